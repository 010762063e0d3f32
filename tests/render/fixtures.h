#pragma once
// Small deterministic test data for the render tests, generated in code (no
// random library: a fixed 64-bit LCG, the same on every platform).
#include <cstdint>
#include <vector>

#include "render/field.h"
#include "render/snapshot.h"

namespace shakebox::render::testing {

// A 30 cm wide box: floor and side walls of radius-1 particles 2 cm apart,
// about 20 cm of grains (radii in [0.85, 1.15] cm) on a jittered hexagonal
// lattice, and an intruder of radius 4 cm near the bottom centre.
struct PackingFixture {
  std::vector<double> x_cm, y_cm, radius_cm, speed_cm_per_s;
  std::vector<std::int32_t> species;
  double box_width_cm = 30.0;
  SnapshotData data() const { return {x_cm, y_cm, radius_cm, species, speed_cm_per_s}; }
};
PackingFixture makePacking();

// Two convection rolls (up in the middle, down at the walls) on 2 cm cells
// over the 30 × 24 cm box; cells above 20 cm and a few others masked.
struct FieldFixture {
  std::vector<double> x_edges_cm, y_edges_cm, vx_cm_per_s, vy_cm_per_s;
  std::vector<std::uint8_t> masked;
  VectorFieldData data() const {
    return {x_edges_cm, y_edges_cm, vx_cm_per_s, vy_cm_per_s, masked};
  }
};
FieldFixture makeField();

// Uniform in [0, 1) from a 64-bit LCG (Knuth's MMIX constants), top 53 bits.
class Lcg {
 public:
  explicit Lcg(std::uint64_t seed) : state_(seed) {}
  double uniform() {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(state_ >> 11) * (1.0 / 9007199254740992.0);
  }

 private:
  std::uint64_t state_;
};

}  // namespace shakebox::render::testing
