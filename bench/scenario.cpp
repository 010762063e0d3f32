#include "bench/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/packing.h"
#include "core/run.h"
#include "core/simulation.h"

namespace shakebox::bench {

Config benchConfig(Sides sides) {
  Config c;
  c.box.sides = sides;
  c.intruder.radius_cm = 4.0;
  c.box.frequency_hz = 2.8;
  // As the figure recipes (figures/recipes/base.toml): the paper's soft bed
  // lands on the floor with overlaps near 0.5 R at this frequency.
  c.run.max_overlap_ratio = 0.9;
  return c;
}

long stepsPerPeriod(const Config& c) {
  return std::lround(1.0 / (c.box.frequency_hz * c.run.dt_s));
}

System settledBox(const Config& config, const std::string& from_path, double settle_s) {
  if (!from_path.empty()) {
    System system = systemFromTrajectory(from_path, config);
    checkTimeStep(system, config);
    return system;
  }
  System system = buildSystem(config);
  checkTimeStep(system, config);
  std::fprintf(stderr, "shakebox-bench: settling the paper box for up to %g s (untimed)...\n",
               settle_s);
  Simulation settling(system, simulationOptions(config, 1));
  settling.restartClock(DriveSpec{});
  RunConfig run = config.run;
  run.settle_s = settle_s;
  settle(settling, run, {});
  return settling.currentSystem();
}

System wideBox(const System& box, const Config& config, long grains) {
  const std::size_t per_box = box.dynamic - (box.intruder() >= 0 ? 1 : 0);
  const long copies =
      std::max(1L, std::lround(static_cast<double>(grains) / static_cast<double>(per_box)));
  if (copies == 1) return box;
  if (box.container.periodic)
    throw ConfigError("--sides periodic times the paper box alone (--grains 950)");
  return repeatSideBySide(box, static_cast<int>(copies), config.box.width_cm);
}

}  // namespace shakebox::bench
