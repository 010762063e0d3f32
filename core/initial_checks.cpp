#include "core/initial_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "core/packing.h"
#include "files/error.h"
#include "traj/layout.h"

namespace shakebox {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

bool stopped(const std::atomic<bool>* stop) {
  return stop != nullptr && stop->load(std::memory_order_relaxed);
}

// Particles binned in square cells of the largest diameter: two particles
// that touch lie in the same or neighbouring cells.
class CellGrid {
 public:
  CellGrid(const System& s, double cell_cm) : cell_(cell_cm) {
    for (std::size_t p = 0; p < s.size(); ++p)
      cells_[key(cellOf(s.x_cm[p]), cellOf(s.y_cm[p]))].push_back(p);
  }
  // f(q) for the particles q in the cells around the point (x, y).
  template <typename F>
  void forNeighbours(double x, double y, F&& f) const {
    const std::int64_t cx = cellOf(x), cy = cellOf(y);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(key(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (const std::size_t q : it->second) f(q);
      }
  }

 private:
  std::int64_t cellOf(double v) const { return static_cast<std::int64_t>(std::floor(v / cell_)); }
  static std::int64_t key(std::int64_t cx, std::int64_t cy) {
    return cx * 2'000'003 + cy;  // cells are never 2e6 apart in a box of at most 1e5 cm
  }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

}  // namespace

void checkOverlaps(const System& s, double max_overlap_ratio, const std::string& source,
                   const ParticleName& name, const std::atomic<bool>* stop) {
  double r_max = 0.0;
  for (const double r : s.radius_cm) r_max = std::max(r_max, r);
  if (s.size() < 2 || !(r_max > 0.0)) return;
  const CellGrid grid(s, 2.0 * r_max);
  std::vector<std::string> found;
  std::size_t pairs = 0;
  // With periodic sides (x in [0, W)) a pair also meets across the seam:
  // p's image at x + W meets the particles beside x = W (each such pair
  // once, from the one beside x = 0), its image at x - W the wall
  // particles beside x = 0 (walls are never p).
  const double period = s.container.present && s.container.periodic ? s.container.width_cm : 0.0;
  for (std::size_t p = 0; p < s.dynamic; ++p) {
    if (p % 65536 == 0 && stopped(stop))
      throw files::Interrupted("interrupted while checking the particles of " + source);
    auto test = [&](std::size_t q, double shift_cm) {
      const double dx = s.x_cm[q] - (s.x_cm[p] + shift_cm), dy = s.y_cm[q] - s.y_cm[p];
      const double d = std::hypot(dx, dy);
      const double overlap = s.radius_cm[p] + s.radius_cm[q] - d;
      const double smaller = std::min(s.radius_cm[p], s.radius_cm[q]);
      if (!(overlap > max_overlap_ratio * smaller)) return;
      ++pairs;
      if (found.size() >= 3) return;
      if (d == 0.0)
        found.push_back(name(p) + " and " + name(q) + " are at the same point (" + fmt(s.x_cm[p]) +
                        ", " + fmt(s.y_cm[p]) + ") cm");
      else
        found.push_back(name(p) + " and " + name(q) + " overlap by " + fmt(overlap) +
                        " cm = " + fmt(overlap / smaller) + " of the smaller radius" +
                        (shift_cm != 0.0 ? " (across the periodic seam x = 0 = W)" : ""));
    };
    grid.forNeighbours(s.x_cm[p], s.y_cm[p], [&](std::size_t q) {
      if (q == p || (q < s.dynamic && q < p)) return;  // each pair once; walls after grains
      test(q, 0.0);
    });
    if (period == 0.0) continue;
    grid.forNeighbours(s.x_cm[p] + period, s.y_cm[p], [&](std::size_t q) {
      if (q != p) test(q, period);
    });
    grid.forNeighbours(s.x_cm[p] - period, s.y_cm[p], [&](std::size_t q) {
      if (q >= s.dynamic) test(q, -period);
    });
  }
  if (pairs == 0) return;
  std::string text =
      source + ": " + std::to_string(pairs) + " pair" + (pairs == 1 ? "" : "s") +
      " of particles overlap by more than run.max_overlap_ratio = " + fmt(max_overlap_ratio) +
      " of the smaller radius (coincident particles "
      "never separate; a deep overlap blows apart at the first step):";
  for (const std::string& f : found) text += "\n  " + f;
  if (pairs > found.size()) text += "\n  ... and " + std::to_string(pairs - found.size()) + " more";
  throw ConfigError(text);
}

void checkFitsTheBox(const System& s, const std::string& source, const ParticleName& name) {
  const Container& box = s.container;
  if (!box.present) return;
  const double inner = box.x_max_cm - box.x_min_cm;
  for (std::size_t p = 0; p < s.dynamic; ++p)
    if (2.0 * s.radius_cm[p] > box.width_cm && 2.0 * s.radius_cm[p] > 0.0)
      throw ConfigError(source + ": " + name(p) + " has radius " + fmt(s.radius_cm[p]) +
                        " cm: it cannot fit in the box, " + fmt(box.width_cm) + " cm wide (" +
                        fmt(inner) + " cm between the walls' outer faces)");
}

namespace {

// One key that contradicts the particles.
struct Contradiction {
  std::string key, config_value, particles_value, set_to;
};

// The value of `key` in a stored config's TOML, "" when absent.
std::string storedValue(const std::string& toml, const std::string& key) {
  if (toml.empty()) return {};
  try {
    const Config c = parseConfig(toml, "stored config");
    const std::string text = toToml(c);
    const std::string section = key.substr(0, key.find('.'));
    const std::string name = key.substr(key.find('.') + 1);
    std::istringstream in(text);
    std::string line, current;
    while (std::getline(in, line)) {
      if (!line.empty() && line.front() == '[') current = line.substr(1, line.find(']') - 1);
      if (current == section && line.rfind(name + " = ", 0) == 0)
        return line.substr(name.size() + 3);
    }
  } catch (const ConfigError&) {
  }
  return {};
}

struct Census {
  std::size_t grains = 0, walls = 0;
  std::vector<std::size_t> intruders;
  double grain_r_min = INFINITY, grain_r_max = 0.0;
  double wall_r_min = INFINITY, wall_r_max = 0.0;
};

Census countParticles(const System& s) {
  Census c;
  for (std::size_t p = 0; p < s.size(); ++p) {
    const double r = s.radius_cm[p];
    if (s.species[p] == traj::kGrainCode) {
      ++c.grains;
      c.grain_r_min = std::min(c.grain_r_min, r);
      c.grain_r_max = std::max(c.grain_r_max, r);
    } else if (s.species[p] == traj::kIntruderCode) {
      c.intruders.push_back(p);
    } else if (s.species[p] == traj::kWallCode) {
      ++c.walls;
      c.wall_r_min = std::min(c.wall_r_min, r);
      c.wall_r_max = std::max(c.wall_r_max, r);
    }
  }
  return c;
}

bool near(double a, double b) {
  return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b));
}

std::vector<Contradiction> contradictions(const System& s, const Config& c, const Census& n) {
  std::vector<Contradiction> out;
  if (n.grains != static_cast<std::size_t>(c.grains.count))
    out.push_back({"grains.count", std::to_string(c.grains.count),
                   std::to_string(n.grains) + " grains", std::to_string(n.grains)});
  const double intruder_r = n.intruders.empty() ? 0.0 : s.radius_cm[n.intruders.front()];
  if (n.intruders.size() <= 1 && std::fabs(intruder_r - c.intruder.radius_cm) > 1e-12)
    out.push_back({"intruder.radius_cm", fmt(c.intruder.radius_cm),
                   n.intruders.empty() ? "no intruder" : "an intruder of radius " + fmt(intruder_r),
                   fmt(intruder_r)});
  if (n.grains > 0 && n.grain_r_min < c.grains.radius_min_cm * (1.0 - 1e-12))
    out.push_back({"grains.radius_min_cm", fmt(c.grains.radius_min_cm),
                   "the smallest grain of radius " + fmt(n.grain_r_min), fmt(n.grain_r_min)});
  if (n.grains > 0 && n.grain_r_max > c.grains.radius_max_cm * (1.0 + 1e-12))
    out.push_back({"grains.radius_max_cm", fmt(c.grains.radius_max_cm),
                   "the largest grain of radius " + fmt(n.grain_r_max), fmt(n.grain_r_max)});
  if ((n.walls > 0) != c.box.walls)
    out.push_back({"box.walls", c.box.walls ? "true" : "false",
                   n.walls > 0 ? std::to_string(n.walls) + " wall particles" : "no wall particles",
                   n.walls > 0 ? "true" : "false"});
  if (n.walls > 0 && near(n.wall_r_min, n.wall_r_max) && !near(n.wall_r_max, c.box.wall_radius_cm))
    out.push_back({"box.wall_radius_cm", fmt(c.box.wall_radius_cm),
                   "wall particles of radius " + fmt(n.wall_r_max), fmt(n.wall_r_max)});
  // Side walls are whole particles: the height they reach is the key's
  // value rounded up to the spacing of their particles (periodic sides have
  // none: the height is the key's, as given).
  if (n.walls > 0 && c.box.wall_height_cm && s.container.present && !s.container.periodic &&
      !near(builtWallHeight_cm(*c.box.wall_height_cm, n.wall_r_max), s.container.wall_height_cm))
    out.push_back({"box.wall_height_cm", fmt(*c.box.wall_height_cm),
                   "walls " + fmt(s.container.wall_height_cm) + " cm high",
                   fmt(s.container.wall_height_cm)});
  return out;
}

// Keys the particles cannot show, against the config stored with them.
void compareStored(const Config& c, const std::string& file_config, const Census& n,
                   std::vector<Contradiction>& out) {
  if (file_config.empty() || n.walls == 0) return;
  const std::string key = "box.wall_mass";
  const std::string stored = storedValue(file_config, key), ours = storedValue(toToml(c), key);
  if (!stored.empty() && stored != ours)
    out.push_back({key, ours, "walls whose masses follow " + key + " = " + stored, stored});
}

}  // namespace

void checkConfigDescribes(const System& s, const Config& c, const std::string& source,
                          const std::string& file_config, const ParticleName& name) {
  const Census n = countParticles(s);
  if (n.intruders.size() > 1) {
    std::string which;
    for (std::size_t k = 0; k < n.intruders.size() && k < 4; ++k)
      which += (k ? ", " : "") + name(n.intruders[k]);
    if (n.intruders.size() > 4) which += ", ...";
    throw ConfigError(source + ": holds " + std::to_string(n.intruders.size()) + " intruders (" +
                      which +
                      "); a run has at most one (its track and the "
                      "analysis follow one): make the others grains");
  }
  std::vector<Contradiction> found = contradictions(s, c, n);
  compareStored(c, file_config, n, found);
  if (found.empty()) return;
  std::string text = source + ": the config contradicts the particles in " +
                     std::to_string(found.size()) + " key" + (found.size() == 1 ? "" : "s") +
                     " (the config stored with the new trajectory must describe them):";
  std::string fix;
  for (const Contradiction& k : found) {
    text += "\n  " + k.key + " = " + k.config_value + " in the config, but the particles have " +
            k.particles_value;
    const std::string stored = storedValue(file_config, k.key);
    if (!stored.empty() && stored != k.config_value)
      text += " (the run that made them had " + k.key + " = " + stored + ")";
    fix += " --set " + k.key + "=" + (stored.empty() ? k.set_to : stored);
  }
  text += "\n  to run them as they are:" + fix;
  throw ConfigError(text);
}

}  // namespace shakebox
