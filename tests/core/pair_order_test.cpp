// The force sums follow the pair list, whose order is canonical: the same
// trajectory, to the last bit, whatever the skin (and so the moments of the
// rebuilds and the cell grid) and whatever the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <tuple>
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
  std::size_t builds = 0, pairs = 0;
  std::array<std::vector<double>, 6> gear;
  StepCounts windows;  // what the observer saw
};

// How advance() may take its steps (core/simulation_pipeline.cpp).
struct InFlight {
  int steps = 1;  // 1: one at a time
  bool lookahead = true;
  bool early_rebuild = true;  // the pair list built ahead of need at a window's start
};

// 0.3 s: the grains fall from their lattice, land and collide; long enough
// for the skins below to rebuild at different moments.
constexpr std::int64_t kSteps = 6000;

// 150 grains and an intruder dropped from their lattice into a 20 cm box
// shaken at Γ = 1.5 (1.5 cm at 5 Hz): falling, colliding, sliding on the walls.
constexpr const char* kBox =
    "[box]\nwidth_cm = 20.0\namplitude_cm = 1.5\nfrequency_hz = 5.0\n[grains]\ncount = 150\n"
    "[intruder]\nradius_cm = 3.0\n[run]\nmax_overlap_ratio = 0.9\n";
Outcome shake(double skin_cm, int threads, std::int64_t chunk = 1, InFlight in_flight = {},
              const char* toml = kBox, std::int64_t steps = kSteps) {
  const Config c = parseConfig(toml, "pair_order.toml");
  SimulationOptions o = simulationOptions(c, threads);
  o.skin_cm = skin_cm;
  o.steps_in_flight_per_thread = in_flight.steps;
  o.steps_in_flight_from_grains = 1;  // this small box too
  o.window_lookahead = in_flight.lookahead;
  o.early_rebuild = in_flight.early_rebuild;
  Outcome out;
  o.observer = &out.windows;
  Simulation sim(buildSystem(c), o);
  for (std::int64_t k = 0; k < steps; k += chunk) {
    if (chunk == 1) {
      sim.step();
      out.max_overlap_ratio = std::max(out.max_overlap_ratio, sim.maxOverlapRatio());
    } else {
      out.max_overlap_ratio =
          std::max(out.max_overlap_ratio, sim.advance(std::min<std::int64_t>(chunk, steps - k)));
    }
  }
  sim.positions(out.xy);
  sim.velocities(out.v);
  sim.spins(out.spin);
  sim.contactForces(out.force);
  out.wall_work_erg = sim.audit().wall_work_erg;
  out.dissipated_erg = sim.audit().dissipated_erg();
  out.builds = sim.neighbors().builds();
  out.pairs = sim.neighbors().pairCount();
  const Energies e = sim.energies();
  out.energy_erg = e.kinetic_translational_erg + e.kinetic_rotational_erg +
                   e.potential_gravitational_erg + e.potential_elastic_erg;
  out.gear = sim.state().gear_x;
  return out;
}

bool sameBytes(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expectSameBytes(const Outcome& o, const Outcome& one) {
  EXPECT_TRUE(sameBytes(o.xy, one.xy));
  EXPECT_TRUE(sameBytes(o.v, one.v));
  EXPECT_TRUE(sameBytes(o.spin, one.spin));
  EXPECT_TRUE(sameBytes(o.force, one.force));
  for (std::size_t k = 0; k < 6; ++k) EXPECT_TRUE(sameBytes(o.gear[k], one.gear[k])) << k;
  EXPECT_EQ(std::memcmp(&o.energy_erg, &one.energy_erg, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&o.wall_work_erg, &one.wall_work_erg, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&o.dissipated_erg, &one.dissipated_erg, sizeof(double)), 0);
  EXPECT_EQ(o.max_overlap_ratio, one.max_overlap_ratio);
  // Built ahead of need, the list is built at other steps (the bytes are
  // the claim); otherwise at the very steps.
  if (o.windows.builds_ahead == 0) {
    EXPECT_EQ(o.builds, one.builds) << "the pair list is rebuilt where one step at a time does";
  }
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
    expectSameBytes(shake(0.8, 1, chunk), one);
  }
}

// `grains` grains and a 4 cm intruder in a box `width_cm` wide shaken at
// Γ = 1.5 (1.5 cm at 5 Hz).
std::string wideBox(int width_cm, int grains) {
  return "[box]\nwidth_cm = " + std::to_string(width_cm) +
         ".0\namplitude_cm = 1.5\nfrequency_hz = 5.0\n[grains]\ncount = " + std::to_string(grains) +
         "\n[intruder]\nradius_cm = 4.0\n[run]\nmax_overlap_ratio = 0.9\n";
}

// From 16384 particles the pair-list build's per-particle passes, and from
// 32768 listed pairs those of the pair arrays (block reaches, owners, shared
// particles, slots), go on the threads, split by ranges of particles and
// parts of the list: a box that large, one step at a time on two and three
// threads, gives the bytes of one thread.
TEST(PairOrder, ALargeBoxWhosePairPassesGoOnTheThreadsGivesTheBytesOfOneThread) {
  const std::string large = wideBox(700, 17000);
  constexpr std::int64_t kLargeSteps = 600;
  const Outcome one = shake(0.8, 1, 200, {}, large.c_str(), kLargeSteps);
  ASSERT_GE(one.builds, 2u) << "the list is rebuilt";
  ASSERT_GT(one.xy.size(), 2u * 16384);
  ASSERT_GT(one.pairs, 32768u);
  for (const int threads : {2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    expectSameBytes(shake(0.8, threads, 200, {}, large.c_str(), kLargeSteps), one);
  }
}

}  // namespace
}  // namespace shakebox

namespace shakebox {
namespace {

// Steps in flight, two to four, give the bytes of one step at a time: through
// the landing (the pair list rebuilt every few dozen steps), a re-sort of
// memory (step 4096) and the ends of advance() calls of 37 and 1000 steps.
TEST(StepsInFlight, GiveTheBytesOfOneStepAtATime) {
  for (const std::int64_t chunk : {37, 1000}) {
    const Outcome one = shake(0.8, 1, chunk);
    ASSERT_EQ(one.windows.windows, 0);
    ASSERT_GT(one.builds, 20u) << "the list is rebuilt often";
    for (const int steps : {2, 3, 4}) {
      SCOPED_TRACE(std::to_string(steps) + " in flight, chunks of " + std::to_string(chunk));
      const Outcome o = shake(0.8, 1, chunk, {steps, true});
      expectSameBytes(o, one);
      EXPECT_GT(o.windows.steps, kSteps / 2) << "most steps were taken in windows";
    }
  }
}

// A box of several blocks of places, in which each step in flight follows the
// one before it through memory (the small box above has one block: each step
// waits for the whole step before it).
TEST(StepsInFlight, FollowingThroughMemoryGivesTheBytesOfOneStepAtATime) {
  const std::string wide = wideBox(90, 2200);
  constexpr std::int64_t kWideSteps = 2500;
  const Outcome one = shake(0.8, 1, 500, {}, wide.c_str(), kWideSteps);
  ASSERT_GT(one.builds, 10u) << "the list is rebuilt often";
  ASSERT_GT(one.xy.size(), 2u * 4 * 512) << "several blocks";
  // With threads each takes a sweep of its own (the number in flight per
  // thread), the step after the last of one thread's on the next, and a
  // thread whose steps must wait takes blocks of another's.
  const std::vector<std::pair<InFlight, int>> cases = {{{4, true}, 1}, {{3, false}, 1},
                                                       {{8, true}, 2}, {{3, false}, 2},
                                                       {{2, true}, 3}, {{2, true}, 4}};
  for (const auto& [in_flight, threads] : cases) {
    SCOPED_TRACE(std::to_string(in_flight.steps) + " in flight, " + std::to_string(threads) +
                 " threads");
    const Outcome o = shake(0.8, threads, 500, in_flight, wide.c_str(), kWideSteps);
    expectSameBytes(o, one);
    if (in_flight.lookahead) {
      EXPECT_GT(o.windows.steps, kWideSteps / 2);
    } else {
      EXPECT_GT(o.windows.taken_again, 5);  // and windows after each, past the rebuild
      EXPECT_GT(o.windows.steps, 0);
    }
  }
}

// Where the skin has room left for only a short window, the pair list is
// built at that window's start instead, and the steps that would have gone
// one at a time up to the build go in windows: the bytes of one step at a
// time, and more of the steps in windows than with builds only where needed.
TEST(StepsInFlight, APairListBuiltAheadOfNeedGivesTheBytesOfOneStepAtATime) {
  const std::string wide = wideBox(90, 2200);
  constexpr std::int64_t kWideSteps = 2500;
  const Outcome one = shake(0.8, 1, 500, {}, wide.c_str(), kWideSteps);
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const Outcome ahead = shake(0.8, threads, 500, {8, true, true}, wide.c_str(), kWideSteps);
    const Outcome needed = shake(0.8, threads, 500, {8, true, false}, wide.c_str(), kWideSteps);
    expectSameBytes(ahead, one);
    expectSameBytes(needed, one);
    EXPECT_GT(ahead.windows.builds_ahead, 5);
    EXPECT_EQ(needed.windows.builds_ahead, 0);
    EXPECT_GT(ahead.windows.steps, needed.windows.steps);
  }
}

// Each thread takes its own sweep of steps: the steps in flight are the
// number per thread times the threads, up to the engine's largest.
TEST(StepsInFlight, AreTheNumberPerThreadTimesTheThreads) {
  const Config c = parseConfig(kBox, "pair_order.toml");
  auto inFlight = [&](int per_thread, int threads) {
    SimulationOptions o = simulationOptions(c, threads);
    o.steps_in_flight_per_thread = per_thread;
    o.steps_in_flight_from_grains = 1;
    return Simulation(buildSystem(c), o).stepsInFlight();
  };
  EXPECT_EQ(inFlight(3, 1), 3);
  EXPECT_EQ(inFlight(3, 2), 6);
  EXPECT_EQ(inFlight(8, 3), 24);
  EXPECT_EQ(inFlight(1, 2), 1);  // one step at a time
  EXPECT_EQ(inFlight(40, 2), Simulation::kMaxStepsInFlight);
  SimulationOptions small = simulationOptions(c, 2);  // below the size for steps in flight
  small.steps_in_flight_from_grains = 1u << 20;
  EXPECT_EQ(Simulation(buildSystem(c), small).stepsInFlight(), 1);
}

// Where the buffers' grains part cannot be shared (a system without memfd),
// two separate buffers and no windows: the same bytes, one step at a time.
TEST(StepsInFlight, WithoutSharedBuffersStepsGoOneAtATimeWithTheSameBytes) {
  const Config c = parseConfig(kBox, "pair_order.toml");
  auto run = [&](bool share, int threads) {
    SimulationOptions o = simulationOptions(c, threads);
    o.steps_in_flight_from_grains = 1;
    o.share_buffers = share;
    StepCounts windows;
    o.observer = &windows;
    Simulation sim(buildSystem(c), o);
    sim.advance(2000);
    return std::make_tuple(sim.stepsInFlight(), windows.steps, sim.state().gear_x[0]);
  };
  const auto [shared_in_flight, shared_windowed, shared_x] = run(true, 2);
  EXPECT_EQ(shared_in_flight, 16);
  EXPECT_GT(shared_windowed, 1000);
  for (const int threads : {1, 2}) {
    const auto [in_flight, windowed, x] = run(false, threads);
    EXPECT_EQ(in_flight, 1);
    EXPECT_EQ(windowed, 0);
    EXPECT_EQ(x, shared_x);
  }
}

// With the lookahead off every window runs to its full length, and those in
// which the list had to be rebuilt are taken again step by step: the same
// bytes.
TEST(StepsInFlight, WindowsTakenAgainGiveTheSameBytes) {
  // advance() calls of 37 steps (windows no longer than that, some of them
  // without a rebuild) and of 1000 (windows of up to kWindowMax steps).
  for (const std::int64_t chunk : {37, 1000}) {
    const Outcome one = shake(0.8, 1, chunk);
    for (const int steps : {2, 4}) {
      SCOPED_TRACE(std::to_string(steps) + " in flight, chunks of " + std::to_string(chunk));
      const Outcome o = shake(0.8, 1, chunk, {steps, false});
      EXPECT_GT(o.windows.taken_again, 10);
      // Most taken again from the state an earlier window since the last
      // pair-list build started from, through its steps and those after it.
      EXPECT_GT(o.windows.replayed, 100);
      if (chunk == 37) {
        EXPECT_LT(o.windows.taken_again, o.windows.windows);
      }
      expectSameBytes(o, one);
    }
  }
}

// restore() between windows: a window taken again after it starts from the
// restored state (through the steps since), not from where a window before
// the restore started.
TEST(StepsInFlight, AWindowTakenAgainAfterRestoreStartsFromTheRestoredState) {
  const Config c = parseConfig(kBox, "pair_order.toml");
  StepCounts counts;
  auto options = [&](int in_flight) {
    SimulationOptions o = simulationOptions(c, 1);
    if (in_flight > 1) o.observer = &counts;
    o.steps_in_flight_per_thread = in_flight;
    o.steps_in_flight_from_grains = 1;
    o.window_lookahead = false;  // windows in which the list is rebuilt: taken again
    return o;
  };
  Simulation windows(buildSystem(c), options(4));
  for (int k = 0; k < 30; ++k) windows.advance(37);
  // Every grain 1 % faster: another state at the same step, with the same
  // pair list and count of builds.
  SimulationState s = windows.state();
  for (auto* g : {&s.gear_x, &s.gear_y})
    for (double& rate : (*g)[1]) rate *= 1.01;
  windows.restore(s);
  Simulation alone(buildSystem(c), options(1));
  alone.restore(s);
  const StepCounts before = counts;
  for (int k = 0; k < 20; ++k) {
    windows.advance(37);
    alone.advance(37);
  }
  EXPECT_GT(counts.taken_again, before.taken_again);
  EXPECT_GT(counts.replayed, before.replayed);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_TRUE(sameBytes(windows.state().gear_x[k], alone.state().gear_x[k])) << "x, r" << k;
    EXPECT_TRUE(sameBytes(windows.state().gear_y[k], alone.state().gear_y[k])) << "y, r" << k;
  }
}

// A window that holds steps the periodic state check reads (every
// kCheckEvery): a grain gone NaN is reported as one step at a time reports
// it, at the same step.
TEST(StepsInFlight, AStateGoneBadInsideAWindowIsReportedAsOneStepAtATime) {
  auto failure = [&](int steps_in_flight) {
    const Config c = parseConfig(kBox, "pair_order.toml");
    SimulationOptions o = simulationOptions(c, 1);
    o.steps_in_flight_per_thread = steps_in_flight;
    o.steps_in_flight_from_grains = 1;
    o.skin_cm = 4.0;  // no rebuild for a while: long windows, across the checks
    StepCounts windows;
    o.observer = &windows;
    Simulation sim(buildSystem(c), o);
    sim.advance(1000);
    // A spin of NaN for one grain, through a state that resumes exactly: its
    // position stays finite (unless it touches another), so the pair-list
    // test does not see it; the state check does.
    SimulationState s = sim.state();
    s.gear_angle[1][7] = std::nan("");
    sim.restore(s);
    std::string what = "no failure";
    try {
      sim.advance(1000);
    } catch (const RunFailure& e) {
      what = e.what();
    }
    return what + " / windows taken again: " + std::to_string(windows.taken_again > 0);
  };
  const std::string one = failure(1);
  ASSERT_NE(one.find("NaN"), std::string::npos) << one;
  const std::string four = failure(4);
  EXPECT_EQ(four.substr(0, four.find(" / ")), one.substr(0, one.find(" / ")));
  EXPECT_NE(four.find("taken again: 1"), std::string::npos) << four;
}

// A runaway overlap inside a window: reported as one step at a time reports
// it (the window is taken again up to the failing step).
TEST(StepsInFlight, ARunawayOverlapIsReportedAsOneStepAtATime) {
  const Config c = parseConfig(
      "[box]\nwidth_cm = 20.0\namplitude_cm = 1.5\nfrequency_hz = 5.0\n[grains]\ncount = 150\n"
      "[intruder]\nradius_cm = 3.0\n",
      "pair_order.toml");
  auto failure = [&](int steps_in_flight, int threads, StepCounts& windows) {
    SimulationOptions o = simulationOptions(c, threads);
    o.observer = &windows;
    o.max_overlap_ratio = 0.02;  // the first hard landing
    o.steps_in_flight_per_thread = steps_in_flight;
    o.steps_in_flight_from_grains = 1;
    Simulation sim(buildSystem(c), o);
    std::string what = "no failure";
    try {
      sim.advance(kSteps);
    } catch (const RunFailure& e) {
      what = e.what();
    }
    return what;
  };
  StepCounts none, some;
  const std::string one = failure(1, 1, none);
  ASSERT_NE(one.find("runaway overlap"), std::string::npos) << one;
  EXPECT_EQ(failure(4, 1, some), one);
  EXPECT_GT(some.taken_again, 0);
  EXPECT_EQ(failure(4, 2, some), one);
}

}  // namespace
}  // namespace shakebox

namespace shakebox {
namespace {

// The observer hears of every pair-list build and every window, and what it
// is told changes nothing: the bytes with one and without are the same.
TEST(StepsInFlight, AnObserverHearsEveryBuildAndWindowAndChangesNoByte) {
  const Config c = parseConfig(kBox, "pair_order.toml");
  auto run = [&](StepObserver* observer, std::vector<double>& xy) {
    SimulationOptions o = simulationOptions(c, 2);
    o.steps_in_flight_per_thread = 4;
    o.steps_in_flight_from_grains = 1;
    o.observer = observer;
    Simulation sim(buildSystem(c), o);
    for (int k = 0; k < 20; ++k) sim.advance(100);
    sim.positions(xy);
    return sim.neighbors().builds();
  };
  StepCounts counts;
  std::vector<double> watched, alone;
  const std::size_t builds = run(&counts, watched);
  run(nullptr, alone);
  EXPECT_TRUE(sameBytes(watched, alone));
  EXPECT_EQ(counts.builds, static_cast<std::int64_t>(builds));
  EXPECT_GT(counts.builds_ahead, 0);
  EXPECT_GT(counts.windows, 10);
  EXPECT_GT(counts.steps, 1000);
  EXPECT_LE(counts.steps, 2000);
}

}  // namespace
}  // namespace shakebox
