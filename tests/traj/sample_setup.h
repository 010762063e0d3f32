#pragma once
// The writer setup the trajectory tests share: a 60 cm box, track samples
// on, 4 frames a period; the particles' arrays are the caller's (WriterSetup
// holds spans).
#include <cstdint>
#include <vector>

#include "traj/writer.h"

namespace shakebox::traj::testing {

inline WriterSetup sampleSetup(const std::vector<double>& radius_cm,
                               const std::vector<double>& mass_g,
                               const std::vector<std::int32_t>& species, bool forces) {
  WriterSetup setup;
  setup.radius_cm = radius_cm;
  setup.mass_g = mass_g;
  setup.species = species;
  setup.box_width_cm = 60.0;
  setup.wall_height_cm = 180.0;
  setup.forces = forces;
  setup.intruder_track = true;
  setup.config_toml = "[box]\nwidth_cm = 60.0\n";
  setup.seed = 42;
  setup.frames_per_period = 4;
  setup.dt_s = 5e-5;
  return setup;
}

}  // namespace shakebox::traj::testing
