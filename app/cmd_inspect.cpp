// shakebox inspect FILE [--at X,Y] [--flux] [--json]
// Says what a trajectory or an analysis file holds. For an analysis file,
// --at X,Y prints the velocity of the cell holding the point and its sample
// count, --flux the Φ(D) table. --json prints one JSON object instead.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/flux.h"
#include "analysis/intruder.h"
#include "analysis/load.h"
#include "analysis/results_io.h"
#include "analysis/summary.h"
#include "analysis/velocity_field.h"
#include "app/commands.h"
#include "app/json.h"
#include "files/error.h"
#include "files/input.h"
#include "files/lock.h"
#include "traj/reader.h"

namespace shakebox::app {

namespace {

using analysis::format;

struct InspectArgs {
  std::string path;
  std::string at;
  bool flux = false;
  bool json = false;
};

bool parsePoint(const std::string& text, double& x, double& y) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) return false;
  try {
    std::size_t used = 0;
    x = std::stod(text.substr(0, comma), &used);
    if (used != comma) return false;
    const std::string rest = text.substr(comma + 1);
    y = std::stod(rest, &used);
    return used == rest.size();
  } catch (const std::exception&) {
    return false;
  }
}

// ---- trajectories ----------------------------------------------------------

// Frames whose checksum fails, named on stderr; a damaged file is bad input.
void reportDamage(const std::string& path, const std::vector<traj::DamagedFrame>& damaged) {
  if (damaged.empty()) return;
  std::fflush(stdout);
  for (std::size_t k = 0; k < damaged.size() && k < 10; ++k)
    std::fprintf(stderr, "shakebox inspect: error: %s\n",
                 traj::damagedFrameText(path, damaged[k]).c_str());
  if (damaged.size() > 10)
    std::fprintf(stderr, "shakebox inspect: error: ... and %zu more damaged frame datasets\n",
                 damaged.size() - 10);
  throw CommandExit{2};
}

void inspectTrajectory(const InspectArgs& args) {
  if (!args.at.empty() || args.flux) {
    throw std::runtime_error(args.path +
                             " is a trajectory: --at and --flux read an analysis file (run "
                             "'shakebox analyze' first)");
  }
  traj::Reader reader = [&] {
    try {
      return traj::Reader(args.path);
    } catch (const traj::Error& e) {
      throw std::runtime_error(std::string("neither a shakebox analysis file nor a readable "
                                           "trajectory: ") +
                               e.what());
    }
  }();
  std::size_t grains = 0, intruders = 0, walls = 0, other = 0;
  double intruder_radius = 0.0;
  for (std::size_t i = 0; i < reader.particleCount(); ++i) {
    switch (reader.species()[i]) {
      case 0:
        ++grains;
        break;
      case 1:
        ++intruders;
        intruder_radius = reader.radius_cm()[i];
        break;
      case 2:
        ++walls;
        break;
      default:
        ++other;
    }
  }
  const std::size_t frames = reader.frameCount();
  const double t0 = frames > 0 ? reader.frameTime_s().front() : 0.0;
  const double t1 = frames > 0 ? reader.frameTime_s().back() : 0.0;
  const bool forces = reader.has(std::string(traj::path::kForce) + "/value");
  const bool velocity = reader.has(std::string(traj::path::kVelocity) + "/value");
  const bool track = reader.has(traj::path::kIntruderPosition);
  double f_min = 0.0, f_max = 0.0, amplitude = 0.0;
  bool has_drive = false;
  std::string drive_problem;
  try {
    const analysis::DriveModel drive = analysis::fitDrive(analysis::frameDrive(reader));
    has_drive = true;
    amplitude = drive.amplitude_cm;
    const auto& f = drive.samples.frequency_hz;
    f_min = *std::min_element(f.begin(), f.end());
    f_max = *std::max_element(f.begin(), f.end());
  } catch (const std::exception& e) {
    drive_problem = e.what();
  }
  std::size_t track_samples = 0;
  double track_t0 = 0.0, track_t1 = 0.0;
  if (track) {
    const traj::Series s = reader.observable(traj::path::kIntruderPosition);
    track_samples = s.size();
    if (track_samples > 0) {
      track_t0 = s.time_s.front();
      track_t1 = s.time_s.back();
    }
  }
  const int k = reader.framesPerPeriod();
  const std::size_t periods = k > 0 && frames > 0 ? (frames - 1) / static_cast<std::size_t>(k) : 0;
  // Every frame read once: one whose checksum fails is named (and the
  // command exits 2 after its report).
  const std::vector<traj::DamagedFrame> damaged = reader.damagedFrames();
  const long writer = files::writerOf(args.path);

  if (args.json) {
    Json j;
    j.begin('{').field("kind", "trajectory").field("path", args.path);
    j.key("particles").begin('{').field("total", reader.particleCount()).field("grains", grains);
    j.field("intruders", intruders).field("walls", walls).field("other", other);
    if (intruders > 0) j.field("intruder_radius_cm", intruder_radius);
    j.end('}');
    j.field("box_width_cm", reader.boxWidth_cm()).field("wall_height_cm", reader.wallHeight_cm());
    j.field("frames", frames).field("time_begin_s", t0).field("time_end_s", t1);
    j.field("frames_per_period", k).field("strobe_periods", periods).field("dt_s", reader.dt_s());
    j.field("has_drive", has_drive);
    if (has_drive) {
      j.field("amplitude_cm", amplitude).field("frequency_min_hz", f_min);
      j.field("frequency_max_hz", f_max);
    }
    j.field("has_velocity", velocity).field("has_forces", forces);
    j.field("has_intruder_track", track).field("intruder_track_samples", track_samples);
    j.field("seed", static_cast<long long>(reader.seed()));
    j.field("has_config", !reader.configToml().empty());
    const traj::FileState& state = reader.fileState();
    j.field("closed_by_writer", state.closed_by_writer).field("cut_short", state.cut_short);
    j.field("file_bytes", static_cast<long long>(state.file_bytes));
    j.field("recorded_bytes", static_cast<long long>(state.recorded_bytes));
    j.field("frames_recorded", state.frames_recorded);
    j.field("being_written_by_pid", static_cast<long long>(writer));
    j.key("damaged_frames").begin('[');
    for (const traj::DamagedFrame& d : damaged)
      j.begin('{').field("frame", d.frame).field("dataset", d.dataset).end('}');
    j.end(']').end('}');
    std::printf("%s\n", j.str().c_str());
    reportDamage(args.path, damaged);
    return;
  }
  std::printf("%s: shakebox trajectory (H5MD)\n", args.path.c_str());
  std::printf("  particles: %zu = %zu grains, %zu intruder%s, %zu wall%s\n", reader.particleCount(),
              grains, intruders, intruders == 1 ? "" : "s", walls, walls == 1 ? "" : "s");
  if (other > 0) std::printf("  (%zu particles of unknown species)\n", other);
  if (intruders > 0) std::printf("  intruder radius: %.4g cm\n", intruder_radius);
  std::printf("  box: width %.4g cm, wall height %.4g cm\n", reader.boxWidth_cm(),
              reader.wallHeight_cm());
  const traj::FileState& state = reader.fileState();
  if (!state.closed_by_writer || state.cut_short) {
    std::string found = state.closed_by_writer ? "" : "its writer never closed it (run killed?)";
    if (state.cut_short)
      found += (found.empty() ? "" : ", and ") + traj::cutShortText(state) +
               " (power cut? partial copy?)";
    std::printf("  file: %s; read up to its last complete frame (%zu of %zu recorded)\n",
                found.c_str(), frames, state.frames_recorded);
  }
  std::printf("  frames: %zu, t = %.6g .. %.6g s", frames, t0, t1);
  if (k > 0) {
    std::printf(", %d per period (%zu strobe period%s)\n", k, periods, periods == 1 ? "" : "s");
  } else {
    std::printf(", not phase-locked\n");
  }
  std::printf("  time step: %.3g s\n", reader.dt_s());
  if (has_drive) {
    if (f_max - f_min > 1e-9) {
      std::printf("  drive: A = %.4g cm, f = %.4g .. %.4g Hz (ramp)\n", amplitude, f_min, f_max);
    } else {
      std::printf("  drive: A = %.4g cm, f = %.4g Hz\n", amplitude, f_min);
    }
  } else {
    std::printf("  drive: unknown (%s)\n", drive_problem.c_str());
  }
  std::printf("  velocities: %s; forces: %s\n", velocity ? "yes" : "no", forces ? "yes" : "no");
  if (track) {
    std::printf("  intruder track: %zu samples, t = %.6g .. %.6g s\n", track_samples, track_t0,
                track_t1);
  } else {
    std::printf("  intruder track: no\n");
  }
  std::printf("  seed: %llu; config: %s\n", static_cast<unsigned long long>(reader.seed()),
              reader.configToml().empty() ? "absent" : "present");
  if (writer != 0)
    std::printf("  being written by shakebox, pid %ld (frames may still be added)\n", writer);
  std::printf("  checksums: %s\n", damaged.empty()
                                       ? "every frame's data read back whole"
                                       : (std::to_string(damaged.size()) + " frame dataset" +
                                          (damaged.size() == 1 ? "" : "s") + " damaged")
                                             .c_str());
  reportDamage(args.path, damaged);
}

// ---- analysis files ----------------------------------------------------------

void inspectAnalysis(const InspectArgs& args) {
  const analysis::AnalysisResults r = analysis::readAnalysis(args.path);
  double x = 0.0, y = 0.0;
  analysis::CellValue cell;
  if (!args.at.empty()) {
    if (!parsePoint(args.at, x, y)) {
      throw std::runtime_error("--at wants X,Y in cm (e.g. --at 30,12.5), got '" + args.at + "'");
    }
    if (!r.has_velocity_field) {
      throw std::runtime_error(args.path + " has no velocity field (/velocity_field)");
    }
    cell = analysis::cellAt(r.velocity_field, x, y);
    if (!cell.inside) {
      const auto& f = r.velocity_field;
      throw std::runtime_error(format("(%g, %g) cm is outside the grid [%g, %g] x [%g, %g] cm", x,
                                      y, f.x_edges_cm.front(), f.x_edges_cm.back(),
                                      f.y_edges_cm.front(), f.y_edges_cm.back()));
    }
  }
  if (args.flux && !r.has_flux) throw std::runtime_error(args.path + " has no flux (/flux)");

  if (args.json) {
    Json j;
    j.begin('{').field("kind", "analysis").field("path", args.path);
    j.field("format_version", r.format_version).field("source", r.source);
    j.field("creator", r.creator).field("box_width_cm", r.box_width_cm);
    j.field("grains", r.grains).field("has_intruder_particle", r.has_intruder_particle);
    const analysis::Window& w = r.window;
    j.key("window").begin('{').field("first_period", w.first_period).field("periods", w.periods);
    j.field("periods_available", w.periods_available).field("begin_s", w.begin_s);
    j.field("end_s", w.end_s).field("mean_frequency_hz", w.mean_frequency_hz);
    j.field("shortened", w.shortened).end('}');
    j.field("has_velocity_field", r.has_velocity_field).field("has_flux", r.has_flux);
    j.field("has_intruder", r.has_intruder).field("has_force_ring", r.has_force_ring);
    j.field("has_ramp", r.has_ramp);
    if (r.has_flux) j.field("surface_height_cm", r.flux.surface.mean_cm);
    if (r.has_intruder) {
      const auto& in = r.intruder;
      j.key("intruder").begin('{').field("rose", in.rose);
      j.field("waiting_time_s", in.rose ? in.waiting_time_s : NAN);
      j.field("threshold_cm", in.threshold_cm).field("at_top", in.at_top);
      j.field("top_mean_height_cm", in.top_mean_height_cm);
      j.field("top_amplitude_cm", in.top_amplitude_cm).field("has_period", in.has_period);
      j.field("top_period_s", in.top_period_s).field("top_regularity", in.top_regularity);
      j.end('}');
    }
    if (r.has_force_ring) {
      const auto& fr = r.force_ring;
      j.key("force_ring").begin('{').field("whole_dyn", fr.whole.mean_force_dyn);
      j.field("lower_dyn", fr.lower.mean_force_dyn).field("upper_dyn", fr.upper.mean_force_dyn);
      j.field("has_pair", fr.has_pair);
      if (fr.has_pair) {
        j.field("excess_whole_percent", fr.excess_whole.force_percent);
        j.field("excess_whole_stderr_percent", fr.excess_whole.force_stderr_percent);
        j.field("excess_lower_percent", fr.excess_lower.force_percent);
        j.field("excess_upper_percent", fr.excess_upper.force_percent);
        j.field("temperature_excess_percent", fr.excess_whole.temperature_percent);
      }
      j.end('}');
    }
    if (r.has_ramp) {
      const auto& rp = r.ramp;
      j.key("ramp").begin('{').field("rising_found", rp.rising.found);
      j.field("rising_hz", rp.rising.frequency_hz).field("falling_found", rp.falling.found);
      j.field("falling_hz", rp.falling.frequency_hz);
      j.field("has_hysteresis", rp.has_hysteresis).field("hysteresis_hz", rp.hysteresis_hz);
      j.end('}');
    }
    if (!args.at.empty()) {
      j.key("at").begin('{').field("x_cm", x).field("y_cm", y).field("i", cell.i);
      j.field("j", cell.j).field("vx_cm_per_s", cell.vx_cm_per_s);
      j.field("vy_cm_per_s", cell.vy_cm_per_s).field("count", static_cast<long long>(cell.count));
      j.field("masked", cell.masked).end('}');
    }
    if (args.flux) {
      const auto& f = r.flux;
      j.key("flux").begin('{').array("height_cm", f.height_cm);
      j.array("phi_particles_per_period", f.phi_particles_per_period);
      j.array("phi_stderr_particles_per_period", f.phi_stderr_particles_per_period);
      j.array("j_centre_particles_per_period", f.j_centre_particles_per_period);
      j.array("j_walls_particles_per_period", f.j_walls_particles_per_period).end('}');
    }
    j.array("notes", r.notes).array("warnings", r.warnings).end('}');
    std::printf("%s\n", j.str().c_str());
    return;
  }

  if (!args.at.empty()) {
    const auto& f = r.velocity_field;
    std::printf("(%g, %g) cm: cell (%zu, %zu) = [%g, %g] x [%g, %g] cm: ", x, y, cell.i, cell.j,
                f.x_edges_cm[cell.i], f.x_edges_cm[cell.i + 1], f.y_edges_cm[cell.j],
                f.y_edges_cm[cell.j + 1]);
    if (cell.masked) {
      std::printf("masked (%lld samples < %lld)\n", static_cast<long long>(cell.count),
                  static_cast<long long>(f.min_count));
    } else {
      std::printf("vx = %.6g cm/s, vy = %.6g cm/s, |v| = %.6g cm/s, %lld samples\n",
                  cell.vx_cm_per_s, cell.vy_cm_per_s,
                  std::hypot(cell.vx_cm_per_s, cell.vy_cm_per_s),
                  static_cast<long long>(cell.count));
    }
  }
  if (args.flux) {
    const auto& f = r.flux;
    std::printf("# flux Phi(D) over %zu periods, surface %.4g cm, %s\n", f.periods,
                f.surface.mean_cm, analysis::fluxBandsDescription(f).c_str());
    std::printf("%10s %14s %14s %14s %14s\n", "D_cm", "phi_per_period", "phi_stderr", "j_centre",
                "j_walls");
    for (std::size_t k = 0; k < f.height_cm.size(); ++k) {
      std::printf("%10.4f %14.5g %14.3g %14.5g %14.5g\n", f.height_cm[k],
                  f.phi_particles_per_period[k], f.phi_stderr_particles_per_period[k],
                  f.j_centre_particles_per_period[k], f.j_walls_particles_per_period[k]);
    }
  }
  if (!args.at.empty() || args.flux) return;
  std::printf("%s: shakebox analysis (format %d) of %s\n", args.path.c_str(), r.format_version,
              r.source.c_str());
  std::printf("  creator: %s\n", r.creator.c_str());
  std::printf("  %zu grains%s, box width %.4g cm\n", r.grains,
              r.has_intruder_particle ? " and an intruder" : "", r.box_width_cm);
  for (const auto& line : analysis::describe(r)) std::printf("  %s\n", line.c_str());
  for (const auto& n : r.notes) std::printf("  note: %s\n", n.c_str());
  for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
}

}  // namespace

void addInspectCommand(CLI::App& app) {
  auto args = std::make_shared<InspectArgs>();
  auto* cmd = app.add_subcommand("inspect", "Say what a trajectory or an analysis file holds");
  // No CLI::ExistingFile: the readers name a missing file and exit with 2.
  cmd->add_option("file", args->path, "Trajectory or analysis file")->required();
  cmd->add_option("--at", args->at, "X,Y in cm: velocity and sample count of that cell");
  cmd->add_flag("--flux", args->flux, "Print the flux table Phi(D)");
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->callback([args] {
    // Every refusal here is bad input (a file that is neither kind, a bad
    // --at): exit code 2, as `shakebox run`.
    try {
      files::requireRegularFile(args->path, "trajectory or analysis");
      if (analysis::isAnalysisFile(args->path)) {
        inspectAnalysis(*args);
      } else {
        inspectTrajectory(*args);
      }
    } catch (const std::runtime_error& e) {
      std::fflush(stdout);
      std::fprintf(stderr, "shakebox inspect: error: %s\n", e.what());
      throw CommandExit{2};
    }
  });
}

}  // namespace shakebox::app
