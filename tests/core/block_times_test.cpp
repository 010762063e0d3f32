// Simulation::timeBlocks: every block of the windows' steps counted once, at
// its step's place in the sweep, by the thread whose run it is in or by
// another; and timing changes no byte of the trajectory.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/packing.h"
#include "core/run.h"
#include "core/simulation.h"

namespace shakebox {
namespace {

// 2200 grains in a 90 cm box shaken at Γ = 1.5: several blocks of places,
// the pair list rebuilt every few dozen steps (windows end there).
struct Shaken {
  std::vector<double> xy, v;
  Simulation::BlockTimes times;
  Simulation::WindowStats windows;
};
Shaken shake(int threads, bool time_blocks) {
  const Config c = parseConfig(
      "[box]\nwidth_cm = 90.0\namplitude_cm = 1.5\nfrequency_hz = 5.0\n[grains]\ncount = 2200\n"
      "[intruder]\nradius_cm = 4.0\n[run]\nmax_overlap_ratio = 0.9\n",
      "block_times.toml");
  SimulationOptions o = simulationOptions(c, threads);
  o.steps_in_flight_per_thread = 4;
  o.steps_in_flight_from_grains = 1;  // this box too
  Simulation sim(buildSystem(c), o);
  sim.advance(300);
  sim.timeBlocks(time_blocks);
  for (int chunk = 0; chunk < 3; ++chunk) sim.advance(300);
  Shaken s;
  sim.positions(s.xy);
  sim.velocities(s.v);
  s.times = sim.blockTimes();
  s.windows = sim.windowStats();
  return s;
}

bool sameBytes(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(StepsInFlight, TimedBlocksAreCountedOnceEachAtTheirPlaceAndChangeNoByte) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const Shaken untimed = shake(threads, false);
    const Shaken timed = shake(threads, true);
    EXPECT_TRUE(sameBytes(timed.xy, untimed.xy));
    EXPECT_TRUE(sameBytes(timed.v, untimed.v));
    EXPECT_TRUE(untimed.times.places.empty());
    EXPECT_EQ(untimed.times.window_steps, 0);

    const Simulation::BlockTimes& t = timed.times;
    ASSERT_GT(t.window_steps, 300) << "most of the 900 timed steps went in full windows";
    ASSERT_GE(t.blocks_per_step, 4u);
    EXPECT_EQ(t.particles_per_block, 512u);
    ASSERT_EQ(t.places.size(), static_cast<std::size_t>(4 * threads));
    std::int64_t blocks = 0;
    for (std::size_t p = 0; p < t.places.size(); ++p) {
      const auto& place = t.places[p];
      EXPECT_EQ(place.thread, static_cast<int>(p) / 4) << "place " << p;
      EXPECT_GT(place.own_blocks, 0) << "place " << p;
      EXPECT_GT(place.own_s, 0.0) << "place " << p;
      if (threads == 1) {
        EXPECT_EQ(place.other_blocks, 0) << "place " << p;
      }
      blocks += place.own_blocks + place.other_blocks;
    }
    EXPECT_EQ(blocks, t.window_steps * static_cast<std::int64_t>(t.blocks_per_step));
    ASSERT_EQ(t.window_s.size(), static_cast<std::size_t>(threads));
    for (std::size_t k = 0; k < t.window_s.size(); ++k) {
      EXPECT_GT(t.block_s[k], 0.0);
      EXPECT_LE(t.block_s[k], t.window_s[k]);
    }
  }
}

}  // namespace
}  // namespace shakebox
