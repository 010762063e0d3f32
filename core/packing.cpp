#include "core/packing.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/contact.h"
#include "core/initial_checks.h"
#include "core/initial_csv.h"
#include "core/rng.h"
#include "core/simulation.h"
#include "traj/box_frame.h"
#include "traj/reader.h"

namespace shakebox {

long System::intruder() const {
  for (std::size_t p = 0; p < dynamic; ++p)
    if (species[p] == static_cast<std::int32_t>(traj::Species::Intruder))
      return static_cast<long>(p);
  return -1;
}

System renumberedGrains(const System& s, const std::vector<std::size_t>& from) {
  System r = s;
  auto take = [&](auto& to, const auto& of) {
    for (std::size_t k = 0; k < s.dynamic; ++k) to[k] = of[from[k]];
  };
  take(r.radius_cm, s.radius_cm);
  take(r.mass_g, s.mass_g);
  take(r.inv_mass_per_g, s.inv_mass_per_g);
  take(r.inv_inertia_per_g_cm2, s.inv_inertia_per_g_cm2);
  take(r.species, s.species);
  take(r.x_cm, s.x_cm);
  take(r.y_cm, s.y_cm);
  take(r.vx_cm_per_s, s.vx_cm_per_s);
  take(r.vy_cm_per_s, s.vy_cm_per_s);
  take(r.angle_rad, s.angle_rad);
  take(r.omega_rad_per_s, s.omega_rad_per_s);
  return r;
}

namespace {
// Appends particle p of `from` to every per-particle array of `to`.
void appendParticle(System& to, const System& from, std::size_t p) {
  to.radius_cm.push_back(from.radius_cm[p]);
  to.mass_g.push_back(from.mass_g[p]);
  to.inv_mass_per_g.push_back(from.inv_mass_per_g[p]);
  to.inv_inertia_per_g_cm2.push_back(from.inv_inertia_per_g_cm2[p]);
  to.species.push_back(from.species[p]);
  to.x_cm.push_back(from.x_cm[p]);
  to.y_cm.push_back(from.y_cm[p]);
  to.vx_cm_per_s.push_back(from.vx_cm_per_s[p]);
  to.vy_cm_per_s.push_back(from.vy_cm_per_s[p]);
  to.angle_rad.push_back(from.angle_rad[p]);
  to.omega_rad_per_s.push_back(from.omega_rad_per_s[p]);
}

}  // namespace

System repeatSideBySide(const System& box, int copies, double box_width_cm) {
  double wall_r = 0.0;
  for (std::size_t p = box.dynamic; p < box.size(); ++p)
    wall_r = std::max(wall_r, box.radius_cm[p]);
  const double width_cm = box_width_cm + 2.0 * wall_r;
  System s;
  // Particle p of the box at (x, y), angle 0; wall particles at rest.
  auto add = [&s, &box](std::size_t p, double x, double y) {
    appendParticle(s, box, p);
    s.x_cm.back() = x;
    s.y_cm.back() = y;
    s.angle_rad.back() = 0.0;
    if (p >= box.dynamic)
      s.vx_cm_per_s.back() = s.vy_cm_per_s.back() = s.omega_rad_per_s.back() = 0.0;
  };
  const long intruder = box.intruder();
  for (int c = 0; c < copies; ++c)
    for (std::size_t p = 0; p < box.dynamic; ++p)
      if (c == 0 || static_cast<long>(p) != intruder)
        add(p, box.x_cm[p] + static_cast<double>(c) * width_cm, box.y_cm[p]);
  s.dynamic = s.size();
  const double total_cm = static_cast<double>(copies) * width_cm - 2.0 * wall_r;
  std::size_t floor_model = box.dynamic, side_model = box.dynamic;
  for (std::size_t p = box.dynamic; p < box.size(); ++p) {
    if (box.y_cm[p] < 0.0) floor_model = p;
    if (box.x_cm[p] < 0.0 && box.y_cm[p] > 0.0) side_model = p;
  }
  const double r = box.radius_cm[floor_model];
  const auto floor_gaps = static_cast<std::size_t>(std::ceil((total_cm + 2 * r) / (2 * r) - 1e-9));
  for (std::size_t k = 0; k <= floor_gaps; ++k)
    add(floor_model,
        -r + (total_cm + 2 * r) * static_cast<double>(k) / static_cast<double>(floor_gaps), -r);
  for (std::size_t p = box.dynamic; p < box.size(); ++p)
    if (box.y_cm[p] > 0.0) add(side_model, box.x_cm[p] < 0.0 ? -r : total_cm + r, box.y_cm[p]);
  s.container = box.container;
  s.container.width_cm = total_cm;
  s.container.x_max_cm = total_cm + 2 * r;
  return s;
}

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void addParticle(System& s, double x, double y, double vx, double vy, double w, double r,
                 std::int32_t species) {
  s.x_cm.push_back(x);
  s.y_cm.push_back(y);
  s.vx_cm_per_s.push_back(vx);
  s.vy_cm_per_s.push_back(vy);
  s.angle_rad.push_back(0.0);
  s.omega_rad_per_s.push_back(w);
  s.radius_cm.push_back(r);
  s.species.push_back(species);
}

// Masses and inertias from the radii, by the config's rule; walls by
// box.wall_mass.
void assignMasses(System& s, const Config& c) {
  const std::size_t n = s.size();
  s.mass_g.resize(n);
  s.inv_mass_per_g.resize(n);
  s.inv_inertia_per_g_cm2.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    const double m = grainMass_g(s.radius_cm[p], c.grains);
    s.mass_g[p] = m;
    const bool wall = s.species[p] == traj::kWallCode;
    const bool infinite = wall && c.box.wall_mass == WallMass::Infinite;
    s.inv_mass_per_g[p] = infinite ? 0.0 : 1.0 / m;
    // Walls do not turn; their inertia is never used.
    s.inv_inertia_per_g_cm2[p] = wall ? 0.0 : 2.0 / (m * s.radius_cm[p] * s.radius_cm[p]);
  }
}

// Dynamic particles first, walls after, each group in its original order.
// Returns where each particle came from: new p was old order[p].
std::vector<std::size_t> partition(System& s) {
  std::vector<std::size_t> order(s.size());
  for (std::size_t p = 0; p < order.size(); ++p) order[p] = p;
  std::stable_partition(order.begin(), order.end(),
                        [&](std::size_t p) { return s.species[p] != traj::kWallCode; });
  auto apply = [&](auto& v) {
    auto copy = v;
    for (std::size_t k = 0; k < order.size(); ++k) v[k] = copy[order[k]];
  };
  apply(s.x_cm);
  apply(s.y_cm);
  apply(s.vx_cm_per_s);
  apply(s.vy_cm_per_s);
  apply(s.angle_rad);
  apply(s.omega_rad_per_s);
  apply(s.radius_cm);
  apply(s.species);
  s.dynamic = static_cast<std::size_t>(std::count_if(
      s.species.begin(), s.species.end(), [](std::int32_t k) { return k != traj::kWallCode; }));
  return order;
}

// More wall particles than any run can afford: refused before allocating them.
constexpr double kMaxWallParticles = 1e7;

// Periodic sides: a floor of touching particles spanning exactly the period,
// n of them W / n apart (at most 2r: no grain slips through), at
// x = (k + 1/2) W / n.
void addPeriodicFloor(System& s, double width, double r) {
  const double count = std::ceil(width / (2.0 * r) - 1e-9);
  if (!(count <= kMaxWallParticles))
    throw ConfigError("box.wall_radius_cm = " + fmt(r) + " with box.width_cm = " + fmt(width) +
                      " makes " + fmt(count) + " floor particles: allowed at most " +
                      fmt(kMaxWallParticles) + "; raise box.wall_radius_cm or lower box.width_cm");
  const auto n = static_cast<std::size_t>(std::max(1.0, count));
  for (std::size_t k = 0; k < n; ++k)
    addParticle(s, (static_cast<double>(k) + 0.5) * width / static_cast<double>(n), -r, 0, 0, 0, r,
                traj::kWallCode);
}

void addWalls(System& s, double width, double height, double r) {
  const double spacing = 2.0 * r;
  // Floor from corner to corner; the spacing is at most 2r so that no grain
  // slips between wall particles.
  const double span = width + 2.0 * r;
  const double floor_count = std::ceil(span / spacing - 1e-9) + 1.0;
  const double side_count = std::ceil((height + r) / spacing - 1e-9);
  if (!(floor_count + 2.0 * side_count <= kMaxWallParticles))
    throw ConfigError("box.wall_radius_cm = " + fmt(r) + " with box.width_cm = " + fmt(width) +
                      " and a wall height of " + fmt(height) + " cm (box.wall_height_cm) makes " +
                      fmt(floor_count + 2.0 * side_count) + " wall particles: allowed at most " +
                      fmt(kMaxWallParticles) +
                      "; raise box.wall_radius_cm, or lower box.width_cm or box.wall_height_cm");
  const auto floor_gaps = static_cast<std::size_t>(floor_count - 1.0);
  for (std::size_t k = 0; k <= floor_gaps; ++k)
    addParticle(s, -r + span * static_cast<double>(k) / static_cast<double>(floor_gaps), -r, 0, 0,
                0, r, traj::kWallCode);
  const auto side = static_cast<std::size_t>(side_count);
  for (std::size_t k = 1; k <= side; ++k) {
    addParticle(s, -r, -r + spacing * static_cast<double>(k), 0, 0, 0, r, traj::kWallCode);
    addParticle(s, width + r, -r + spacing * static_cast<double>(k), 0, 0, 0, r, traj::kWallCode);
  }
}

// `height`: with periodic sides, the height the side walls would have had
// (the trajectory's box edge), there being none.
void setContainerFromWalls(System& s, const Config& c, double height) {
  Container& box = s.container;
  box.present = false;
  box.periodic = c.box.sides == Sides::Periodic;
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY, rmax = 0;
  for (std::size_t p = 0; p < s.size(); ++p) {
    if (s.species[p] != traj::kWallCode) continue;
    box.present = true;
    xmin = std::min(xmin, s.x_cm[p]);
    xmax = std::max(xmax, s.x_cm[p]);
    ymin = std::min(ymin, s.y_cm[p]);
    ymax = std::max(ymax, s.y_cm[p]);
    rmax = std::max(rmax, s.radius_cm[p]);
  }
  if (!box.present) {
    box.periodic = false;
    return;
  }
  box.width_cm = c.box.width_cm;
  box.wall_height_cm = ymax + rmax;
  box.x_min_cm = xmin - rmax;
  box.x_max_cm = xmax + rmax;
  box.y_min_cm = ymin - rmax;
  if (box.periodic) {
    box.wall_height_cm = height;
    box.x_min_cm = 0.0;
    box.x_max_cm = c.box.width_cm;
  }
}

// Periodic sides: a period W must hold each pair once, with room for the
// pair list's skin on both sides (NeighborList::setPeriod):
// W > 2 (R_a + R_b + 2 skin) for the two largest particles that may touch.
void checkPeriod(const System& s, const Config& c) {
  if (!s.container.periodic) return;
  double first = 0.0, second = 0.0, wall = 0.0;
  for (std::size_t p = 0; p < s.size(); ++p) {
    if (s.species[p] == traj::kWallCode) {
      wall = std::max(wall, s.radius_cm[p]);
      continue;
    }
    second = std::max(second, std::min(first, s.radius_cm[p]));
    first = std::max(first, s.radius_cm[p]);
  }
  const double skin = SimulationOptions{}.skin_cm;
  const double pair = first + std::max(second, wall);
  const double needed = 2.0 * (pair + 2.0 * skin);
  if (!(c.box.width_cm > needed))
    throw ConfigError("box.width_cm = " + fmt(c.box.width_cm) +
                      " is too small for box.sides = \"periodic\": the largest pair of " +
                      "particles (R = " + fmt(first) + " and " + fmt(std::max(second, wall)) +
                      " cm) needs a period of more than 2 (R_a + R_b + 2 x the pair list's skin " +
                      fmt(skin) + " cm) = " + fmt(needed) + " cm, so that it meets one image only");
}

// Bad input, not a run gone bad: a dynamic particle placed outside the walls
// (with periodic sides: outside the period [0, W), or below the floor).
void checkInside(const System& s, const std::string& source, const ParticleName& name) {
  const Container& box = s.container;
  if (!box.present) return;
  for (std::size_t p = 0; p < s.dynamic; ++p) {
    const double x = s.x_cm[p], y = s.y_cm[p];
    if (box.periodic) {
      if (!(x >= 0.0 && x < box.width_cm && y >= box.y_min_cm))
        throw ConfigError(source + ": " + name(p) + " at (" + fmt(x) + ", " + fmt(y) +
                          ") cm lies outside the periodic box (x in [0, " + fmt(box.width_cm) +
                          ") cm, the period; y >= " + fmt(box.y_min_cm) + " cm)");
      continue;
    }
    if (x < box.x_min_cm || x > box.x_max_cm || y < box.y_min_cm)
      throw ConfigError(source + ": " + name(p) + " at (" + fmt(x) + ", " + fmt(y) +
                        ") cm lies outside the box (x in [" + fmt(box.x_min_cm) + ", " +
                        fmt(box.x_max_cm) + "] cm, y >= " + fmt(box.y_min_cm) + " cm)");
  }
}

// The checks every set of particles read from a file passes (CSV, --from).
void checkReadParticles(const System& s, const Config& c, const std::string& source,
                        const std::string& file_config, const ParticleName& name,
                        const std::atomic<bool>* stop) {
  checkInside(s, source, name);
  checkConfigDescribes(s, c, source, file_config, name);
  checkFitsTheBox(s, source, name);
  checkOverlaps(s, c.run.max_overlap_ratio, source, name, stop);
}

}  // namespace

double grainMass_g(double radius_cm, const GrainsConfig& grains) {
  const double area_factor = grains.mass_rule == MassRule::Paper ? 2.0 * M_PI : M_PI;
  return area_factor * radius_cm * radius_cm * grains.density_g_per_cm2;
}

double defaultWallHeight_cm(double particle_area_cm2, double width_cm) {
  return 3.0 * particle_area_cm2 / (width_cm * 0.82);
}

double builtWallHeight_cm(double wall_height_cm, double wall_radius_cm) {
  const double spacing = 2.0 * wall_radius_cm;  // as addWalls places them
  return spacing * std::ceil((wall_height_cm + wall_radius_cm) / spacing - 1e-9);
}

namespace {

// Explicit particles from [initial] csv, checked against the config; walls
// generated where the file has none and the config asks for them.
System systemFromCsv(const Config& c, const files::InputOptions& options) {
  System s;
  const InitialParticles in = loadInitialCsv(c.initial.csv, options);
  double area = 0.0;
  for (std::size_t p = 0; p < in.size(); ++p)
    if (in.kind[p] != traj::Species::Wall) area += M_PI * in.radius_cm[p] * in.radius_cm[p];
  const double height = c.box.wall_height_cm.value_or(defaultWallHeight_cm(area, c.box.width_cm));
  bool has_walls = false;
  for (std::size_t p = 0; p < in.size(); ++p) {
    addParticle(s, in.x_cm[p], in.y_cm[p], in.vx_cm_per_s[p], in.vy_cm_per_s[p],
                in.omega_rad_per_s[p], in.radius_cm[p], static_cast<std::int32_t>(in.kind[p]));
    has_walls = has_walls || in.kind[p] == traj::Species::Wall;
  }
  const bool periodic = c.box.sides == Sides::Periodic;
  if (has_walls && periodic)
    throw ConfigError(c.initial.csv +
                      ": holds wall particles, but with box.sides = \"periodic\" the floor is "
                      "built by shakebox (spanning the period); leave the walls out of the file");
  if (!has_walls && periodic) addPeriodicFloor(s, c.box.width_cm, c.box.wall_radius_cm);
  if (!has_walls && c.box.walls && !periodic)
    addWalls(s, c.box.width_cm, height, c.box.wall_radius_cm);
  const std::vector<std::size_t> from = partition(s);
  assignMasses(s, c);
  setContainerFromWalls(s, c, height);
  checkPeriod(s, c);
  const ParticleName name = [&](std::size_t p) {
    return from[p] < in.size() ? "line " + std::to_string(in.line[from[p]])
                               : "generated wall particle " + std::to_string(p);
  };
  checkReadParticles(s, c, c.initial.csv, "", name, options.stop);
  return s;
}

}  // namespace

System buildSystem(const Config& c, const files::InputOptions& options) {
  if (!c.initial.csv.empty()) return systemFromCsv(c, options);
  System s;
  const double wall_r = c.box.wall_radius_cm;
  const bool periodic = c.box.sides == Sides::Periodic;
  double wall_height = 0.0;
  {
    const double mean_r2 = (c.grains.radius_min_cm * c.grains.radius_min_cm +
                            c.grains.radius_min_cm * c.grains.radius_max_cm +
                            c.grains.radius_max_cm * c.grains.radius_max_cm) /
                           3.0;
    const double area =
        M_PI * (c.grains.count * mean_r2 + c.intruder.radius_cm * c.intruder.radius_cm);
    const double height = c.box.wall_height_cm.value_or(defaultWallHeight_cm(area, c.box.width_cm));
    wall_height = height;
    if (periodic) {
      addPeriodicFloor(s, c.box.width_cm, wall_r);
    } else if (c.box.walls) {
      addWalls(s, c.box.width_cm, height, wall_r);
    }
    const double r_max = c.grains.radius_max_cm;
    const double gap = 0.1 * r_max;
    const double spacing = 2.0 * r_max + gap;
    const double width = c.box.walls ? c.box.width_cm : std::max(c.box.width_cm, spacing);
    const auto per_row = static_cast<long>(std::floor((width - gap) / spacing));
    if (c.grains.count > 0 && per_row < 1)
      throw ConfigError("box.width_cm = " + fmt(c.box.width_cm) +
                        " is too narrow for one grain of radius " + fmt(r_max) + " cm");
    Rng rng(c.run.seed);
    double big_x = 0, big_y = 0, big_r = c.intruder.radius_cm;
    if (big_r > 0.0) {
      big_x = c.intruder.x_cm.value_or(0.5 * c.box.width_cm);
      // Default: resting on one row of grains, the lattice's first row fitting
      // under it (one row lower, y = R1, puts it on the floor: claim 8).
      big_y = c.intruder.y_cm.value_or(big_r + 2.2 * c.grains.radius_max_cm);
      const bool outside_x = !periodic && (big_x - big_r < 0.0 || big_x + big_r > c.box.width_cm);
      if (c.box.walls && (outside_x || big_y - big_r < 0.0))
        throw ConfigError("intruder at (" + fmt(big_x) + ", " + fmt(big_y) + ") cm with radius " +
                          fmt(big_r) + " cm does not fit in the box (width " + fmt(c.box.width_cm) +
                          " cm, floor at y = 0)");
      addParticle(s, big_x, big_y, 0, 0, 0, big_r, traj::kIntruderCode);
    }
    // Grains on a lattice of spacing 2 r_max + gap, rows from the floor up;
    // each grain jittered sideways within its slack to break the symmetry.
    int placed = 0;
    for (long row = 0; placed < c.grains.count; ++row) {
      const double y = gap + r_max + spacing * static_cast<double>(row);
      // (No side walls with periodic sides: nothing to stay below.)
      if (c.box.walls && !periodic && y + r_max > height)
        throw ConfigError(
            std::to_string(c.grains.count) + " grains do not fit in the box: " +
            std::to_string(placed) + " placed below the wall top at " + fmt(height) +
            " cm; raise box.wall_height_cm, widen box.width_cm or lower grains.count");
      for (long col = 0; col < per_row && placed < c.grains.count; ++col) {
        const double x = gap + r_max + spacing * static_cast<double>(col);
        if (big_r > 0.0 && std::hypot(x - big_x, y - big_y) < big_r + r_max + gap) continue;
        const double r = rng.uniform(c.grains.radius_min_cm, c.grains.radius_max_cm);
        const double slack = r_max - r + 0.5 * gap;
        addParticle(s, x + rng.uniform(-slack, slack), y, 0, 0, 0, r, traj::kGrainCode);
        ++placed;
      }
    }
  }
  partition(s);
  assignMasses(s, c);
  setContainerFromWalls(s, c, wall_height);
  checkPeriod(s, c);
  checkInside(s, "generated packing",
              [](std::size_t p) { return "particle " + std::to_string(p); });
  return s;
}

namespace {

// The last complete frame of a trajectory, in the box frame.
struct LastFrame {
  std::size_t index = 0;
  traj::BoxFrame at;
  std::vector<double> vel, angle, omega;
};

LastFrame readLastFrame(const traj::Reader& reader, const std::string& path) {
  const std::size_t frames = reader.frameCount();
  if (frames == 0) throw ConfigError("--from " + path + ": the file holds no complete frame");
  LastFrame f;
  f.index = frames - 1;
  try {
    // Box frame: the saved frame may be taken while the box was displaced.
    f.at = traj::boxFrame(reader, f.index);
    reader.velocity_cm_per_s(f.index, f.vel);
    reader.angle_rad(f.index, f.angle);
    reader.omega_rad_per_s(f.index, f.omega);
  } catch (const traj::Error& e) {
    throw ConfigError(std::string("--from: ") + e.what());
  }
  // A NaN would start the run from a state that is none.
  const std::size_t n = reader.particleCount();
  for (std::size_t p = 0; p < n; ++p) {
    const char* bad = !std::isfinite(f.at.x_cm[p]) || !std::isfinite(f.at.y_cm[p]) ? "position"
                      : !std::isfinite(f.vel[2 * p]) || !std::isfinite(f.vel[2 * p + 1])
                          ? "velocity"
                      : !std::isfinite(f.angle[p]) ? "angle"
                      : !std::isfinite(f.omega[p]) ? "spin"
                                                   : nullptr;
    if (bad != nullptr)
      throw ConfigError("--from " + path + ": particle " + std::to_string(p) + " has a " + bad +
                        " that is NaN or infinite in the last frame (frame " +
                        std::to_string(f.index) + ", t = " + fmt(f.at.time_s) +
                        " s): no run can start from it");
  }
  return f;
}

// Masses by this config's rule against the file's (where the file keeps
// the engine's order: walls last).
void checkMasses(const System& s, const traj::Reader& reader, const std::string& path) {
  const auto& file_mass = reader.mass_g();
  const auto& radius = reader.radius_cm();
  if (file_mass.empty()) return;
  bool same_order = true;
  for (std::size_t p = 0; p < s.size() && same_order; ++p) same_order = s.radius_cm[p] == radius[p];
  for (std::size_t p = 0; same_order && p < s.size(); ++p) {
    if (s.species[p] == traj::kWallCode) continue;
    if (std::fabs(s.mass_g[p] - file_mass[p]) > 1e-9 * file_mass[p])
      throw ConfigError("--from " + path + ": particle " + std::to_string(p) + " has mass " +
                        fmt(file_mass[p]) + " g in the file but " + fmt(s.mass_g[p]) +
                        " g by this config's grains.mass_rule and density_g_per_cm2");
  }
}

}  // namespace

System systemFromTrajectory(const std::string& path, const Config& c,
                            const files::InputOptions& options) {
  std::unique_ptr<traj::Reader> reader;
  try {
    reader = std::make_unique<traj::Reader>(path);
  } catch (const traj::Error& e) {
    throw ConfigError(std::string("--from: ") + e.what());
  }
  const LastFrame f = readLastFrame(*reader, path);
  const double width = reader->boxWidth_cm();
  const auto& radius = reader->radius_cm();
  const auto& species = reader->species();
  bool walls = false;
  for (auto k : species) walls = walls || k == traj::kWallCode;
  if (walls && c.box.walls && std::isfinite(width) && std::fabs(width - c.box.width_cm) > 1e-9)
    throw ConfigError("--from " + path + ": the packing was made in a box " + fmt(width) +
                      " cm wide but box.width_cm = " + fmt(c.box.width_cm) +
                      "; set --set box.width_cm=" + fmt(width));
  // Side walls in the file and a period asked for (or the other way round)
  // would run a box that is neither: the walls' particles would stand in
  // the period, or grains with no walls would leave the box.
  const bool periodic = c.box.sides == Sides::Periodic;
  if (walls && reader->periodicX() != periodic) {
    const char* file_sides = reader->periodicX() ? "periodic" : "walls";
    throw ConfigError("--from " + path + ": the packing was made with box.sides = \"" + file_sides +
                      "\" but box.sides = \"" + (periodic ? "periodic" : "walls") +
                      "\"; set --set box.sides=" + file_sides +
                      " (a box of the other kind needs a packing of its own)");
  }
  System s;
  for (std::size_t p = 0; p < radius.size(); ++p) {
    if (species[p] < traj::kGrainCode || species[p] > traj::kWallCode)
      throw ConfigError("--from " + path + ": particle " + std::to_string(p) +
                        " has unknown species " + std::to_string(species[p]));
    addParticle(s, f.at.x_cm[p], f.at.y_cm[p], f.vel[2 * p], f.vel[2 * p + 1], f.omega[p],
                radius[p], species[p]);
    s.angle_rad.back() = f.angle[p];
  }
  const std::vector<std::size_t> from = partition(s);
  assignMasses(s, c);
  setContainerFromWalls(s, c, reader->wallHeight_cm());
  checkPeriod(s, c);
  // The config must describe the particles it runs, so that the resolved
  // config written into the new trajectory is true.
  const ParticleName name = [&](std::size_t p) { return "particle " + std::to_string(from[p]); };
  checkReadParticles(s, c, "--from " + path, reader->configToml(), name, options.stop);
  checkMasses(s, *reader, path);
  return s;
}

void checkTimeStep(const System& s, const Config& c) {
  ContactLaw law{c.contact.stiffness_g_per_s2, c.contact.gamma_n_per_s, c.contact.gamma_s_per_s,
                 c.contact.mu, c.contact.clamp_normal};
  // The lightest pairs have the shortest contacts: the two lightest dynamic
  // particles, and the lightest one against the lightest wall particle.
  double m1 = INFINITY, m2 = INFINITY, wall_inv = -1.0;
  for (std::size_t p = 0; p < s.size(); ++p) {
    if (s.species[p] == traj::kWallCode) {
      wall_inv = std::max(wall_inv, s.inv_mass_per_g[p]);
      continue;
    }
    const double m = s.mass_g[p];
    if (m < m1) {
      m2 = m1;
      m1 = m;
    } else if (m < m2) {
      m2 = m;
    }
  }
  double shortest = INFINITY;
  if (std::isfinite(m2)) shortest = std::min(shortest, contactTime_s(law, m1 * m2 / (m1 + m2)));
  if (std::isfinite(m1) && wall_inv >= 0.0)
    shortest = std::min(shortest, contactTime_s(law, 1.0 / (1.0 / m1 + wall_inv)));
  if (std::isfinite(shortest) && c.run.dt_s > shortest / 20.0)
    throw ConfigError("run.dt_s = " + fmt(c.run.dt_s) + " s is too large: the shortest binary " +
                      "contact time in this system is t_c = " + fmt(shortest) +
                      " s, and dt must be at most t_c/20 = " + fmt(shortest / 20.0) + " s");
}

}  // namespace shakebox
