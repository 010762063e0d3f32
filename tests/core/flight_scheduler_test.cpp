// The steps-in-flight scheduler alone (core/flight_scheduler.h), over
// stages that only record what they are asked, on one to four threads:
// every block of every step taken once and in block order; a block only
// once the step before has taken the particles it reads to the step; each
// step's Gear pass over its particles once, in order, with its blocks; a
// step ended after its last block; a slot taken up again only by the step
// `in_flight` later, once the step before it in that slot has ended.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/flight_scheduler.h"

namespace shakebox {
namespace {

struct RecordingStages {
  struct ThreadScope {};

  explicit RecordingStages(const FlightPlan& p)
      : plan(p),
        started(static_cast<std::size_t>(p.steps)),
        next_block(static_cast<std::size_t>(p.steps)),
        geared(static_cast<std::size_t>(p.steps)),
        ended(static_cast<std::size_t>(p.steps)) {}

  void fail(const std::string& what) {
    if (failures.fetch_add(1) == 0) first_failure = what;
  }
  // Some work, uneven across steps and blocks, so that the threads' order
  // varies.
  static void work(std::int64_t k, std::size_t b) {
    volatile double sink = 0.0;
    for (std::size_t i = 0; i < 200 * ((static_cast<std::size_t>(k) * 7 + b * 3) % 5); ++i)
      sink = sink + 1.0;
  }

  void start(std::int64_t k) {
    const auto in_flight = static_cast<std::int64_t>(plan.in_flight);
    if (k >= in_flight && ended[static_cast<std::size_t>(k - in_flight)].load() == 0)
      fail("step " + std::to_string(k) + " took a slot whose step had not ended");
    if (started[static_cast<std::size_t>(k)].exchange(1) != 0)
      fail("step " + std::to_string(k) + " started twice");
  }

  void forces(std::int64_t k, std::size_t b, std::size_t thread) {
    const auto step = static_cast<std::size_t>(k);
    if (thread >= static_cast<std::size_t>(plan.threads)) fail("a thread beyond the team");
    if (started[step].load() == 0) fail("a block of a step not started");
    if (next_block[step].load() != b) fail("blocks out of order in step " + std::to_string(k));
    if (k > 0 && ended[step - 1].load() == 0 && geared[step - 1].load() < plan.reach[b])
      fail("step " + std::to_string(k) + " block " + std::to_string(b) +
           " before the step before had taken what it reads");
    work(k, b);
    next_block[step].store(b + 1);
    forces_called.fetch_add(1);
  }

  void correct(std::int64_t k, std::size_t begin, std::size_t end, std::size_t) {
    const auto step = static_cast<std::size_t>(k);
    if (begin != geared[step].load() || end <= begin || end > plan.dynamic)
      fail("Gear pass of step " + std::to_string(k) + " not over its particles in order");
    // The pass takes what the blocks so far completed: no further than
    // their own particles.
    if (end > next_block[step].load() * plan.particles_per_block)
      fail("Gear pass of step " + std::to_string(k) + " ahead of its blocks");
    geared[step].store(end);
  }

  void finish(std::int64_t k) {
    const auto step = static_cast<std::size_t>(k);
    if (next_block[step].load() != plan.blocks || geared[step].load() != plan.dynamic)
      fail("step " + std::to_string(k) + " ended before its blocks and Gear pass");
    if (ended[step].exchange(1) != 0) fail("step " + std::to_string(k) + " ended twice");
  }

  const FlightPlan plan;
  std::vector<std::atomic<int>> started;
  std::vector<std::atomic<std::size_t>> next_block, geared;
  std::vector<std::atomic<int>> ended;
  std::atomic<std::int64_t> forces_called{0};
  std::atomic<int> failures{0};
  std::string first_failure;
};

struct Case {
  std::int64_t steps;
  std::size_t in_flight, particles_per_block, dynamic, blocks;
  std::size_t reach_blocks;  // block b reads [0, (b + reach_blocks) blocks)
};

void runCase(const Case& c, int threads) {
  std::vector<std::size_t> reach(c.blocks);
  for (std::size_t b = 0; b < c.blocks; ++b)
    reach[b] = std::min((b + c.reach_blocks) * c.particles_per_block, c.dynamic);
  const FlightPlan plan{c.steps,   c.in_flight,  c.blocks, c.particles_per_block,
                        c.dynamic, reach.data(), threads};
  RecordingStages stages(plan);
  const auto flights = std::make_unique<Flight[]>(c.in_flight);
  FlightScheduler<RecordingStages>(plan, flights.get(), stages).run();
  EXPECT_EQ(stages.failures.load(), 0) << stages.first_failure;
  EXPECT_EQ(stages.forces_called.load(), c.steps * static_cast<std::int64_t>(c.blocks));
  for (std::int64_t k = 0; k < c.steps; ++k)
    EXPECT_EQ(stages.ended[static_cast<std::size_t>(k)].load(), 1) << "step " << k;
}

TEST(FlightScheduler, TakesEveryBlockOnceInAnOrderTheStepsAllow) {
  const std::vector<Case> cases = {
      {40, 8, 16, 180, 12, 2},   // each block reads into the next
      {33, 5, 16, 180, 12, 1},   // its own particles only
      {25, 4, 16, 180, 12, 12},  // the whole step before
      {30, 6, 16, 150, 12, 2},   // the last blocks hold walls only: no Gear pass
      {9, 9, 8, 64, 8, 2},       // every step in flight at once
      {50, 2, 32, 300, 10, 3},   // two slots
  };
  for (const Case& c : cases)
    for (const int threads : {1, 2, 3, 4}) {
      SCOPED_TRACE(std::to_string(c.steps) + " steps, " + std::to_string(c.in_flight) +
                   " in flight, " + std::to_string(threads) + " threads");
      runCase(c, threads);
    }
}

}  // namespace
}  // namespace shakebox
