// shakebox.analysis: the measurements of SPEC §5 made by the C++ analysis
// (analysis/analyze.h) on a trajectory, returned as dicts of numpy arrays.
#include <functional>
#include <map>
#include <set>
#include <string>

#include <pybind11/stl.h>
#include "analysis/analyze.h"
#include "analysis/results_io.h"
#include "analysis/summary.h"

#include "python/bindings.h"
#include "python/convert.h"

namespace shakebox::python {

namespace {

using namespace analysis;

// Keyword options, named as `shakebox analyze`'s flags (without "--", "_" for "-").
using Setter = std::function<void(AnalysisOptions&, const py::handle&)>;
template <class T>
Setter set(T AnalysisOptions::*field) {
  return [field](AnalysisOptions& o, const py::handle& v) { o.*field = v.cast<T>(); };
}
template <class S, class T>
Setter set(S AnalysisOptions::*part, T S::*field) {
  return [part, field](AnalysisOptions& o, const py::handle& v) { (o.*part).*field = v.cast<T>(); };
}

const std::map<std::string, Setter>& optionSetters() {
  static const std::map<std::string, Setter> setters = {
      {"from_period", set(&AnalysisOptions::first_period)},
      {"periods", set(&AnalysisOptions::periods)},
      {"strobe_offset", set(&AnalysisOptions::strobe_offset)},
      {"include_intruder", set(&AnalysisOptions::include_intruder)},
      {"pair",
       [](AnalysisOptions& o, const py::handle& v) {
         if (!v.is_none()) o.pair_path = pathFrom(py::reinterpret_borrow<py::object>(v));
       }},
      {"cell_cm", set(&AnalysisOptions::field, &FieldOptions::cell_cm)},
      {"min_count", set(&AnalysisOptions::field, &FieldOptions::min_count)},
      {"grid_height_cm", set(&AnalysisOptions::field, &FieldOptions::height_cm)},
      {"surface_cm", set(&AnalysisOptions::surface_cm)},
      {"surface_column_cm", set(&AnalysisOptions::surface, &SurfaceOptions::column_cm)},
      {"lines", set(&AnalysisOptions::flux, &FluxOptions::lines)},
      {"band_cm", set(&AnalysisOptions::flux, &FluxOptions::centre_half_width_cm)},
      {"blocks",
       [](AnalysisOptions& o, const py::handle& v) {
         o.flux.blocks = v.cast<std::size_t>();
         o.ring.blocks = o.flux.blocks;
       }},
      {"rise_threshold_cm", set(&AnalysisOptions::intruder, &IntruderOptions::threshold_cm)},
      {"top_fraction", set(&AnalysisOptions::intruder, &IntruderOptions::top_fraction)},
      {"ring_inner_cm", set(&AnalysisOptions::ring, &RingOptions::inner_cm)},
      {"ring_outer_cm", set(&AnalysisOptions::ring, &RingOptions::outer_cm)},
      {"ramp_plane_cm", set(&AnalysisOptions::ramp, &RampOptions::plane_cm)},
      {"ramp_plane_fraction", set(&AnalysisOptions::ramp_plane_fraction)},
      {"ramp_window", set(&AnalysisOptions::ramp, &RampOptions::running_mean_periods)},
      {"ramp_sigmas", set(&AnalysisOptions::ramp, &RampOptions::threshold_sigmas)},
      {"ramp_reference", set(&AnalysisOptions::ramp, &RampOptions::reference_fraction)},
  };
  return setters;
}

AnalysisOptions optionsFrom(const py::kwargs& kwargs) {
  AnalysisOptions o;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key).cast<std::string>();
    const auto it = optionSetters().find(name);
    if (it == optionSetters().end()) {
      std::string known;
      for (const auto& [k, _] : optionSetters()) known += (known.empty() ? "" : ", ") + k;
      throw py::type_error("unknown analysis option '" + name + "'; known: " + known);
    }
    try {
      it->second(o, value);
    } catch (const py::cast_error&) {
      throw py::type_error("analysis option " + name + " = " + py::repr(value).cast<std::string>() +
                           ": wrong type");
    }
  }
  return o;
}

py::dict windowDict(const Window& w) {
  py::dict d;
  d["frames_per_period"] = w.frames_per_period;
  d["strobe_offset"] = w.strobe_offset;
  d["requested_first_period"] = w.requested_first_period;
  d["requested_periods"] = w.requested_periods;
  d["first_period"] = w.first_period;
  d["periods"] = w.periods;
  d["periods_available"] = w.periods_available;
  d["begin_s"] = w.begin_s;
  d["end_s"] = w.end_s;
  d["mean_period_s"] = w.mean_period_s;
  d["mean_frequency_hz"] = w.mean_frequency_hz;
  d["shortened"] = w.shortened;
  return d;
}

py::dict fieldDict(const VelocityField& v) {
  const std::vector<py::ssize_t> grid{static_cast<py::ssize_t>(v.ny()),
                                      static_cast<py::ssize_t>(v.nx())};
  py::dict d;
  d["x_edges_cm"] = toArray(v.x_edges_cm);
  d["y_edges_cm"] = toArray(v.y_edges_cm);
  d["vx_cm_per_s"] = toArray(v.vx_cm_per_s, grid);
  d["vy_cm_per_s"] = toArray(v.vy_cm_per_s, grid);
  d["speed_cm_per_s"] = toArray(v.speed_cm_per_s, grid);
  d["mean_abs_speed_cm_per_s"] = toArray(v.mean_abs_speed_cm_per_s, grid);
  d["vorticity_per_s"] = toArray(v.vorticity_per_s, grid);
  d["count"] = toArray(v.count, grid);
  d["mask"] = toArray(v.mask, grid).attr("astype")("bool");
  d["vorticity_mask"] = toArray(v.vorticity_mask, grid).attr("astype")("bool");
  d["min_count"] = v.min_count;
  d["samples_outside"] = v.samples_outside;
  d["cell_cm"] = v.cell_cm;
  d["include_intruder"] = v.include_intruder;
  return d;
}

py::dict surfaceDict(const SurfaceHeight& s) {
  return py::dict(py::arg("mean_cm") = s.mean_cm, py::arg("std_cm") = s.std_cm,
                  py::arg("column_cm") = s.column_cm, py::arg("given") = s.given,
                  py::arg("definition") = s.definition);
}

py::dict fluxDict(const FluxProfile& f) {
  py::dict d;
  d["height_cm"] = toArray(f.height_cm);
  d["j_centre_count"] = toArray(f.j_centre_count);
  d["j_walls_count"] = toArray(f.j_walls_count);
  d["j_centre_particles_per_period"] = toArray(f.j_centre_particles_per_period);
  d["j_walls_particles_per_period"] = toArray(f.j_walls_particles_per_period);
  d["phi_particles_per_period"] = toArray(f.phi_particles_per_period);
  d["phi_stderr_particles_per_period"] = toArray(f.phi_stderr_particles_per_period);
  d["has_stderr"] = f.has_stderr;
  d["blocks"] = f.blocks;
  d["periods"] = f.periods;
  d["box_width_cm"] = f.box_width_cm;
  d["centre_half_width_cm"] = f.centre_half_width_cm;
  d["bands_by_flow"] = f.bands_by_flow;  // periodic x: centre = rising columns, walls = sinking
  d["flow_column_cm"] = f.flow_column_cm;
  d["surface"] = surfaceDict(f.surface);
  d["include_intruder"] = f.include_intruder;
  return d;
}

py::dict intruderDict(const IntruderResult& r) {
  py::dict d;
  d["time_s"] = toArray(r.time_s);
  d["height_cm"] = toArray(r.height_cm);
  d["x_cm"] = toArray(r.x_cm);
  d["source"] = r.source;
  d["radius_cm"] = r.radius_cm;
  d["start_height_cm"] = r.start_height_cm;
  d["threshold_cm"] = r.threshold_cm;
  d["rose"] = r.rose;
  d["waiting_time_s"] = r.rose ? py::object(py::float_(r.waiting_time_s)) : py::none();
  d["has_top_phase"] = r.has_top_phase;
  d["at_top"] = r.at_top;
  d["top_fraction"] = r.top_fraction;
  d["arrival_time_s"] = r.arrival_time_s;
  d["top_duration_s"] = r.top_duration_s;
  d["top_drift_cm_per_s"] = r.top_drift_cm_per_s;
  d["top_mean_height_cm"] = r.top_mean_height_cm;
  d["top_std_height_cm"] = r.top_std_height_cm;
  d["top_amplitude_cm"] = r.top_amplitude_cm;
  d["has_period"] = r.has_period;
  d["top_period_s"] = r.top_period_s;
  d["top_regularity"] = r.top_regularity;
  d["top_autocorrelation_lag_s"] = toArray(r.top_autocorrelation_lag_s);
  d["top_autocorrelation"] = toArray(r.top_autocorrelation);
  return d;
}

py::dict ringValuesDict(const RingValues& v) {
  return py::dict(py::arg("mean_force_dyn") = v.mean_force_dyn,
                  py::arg("mean_force_stderr_dyn") = v.mean_force_stderr_dyn,
                  py::arg("temperature_cm2_per_s2") = v.temperature_cm2_per_s2,
                  py::arg("temperature_stderr_cm2_per_s2") = v.temperature_stderr_cm2_per_s2,
                  py::arg("mean_grains") = v.mean_grains, py::arg("frames") = v.frames);
}

py::dict excessDict(const RingExcess& e) {
  return py::dict(py::arg("force_percent") = e.force_percent,
                  py::arg("force_stderr_percent") = e.force_stderr_percent,
                  py::arg("temperature_percent") = e.temperature_percent,
                  py::arg("temperature_stderr_percent") = e.temperature_stderr_percent);
}

py::dict ringDict(const ForceRingResult& f) {
  py::dict d;
  d["inner_cm"] = f.inner_cm;
  d["outer_cm"] = f.outer_cm;
  d["frames"] = f.frames;
  d["blocks"] = f.blocks;
  d["whole"] = ringValuesDict(f.whole);
  d["lower"] = ringValuesDict(f.lower);
  d["upper"] = ringValuesDict(f.upper);
  d["time_s"] = toArray(f.time_s);
  d["mean_force_dyn"] = toArray(f.mean_force_dyn);
  d["has_pair"] = f.has_pair;
  if (f.has_pair) {
    d["pair_source"] = f.pair_source;
    d["pair"] = py::dict(py::arg("whole") = ringValuesDict(f.pair_whole),
                         py::arg("lower") = ringValuesDict(f.pair_lower),
                         py::arg("upper") = ringValuesDict(f.pair_upper));
    d["excess"] = py::dict(py::arg("whole") = excessDict(f.excess_whole),
                           py::arg("lower") = excessDict(f.excess_lower),
                           py::arg("upper") = excessDict(f.excess_upper));
  }
  return d;
}

py::dict transitionDict(const RampTransition& t) {
  py::dict d;
  d["found"] = t.found;
  d["frequency_hz"] = t.frequency_hz;
  d["resolution_hz"] = t.resolution_hz;
  d["step_fit_found"] = t.step_fit_found;
  d["step_fit_hz"] = t.step_fit_hz;
  d["low_mean_particles"] = t.low_mean_particles;
  d["low_std_particles"] = t.low_std_particles;
  d["threshold_particles"] = t.threshold_particles;
  d["periods"] = t.periods;
  return d;
}

py::dict rampDict(const RampResult& r) {
  py::dict d;
  d["plane_height_cm"] = r.plane_height_cm;
  d["time_s"] = toArray(r.time_s);
  d["frequency_hz"] = toArray(r.frequency_hz);
  d["flux_particles"] = toArray(r.flux_particles);
  d["branch"] = toArray(r.branch);
  d["running_mean_periods"] = r.running_mean_periods;
  d["threshold_sigmas"] = r.threshold_sigmas;
  d["reference_fraction"] = r.reference_fraction;
  d["rising"] = transitionDict(r.rising);
  d["falling"] = transitionDict(r.falling);
  d["has_hysteresis"] = r.has_hysteresis;
  d["hysteresis_hz"] = r.hysteresis_hz;
  return d;
}

py::dict resultsDict(const AnalysisResults& r) {
  py::dict d;
  d["source"] = r.source;
  d["creator"] = r.creator;
  d["source_config"] = dictFromToml(r.source_config_toml);
  d["source_seed"] = r.source_seed;
  d["box_width_cm"] = r.box_width_cm;
  d["grains"] = r.grains;
  d["has_intruder_particle"] = r.has_intruder_particle;
  d["window"] = windowDict(r.window);
  d["notes"] = py::cast(r.notes);
  d["warnings"] = py::cast(r.warnings);
  d["summary"] = py::cast(describe(r));
  d["velocity_field"] = r.has_velocity_field ? py::object(fieldDict(r.velocity_field)) : py::none();
  d["flux"] = r.has_flux ? py::object(fluxDict(r.flux)) : py::none();
  d["intruder"] = r.has_intruder ? py::object(intruderDict(r.intruder)) : py::none();
  d["force_ring"] = r.has_force_ring ? py::object(ringDict(r.force_ring)) : py::none();
  d["ramp"] = r.has_ramp ? py::object(rampDict(r.ramp)) : py::none();
  return d;
}

AnalysisResults analyzeWith(const py::object& path, AnalysisOptions options) {
  const std::string file = pathFrom(path);
  const py::gil_scoped_release released;
  return analyzeTrajectory(file, options);
}

py::dict analyzePy(const py::object& path, const py::object& output, const py::object& only,
                   const py::kwargs& kwargs) {
  AnalysisOptions options = optionsFrom(kwargs);
  if (!only.is_none()) {
    const py::list names =
        py::isinstance<py::str>(only) ? py::list(py::str(only).attr("split")(",")) : py::list(only);
    for (const auto& n : names) options.only.insert(parseMeasurement(n.cast<std::string>()));
  }
  const AnalysisResults r = analyzeWith(path, options);
  if (!output.is_none()) writeAnalysis(pathFrom(output), r);
  return resultsDict(r);
}

// One measurement, asked for explicitly (an error names what the file lacks).
py::dict one(const py::object& path, Measurement m, const py::kwargs& kwargs, const char* key) {
  AnalysisOptions options = optionsFrom(kwargs);
  options.only = {m};
  py::dict r = resultsDict(analyzeWith(path, options));
  py::dict out = r[key].cast<py::dict>();
  out["window"] = r["window"];
  out["warnings"] = r["warnings"];
  return out;
}

}  // namespace

void bindAnalysis(py::module_& m) {
  m.def("analyze", &analyzePy, py::arg("trajectory"), py::arg("output") = py::none(),
        py::arg("only") = py::none(),
        R"(Every measurement of SPEC §5 the trajectory allows, as `shakebox analyze`.

Keyword options as the CLI's flags: from_period (20), periods (50),
strobe_offset, include_intruder, pair (a run without the intruder, for the
force ring), cell_cm, min_count, grid_height_cm, surface_cm,
surface_column_cm, lines, band_cm, blocks, rise_threshold_cm, top_fraction,
ring_inner_cm, ring_outer_cm, ramp_plane_cm, ramp_plane_fraction,
ramp_window, ramp_sigmas, ramp_reference. only: measurements that must be
made ("field,flux" or a list). output: also write the analysis file.
Returns a dict: window, notes, warnings, summary (the CLI's lines), and
velocity_field, flux, intruder, force_ring, ramp (None when not made).)");
  m.def(
      "read", [](const py::object& path) { return resultsDict(readAnalysis(pathFrom(path))); },
      py::arg("path"), "Reads an analysis file (shakebox analyze -o) into the same dict.");
  m.def(
      "velocity_field",
      [](const py::object& p, const py::kwargs& k) {
        return one(p, Measurement::Field, k, "velocity_field");
      },
      py::arg("trajectory"),
      "Period-averaged velocity field (SPEC §5.1): arrays [ny][nx], edges in cm.");
  m.def(
      "flux",
      [](const py::object& p, const py::kwargs& k) { return one(p, Measurement::Flux, k, "flux"); },
      py::arg("trajectory"), "Convective flux Φ(D) (SPEC §5.2), particles per period.");
  m.def(
      "intruder",
      [](const py::object& p, const py::kwargs& k) {
        return one(p, Measurement::Intruder, k, "intruder");
      },
      py::arg("trajectory"),
      "Intruder height above the floor and waiting time (SPEC §5.3); waiting_time_s is None "
      "when it did not rise.");
  m.def(
      "force_ring",
      [](const py::object& p, const py::kwargs& k) {
        return one(p, Measurement::Ring, k, "force_ring");
      },
      py::arg("trajectory"),
      "Mean force and granular temperature in a ring around the intruder (SPEC §5.4); "
      "pair=PATH adds the excess over a run without it.");
  m.def(
      "ramp",
      [](const py::object& p, const py::kwargs& k) { return one(p, Measurement::Ramp, k, "ramp"); },
      py::arg("trajectory"), "Flux through a plane per period along a frequency ramp (SPEC §5.5).");
}

}  // namespace shakebox::python
