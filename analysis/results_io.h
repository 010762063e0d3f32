#pragma once
// The analysis file: HDF5, one group per measurement, every dataset with a
// "unit" attribute ("1" for counts and flags) and a "description"
// (analysis/descriptions.cpp). Layout (format version 1):
//
//   /  attrs  format = "shakebox-analysis", format_version, creator, source,
//             source_seed, box_width_cm, grains, has_intruder_particle,
//             notes [strings], warnings [strings]
//      dataset source_config_toml (string)
//   /window          attrs frames_per_period, strobe_offset, requested_first_period,
//                    requested_periods, first_period, periods, periods_available,
//                    begin_s, end_s, mean_period_s, mean_frequency_hz, shortened
//   /velocity_field  x_edges_cm [nx+1], y_edges_cm [ny+1];
//                    vx_cm_per_s, vy_cm_per_s, speed_cm_per_s, mean_abs_speed_cm_per_s,
//                    vorticity_per_s [ny][nx] double; count [ny][nx] int64;
//                    mask, vorticity_mask [ny][nx] uint8 (1 = masked; values there are 0)
//                    attrs min_count, samples_outside, cell_cm, include_intruder
//   /flux            height_cm [80], j_centre_count, j_walls_count [80] int64,
//                    j_centre_particles_per_period, j_walls_particles_per_period,
//                    phi_particles_per_period, phi_stderr_particles_per_period [80]
//                    attrs has_stderr, blocks, periods, box_width_cm, centre_half_width_cm,
//                    surface_height_cm, surface_height_std_cm, surface_column_cm,
//                    surface_given, surface_definition, include_intruder
//   /intruder        time_s, height_cm, x_cm [m]; top_autocorrelation_lag_s,
//                    top_autocorrelation [l]
//                    attrs source, radius_cm, start_height_cm, threshold_cm, rose,
//                    waiting_time_s, has_top_phase, at_top, top_fraction, arrival_time_s,
//                    top_duration_s, top_drift_cm_per_s,
//                    top_mean_height_cm, top_std_height_cm, top_amplitude_cm, has_period,
//                    top_period_s, top_regularity
//   /force_ring      time_s, mean_force_dyn [frames]
//                    attrs inner_cm, outer_cm, frames, blocks, has_pair, pair_source
//     /whole, /lower, /upper            attrs of RingValues (mean_force_dyn, ...)
//     /pair/{whole,lower,upper}         idem, only with has_pair
//     /excess/{whole,lower,upper}       attrs force_percent, force_stderr_percent,
//                                       temperature_percent, temperature_stderr_percent
//   /ramp            time_s, frequency_hz, flux_particles [P] double, branch [P] int8
//                    attrs plane_height_cm, running_mean_periods, threshold_sigmas,
//                    reference_fraction, has_hysteresis, hysteresis_hz
//     /rising, /falling                 attrs of RampTransition
//   /fields          coarse-grained continuum fields (--fields; docs/fields.md): x_cm [nx],
//                    y_cm [ny] (cell centres, box frame), frame [F] int64, frame_time_s [F];
//                    density [ny][nx] g cm-2, velocity [ny][nx][2] cm s-1, temperature
//                    [ny][nx] cm2 s-2, kinetic_stress, stress [ny][nx][2][2] dyn cm-1,
//                    pressure, shear_stress [ny][nx] dyn cm-1, principal_stress [ny][nx][2],
//                    principal_angle [ny][nx] rad, mask [ny][nx] uint8; with contacts also
//                    contact_stress [ny][nx][2][2] dyn cm-1, fabric [ny][nx][2][2],
//                    fabric_anisotropy [ny][nx], contact_density [ny][nx] cm-2
//                    attrs kernel, width_cm, cutoff_cm, cell_cm, min_density_fraction,
//                    has_contacts, material_mass_g, mass_in_grid_g, mean_contacts,
//                    mean_wall_contacts, layout
//     /frames        density [F][ny][nx], velocity [F][ny][nx][2], contact_stress
//                    [F][ny][nx][2][2] (with contacts): each strobe frame's
//
// A group is present exactly when the matching has_* flag is true.
#include <string>
#include <vector>

#include "analysis/error.h"
#include "analysis/results.h"

namespace shakebox::analysis {

// Creates (truncates) the file. Throws analysis::Error naming the path.
void writeAnalysis(const std::string& path, const AnalysisResults& results);

// Reads a file written by writeAnalysis. Throws analysis::Error when the file
// is not HDF5, not an analysis file, of a newer format, or lacks a dataset
// (the message names it).
AnalysisResults readAnalysis(const std::string& path);

// True when `path` is an HDF5 file whose root says format = "shakebox-analysis".
// Never throws.
bool isAnalysisFile(const std::string& path);

// Writes one CSV per measurement present (header line first, units in the
// column names) into `directory` (created if absent): velocity_field.csv,
// flux.csv, intruder.csv, force_ring.csv, force_ring_summary.csv,
// force_ring_excess.csv (with a pair), ramp.csv, ramp_summary.csv, fields.csv, and always
// analysis_info.csv (source, window, notes, warnings). Returns the paths written.
std::vector<std::string> writeCsv(const std::string& directory, const AnalysisResults& results);

}  // namespace shakebox::analysis
