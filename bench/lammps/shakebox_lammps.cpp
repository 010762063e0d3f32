// shakebox_lammps: the glue between shakebox and the LAMMPS cross-check
// (bench/lammps/README.md). It writes a shakebox frame as a LAMMPS data file,
// and it computes the compared quantities (packing heights, time averages of
// the kinetic energy and of the centre-of-mass height) from shakebox
// trajectories and from the LAMMPS deck's text output with the same code, so
// that the two engines are measured alike.
//
//   shakebox_lammps data TRAJ OUT.data [--frame K] [--margin-cm M]
//   shakebox_lammps heights TRAJ [--frame K]
//   shakebox_lammps heights-dump DUMP --width-cm W
//   shakebox_lammps series TRAJ --from-s T0 --period-s P
//   shakebox_lammps series-table TABLE --from-s T0 --period-s P
//   shakebox_lammps state TRAJ [--frame K]
//
// The compared quantities of a shaken run, per dynamic particle (grains and
// intruder), averaged over whole periods: translational and rotational
// kinetic energy and the centre-of-mass height (lab frame), and the
// translational kinetic energy in the dynamic particles' centre-of-mass frame
// ("fluctuation": the bed's motion with the box taken out).
//
// Every command prints `key value` lines on stdout (machine-readable); errors
// go to stderr with exit code 1 (2 for bad arguments).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lammps/data_file.h"
#include "lammps/dump.h"
#include "traj/box_frame.h"
#include "traj/error.h"
#include "traj/layout.h"
#include "traj/reader.h"

namespace {

constexpr int kGrain = static_cast<int>(shakebox::traj::Species::Grain);
constexpr int kIntruder = static_cast<int>(shakebox::traj::Species::Intruder);
constexpr int kWall = static_cast<int>(shakebox::traj::Species::Wall);

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One frame of particles in the box frame (y from the floor line).
struct Snapshot {
  std::vector<double> x, y, vx, vy, omega, radius, mass;
  std::vector<int> species;
  double width_cm = std::numeric_limits<double>::quiet_NaN();
  double box_offset_cm = 0.0, box_velocity_cm_per_s = 0.0, time_s = 0.0;
  std::size_t size() const { return x.size(); }
};

std::size_t frameIndex(const shakebox::traj::Reader& r, long requested) {
  const std::size_t n = r.frameCount();
  if (n == 0) throw std::runtime_error(r.path() + ": no complete frame");
  if (requested < 0) return n - 1;
  if (static_cast<std::size_t>(requested) >= n)
    throw std::runtime_error(r.path() + ": frame " + std::to_string(requested) + " of " +
                             std::to_string(n));
  return static_cast<std::size_t>(requested);
}

Snapshot readSnapshot(const std::string& path, long frame_arg) {
  shakebox::traj::Reader r(path);
  const std::size_t frame = frameIndex(r, frame_arg);
  Snapshot s;
  std::vector<double> vel, omega;
  const shakebox::traj::BoxFrame at = shakebox::traj::boxFrame(r, frame);
  r.velocity_cm_per_s(frame, vel);
  r.omega_rad_per_s(frame, omega);
  if (r.mass_g().empty()) throw std::runtime_error(path + ": no /particles/all/mass");
  const std::size_t n = r.particleCount();
  s.box_offset_cm = at.box_offset_cm;
  if (r.has(shakebox::traj::path::kBoxVelocity)) {
    const auto vb = r.observable(shakebox::traj::path::kBoxVelocity);
    if (frame < vb.size()) s.box_velocity_cm_per_s = vb.value[frame];
  }
  s.time_s = r.frameTime_s()[frame];
  s.width_cm = r.boxWidth_cm();
  for (std::size_t p = 0; p < n; ++p) {
    s.x.push_back(at.x_cm[p]);
    s.y.push_back(at.y_cm[p]);
    s.vx.push_back(vel[2 * p]);
    s.vy.push_back(vel[2 * p + 1]);
    s.omega.push_back(omega[p]);
    s.radius.push_back(r.radius_cm()[p]);
    s.mass.push_back(r.mass_g()[p]);
    s.species.push_back(r.species()[p]);
  }
  return s;
}

// --- data ------------------------------------------------------------------

// The product's LAMMPS data file (lammps/data_file.h: atom_style sphere,
// density m / (4/3 π r³) so that LAMMPS's mass is shakebox's), from one
// frame in the box frame; the velocities as the frame has them (lab frame).
void writeData(const Snapshot& s, const std::string& out_path, double margin_cm,
               const std::string& source) {
  std::size_t counts[3] = {0, 0, 0};
  double dynamic_mass = 0.0;
  shakebox::lammps::DataParticles particles;
  for (std::size_t p = 0; p < s.size(); ++p) {
    if (s.species[p] < 0 || s.species[p] > 2)
      throw std::runtime_error("unknown species " + std::to_string(s.species[p]));
    ++counts[s.species[p]];
    if (s.species[p] != kWall) dynamic_mass += s.mass[p];
    particles.species.push_back(s.species[p]);
  }
  particles.radius_cm = s.radius;
  particles.mass_g = s.mass;
  particles.x_cm = s.x;
  particles.y_cm = s.y;
  particles.vx_cm_per_s = s.vx;
  particles.vy_cm_per_s = s.vy;
  particles.omega_rad_per_s = s.omega;
  char title[512];
  std::snprintf(title, sizeof title,
                "LAMMPS data file from shakebox frame at t = %.17g s of %s (box frame; box offset "
                "%.17g cm subtracted)",
                s.time_s, source.c_str(), s.box_offset_cm);
  // The box moves by ±A and grains may be thrown up: the margin keeps every
  // particle inside the bench deck's fixed boundaries.
  shakebox::lammps::writeDataFile(out_path, particles, title, margin_cm);
  std::printf("particles %zu\ngrains %zu\nintruders %zu\nwalls %zu\n", s.size(), counts[kGrain],
              counts[kIntruder], counts[kWall]);
  std::printf("dynamic %zu\ndynamic_mass_g %.17g\nwidth_cm %.17g\n", counts[0] + counts[1],
              dynamic_mass, s.width_cm);
  std::printf("box_offset_cm %.17g\nbox_velocity_cm_per_s %.17g\n", s.box_offset_cm,
              s.box_velocity_cm_per_s);
}

// --- heights -----------------------------------------------------------------

// The packing's heights in the box frame: the mean height of the grains'
// centres (species grain only), and the surface height as analysis/README.md
// defines it: the width cut into 2 cm columns; in each the top y + R of the
// highest grain whose centre lies in it; the mean over non-empty columns.
void printHeights(const Snapshot& s, double width_cm) {
  if (!std::isfinite(width_cm) || width_cm <= 0.0)
    throw std::runtime_error("box width unknown: give --width-cm");
  const double column_cm = 2.0;
  const auto columns = static_cast<std::size_t>(std::ceil(width_cm / column_cm - 1e-9));
  std::vector<double> top(columns, -INFINITY);
  double sum_y = 0.0, max_top = -INFINITY;
  std::size_t grains = 0;
  for (std::size_t p = 0; p < s.size(); ++p) {
    if (s.species[p] != kGrain) continue;
    ++grains;
    sum_y += s.y[p];
    max_top = std::max(max_top, s.y[p] + s.radius[p]);
    const double c = std::floor(s.x[p] / column_cm);
    if (c < 0.0 || c >= static_cast<double>(columns)) continue;
    auto& t = top[static_cast<std::size_t>(c)];
    t = std::max(t, s.y[p] + s.radius[p]);
  }
  double sum_top = 0.0;
  std::size_t filled = 0;
  for (double t : top)
    if (std::isfinite(t)) {
      sum_top += t;
      ++filled;
    }
  if (grains == 0 || filled == 0) throw std::runtime_error("no grains in the frame");
  std::printf("grains %zu\nmean_grain_y_cm %.6f\nsurface_cm %.6f\nmax_grain_top_cm %.6f\n", grains,
              sum_y / static_cast<double>(grains), sum_top / static_cast<double>(filled), max_top);
}

// The last snapshot of a LAMMPS text dump (the product's reader,
// lammps/dump.h: id type radius x y vx vy). y is the lab frame; the deck
// dumps with the box at rest (offset 0).
Snapshot readDump(const std::string& path) {
  const auto dump = shakebox::lammps::openTextDump(path);
  shakebox::lammps::Snapshot last, next;
  bool any = false;
  while (dump->next(next)) {
    last = std::move(next);
    any = true;
  }
  if (!any) throw std::runtime_error(path + ": no complete snapshot");
  Snapshot s;
  for (std::size_t p = 0; p < last.size(); ++p) {
    s.species.push_back(last.type[p] - 1);
    s.x.push_back(last.position_cm[2 * p]);
    s.y.push_back(last.position_cm[2 * p + 1]);
    s.radius.push_back(last.radius_cm[p]);
  }
  return s;
}

// --- series ------------------------------------------------------------------

// Time averages over t >= from_s in blocks of whole periods: the mean over
// blocks and its standard error (sd of the block means / √blocks). A sample
// may carry only some of the quantities (NaN for the others).
struct Sample {
  double t;
  double q[5];  // ke_trans, ke_rot, com_y, ke_fluct, ke_trans from frames
};
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

void printSeries(const std::vector<Sample>& samples, double from_s, double period_s) {
  if (!(period_s > 0.0)) throw UsageError("--period-s must be > 0");
  double t_end = -INFINITY;
  for (const auto& s : samples) t_end = std::max(t_end, s.t);
  const auto blocks = static_cast<long>(std::floor((t_end - from_s) / period_s + 1e-9));
  if (blocks < 2)
    throw std::runtime_error("fewer than 2 whole periods after --from-s (series ends at " +
                             std::to_string(t_end) + " s)");
  struct Acc {
    double sum[5] = {0, 0, 0, 0, 0};
    long n[5] = {0, 0, 0, 0, 0};
  };
  std::vector<Acc> acc(static_cast<std::size_t>(blocks));
  for (const auto& s : samples) {
    // Half-open blocks [from + k P, from + (k+1) P), with a little slack so
    // that samples exactly on a boundary land in the later block.
    const double k = std::floor((s.t - from_s) / period_s + 1e-9);
    if (k < 0.0 || k >= static_cast<double>(blocks)) continue;
    auto& a = acc[static_cast<std::size_t>(k)];
    for (int q = 0; q < 5; ++q)
      if (std::isfinite(s.q[q])) {
        a.sum[q] += s.q[q];
        ++a.n[q];
      }
  }
  // The last: the translational energy sampled like the fluctuation energy
  // (shakebox: at the frames), against the first: what the sampling does.
  const char* names[5] = {"ke_trans_per_particle_erg", "ke_rot_per_particle_erg", "com_y_cm",
                          "ke_fluct_per_particle_erg", "ke_trans_frames_per_particle_erg"};
  std::printf("periods %ld\n", blocks);
  for (int q = 0; q < 5; ++q) {
    double m = 0.0, m2 = 0.0;
    long used = 0;
    bool complete = true;
    for (const auto& a : acc) {
      if (a.n[q] == 0) {
        complete = false;
        break;
      }
      const double b = a.sum[q] / static_cast<double>(a.n[q]);
      m += b;
      m2 += b * b;
      used += a.n[q];
    }
    if (!complete) continue;  // this source lacks the quantity
    const auto nb = static_cast<double>(blocks);
    m /= nb;
    const double var = std::max(0.0, (m2 / nb - m * m) * nb / (nb - 1.0));
    std::printf("%s %.6g\n%s_se %.3g\n%s_samples %ld\n", names[q], m, names[q], std::sqrt(var / nb),
                names[q], used);
  }
}

// Translational kinetic energy per dynamic particle in the frame of their
// centre of mass: the bed's random motion without its motion with the box.
// `lab` gets the lab-frame translational energy per dynamic particle.
double fluctuationEnergy(const std::vector<double>& vel, const std::vector<double>& mass,
                         const std::vector<std::int32_t>& species, double& lab) {
  double m = 0.0, px = 0.0, py = 0.0, ke = 0.0;
  std::size_t n = 0;
  for (std::size_t p = 0; p < mass.size(); ++p) {
    if (species[p] == kWall) continue;
    m += mass[p];
    px += mass[p] * vel[2 * p];
    py += mass[p] * vel[2 * p + 1];
    ke += 0.5 * mass[p] * (vel[2 * p] * vel[2 * p] + vel[2 * p + 1] * vel[2 * p + 1]);
    ++n;
  }
  lab = ke / static_cast<double>(n);
  return (ke - 0.5 * (px * px + py * py) / m) / static_cast<double>(n);
}

// From a shakebox trajectory: /observables/kinetic_energy (translational,
// rotational; sums over the dynamic particles, lab frame) and
// /observables/potential_energy (gravitational Σ m g y, lab frame), every
// track_interval_s. Per dynamic particle, and the centre of mass height of
// the dynamic particles = E_grav / (g Σ m). The fluctuation energy from the
// frames' velocities.
std::vector<Sample> traj_series(const std::string& path) {
  shakebox::traj::Reader r(path);
  const auto ke = r.observable(shakebox::traj::path::kKineticEnergy);
  const auto pe = r.observable(shakebox::traj::path::kPotentialEnergy);
  std::size_t dynamic = 0;
  double mass = 0.0;
  for (std::size_t p = 0; p < r.particleCount(); ++p)
    if (r.species()[p] != kWall) {
      ++dynamic;
      mass += r.mass_g()[p];
    }
  // g from the stored config; the paper's 981 cm/s² when the key is absent.
  double g = 981.0;
  {
    std::istringstream cfg(r.configToml());
    std::string line, section;
    for (; std::getline(cfg, line);) {
      if (!line.empty() && line[0] == '[') section = line;
      if (section == "[gravity]" && line.rfind("g_cm_per_s2", 0) == 0)
        g = std::stod(line.substr(line.find('=') + 1));
    }
  }
  if (dynamic == 0 || ke.width != 2 || pe.width != 2 || pe.size() != ke.size())
    throw std::runtime_error(path + ": unexpected energy observables");
  std::vector<Sample> out;
  const auto n = static_cast<double>(dynamic);
  for (std::size_t k = 0; k < ke.size(); ++k)
    out.push_back({ke.time_s[k],
                   {ke.value[2 * k] / n, ke.value[2 * k + 1] / n, pe.value[2 * k] / (g * mass),
                    kNone, kNone}});
  std::vector<double> vel;
  for (std::size_t f = 0; f < r.frameCount(); ++f) {
    r.velocity_cm_per_s(f, vel);
    double lab = 0.0;
    const double fluct = fluctuationEnergy(vel, r.mass_g(), r.species(), lab);
    out.push_back({r.frameTime_s()[f], {kNone, kNone, kNone, fluct, lab}});
  }
  return out;
}

// From the LAMMPS deck's fix ave/time file: "step time ke_trans ke_rot com_y
// ke_fluct", per dynamic particle; '#' lines skipped.
std::vector<Sample> table_series(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<Sample> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double step;
    Sample s{};
    s.q[4] = kNone;
    if (row >> step >> s.t >> s.q[0] >> s.q[1] >> s.q[2] >> s.q[3]) out.push_back(s);
  }
  if (out.empty()) throw std::runtime_error(path + ": no samples");
  return out;
}

// --- state -------------------------------------------------------------------

void printState(const Snapshot& s) {
  std::printf("time_s %.17g\n", s.time_s);
  for (std::size_t p = 0; p < s.size(); ++p) {
    if (s.species[p] == kWall) continue;
    std::printf("particle %zu x %.10g y %.10g vx %.10g vy %.10g omega %.10g\n", p + 1, s.x[p],
                s.y[p], s.vx[p], s.vy[p], s.omega[p]);
  }
}

// --- arguments -----------------------------------------------------------------

struct Args {
  std::vector<std::string> positional;
  long frame = -1;
  double margin_cm = 5.0, width_cm = NAN, from_s = NAN, period_s = NAN;
};

double number(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v))
    throw UsageError(flag + ": not a number: " + text);
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int k = 2; k < argc; ++k) {
    const std::string s = argv[k];
    auto value = [&]() -> const char* {
      if (k + 1 >= argc) throw UsageError(s + " needs a value");
      return argv[++k];
    };
    if (s == "--frame")
      a.frame = static_cast<long>(number(s, value()));
    else if (s == "--margin-cm")
      a.margin_cm = number(s, value());
    else if (s == "--width-cm")
      a.width_cm = number(s, value());
    else if (s == "--from-s")
      a.from_s = number(s, value());
    else if (s == "--period-s")
      a.period_s = number(s, value());
    else if (!s.empty() && s[0] == '-')
      throw UsageError("unknown option " + s);
    else
      a.positional.push_back(s);
  }
  return a;
}

const char* kUsage =
    "usage:\n"
    "  shakebox_lammps data TRAJ OUT.data [--frame K] [--margin-cm M]\n"
    "  shakebox_lammps heights TRAJ [--frame K]\n"
    "  shakebox_lammps heights-dump DUMP --width-cm W\n"
    "  shakebox_lammps series TRAJ --from-s T0 --period-s P\n"
    "  shakebox_lammps series-table TABLE --from-s T0 --period-s P\n"
    "  shakebox_lammps state TRAJ [--frame K]\n";

int run(int argc, char** argv) {
  if (argc < 2) throw UsageError("no command");
  const std::string cmd = argv[1];
  const Args a = parse(argc, argv);
  auto need = [&](std::size_t n) {
    if (a.positional.size() != n)
      throw UsageError(cmd + " takes " + std::to_string(n) + " file argument(s)");
  };
  if (cmd == "data") {
    need(2);
    writeData(readSnapshot(a.positional[0], a.frame), a.positional[1], a.margin_cm,
              a.positional[0]);
  } else if (cmd == "heights") {
    need(1);
    const Snapshot s = readSnapshot(a.positional[0], a.frame);
    printHeights(s, std::isfinite(a.width_cm) ? a.width_cm : s.width_cm);
  } else if (cmd == "heights-dump") {
    need(1);
    printHeights(readDump(a.positional[0]), a.width_cm);
  } else if (cmd == "series" || cmd == "series-table") {
    need(1);
    if (!std::isfinite(a.from_s) || !std::isfinite(a.period_s))
      throw UsageError(cmd + " needs --from-s and --period-s");
    printSeries(cmd == "series" ? traj_series(a.positional[0]) : table_series(a.positional[0]),
                a.from_s, a.period_s);
  } else if (cmd == "state") {
    need(1);
    printState(readSnapshot(a.positional[0], a.frame));
  } else {
    throw UsageError("unknown command " + cmd);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "shakebox_lammps: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shakebox_lammps: %s\n", e.what());
    return 1;
  }
}
