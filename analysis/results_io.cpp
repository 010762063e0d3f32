#include "analysis/results_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "analysis/descriptions.h"
#include "analysis/h5.h"

namespace shakebox::analysis {

namespace {

constexpr const char* kFormat = "shakebox-analysis";

using h5::Handle;
using h5::Location;
using h5::setAttribute;

Location at(const Handle& h, const Location& parent, const std::string& name) {
  return Location{h.get(), parent.file, parent.child(name)};
}

std::vector<hsize_t> gridDims(const VelocityField& f) {
  return {static_cast<hsize_t>(f.ny()), static_cast<hsize_t>(f.nx())};
}

// ---- writing -------------------------------------------------------------

void writeWindow(const Location& root, const Window& w) {
  Handle g = h5::createGroup(root, "window");
  const Location l = at(g, root, "window");
  setAttribute(l, "frames_per_period", w.frames_per_period);
  setAttribute(l, "strobe_offset", w.strobe_offset);
  setAttribute(l, "requested_first_period", w.requested_first_period);
  setAttribute(l, "requested_periods", w.requested_periods);
  setAttribute(l, "first_period", w.first_period);
  setAttribute(l, "periods", w.periods);
  setAttribute(l, "periods_available", w.periods_available);
  setAttribute(l, "begin_s", w.begin_s);
  setAttribute(l, "end_s", w.end_s);
  setAttribute(l, "mean_period_s", w.mean_period_s);
  setAttribute(l, "mean_frequency_hz", w.mean_frequency_hz);
  setAttribute(l, "shortened", w.shortened);
}

void writeField(const Location& root, const VelocityField& f) {
  Handle g = h5::createGroup(root, "velocity_field");
  const Location l = at(g, root, "velocity_field");
  const auto dims = gridDims(f);
  h5::writeDataset(l, "x_edges_cm", f.x_edges_cm, "cm");
  h5::writeDataset(l, "y_edges_cm", f.y_edges_cm, "cm");
  h5::writeDataset(l, "vx_cm_per_s", f.vx_cm_per_s, "cm s-1", dims);
  h5::writeDataset(l, "vy_cm_per_s", f.vy_cm_per_s, "cm s-1", dims);
  h5::writeDataset(l, "speed_cm_per_s", f.speed_cm_per_s, "cm s-1", dims);
  h5::writeDataset(l, "mean_abs_speed_cm_per_s", f.mean_abs_speed_cm_per_s, "cm s-1", dims);
  h5::writeDataset(l, "vorticity_per_s", f.vorticity_per_s, "s-1", dims);
  h5::writeDataset(l, "count", f.count, "1", dims);
  h5::writeDataset(l, "mask", f.mask, "1", dims);
  h5::writeDataset(l, "vorticity_mask", f.vorticity_mask, "1", dims);
  setAttribute(l, "min_count", f.min_count);
  setAttribute(l, "samples_outside", f.samples_outside);
  setAttribute(l, "cell_cm", f.cell_cm);
  setAttribute(l, "include_intruder", f.include_intruder);
  setAttribute(l, "layout",
               "row-major [ny][nx]; row j counts up from the floor, column i from x = 0");
}

void writeFlux(const Location& root, const FluxProfile& f) {
  Handle g = h5::createGroup(root, "flux");
  const Location l = at(g, root, "flux");
  h5::writeDataset(l, "height_cm", f.height_cm, "cm");
  h5::writeDataset(l, "j_centre_count", f.j_centre_count, "particles");
  h5::writeDataset(l, "j_walls_count", f.j_walls_count, "particles");
  h5::writeDataset(l, "j_centre_particles_per_period", f.j_centre_particles_per_period,
                   "particles per period");
  h5::writeDataset(l, "j_walls_particles_per_period", f.j_walls_particles_per_period,
                   "particles per period");
  h5::writeDataset(l, "phi_particles_per_period", f.phi_particles_per_period,
                   "particles per period");
  h5::writeDataset(l, "phi_stderr_particles_per_period", f.phi_stderr_particles_per_period,
                   "particles per period");
  setAttribute(l, "has_stderr", f.has_stderr);
  setAttribute(l, "blocks", f.blocks);
  setAttribute(l, "periods", f.periods);
  setAttribute(l, "box_width_cm", f.box_width_cm);
  setAttribute(l, "centre_half_width_cm", f.centre_half_width_cm);
  setAttribute(l, "surface_height_cm", f.surface.mean_cm);
  setAttribute(l, "surface_height_std_cm", f.surface.std_cm);
  setAttribute(l, "surface_column_cm", f.surface.column_cm);
  setAttribute(l, "surface_given", f.surface.given);
  setAttribute(l, "surface_definition", f.surface.definition);
  setAttribute(l, "include_intruder", f.include_intruder);
  if (f.bands_by_flow) {  // (only then: files of a box with walls keep their bytes)
    setAttribute(l, "bands", "rising and sinking columns (periodic x)");
    setAttribute(l, "flow_column_cm", f.flow_column_cm);
  }
}

void writeIntruder(const Location& root, const IntruderResult& r) {
  Handle g = h5::createGroup(root, "intruder");
  const Location l = at(g, root, "intruder");
  h5::writeDataset(l, "time_s", r.time_s, "s");
  h5::writeDataset(l, "height_cm", r.height_cm, "cm");
  h5::writeDataset(l, "x_cm", r.x_cm, "cm");
  h5::writeDataset(l, "top_autocorrelation_lag_s", r.top_autocorrelation_lag_s, "s");
  h5::writeDataset(l, "top_autocorrelation", r.top_autocorrelation, "1");
  setAttribute(l, "source", r.source);
  setAttribute(l, "radius_cm", r.radius_cm);
  setAttribute(l, "start_height_cm", r.start_height_cm);
  setAttribute(l, "threshold_cm", r.threshold_cm);
  setAttribute(l, "rose", r.rose);
  setAttribute(l, "waiting_time_s", r.waiting_time_s);
  setAttribute(l, "has_top_phase", r.has_top_phase);
  setAttribute(l, "at_top", r.at_top);
  setAttribute(l, "top_drift_cm_per_s", r.top_drift_cm_per_s);
  setAttribute(l, "top_fraction", r.top_fraction);
  setAttribute(l, "arrival_time_s", r.arrival_time_s);
  setAttribute(l, "top_duration_s", r.top_duration_s);
  setAttribute(l, "top_mean_height_cm", r.top_mean_height_cm);
  setAttribute(l, "top_std_height_cm", r.top_std_height_cm);
  setAttribute(l, "top_amplitude_cm", r.top_amplitude_cm);
  setAttribute(l, "has_period", r.has_period);
  setAttribute(l, "top_period_s", r.top_period_s);
  setAttribute(l, "top_regularity", r.top_regularity);
}

void writeRingValues(const Location& parent, const std::string& name, const RingValues& v) {
  Handle g = h5::createGroup(parent, name);
  const Location l = at(g, parent, name);
  setAttribute(l, "mean_force_dyn", v.mean_force_dyn);
  setAttribute(l, "mean_force_stderr_dyn", v.mean_force_stderr_dyn);
  setAttribute(l, "temperature_cm2_per_s2", v.temperature_cm2_per_s2);
  setAttribute(l, "temperature_stderr_cm2_per_s2", v.temperature_stderr_cm2_per_s2);
  setAttribute(l, "mean_grains", v.mean_grains);
  setAttribute(l, "frames", v.frames);
}

void writeRingExcess(const Location& parent, const std::string& name, const RingExcess& e) {
  Handle g = h5::createGroup(parent, name);
  const Location l = at(g, parent, name);
  setAttribute(l, "force_percent", e.force_percent);
  setAttribute(l, "force_stderr_percent", e.force_stderr_percent);
  setAttribute(l, "temperature_percent", e.temperature_percent);
  setAttribute(l, "temperature_stderr_percent", e.temperature_stderr_percent);
}

void writeRing(const Location& root, const ForceRingResult& r) {
  Handle g = h5::createGroup(root, "force_ring");
  const Location l = at(g, root, "force_ring");
  h5::writeDataset(l, "time_s", r.time_s, "s");
  h5::writeDataset(l, "mean_force_dyn", r.mean_force_dyn, "dyn");
  setAttribute(l, "inner_cm", r.inner_cm);
  setAttribute(l, "outer_cm", r.outer_cm);
  setAttribute(l, "frames", r.frames);
  setAttribute(l, "blocks", r.blocks);
  setAttribute(l, "has_pair", r.has_pair);
  setAttribute(l, "pair_source", r.pair_source);
  writeRingValues(l, "whole", r.whole);
  writeRingValues(l, "lower", r.lower);
  writeRingValues(l, "upper", r.upper);
  if (!r.has_pair) return;
  Handle pg = h5::createGroup(l, "pair");
  const Location pl = at(pg, l, "pair");
  writeRingValues(pl, "whole", r.pair_whole);
  writeRingValues(pl, "lower", r.pair_lower);
  writeRingValues(pl, "upper", r.pair_upper);
  Handle eg = h5::createGroup(l, "excess");
  const Location el = at(eg, l, "excess");
  writeRingExcess(el, "whole", r.excess_whole);
  writeRingExcess(el, "lower", r.excess_lower);
  writeRingExcess(el, "upper", r.excess_upper);
}

void writeTransition(const Location& parent, const std::string& name, const RampTransition& t) {
  Handle g = h5::createGroup(parent, name);
  const Location l = at(g, parent, name);
  setAttribute(l, "found", t.found);
  setAttribute(l, "frequency_hz", t.frequency_hz);
  setAttribute(l, "resolution_hz", t.resolution_hz);
  setAttribute(l, "step_fit_found", t.step_fit_found);
  setAttribute(l, "step_fit_hz", t.step_fit_hz);
  setAttribute(l, "low_mean_particles", t.low_mean_particles);
  setAttribute(l, "low_std_particles", t.low_std_particles);
  setAttribute(l, "threshold_particles", t.threshold_particles);
  setAttribute(l, "periods", t.periods);
}

void writeRamp(const Location& root, const RampResult& r) {
  Handle g = h5::createGroup(root, "ramp");
  const Location l = at(g, root, "ramp");
  h5::writeDataset(l, "time_s", r.time_s, "s");
  h5::writeDataset(l, "frequency_hz", r.frequency_hz, "Hz");
  h5::writeDataset(l, "flux_particles", r.flux_particles, "particles per period");
  h5::writeDataset(l, "branch", r.branch, "1");
  setAttribute(l, "plane_height_cm", r.plane_height_cm);
  setAttribute(l, "running_mean_periods", r.running_mean_periods);
  setAttribute(l, "threshold_sigmas", r.threshold_sigmas);
  setAttribute(l, "reference_fraction", r.reference_fraction);
  setAttribute(l, "has_hysteresis", r.has_hysteresis);
  setAttribute(l, "hysteresis_hz", r.hysteresis_hz);
  writeTransition(l, "rising", r.rising);
  writeTransition(l, "falling", r.falling);
}

void writeFields(const Location& root, const ContinuumFields& f) {
  Handle g = h5::createGroup(root, "fields");
  const Location l = at(g, root, "fields");
  const auto ny = static_cast<hsize_t>(f.ny()), nx = static_cast<hsize_t>(f.nx());
  const std::vector<hsize_t> cells{ny, nx}, vectors{ny, nx, 2}, tensors{ny, nx, 2, 2};
  h5::writeDataset(l, "x_cm", f.x_cm, "cm");
  h5::writeDataset(l, "y_cm", f.y_cm, "cm");
  h5::writeDataset(l, "frame", f.frame, "1");
  h5::writeDataset(l, "frame_time_s", f.frame_time_s, "s");
  h5::writeDataset(l, "density", f.density_g_per_cm2, "g cm-2", cells);
  h5::writeDataset(l, "velocity", f.velocity_cm_per_s, "cm s-1", vectors);
  h5::writeDataset(l, "temperature", f.temperature_cm2_per_s2, "cm2 s-2", cells);
  h5::writeDataset(l, "kinetic_stress", f.kinetic_stress_dyn_per_cm, "dyn cm-1", tensors);
  h5::writeDataset(l, "stress", f.stress_dyn_per_cm, "dyn cm-1", tensors);
  h5::writeDataset(l, "pressure", f.pressure_dyn_per_cm, "dyn cm-1", cells);
  h5::writeDataset(l, "shear_stress", f.shear_stress_dyn_per_cm, "dyn cm-1", cells);
  h5::writeDataset(l, "principal_stress", f.principal_stress_dyn_per_cm, "dyn cm-1", vectors);
  h5::writeDataset(l, "principal_angle", f.principal_angle_rad, "rad", cells);
  h5::writeDataset(l, "mask", f.mask, "1", cells);
  if (f.has_contacts) {
    h5::writeDataset(l, "contact_stress", f.contact_stress_dyn_per_cm, "dyn cm-1", tensors);
    h5::writeDataset(l, "fabric", f.fabric, "1", tensors);
    h5::writeDataset(l, "fabric_anisotropy", f.fabric_anisotropy, "1", cells);
    h5::writeDataset(l, "contact_density", f.contact_density_per_cm2, "cm-2", cells);
  }
  const auto frames = static_cast<hsize_t>(f.frame.size());
  if (!f.frame_density_g_per_cm2.empty()) {
    Handle pg = h5::createGroup(l, "frames");
    const Location pl = at(pg, l, "frames");
    h5::writeDataset(pl, "density", f.frame_density_g_per_cm2, "g cm-2", {frames, ny, nx});
    h5::writeDataset(pl, "velocity", f.frame_velocity_cm_per_s, "cm s-1", {frames, ny, nx, 2});
    if (f.has_contacts)
      h5::writeDataset(pl, "contact_stress", f.frame_contact_stress_dyn_per_cm, "dyn cm-1",
                       {frames, ny, nx, 2, 2});
  }
  setAttribute(l, "kernel", f.kernel);
  setAttribute(l, "width_cm", f.width_cm);
  setAttribute(l, "cutoff_cm", f.cutoff_cm);
  setAttribute(l, "cell_cm", f.cell_cm);
  setAttribute(l, "min_density_fraction", f.min_density_fraction);
  setAttribute(l, "has_contacts", f.has_contacts);
  setAttribute(l, "material_mass_g", f.material_mass_g);
  setAttribute(l, "mass_in_grid_g", f.mass_in_grid_g);
  setAttribute(l, "mean_contacts", f.mean_contacts);
  setAttribute(l, "mean_wall_contacts", f.mean_wall_contacts);
  setAttribute(l, "layout",
               "cells row-major [ny][nx] at (x_cm[i], y_cm[j]), box frame; vectors [..][2] (x, "
               "y); tensors [..][2][2] row = force component, column = branch component; "
               "stresses positive in compression");
}

// ---- reading -------------------------------------------------------------

std::size_t sizeAttr(const Location& l, const char* name) {
  const std::int64_t v = h5::intAttribute(l, name);
  if (v < 0) throw Error(l.file + ": attribute " + l.path + "@" + name + " is negative");
  return static_cast<std::size_t>(v);
}
bool boolAttr(const Location& l, const char* name) {
  return h5::intAttribute(l, name) != 0;
}

Window readWindow(const Location& root) {
  Handle g = h5::openGroup(root, "window");
  const Location l = at(g, root, "window");
  Window w;
  w.frames_per_period = static_cast<int>(h5::intAttribute(l, "frames_per_period"));
  w.strobe_offset = sizeAttr(l, "strobe_offset");
  w.requested_first_period = sizeAttr(l, "requested_first_period");
  w.requested_periods = sizeAttr(l, "requested_periods");
  w.first_period = sizeAttr(l, "first_period");
  w.periods = sizeAttr(l, "periods");
  w.periods_available = sizeAttr(l, "periods_available");
  w.begin_s = h5::doubleAttribute(l, "begin_s");
  w.end_s = h5::doubleAttribute(l, "end_s");
  w.mean_period_s = h5::doubleAttribute(l, "mean_period_s");
  w.mean_frequency_hz = h5::doubleAttribute(l, "mean_frequency_hz");
  w.shortened = boolAttr(l, "shortened");
  return w;
}

template <class T>
std::vector<T> readCells(const Location& l, const char* name, std::size_t cells) {
  std::vector<T> v = h5::readDataset<T>(l, name);
  if (v.size() != cells) {
    throw Error(l.file + ": dataset " + l.child(name) + " has " + std::to_string(v.size()) +
                " values, the grid has " + std::to_string(cells) + " cells");
  }
  return v;
}

VelocityField readField(const Location& root) {
  Handle g = h5::openGroup(root, "velocity_field");
  const Location l = at(g, root, "velocity_field");
  VelocityField f;
  f.x_edges_cm = h5::readDataset<double>(l, "x_edges_cm");
  f.y_edges_cm = h5::readDataset<double>(l, "y_edges_cm");
  const std::size_t cells = f.nx() * f.ny();
  f.vx_cm_per_s = readCells<double>(l, "vx_cm_per_s", cells);
  f.vy_cm_per_s = readCells<double>(l, "vy_cm_per_s", cells);
  f.speed_cm_per_s = readCells<double>(l, "speed_cm_per_s", cells);
  f.mean_abs_speed_cm_per_s = readCells<double>(l, "mean_abs_speed_cm_per_s", cells);
  f.vorticity_per_s = readCells<double>(l, "vorticity_per_s", cells);
  f.count = readCells<std::int64_t>(l, "count", cells);
  f.mask = readCells<std::uint8_t>(l, "mask", cells);
  f.vorticity_mask = readCells<std::uint8_t>(l, "vorticity_mask", cells);
  f.min_count = h5::intAttribute(l, "min_count");
  f.samples_outside = h5::intAttribute(l, "samples_outside");
  f.cell_cm = h5::doubleAttribute(l, "cell_cm");
  f.include_intruder = boolAttr(l, "include_intruder");
  return f;
}

template <class T>
std::vector<T> readLines(const Location& l, const char* name, std::size_t lines) {
  std::vector<T> v = h5::readDataset<T>(l, name);
  if (v.size() != lines) {
    throw Error(l.file + ": dataset " + l.child(name) + " has " + std::to_string(v.size()) +
                " values, expected " + std::to_string(lines));
  }
  return v;
}

FluxProfile readFlux(const Location& root) {
  Handle g = h5::openGroup(root, "flux");
  const Location l = at(g, root, "flux");
  FluxProfile f;
  f.height_cm = h5::readDataset<double>(l, "height_cm");
  const std::size_t n = f.height_cm.size();
  f.j_centre_count = readLines<std::int64_t>(l, "j_centre_count", n);
  f.j_walls_count = readLines<std::int64_t>(l, "j_walls_count", n);
  f.j_centre_particles_per_period = readLines<double>(l, "j_centre_particles_per_period", n);
  f.j_walls_particles_per_period = readLines<double>(l, "j_walls_particles_per_period", n);
  f.phi_particles_per_period = readLines<double>(l, "phi_particles_per_period", n);
  f.phi_stderr_particles_per_period = readLines<double>(l, "phi_stderr_particles_per_period", n);
  f.has_stderr = boolAttr(l, "has_stderr");
  f.blocks = sizeAttr(l, "blocks");
  f.periods = sizeAttr(l, "periods");
  f.box_width_cm = h5::doubleAttribute(l, "box_width_cm");
  f.centre_half_width_cm = h5::doubleAttribute(l, "centre_half_width_cm");
  f.surface.mean_cm = h5::doubleAttribute(l, "surface_height_cm");
  f.surface.std_cm = h5::doubleAttribute(l, "surface_height_std_cm");
  f.surface.column_cm = h5::doubleAttribute(l, "surface_column_cm");
  f.surface.given = boolAttr(l, "surface_given");
  f.surface.definition = h5::stringAttribute(l, "surface_definition");
  f.include_intruder = boolAttr(l, "include_intruder");
  f.bands_by_flow = h5::hasAttribute(l, "flow_column_cm");
  if (f.bands_by_flow) f.flow_column_cm = h5::doubleAttribute(l, "flow_column_cm");
  return f;
}

IntruderResult readIntruder(const Location& root) {
  Handle g = h5::openGroup(root, "intruder");
  const Location l = at(g, root, "intruder");
  IntruderResult r;
  r.time_s = h5::readDataset<double>(l, "time_s");
  r.height_cm = readLines<double>(l, "height_cm", r.time_s.size());
  r.x_cm = readLines<double>(l, "x_cm", r.time_s.size());
  r.top_autocorrelation_lag_s = h5::readDataset<double>(l, "top_autocorrelation_lag_s");
  r.top_autocorrelation =
      readLines<double>(l, "top_autocorrelation", r.top_autocorrelation_lag_s.size());
  r.source = h5::stringAttribute(l, "source");
  r.radius_cm = h5::doubleAttribute(l, "radius_cm");
  r.start_height_cm = h5::doubleAttribute(l, "start_height_cm");
  r.threshold_cm = h5::doubleAttribute(l, "threshold_cm");
  r.rose = boolAttr(l, "rose");
  r.waiting_time_s = h5::doubleAttribute(l, "waiting_time_s");
  r.has_top_phase = boolAttr(l, "has_top_phase");
  r.at_top = boolAttr(l, "at_top");
  r.top_drift_cm_per_s = h5::doubleAttribute(l, "top_drift_cm_per_s");
  r.top_fraction = h5::doubleAttribute(l, "top_fraction");
  r.arrival_time_s = h5::doubleAttribute(l, "arrival_time_s");
  r.top_duration_s = h5::doubleAttribute(l, "top_duration_s");
  r.top_mean_height_cm = h5::doubleAttribute(l, "top_mean_height_cm");
  r.top_std_height_cm = h5::doubleAttribute(l, "top_std_height_cm");
  r.top_amplitude_cm = h5::doubleAttribute(l, "top_amplitude_cm");
  r.has_period = boolAttr(l, "has_period");
  r.top_period_s = h5::doubleAttribute(l, "top_period_s");
  r.top_regularity = h5::doubleAttribute(l, "top_regularity");
  return r;
}

RingValues readRingValues(const Location& parent, const std::string& name) {
  Handle g = h5::openGroup(parent, name);
  const Location l = at(g, parent, name);
  RingValues v;
  v.mean_force_dyn = h5::doubleAttribute(l, "mean_force_dyn");
  v.mean_force_stderr_dyn = h5::doubleAttribute(l, "mean_force_stderr_dyn");
  v.temperature_cm2_per_s2 = h5::doubleAttribute(l, "temperature_cm2_per_s2");
  v.temperature_stderr_cm2_per_s2 = h5::doubleAttribute(l, "temperature_stderr_cm2_per_s2");
  v.mean_grains = h5::doubleAttribute(l, "mean_grains");
  v.frames = sizeAttr(l, "frames");
  return v;
}

RingExcess readRingExcess(const Location& parent, const std::string& name) {
  Handle g = h5::openGroup(parent, name);
  const Location l = at(g, parent, name);
  RingExcess e;
  e.force_percent = h5::doubleAttribute(l, "force_percent");
  e.force_stderr_percent = h5::doubleAttribute(l, "force_stderr_percent");
  e.temperature_percent = h5::doubleAttribute(l, "temperature_percent");
  e.temperature_stderr_percent = h5::doubleAttribute(l, "temperature_stderr_percent");
  return e;
}

ForceRingResult readRing(const Location& root) {
  Handle g = h5::openGroup(root, "force_ring");
  const Location l = at(g, root, "force_ring");
  ForceRingResult r;
  r.time_s = h5::readDataset<double>(l, "time_s");
  r.mean_force_dyn = readLines<double>(l, "mean_force_dyn", r.time_s.size());
  r.inner_cm = h5::doubleAttribute(l, "inner_cm");
  r.outer_cm = h5::doubleAttribute(l, "outer_cm");
  r.frames = sizeAttr(l, "frames");
  r.blocks = sizeAttr(l, "blocks");
  r.has_pair = boolAttr(l, "has_pair");
  r.pair_source = h5::stringAttribute(l, "pair_source");
  r.whole = readRingValues(l, "whole");
  r.lower = readRingValues(l, "lower");
  r.upper = readRingValues(l, "upper");
  if (!r.has_pair) return r;
  Handle pg = h5::openGroup(l, "pair");
  const Location pl = at(pg, l, "pair");
  r.pair_whole = readRingValues(pl, "whole");
  r.pair_lower = readRingValues(pl, "lower");
  r.pair_upper = readRingValues(pl, "upper");
  Handle eg = h5::openGroup(l, "excess");
  const Location el = at(eg, l, "excess");
  r.excess_whole = readRingExcess(el, "whole");
  r.excess_lower = readRingExcess(el, "lower");
  r.excess_upper = readRingExcess(el, "upper");
  return r;
}

ContinuumFields readFields(const Location& root) {
  Handle g = h5::openGroup(root, "fields");
  const Location l = at(g, root, "fields");
  ContinuumFields f;
  f.x_cm = h5::readDataset<double>(l, "x_cm");
  f.y_cm = h5::readDataset<double>(l, "y_cm");
  const std::size_t cells = f.nx() * f.ny();
  f.frame = h5::readDataset<std::int64_t>(l, "frame");
  f.frame_time_s = readLines<double>(l, "frame_time_s", f.frame.size());
  f.density_g_per_cm2 = readCells<double>(l, "density", cells);
  f.velocity_cm_per_s = readCells<double>(l, "velocity", 2 * cells);
  f.temperature_cm2_per_s2 = readCells<double>(l, "temperature", cells);
  f.kinetic_stress_dyn_per_cm = readCells<double>(l, "kinetic_stress", 4 * cells);
  f.stress_dyn_per_cm = readCells<double>(l, "stress", 4 * cells);
  f.pressure_dyn_per_cm = readCells<double>(l, "pressure", cells);
  f.shear_stress_dyn_per_cm = readCells<double>(l, "shear_stress", cells);
  f.principal_stress_dyn_per_cm = readCells<double>(l, "principal_stress", 2 * cells);
  f.principal_angle_rad = readCells<double>(l, "principal_angle", cells);
  f.mask = readCells<std::uint8_t>(l, "mask", cells);
  f.has_contacts = boolAttr(l, "has_contacts");
  if (f.has_contacts) {
    f.contact_stress_dyn_per_cm = readCells<double>(l, "contact_stress", 4 * cells);
    f.fabric = readCells<double>(l, "fabric", 4 * cells);
    f.fabric_anisotropy = readCells<double>(l, "fabric_anisotropy", cells);
    f.contact_density_per_cm2 = readCells<double>(l, "contact_density", cells);
  }
  if (h5::exists(l, "frames")) {
    Handle pg = h5::openGroup(l, "frames");
    const Location pl = at(pg, l, "frames");
    const std::size_t n = f.frame.size();
    f.frame_density_g_per_cm2 = readCells<double>(pl, "density", n * cells);
    f.frame_velocity_cm_per_s = readCells<double>(pl, "velocity", 2 * n * cells);
    if (f.has_contacts)
      f.frame_contact_stress_dyn_per_cm = readCells<double>(pl, "contact_stress", 4 * n * cells);
  }
  f.kernel = h5::stringAttribute(l, "kernel");
  f.width_cm = h5::doubleAttribute(l, "width_cm");
  f.cutoff_cm = h5::doubleAttribute(l, "cutoff_cm");
  f.cell_cm = h5::doubleAttribute(l, "cell_cm");
  f.min_density_fraction = h5::doubleAttribute(l, "min_density_fraction");
  f.material_mass_g = h5::doubleAttribute(l, "material_mass_g");
  f.mass_in_grid_g = h5::doubleAttribute(l, "mass_in_grid_g");
  f.mean_contacts = h5::doubleAttribute(l, "mean_contacts");
  f.mean_wall_contacts = h5::doubleAttribute(l, "mean_wall_contacts");
  return f;
}

RampTransition readTransition(const Location& parent, const std::string& name) {
  Handle g = h5::openGroup(parent, name);
  const Location l = at(g, parent, name);
  RampTransition t;
  t.found = boolAttr(l, "found");
  t.frequency_hz = h5::doubleAttribute(l, "frequency_hz");
  t.resolution_hz = h5::doubleAttribute(l, "resolution_hz");
  t.step_fit_found = boolAttr(l, "step_fit_found");
  t.step_fit_hz = h5::doubleAttribute(l, "step_fit_hz");
  t.low_mean_particles = h5::doubleAttribute(l, "low_mean_particles");
  t.low_std_particles = h5::doubleAttribute(l, "low_std_particles");
  t.threshold_particles = h5::doubleAttribute(l, "threshold_particles");
  t.periods = sizeAttr(l, "periods");
  return t;
}

RampResult readRamp(const Location& root) {
  Handle g = h5::openGroup(root, "ramp");
  const Location l = at(g, root, "ramp");
  RampResult r;
  r.time_s = h5::readDataset<double>(l, "time_s");
  r.frequency_hz = readLines<double>(l, "frequency_hz", r.time_s.size());
  r.flux_particles = readLines<double>(l, "flux_particles", r.time_s.size());
  r.branch = readLines<std::int8_t>(l, "branch", r.time_s.size());
  r.plane_height_cm = h5::doubleAttribute(l, "plane_height_cm");
  r.running_mean_periods = sizeAttr(l, "running_mean_periods");
  r.threshold_sigmas = h5::doubleAttribute(l, "threshold_sigmas");
  r.reference_fraction = h5::doubleAttribute(l, "reference_fraction");
  r.has_hysteresis = boolAttr(l, "has_hysteresis");
  r.hysteresis_hz = h5::doubleAttribute(l, "hysteresis_hz");
  r.rising = readTransition(l, "rising");
  r.falling = readTransition(l, "falling");
  return r;
}

}  // namespace

void writeAnalysis(const std::string& path, const AnalysisResults& r) {
  h5::QuietErrors quiet;
  Handle file = h5::createFile(path);
  const Location root{file.get(), path, "/"};
  setAttribute(root, "format", kFormat);
  setAttribute(root, "format_version", kResultsFormatVersion);
  setAttribute(root, "creator", r.creator);
  setAttribute(root, "source", r.source);
  setAttribute(root, "source_seed", r.source_seed);
  setAttribute(root, "box_width_cm", r.box_width_cm);
  setAttribute(root, "grains", r.grains);
  setAttribute(root, "has_intruder_particle", r.has_intruder_particle);
  setAttribute(root, "notes", r.notes);
  setAttribute(root, "warnings", r.warnings);
  h5::writeScalarString(root, "source_config_toml", r.source_config_toml);
  writeWindow(root, r.window);
  if (r.has_velocity_field) writeField(root, r.velocity_field);
  if (r.has_flux) writeFlux(root, r.flux);
  if (r.has_intruder) writeIntruder(root, r.intruder);
  if (r.has_force_ring) writeRing(root, r.force_ring);
  if (r.has_ramp) writeRamp(root, r.ramp);
  if (r.has_fields) writeFields(root, r.fields);
  describeDatasets(file.get(), path);
  if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) throw Error(path + ": cannot flush");
}

bool isAnalysisFile(const std::string& path) {
  try {
    h5::QuietErrors quiet;
    Handle file = h5::openFileReadOnly(path);
    const Location root{file.get(), path, "/"};
    return h5::hasAttribute(root, "format") && h5::stringAttribute(root, "format") == kFormat;
  } catch (const std::exception&) {
    return false;
  }
}

AnalysisResults readAnalysis(const std::string& path) {
  h5::QuietErrors quiet;
  Handle file = h5::openFileReadOnly(path);
  const Location root{file.get(), path, "/"};
  if (!h5::hasAttribute(root, "format") || h5::stringAttribute(root, "format") != kFormat) {
    throw Error(path + ": not a shakebox analysis file (the root has no format = \"" +
                std::string(kFormat) + "\" attribute; is it a trajectory? try 'shakebox inspect')");
  }
  AnalysisResults r;
  r.format_version = static_cast<int>(h5::intAttribute(root, "format_version"));
  if (r.format_version > kResultsFormatVersion) {
    throw Error(path + ": analysis format version " + std::to_string(r.format_version) +
                " is newer than this shakebox reads (" + std::to_string(kResultsFormatVersion) +
                ")");
  }
  r.creator = h5::stringAttribute(root, "creator");
  r.source = h5::stringAttribute(root, "source");
  r.source_seed = h5::uint64Attribute(root, "source_seed");
  r.box_width_cm = h5::doubleAttribute(root, "box_width_cm");
  r.grains = sizeAttr(root, "grains");
  r.has_intruder_particle = boolAttr(root, "has_intruder_particle");
  r.notes = h5::stringArrayAttribute(root, "notes");
  r.warnings = h5::stringArrayAttribute(root, "warnings");
  r.source_config_toml = h5::readScalarString(root, "source_config_toml");
  r.window = readWindow(root);
  r.has_velocity_field = h5::exists(root, "velocity_field");
  if (r.has_velocity_field) r.velocity_field = readField(root);
  r.has_flux = h5::exists(root, "flux");
  if (r.has_flux) r.flux = readFlux(root);
  r.has_intruder = h5::exists(root, "intruder");
  if (r.has_intruder) r.intruder = readIntruder(root);
  r.has_force_ring = h5::exists(root, "force_ring");
  if (r.has_force_ring) r.force_ring = readRing(root);
  r.has_ramp = h5::exists(root, "ramp");
  if (r.has_ramp) r.ramp = readRamp(root);
  r.has_fields = h5::exists(root, "fields");
  if (r.has_fields) r.fields = readFields(root);
  return r;
}

// ---- CSV -----------------------------------------------------------------

namespace {

class Csv {
 public:
  Csv(const std::filesystem::path& path, const std::string& header) : path_(path), out_(path) {
    if (!out_) throw Error(path.string() + ": cannot write the CSV file");
    out_ << std::setprecision(12) << header << '\n';
  }
  template <class... T>
  void row(const T&... v) {
    bool first = true;
    ((out_ << (first ? "" : ",") << v, first = false), ...);
    out_ << '\n';
  }
  std::string close() {
    out_.close();
    if (!out_) throw Error(path_.string() + ": write failed");
    return path_.string();
  }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void ringRows(Csv& csv, const std::string& run, const RingValues& w, const RingValues& lo,
              const RingValues& up) {
  for (const auto& [name, v] :
       {std::pair<const char*, const RingValues*>{"whole", &w}, {"lower", &lo}, {"upper", &up}}) {
    csv.row(run, name, v->mean_force_dyn, v->mean_force_stderr_dyn, v->temperature_cm2_per_s2,
            v->temperature_stderr_cm2_per_s2, v->mean_grains, v->frames);
  }
}

}  // namespace

std::vector<std::string> writeCsv(const std::string& directory, const AnalysisResults& r) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw Error(directory + ": cannot create the CSV folder: " + ec.message());
  const fs::path dir(directory);
  std::vector<std::string> written;
  if (r.has_velocity_field) {
    const VelocityField& f = r.velocity_field;
    Csv csv(dir / "velocity_field.csv",
            "i,j,x_lo_cm,x_hi_cm,y_lo_cm,y_hi_cm,vx_cm_per_s,vy_cm_per_s,speed_cm_per_s,"
            "mean_abs_speed_cm_per_s,vorticity_per_s,count,mask,vorticity_mask");
    for (std::size_t j = 0; j < f.ny(); ++j) {
      for (std::size_t i = 0; i < f.nx(); ++i) {
        const std::size_t c = f.index(i, j);
        csv.row(i, j, f.x_edges_cm[i], f.x_edges_cm[i + 1], f.y_edges_cm[j], f.y_edges_cm[j + 1],
                f.vx_cm_per_s[c], f.vy_cm_per_s[c], f.speed_cm_per_s[c],
                f.mean_abs_speed_cm_per_s[c], f.vorticity_per_s[c], f.count[c],
                static_cast<int>(f.mask[c]), static_cast<int>(f.vorticity_mask[c]));
      }
    }
    written.push_back(csv.close());
  }
  if (r.has_flux) {
    const FluxProfile& f = r.flux;
    Csv csv(dir / "flux.csv",
            "height_cm,phi_particles_per_period,phi_stderr_particles_per_period,"
            "j_centre_particles_per_period,j_walls_particles_per_period,j_centre_count,"
            "j_walls_count");
    for (std::size_t k = 0; k < f.height_cm.size(); ++k) {
      csv.row(f.height_cm[k], f.phi_particles_per_period[k], f.phi_stderr_particles_per_period[k],
              f.j_centre_particles_per_period[k], f.j_walls_particles_per_period[k],
              f.j_centre_count[k], f.j_walls_count[k]);
    }
    written.push_back(csv.close());
  }
  if (r.has_intruder) {
    const IntruderResult& in = r.intruder;
    Csv csv(dir / "intruder.csv", "time_s,height_cm,x_cm");
    for (std::size_t k = 0; k < in.time_s.size(); ++k) {
      csv.row(in.time_s[k], in.height_cm[k], in.x_cm[k]);
    }
    written.push_back(csv.close());
  }
  if (r.has_force_ring) {
    const ForceRingResult& fr = r.force_ring;
    Csv series(dir / "force_ring.csv", "time_s,mean_force_dyn");
    for (std::size_t k = 0; k < fr.time_s.size(); ++k)
      series.row(fr.time_s[k], fr.mean_force_dyn[k]);
    written.push_back(series.close());
    Csv summary(dir / "force_ring_summary.csv",
                "run,region,mean_force_dyn,mean_force_stderr_dyn,temperature_cm2_per_s2,"
                "temperature_stderr_cm2_per_s2,mean_grains,frames");
    ringRows(summary, "intruder", fr.whole, fr.lower, fr.upper);
    if (fr.has_pair) ringRows(summary, "pair", fr.pair_whole, fr.pair_lower, fr.pair_upper);
    written.push_back(summary.close());
    if (fr.has_pair) {
      Csv excess(dir / "force_ring_excess.csv",
                 "region,force_percent,force_stderr_percent,temperature_percent,"
                 "temperature_stderr_percent");
      for (const auto& [name, e] :
           {std::pair<const char*, const RingExcess*>{"whole", &fr.excess_whole},
            {"lower", &fr.excess_lower},
            {"upper", &fr.excess_upper}}) {
        excess.row(name, e->force_percent, e->force_stderr_percent, e->temperature_percent,
                   e->temperature_stderr_percent);
      }
      written.push_back(excess.close());
    }
  }
  if (r.has_ramp) {
    const RampResult& rp = r.ramp;
    Csv csv(dir / "ramp.csv", "time_s,frequency_hz,flux_particles,branch");
    for (std::size_t k = 0; k < rp.time_s.size(); ++k) {
      csv.row(rp.time_s[k], rp.frequency_hz[k], rp.flux_particles[k],
              static_cast<int>(rp.branch[k]));
    }
    written.push_back(csv.close());
    Csv summary(dir / "ramp_summary.csv",
                "branch,found,frequency_hz,resolution_hz,step_fit_found,step_fit_hz,"
                "low_mean_particles,low_std_particles,threshold_particles,periods");
    for (const auto& [name, t] :
         {std::pair<const char*, const RampTransition*>{"rising", &rp.rising},
          {"falling", &rp.falling}}) {
      summary.row(name, t->found ? 1 : 0, t->frequency_hz, t->resolution_hz,
                  t->step_fit_found ? 1 : 0, t->step_fit_hz, t->low_mean_particles,
                  t->low_std_particles, t->threshold_particles, t->periods);
    }
    written.push_back(summary.close());
  }
  if (r.has_fields) {
    const ContinuumFields& f = r.fields;
    Csv csv(dir / "fields.csv",
            "i,j,x_cm,y_cm,density_g_per_cm2,vx_cm_per_s,vy_cm_per_s,temperature_cm2_per_s2,"
            "pressure_dyn_per_cm,shear_stress_dyn_per_cm,sxx_dyn_per_cm,sxy_dyn_per_cm,"
            "syx_dyn_per_cm,syy_dyn_per_cm,sigma1_dyn_per_cm,sigma2_dyn_per_cm,"
            "principal_angle_rad,fabric_anisotropy,mask");
    for (std::size_t j = 0; j < f.ny(); ++j)
      for (std::size_t i = 0; i < f.nx(); ++i) {
        const std::size_t c = f.index(i, j);
        csv.row(i, j, f.x_cm[i], f.y_cm[j], f.density_g_per_cm2[c], f.velocity_cm_per_s[2 * c],
                f.velocity_cm_per_s[2 * c + 1], f.temperature_cm2_per_s2[c],
                f.pressure_dyn_per_cm[c], f.shear_stress_dyn_per_cm[c], f.stress_dyn_per_cm[4 * c],
                f.stress_dyn_per_cm[4 * c + 1], f.stress_dyn_per_cm[4 * c + 2],
                f.stress_dyn_per_cm[4 * c + 3], f.principal_stress_dyn_per_cm[2 * c],
                f.principal_stress_dyn_per_cm[2 * c + 1], f.principal_angle_rad[c],
                f.has_contacts ? f.fabric_anisotropy[c] : 0.0, static_cast<int>(f.mask[c]));
      }
    written.push_back(csv.close());
  }
  {
    Csv meta(dir / "analysis_info.csv", "key,value");
    meta.row("source", quoted(r.source));
    meta.row("creator", quoted(r.creator));
    meta.row("window_first_period", r.window.first_period);
    meta.row("window_periods", r.window.periods);
    meta.row("window_begin_s", r.window.begin_s);
    meta.row("window_end_s", r.window.end_s);
    if (r.has_flux) meta.row("surface_height_cm", r.flux.surface.mean_cm);
    for (const auto& n : r.notes) meta.row("note", quoted(n));
    for (const auto& w : r.warnings) meta.row("warning", quoted(w));
    written.push_back(meta.close());
  }
  return written;
}

}  // namespace shakebox::analysis
