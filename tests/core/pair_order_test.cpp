// The force sums follow the pair list, whose order is canonical: the same
// trajectory, to the last bit, whatever the skin (and so the moments of the
// rebuilds and the cell grid) and whatever the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

#include "core/config.h"
#include "core/packing.h"
#include "core/run.h"
#include "core/simulation.h"

namespace shakebox {
namespace {

struct Outcome {
  std::vector<double> xy, v, spin, force;
  double wall_work_erg = 0, dissipated_erg = 0, energy_erg = 0, max_overlap_ratio = 0;
  std::size_t builds = 0;
  std::array<std::vector<double>, 6> gear;
};

// 0.3 s: the grains fall from their lattice, land and collide; long enough
// for the skins below to rebuild at different moments.
constexpr std::int64_t kSteps = 6000;

// 150 grains and an intruder dropped from their lattice into a 20 cm box
// shaken at Γ = 1.5 (1.5 cm at 5 Hz): falling, colliding, sliding on the walls.
Outcome shake(double skin_cm, int threads, std::int64_t chunk = 1) {
  const Config c = parseConfig(
      "[box]\nwidth_cm = 20.0\namplitude_cm = 1.5\nfrequency_hz = 5.0\n[grains]\ncount = 150\n"
      "[intruder]\nradius_cm = 3.0\n[run]\nmax_overlap_ratio = 0.9\n",
      "pair_order.toml");
  SimulationOptions o = simulationOptions(c, threads);
  o.skin_cm = skin_cm;
  Simulation sim(buildSystem(c), o);
  Outcome out;
  for (std::int64_t k = 0; k < kSteps; k += chunk) {
    if (chunk == 1) {
      sim.step();
      out.max_overlap_ratio = std::max(out.max_overlap_ratio, sim.maxOverlapRatio());
    } else {
      out.max_overlap_ratio =
          std::max(out.max_overlap_ratio, sim.advance(std::min<std::int64_t>(chunk, kSteps - k)));
    }
  }
  sim.positions(out.xy);
  sim.velocities(out.v);
  sim.spins(out.spin);
  sim.contactForces(out.force);
  out.wall_work_erg = sim.audit().wall_work_erg;
  out.dissipated_erg = sim.audit().dissipated_erg();
  out.builds = sim.neighbors().builds();
  const Energies e = sim.energies();
  out.energy_erg = e.kinetic_translational_erg + e.kinetic_rotational_erg +
                   e.potential_gravitational_erg + e.potential_elastic_erg;
  out.gear = sim.state().gear_x;
  return out;
}

bool sameBytes(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(PairOrder, TrajectoryDoesNotDependOnSkinOrThreads) {
  const Outcome reference = shake(0.4, 1);
  ASSERT_GT(reference.dissipated_erg, 0.0) << "the grains collide";
  for (const auto& [skin, threads] :
       std::vector<std::pair<double, int>>{{0.15, 1}, {1.2, 1}, {0.4, 2}, {0.7, 2}}) {
    const Outcome o = shake(skin, threads);
    SCOPED_TRACE("skin " + std::to_string(skin) + " cm, " + std::to_string(threads) + " threads");
    if (skin != 0.4) {
      EXPECT_NE(o.builds, reference.builds) << "the skin changed the rebuilds";
    }
    EXPECT_TRUE(sameBytes(o.xy, reference.xy));
    EXPECT_TRUE(sameBytes(o.v, reference.v));
    EXPECT_TRUE(sameBytes(o.spin, reference.spin));
    EXPECT_TRUE(sameBytes(o.force, reference.force));
    EXPECT_EQ(std::memcmp(&o.wall_work_erg, &reference.wall_work_erg, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&o.dissipated_erg, &reference.dissipated_erg, sizeof(double)), 0);
  }
}

}  // namespace
}  // namespace shakebox

namespace shakebox {
namespace {

// The worst pair of a failing step is found by one thread as it sums, and
// searched for afterwards with threads: the same pair, the same message.
TEST(PairOrder, ARunawayOverlapIsReportedTheSameOnAnyThreadCount) {
  const Config c = parseConfig(
      "[box]\nwidth_cm = 20.0\namplitude_cm = 1.5\nfrequency_hz = 5.0\n[grains]\ncount = 150\n"
      "[intruder]\nradius_cm = 3.0\n",
      "pair_order.toml");
  auto failure = [&](int threads) {
    SimulationOptions o = simulationOptions(c, threads);
    o.max_overlap_ratio = 0.02;  // the first hard landing
    Simulation sim(buildSystem(c), o);
    try {
      sim.advance(kSteps);
    } catch (const RunFailure& e) {
      return std::string(e.what());
    }
    return std::string("no failure");
  };
  const std::string one = failure(1);
  EXPECT_NE(one.find("runaway overlap"), std::string::npos) << one;
  EXPECT_EQ(failure(2), one);
}

// advance(n) skips writing the corrected state between observations; what
// it leaves, and every later step, is what n calls of step() leave.
TEST(Advance, GivesTheBytesOfSingleSteps) {
  const Outcome one = shake(0.8, 1);
  ASSERT_GT(one.max_overlap_ratio, 0.0);
  for (const std::int64_t chunk : {37, 1000}) {
    SCOPED_TRACE("chunks of " + std::to_string(chunk) + " steps");
    const Outcome o = shake(0.8, 1, chunk);
    EXPECT_TRUE(sameBytes(o.xy, one.xy));
    EXPECT_TRUE(sameBytes(o.v, one.v));
    EXPECT_TRUE(sameBytes(o.spin, one.spin));
    EXPECT_TRUE(sameBytes(o.force, one.force));
    for (std::size_t k = 0; k < 6; ++k) EXPECT_TRUE(sameBytes(o.gear[k], one.gear[k])) << k;
    EXPECT_EQ(std::memcmp(&o.energy_erg, &one.energy_erg, sizeof(double)), 0);
    EXPECT_EQ(o.max_overlap_ratio, one.max_overlap_ratio);
  }
}

}  // namespace
}  // namespace shakebox
