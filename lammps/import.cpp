#include "lammps/import.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/drive.h"
#include "core/packing.h"
#include "core/run.h"
#include "lammps/data_file.h"
#include "lammps/error.h"
#include "traj/layout.h"
#include "traj/writer.h"

namespace shakebox::lammps {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int32_t kWall = static_cast<std::int32_t>(traj::Species::Wall);

std::unique_ptr<DumpReader> openDump(const ImportRequest& r, Format& format) {
  format = detectFormat(r.dump_path);
  switch (format) {
    case Format::TextDump:
      return openTextDump(r.dump_path);
    case Format::H5md:
      return openH5mdDump(r.dump_path, r.group);
    case Format::NotLammps:
      break;
  }
  throw Error(r.dump_path +
              ": not a LAMMPS text dump (\"ITEM: TIMESTEP\" first, gzip or not) nor a dump h5md "
              "file (/h5md/creator name \"lammps\")");
}

// The particles' fixed properties, from the first snapshot and, where it
// lacks them, the data file or the config's mass rule.
struct Particles {
  std::vector<std::int32_t> species;
  std::vector<double> radius_cm, mass_g;
  std::size_t walls = 0;
};

Particles particlesOf(const Snapshot& s, const ImportRequest& r, std::vector<std::string>& notes) {
  Particles p;
  const std::size_t n = s.size();
  DataParticles data;
  const bool need_data = s.radius_cm.empty();
  if (need_data) {
    if (r.data_path.empty())
      throw Error(r.dump_path +
                  ": the dump has no radii (dump h5md writes none): give the data file the run "
                  "read (--lammps-data; `shakebox export lammps` writes data.lammps beside it)");
    data = readDataFile(r.data_path);
    if (data.size() != n)
      throw Error(r.data_path + " holds " + std::to_string(data.size()) + " atoms, " + r.dump_path +
                  " " + std::to_string(n));
    notes.push_back("radii and masses from " + r.data_path);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (need_data && s.id[i] != static_cast<std::int64_t>(i + 1))
      throw Error(r.dump_path + ": atom ids are not 1.." + std::to_string(n) +
                  ", so the data file's atoms cannot be matched to them");
    const std::int32_t type = s.type[i];
    if (type < 1 || type > kAtomTypes)
      throw Error(r.dump_path + ": atom " + std::to_string(s.id[i]) + " has type " +
                  std::to_string(type) + ": shakebox reads types 1 (grain), 2 (intruder) and 3 " +
                  "(wall particle)");
    if (need_data && data.species[i] + 1 != type)
      throw Error(r.data_path + ": atom " + std::to_string(i + 1) + " has type " +
                  std::to_string(data.species[i] + 1) + ", in the dump " + std::to_string(type));
    p.species.push_back(type - 1);
    if (type - 1 == kWall) ++p.walls;
    const double radius = need_data ? data.radius_cm[i] : s.radius_cm[i];
    if (!(radius > 0.0))
      throw Error(r.dump_path + ": atom " + std::to_string(s.id[i]) + " has radius " +
                  std::to_string(radius));
    p.radius_cm.push_back(radius);
    p.mass_g.push_back(!s.mass_g.empty() ? s.mass_g[i]
                       : need_data       ? data.mass_g[i]
                                         : grainMass_g(radius, r.config.grains));
  }
  if (s.mass_g.empty() && !need_data)
    notes.push_back("the dump has no masses: m from the radii by grains.mass_rule of " +
                    r.config_path);
  return p;
}

double meanWallY(const Snapshot& s, const Particles& p) {
  double sum = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (p.species[i] == kWall) sum += s.position_cm[2 * i + 1];
  return sum / static_cast<double>(p.walls);
}

// Frames per period k when every frame lies within one step's phase
// advance of a target 2π j/k, the targets consecutive, the first a
// multiple of 2π; 0 otherwise.
int framesPerPeriod(const std::vector<double>& phase_rad, double max_step_advance_rad) {
  if (phase_rad.size() < 2) return 0;
  const double spacing = phase_rad[1] - phase_rad[0];
  if (!(spacing > 0.0)) return 0;
  const double k = std::round(2.0 * M_PI / spacing);
  if (k < 1.0 || k > 1e4) return 0;
  const double target = 2.0 * M_PI / k;
  const double slack = max_step_advance_rad + 1e-9;
  const double first = std::round(phase_rad[0] / target);
  if (std::fmod(first, k) != 0.0) return 0;
  for (std::size_t f = 0; f < phase_rad.size(); ++f) {
    const double expected = (first + static_cast<double>(f)) * target;
    // A frame falls on the first step at or after its target.
    if (phase_rad[f] < expected - 1e-9 * std::max(1.0, expected) || phase_rad[f] > expected + slack)
      return 0;
  }
  return static_cast<int>(k);
}

}  // namespace

ImportSummary importLammps(const ImportRequest& r) {
  ImportSummary summary;
  std::unique_ptr<DumpReader> dump = openDump(r, summary.format);
  const Config& c = r.config;
  Snapshot first;
  if (!dump->next(first))
    throw Error(r.dump_path + ": holds no complete snapshot" +
                (dump->cutShort() ? " (cut short in its first one)" : ""));
  const Particles particles = particlesOf(first, r, summary.notes);
  const std::size_t n = first.size();
  summary.particles = n;
  const bool driven = c.box.amplitude_cm > 0.0;
  if (driven && particles.walls == 0)
    throw Error(r.dump_path + ": no wall particles (type 3), but " + r.config_path +
                " drives the box: without walls the dump cannot show the drive");
  const Drive drive(driveSpec(c));
  const double dt = c.run.dt_s;
  auto timeOf = [&](const Snapshot& s) { return static_cast<double>(s.step) * dt; };

  // The walls' heights in the box frame at the first frame give the wall
  // height; their mean, frame by frame, must follow the drive.
  const double y0 = particles.walls ? meanWallY(first, particles) : 0.0;
  const double offset0 = drive.offset_cm(timeOf(first));
  double wall_top = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (particles.species[i] == kWall)
      wall_top =
          std::max(wall_top, first.position_cm[2 * i + 1] - offset0 + particles.radius_cm[i]);

  traj::WriterSetup setup;
  setup.radius_cm = particles.radius_cm;
  setup.mass_g = particles.mass_g;
  setup.species = particles.species;
  setup.box_width_cm = particles.walls ? c.box.width_cm : 0.0;
  setup.wall_height_cm = particles.walls ? wall_top : 0.0;
  setup.config_toml = toToml(c);
  setup.seed = c.run.seed;
  setup.dt_s = dt;
  setup.frame_interval_s = driven ? 0.0 : c.output.frame_interval_s;
  // The frames' phases decide the frames per period; the writer needs it
  // first, so the dump is read twice (the second time to write).
  std::vector<double> phases;
  std::size_t frames = 0;
  {
    Snapshot s = first;
    do {
      if (s.size() != n || s.id != first.id)
        throw Error(r.dump_path + ": the snapshot at step " + std::to_string(s.step) +
                    " holds other atoms than the first");
      const double t = timeOf(s);
      if (summary.format == Format::H5md && s.time_s &&
          std::fabs(*s.time_s - t) > 1e-9 * std::max(1.0, std::fabs(t)))
        throw Error(r.dump_path + ": the snapshot at step " + std::to_string(s.step) +
                    " is at t = " + std::to_string(*s.time_s) + " s, not step x run.dt_s = " +
                    std::to_string(t) + " s of " + r.config_path + ": is it the run's config?");
      if (particles.walls > 0) {
        const double moved = meanWallY(s, particles) - y0;
        const double expected = drive.offset_cm(t) - offset0;
        // Dumps round to their format (%g: 6 digits); a wrong drive is off
        // by up to the amplitude.
        const double tolerance = 1e-5 * (1.0 + std::fabs(y0)) + 1e-6 * c.box.amplitude_cm;
        summary.wall_mismatch_cm = std::max(summary.wall_mismatch_cm, std::fabs(moved - expected));
        if (std::fabs(moved - expected) > tolerance)
          throw Error(r.dump_path + ": at step " + std::to_string(s.step) +
                      " the wall particles have moved by " + std::to_string(moved) +
                      " cm, the drive of " + r.config_path + " moves the box by " +
                      std::to_string(expected) + " cm (t = step x " + std::to_string(dt) +
                      " s): is it the run's config?");
      }
      phases.push_back(drive.phase_rad(t));
      ++frames;
    } while (dump->next(s));
  }
  summary.cut_short = dump->cutShort();
  if (summary.cut_short)
    summary.warnings.push_back(r.dump_path + ": its last snapshot is cut short (LAMMPS killed?): " +
                               std::to_string(frames) + " complete snapshots read");
  if (driven) {
    const double f_max = std::max(c.box.frequency_hz, c.box.ramp_s > 0 ? c.box.ramp_to_hz : 0.0);
    const double max_advance = 2.0 * M_PI * f_max * dt;
    summary.frames_per_period = framesPerPeriod(phases, max_advance);
    if (summary.frames_per_period == 0)
      summary.warnings.push_back(r.dump_path +
                                 ": its frames are not phase-locked to the drive of " +
                                 r.config_path + " (the strobe frames of SPEC §5 need them)");
  }
  setup.frames_per_period = summary.frames_per_period;

  traj::Writer writer(r.output_path, setup);
  dump = openDump(r, summary.format);
  Snapshot s;
  const std::vector<double> unknown(n, kNaN);
  for (std::size_t f = 0; f < frames && dump->next(s); ++f) {
    const double t = timeOf(s);
    traj::Frame frame;
    frame.step = s.step;
    frame.time_s = t;
    frame.position_cm = s.position_cm;
    frame.velocity_cm_per_s = s.velocity_cm_per_s;
    frame.angle_rad = unknown;  // LAMMPS's spheres have no angle
    frame.omega_rad_per_s = s.omega_rad_per_s.empty() ? std::span<const double>(unknown)
                                                      : std::span<const double>(s.omega_rad_per_s);
    frame.box_offset_cm = drive.offset_cm(t);
    frame.box_velocity_cm_per_s = drive.velocity_cm_per_s(t);
    frame.drive_phase_rad = drive.phase_rad(t);
    frame.drive_frequency_hz = drive.active() ? drive.frequency_hz(t) : 0.0;
    writer.appendFrame(frame);
  }
  writer.close();
  summary.frames = frames;
  if (first.omega_rad_per_s.empty())
    summary.notes.push_back("the dump has no omegaz: spins are NaN");
  return summary;
}

}  // namespace shakebox::lammps
