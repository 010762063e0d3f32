#pragma once
// The results of `shakebox analyze`: plain data, one struct per measurement of
// SPEC §5, with units in every name. The analysis file (analysis/results_io.h)
// stores exactly these fields; render and figures read them through
// readAnalysis() and never need the trajectory.
//
// Conventions shared by every measurement:
// - Box frame: x as in the trajectory (the grid spans [0, W]); y measured from
//   the floor line (y_box_frame = y_lab - box_offset), so D = 0 is the bottom.
// - Strobe frames: every k-th frame (k = frames per period) starting at the
//   strobe offset; period p runs from strobe frame p to strobe frame p + 1.
// - Grains are species 0. The intruder (species 1) enters the velocity field
//   and the flux only when `include_intruder` is set; walls (species 2) never.
// - A value that cannot be measured is absent (`has_*` false), never NaN,
//   except where a field's comment says otherwise.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace shakebox::analysis {

// Bumped when the analysis file layout changes incompatibly.
inline constexpr int kResultsFormatVersion = 1;

// The periods a strobe-based measurement averaged over.
struct Window {
  int frames_per_period = 0;      // k of the trajectory (1 when frames were not phase-locked)
  std::size_t strobe_offset = 0;  // frame index offset of the strobe phase, < k
  std::size_t requested_first_period = 0;
  std::size_t requested_periods = 0;
  std::size_t first_period = 0;  // used: periods [first_period, first_period + periods)
  std::size_t periods = 0;
  std::size_t periods_available = 0;  // strobe frames in the file minus one
  double begin_s = 0.0;               // time of strobe frame first_period
  double end_s = 0.0;                 // time of strobe frame first_period + periods
  double mean_period_s = 0.0;         // (end_s - begin_s) / periods
  double mean_frequency_hz = 0.0;     // drive frequency averaged over the window's strobe frames
  bool shortened = false;             // fewer periods than requested (see warnings)
};

// SPEC §5.1. Cells are row-major [ny][nx]: index = j * nx + i, j counts up
// from the floor, i from x = 0.
struct VelocityField {
  std::vector<double> x_edges_cm;  // nx + 1
  std::vector<double> y_edges_cm;  // ny + 1
  // Mean over the cell's samples of (r(strobe p+1) - r(strobe p)) / T_p; 0 where masked.
  std::vector<double> vx_cm_per_s;
  std::vector<double> vy_cm_per_s;
  std::vector<double> speed_cm_per_s;           // |mean velocity|; 0 where masked
  std::vector<double> mean_abs_speed_cm_per_s;  // mean of |sample velocity|; 0 where masked
  // Vorticity of the mean field, dvy/dx - dvx/dy by central differences
  // (positive = counter-clockwise roll); 0 and vorticity_mask = 1 where a
  // neighbour needed is masked or outside the grid.
  std::vector<double> vorticity_per_s;
  std::vector<std::int64_t> count;  // samples (grain-periods) binned in the cell
  std::vector<std::uint8_t> mask;   // 1 = count < min_count (values stored as 0)
  std::vector<std::uint8_t> vorticity_mask;
  std::int64_t min_count = 0;
  std::int64_t samples_outside = 0;  // samples whose mean position fell outside the grid
  double cell_cm = 0.0;
  bool include_intruder = false;

  std::size_t nx() const { return x_edges_cm.empty() ? 0 : x_edges_cm.size() - 1; }
  std::size_t ny() const { return y_edges_cm.empty() ? 0 : y_edges_cm.size() - 1; }
  std::size_t index(std::size_t i, std::size_t j) const { return j * nx() + i; }
};

// How the packing's surface height was measured (analysis/flux.h).
struct SurfaceHeight {
  double mean_cm = 0.0;    // mean over the strobe frames of the per-frame surface
  double std_cm = 0.0;     // standard deviation of the per-frame surface over those frames
  double column_cm = 0.0;  // width of the columns the top grain is taken in
  bool given = false;      // true when the user fixed the surface (--surface-cm)
  std::string definition;  // one sentence, also stored in the file
};

// SPEC §5.2.
struct FluxProfile {
  std::vector<double> height_cm;  // D of the 80 lines
  // Raw sums over the window: +1 per upward crossing, -1 per downward.
  std::vector<std::int64_t> j_centre_count;
  std::vector<std::int64_t> j_walls_count;
  std::vector<double> j_centre_particles_per_period;  // j_centre_count / periods
  std::vector<double> j_walls_particles_per_period;
  std::vector<double> phi_particles_per_period;  // (j_centre - j_walls) / periods
  // Standard error of phi over `blocks` equal blocks of periods; 0 with has_stderr false when
  // fewer than 2 blocks were possible.
  std::vector<double> phi_stderr_particles_per_period;
  bool has_stderr = false;
  std::size_t blocks = 0;
  std::size_t periods = 0;
  double box_width_cm = 0.0;
  double centre_half_width_cm = 0.0;  // central band |x - W/2| < this; walls = the rest
  // Periodic x (no walls): "centre" = the rising columns, "walls" = the
  // sinking ones (analysis/flux.h, FlowBands), columns this wide.
  bool bands_by_flow = false;
  double flow_column_cm = 0.0;
  SurfaceHeight surface;
  bool include_intruder = false;
};

// SPEC §5.3.
struct IntruderResult {
  std::vector<double> time_s;
  std::vector<double> height_cm;  // centre above the floor line
  std::vector<double> x_cm;
  // "track" (/observables/intruder_position minus the reconstructed box
  // offset) or "frames" (intruder row of /particles/all/position at the frames).
  std::string source;
  double radius_cm = 0.0;
  double start_height_cm = 0.0;  // the first sample
  double threshold_cm = 0.0;     // rise threshold above the start
  bool rose = false;
  double waiting_time_s = 0.0;  // first time with height > start + threshold, minus time_s[0]
  // Whale effect: the top phase starts at the first sample (after the rise)
  // whose height reaches start + top_fraction * (top_level - start), with
  // top_level the 95th percentile of all heights, and runs to the end.
  // at_top is true only when the intruder has stopped rising there: the
  // least-squares slope of the top-phase height times its duration is at most
  // twice its standard deviation (a steady rise gives sqrt(12) times). The
  // top-phase numbers below are filled whenever has_top_phase is true.
  bool has_top_phase = false;
  bool at_top = false;
  double top_fraction = 0.0;
  double arrival_time_s = 0.0;
  double top_duration_s = 0.0;
  double top_drift_cm_per_s = 0.0;  // least-squares slope of the top-phase height
  double top_mean_height_cm = 0.0;
  double top_std_height_cm = 0.0;
  double top_amplitude_cm = 0.0;  // (95th - 5th percentile of the top-phase height) / 2
  // Dominant oscillation period (only when at_top): the lag of the highest
  // autocorrelation maximum after its first zero crossing; regularity = the
  // autocorrelation there (1 = strictly periodic, near 0 = irregular).
  bool has_period = false;
  double top_period_s = 0.0;
  double top_regularity = 0.0;
  std::vector<double> top_autocorrelation_lag_s;
  std::vector<double> top_autocorrelation;
};

// One region of the force ring: whole ring, lower half (y < y_big), upper half.
struct RingValues {
  double mean_force_dyn = 0.0;          // time average of the per-frame mean |F|
  double mean_force_stderr_dyn = 0.0;   // block standard error over frames
  double temperature_cm2_per_s2 = 0.0;  // time average of <|v - v_mean|^2>
  double temperature_stderr_cm2_per_s2 = 0.0;
  double mean_grains = 0.0;  // grains in the region per frame
  std::size_t frames = 0;    // frames with at least one grain in the region
};

// Relative excess of the run with the intruder over the paired run, in %.
struct RingExcess {
  double force_percent = 0.0;
  double force_stderr_percent = 0.0;
  double temperature_percent = 0.0;
  double temperature_stderr_percent = 0.0;
};

// SPEC §5.4.
struct ForceRingResult {
  double inner_cm = 0.0;
  double outer_cm = 0.0;
  std::size_t frames = 0;  // frames with forces inside the window
  std::size_t blocks = 0;
  RingValues whole, lower, upper;
  // Per frame (whole ring): time and mean |F|, for plots.
  std::vector<double> time_s;
  std::vector<double> mean_force_dyn;
  bool has_pair = false;
  std::string pair_source;
  RingValues pair_whole, pair_lower, pair_upper;
  RingExcess excess_whole, excess_lower, excess_upper;
};

// A transition of one branch of the frequency ramp.
struct RampTransition {
  bool found = false;
  double frequency_hz = 0.0;   // threshold estimator (primary)
  double resolution_hz = 0.0;  // half the f span of the running-mean window there
  bool step_fit_found = false;
  double step_fit_hz = 0.0;          // least-squares one-step fit (cross-check)
  double low_mean_particles = 0.0;   // mean flux per period in the reference (low-f) part
  double low_std_particles = 0.0;    // its standard deviation: the fluctuation level
  double threshold_particles = 0.0;  // low_mean + k * low_std / sqrt(M)
  std::size_t periods = 0;           // periods in this branch
};

// SPEC §5.5. Per period p of the whole trajectory.
struct RampResult {
  double plane_height_cm = 0.0;
  std::vector<double> time_s;            // middle of the period
  std::vector<double> frequency_hz;      // mean of f at the two strobe frames
  std::vector<double> flux_particles;    // (centre up - centre down) - (walls up - walls down)
  std::vector<std::int8_t> branch;       // +1 rising f, -1 falling f, 0 constant
  std::size_t running_mean_periods = 0;  // M
  double threshold_sigmas = 0.0;         // k
  double reference_fraction = 0.0;       // lowest-f fraction of a branch used as reference
  RampTransition rising, falling;
  bool has_hysteresis = false;
  double hysteresis_hz = 0.0;  // rising.frequency_hz - falling.frequency_hz
};

// Coarse-grained continuum fields (analysis/coarse_grain.h, docs/fields.md),
// phase-locked: averaged over the window's strobe frames, and per strobe
// frame. Cells [ny][nx] row-major as the velocity field's; vectors add a
// last dimension [2] (x, y), tensors [2][2] row-major (xx, xy, yx, yy: row =
// force component, column = branch component). Stresses in dyn cm⁻¹,
// positive in compression. Material: grains and the intruder; the wall
// particles are the boundary. Velocities in the box frame.
struct ContinuumFields {
  std::string kernel;  // "gauss" or "lucy"
  double width_cm = 0.0, cutoff_cm = 0.0, cell_cm = 0.0;
  double min_density_fraction = 0.0;  // mask: density below this × the densest cell's
  std::vector<double> x_cm, y_cm;     // cell centres, nx and ny
  bool has_contacts = false;          // contact stress and fabric computed (output.contacts)
  // The strobe frames averaged: source frame index and time.
  std::vector<std::int64_t> frame;
  std::vector<double> frame_time_s;
  double material_mass_g = 0.0;  // grains and intruder
  double mass_in_grid_g = 0.0;   // ∫ density dA over the grid (averaged)
  double mean_contacts = 0.0;    // touching pairs per frame, walls' included
  double mean_wall_contacts = 0.0;
  // Averaged.
  std::vector<double> density_g_per_cm2;            // [ny][nx]
  std::vector<double> velocity_cm_per_s;            // [ny][nx][2]
  std::vector<double> temperature_cm2_per_s2;       // [ny][nx] tr σᵏ / ρ
  std::vector<double> kinetic_stress_dyn_per_cm;    // [ny][nx][2][2]
  std::vector<double> contact_stress_dyn_per_cm;    // [ny][nx][2][2]
  std::vector<double> stress_dyn_per_cm;            // [ny][nx][2][2] kinetic + contact
  std::vector<double> pressure_dyn_per_cm;          // [ny][nx] tr σ / 2
  std::vector<double> shear_stress_dyn_per_cm;      // [ny][nx] (σ₁ − σ₂) / 2
  std::vector<double> principal_stress_dyn_per_cm;  // [ny][nx][2] σ₁ ≥ σ₂
  std::vector<double> principal_angle_rad;          // [ny][nx] σ₁'s axis from +x
  std::vector<double> fabric;                       // [ny][nx][2][2] trace 1
  std::vector<double> fabric_anisotropy;            // [ny][nx]
  std::vector<double> contact_density_per_cm2;      // [ny][nx] contact ends per cm²
  std::vector<std::uint8_t> mask;                   // [ny][nx] 1: too dilute
  // Per strobe frame [frames][...]: density, velocity, contact stress
  // (empty with per_frame off).
  std::vector<double> frame_density_g_per_cm2, frame_velocity_cm_per_s,
      frame_contact_stress_dyn_per_cm;

  std::size_t nx() const { return x_cm.size(); }
  std::size_t ny() const { return y_cm.size(); }
  std::size_t index(std::size_t i, std::size_t j) const { return j * nx() + i; }
};

struct AnalysisResults {
  int format_version = kResultsFormatVersion;
  std::string source;   // trajectory path
  std::string creator;  // "shakebox <version> (<git>)"
  std::string source_config_toml;
  std::uint64_t source_seed = 0;
  double box_width_cm = 0.0;
  std::size_t grains = 0;  // species 0
  bool has_intruder_particle = false;
  Window window;
  std::vector<std::string> notes;     // measurements skipped and why
  std::vector<std::string> warnings;  // results computed on less than asked, etc.

  bool has_velocity_field = false;
  VelocityField velocity_field;
  bool has_flux = false;
  FluxProfile flux;
  bool has_intruder = false;
  IntruderResult intruder;
  bool has_force_ring = false;
  ForceRingResult force_ring;
  bool has_ramp = false;
  RampResult ramp;
  bool has_fields = false;
  ContinuumFields fields;
};

}  // namespace shakebox::analysis
