// Periodic side boundaries (box.sides = "periodic"): the pair search finds
// every pair once by its minimum image, across the seam too; a grain that
// crosses x = W comes back at x = 0 unchanged; contacts across the seam are
// those in the middle of the box; the run is the same on any thread count,
// after a checkpoint and with steps in flight; the energy audit closes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>

#include "../common/command.h"
#include "core/checkpoint.h"
#include "core/config.h"
#include "core/neighbor.h"
#include "core/packing.h"
#include "core/periodic.h"
#include "core/rng.h"
#include "core/run.h"
#include "core/simulation.h"
#include "test_systems.h"
#include "traj/reader.h"

namespace shakebox {
namespace {

using Pairs = std::set<std::pair<std::uint32_t, std::uint32_t>>;

struct Cloud {
  std::vector<double> x, y, r;
  std::vector<std::uint8_t> fixed;
  std::uint32_t intruder = UINT32_MAX;
};

// Grains over [0, height) in y and, unwrapped, over three periods in x (as
// the engine keeps them); a floor of fixed particles spanning the period;
// an intruder of radius `big` across the seam (0 = none).
Cloud makePeriodicCloud(std::uint64_t seed, std::size_t grains, double big, double period,
                        double height) {
  Rng rng(seed);
  Cloud c;
  for (std::size_t k = 0; k < grains; ++k) {
    c.x.push_back(rng.uniform(-period, 2.0 * period));
    c.y.push_back(rng.uniform(0, height));
    c.r.push_back(rng.uniform(0.85, 1.15));
    c.fixed.push_back(0);
  }
  if (big > 0) {
    c.intruder = static_cast<std::uint32_t>(c.x.size());
    c.x.push_back(period - 0.3 * big - period);  // just left of x = 0, an image away
    c.y.push_back(0.5 * height);
    c.r.push_back(big);
    c.fixed.push_back(0);
  }
  const int floor = static_cast<int>(std::ceil(period / 2.0));
  for (int k = 0; k < floor; ++k) {
    c.x.push_back((k + 0.5) * period / floor);
    c.y.push_back(-1);
    c.r.push_back(1.0);
    c.fixed.push_back(1);
  }
  return c;
}

double minimumImageDx(const Cloud& c, std::uint32_t i, std::uint32_t j, double period) {
  const double dx = wrapIntoPeriod(c.x[i], period) - wrapIntoPeriod(c.x[j], period);
  return dx - period * std::nearbyint(dx / period);
}

// Every pair within R_i + R_j + skin by its minimum image, O(N²); `seam`
// counts those whose plain separation of wrapped positions is not the
// minimum image (they meet across x = 0 = W), `intruder_seam` those of the
// intruder among them.
Pairs bruteForce(const Cloud& c, double skin, double period, int* seam = nullptr,
                 int* intruder_seam = nullptr) {
  Pairs pairs;
  for (std::uint32_t i = 0; i < c.x.size(); ++i)
    for (std::uint32_t j = i + 1; j < c.x.size(); ++j) {
      if (c.fixed[i] && c.fixed[j]) continue;
      const double reach = c.r[i] + c.r[j] + skin;
      const double dx = minimumImageDx(c, i, j, period), dy = c.y[i] - c.y[j];
      if (dx * dx + dy * dy >= reach * reach) continue;
      pairs.insert({i, j});
      const double plain = wrapIntoPeriod(c.x[i], period) - wrapIntoPeriod(c.x[j], period);
      const bool across = std::fabs(plain) > 0.5 * period;
      if (seam != nullptr && across) ++*seam;
      if (intruder_seam != nullptr && across && (i == c.intruder || j == c.intruder))
        ++*intruder_seam;
    }
  return pairs;
}

NeighborList periodicList(const Cloud& c, double skin, double period, int threads) {
  NeighborList list;
  list.configure(c.r, c.fixed, skin);
  list.setPeriod(period);
  list.build(c.x.data(), c.y.data(), 0.0, threads);
  return list;
}

Pairs listed(const NeighborList& list) {
  Pairs pairs;
  for (std::size_t k = 0; k < list.pairCount(); ++k)
    EXPECT_TRUE(pairs.insert({list.first()[k], list.second()[k]}).second) << "pair listed twice";
  return pairs;
}

struct Shape {
  double period, height, big;
};

class PeriodicNeighbors : public ::testing::TestWithParam<Shape> {};

// Wide (x along the grid's rows), tall (x across them), square, and a
// period of one cell only: the brute-force pairs, once each, the seam's
// and the intruder's across it included; each pair's shift gives its
// minimum-image separation; the same list on two threads.
TEST_P(PeriodicNeighbors, FindExactlyTheBruteForcePairsAcrossTheSeam) {
  const Shape shape = GetParam();
  const double skin = 0.3;
  const std::size_t grains =
      static_cast<std::size_t>(0.9 * shape.period * shape.height / (M_PI * 1.0));
  int seam_total = 0, intruder_seam_total = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Cloud c = makePeriodicCloud(seed, grains, shape.big, shape.period, shape.height);
    int seam = 0, intruder_seam = 0;
    const Pairs expected = bruteForce(c, skin, shape.period, &seam, &intruder_seam);
    seam_total += seam;
    intruder_seam_total += intruder_seam;
    const NeighborList one = periodicList(c, skin, shape.period, 1);
    SCOPED_TRACE("period " + std::to_string(shape.period) + ", height " +
                 std::to_string(shape.height) + ", seed " + std::to_string(seed));
    EXPECT_EQ(listed(one), expected);
    ASSERT_EQ(one.imageShift().size(), one.pairCount());
    for (std::size_t k = 0; k < one.pairCount(); ++k) {
      const std::uint32_t i = one.first()[k], j = one.second()[k];
      EXPECT_NEAR(c.x[i] - c.x[j] - one.imageShift()[k], minimumImageDx(c, i, j, shape.period),
                  1e-9)
          << "pair " << i << ", " << j;
    }
    const NeighborList two = periodicList(c, skin, shape.period, 2);
    EXPECT_EQ(one.first(), two.first());
    EXPECT_EQ(one.second(), two.second());
    EXPECT_EQ(one.imageShift(), two.imageShift());
  }
  EXPECT_GT(seam_total, 10) << "the clouds put pairs across the seam";
  if (shape.big > 0) {
    EXPECT_GT(intruder_seam_total, 3) << "the intruder meets grains across it";
  }
}

std::string shapeName(const ::testing::TestParamInfo<Shape>& shape) {
  static const char* const kNames[] = {"Wide", "Tall", "Square", "OneCell"};
  return kNames[shape.index];
}

INSTANTIATE_TEST_SUITE_P(Shapes, PeriodicNeighbors,
                         ::testing::Values(Shape{120.0, 12.0, 4.0}, Shape{16.0, 80.0, 4.0},
                                           Shape{30.0, 30.0, 6.0}, Shape{6.0, 30.0, 0.0}),
                         shapeName);

TEST(PeriodicNeighbors, ALargeCloudGivesTheSameListOnTwoThreads) {
  // Above NeighborList's threaded passes (16384 particles).
  const Cloud c = makePeriodicCloud(11, 20000, 4.0, 400.0, 60.0);
  const NeighborList one = periodicList(c, 0.8, 400.0, 1), two = periodicList(c, 0.8, 400.0, 2);
  ASSERT_GT(one.pairCount(), 20000u);
  EXPECT_EQ(one.first(), two.first());
  EXPECT_EQ(one.second(), two.second());
  EXPECT_EQ(one.imageShift(), two.imageShift());
}

TEST(PeriodicNeighbors, APeriodThatAPairCouldReachRoundIsRefused) {
  const Cloud c = makePeriodicCloud(1, 10, 4.0, 30.0, 10.0);
  NeighborList list;
  list.configure(c.r, c.fixed, 0.3);
  // Intruder 4 + grain ≤ 1.15 + 2 skins: 5.75 cm; twice that is 11.5 cm.
  EXPECT_THROW(list.setPeriod(11.0), std::invalid_argument);
  EXPECT_NO_THROW(list.setPeriod(12.0));
}

// ---- the engine ---------------------------------------------------------

using testing::Body;

// Free disks (no gravity) above a floor spanning a period of 20 cm.
constexpr double kPeriod = 20.0;
System periodicSystem(std::vector<Body> bodies) {
  for (int k = 0; k < 10; ++k) bodies.push_back({(k + 0.5) * 2.0, -1.0, 0, 0, 0, 1.0, true});
  System s = testing::makeSystem(bodies);
  s.container.present = true;
  s.container.periodic = true;
  s.container.width_cm = kPeriod;
  s.container.wall_height_cm = 30.0;
  s.container.x_min_cm = 0.0;
  s.container.x_max_cm = kPeriod;
  s.container.y_min_cm = -2.0;
  return s;
}

SimulationOptions freeSpace() {
  SimulationOptions o;
  o.g_cm_per_s2 = 0.0;
  return o;
}

TEST(PeriodicEngine, AGrainCrossingXEqualsWReappearsAtZeroWithItsVelocity) {
  Simulation sim(periodicSystem({{19.0, 10.0, 40.0, -3.0, 2.0, 1.0}}), freeSpace());
  std::vector<double> v0, xy, unwrapped, v;
  sim.velocities(v0);
  sim.advance(1000);  // 0.05 s: 2 cm to the right
  sim.positions(xy);
  sim.unwrappedPositions(unwrapped);
  sim.velocities(v);
  EXPECT_NEAR(xy[0], 1.0, 1e-9);
  EXPECT_NEAR(unwrapped[0], 21.0, 1e-9);
  EXPECT_NEAR(xy[1], 9.85, 1e-9);
  EXPECT_EQ(v[0], v0[0]);
  EXPECT_EQ(v[1], v0[1]);
  // Back across, to the left.
  Simulation back(periodicSystem({{0.5, 10.0, -40.0, 0.0, 0.0, 1.0}}), freeSpace());
  back.advance(1000);
  back.positions(xy);
  EXPECT_NEAR(xy[0], 18.5, 1e-9);
}

// Two disks meeting across the seam, obliquely and spinning, and the same
// two meeting in the middle of the box: the same collision (to rounding);
// the horizontal momentum is what it was.
TEST(PeriodicEngine, ACollisionAcrossTheSeamIsTheCollisionInTheMiddle) {
  auto collide = [](double shift) {
    const double xa = std::fmod(kPeriod - 1.6 + shift, kPeriod),
                 xb = std::fmod(1.4 + shift, kPeriod);
    Simulation sim(periodicSystem({{xa, 10.0, 30.0, 1.0, 5.0, 1.0, false, 3.0},
                                   {xb, 10.6, -25.0, 0.0, -2.0, 1.1}}),
                   freeSpace());
    std::vector<double> v0, v;
    sim.velocities(v0);
    double elastic = 0.0;
    for (int k = 0; k < 40; ++k) {
      sim.advance(50);
      elastic = std::max(elastic, sim.energies().potential_elastic_erg);
    }
    sim.velocities(v);
    std::vector<double> out(v.begin(), v.begin() + 4);
    std::vector<double> spins;
    sim.spins(spins);
    out.push_back(spins[0]);
    out.push_back(spins[1]);
    out.push_back(elastic);
    const System& s = sim.system();
    out.push_back(s.mass_g[0] * v0[0] + s.mass_g[1] * v0[2]);  // momentum before
    out.push_back(s.mass_g[0] * v[0] + s.mass_g[1] * v[2]);    // and after
    return out;
  };
  const std::vector<double> seam = collide(0.0), middle = collide(0.5 * kPeriod);
  EXPECT_GT(seam[6], 0.0) << "they touched";
  EXPECT_GT(std::fabs(seam[0] - 30.0), 1.0) << "and bounced";
  for (std::size_t k = 0; k < 7; ++k)
    EXPECT_NEAR(seam[k], middle[k], 1e-9 * (1.0 + std::fabs(middle[k]))) << "value " << k;
  EXPECT_NEAR(seam[8], seam[7], 1e-12 * std::fabs(seam[7])) << "horizontal momentum";
}

// A dense cloud of grains without gravity, far above the floor, thrown
// sideways (40 cm/s on average) through the seam and into each other: contacts across x = 0 = W
// conserve the grains' total horizontal momentum as those in the middle do
// (a seam that reflected, or lost a contact's partner, would not).
TEST(PeriodicEngine, ContactsAcrossTheSeamKeepTheTotalHorizontalMomentum) {
  std::vector<Body> grains;
  Rng rng(11);
  for (int row = 0; row < 6; ++row)
    for (int col = 0; col < 8; ++col)
      grains.push_back({0.2 + 2.45 * col + rng.uniform(-0.1, 0.1), 40.0 + 2.45 * row,
                        40.0 + rng.uniform(-40.0, 40.0), rng.uniform(-3.0, 3.0),
                        rng.uniform(-5.0, 5.0), rng.uniform(0.9, 1.15)});
  Simulation sim(periodicSystem(grains), freeSpace());
  const System& s = sim.system();
  auto momentum = [&](double& total, double& size) {
    std::vector<double> v;
    sim.velocities(v);
    total = size = 0.0;
    for (std::size_t p = 0; p < grains.size(); ++p) {
      total += s.mass_g[p] * v[2 * p];
      size += std::fabs(s.mass_g[p] * v[2 * p]);
    }
  };
  double before = 0.0, scale = 0.0, after = 0.0, ignored = 0.0;
  momentum(before, scale);
  double elastic = 0.0, lowest = INFINITY;
  std::vector<double> xy;
  for (int k = 0; k < 100; ++k) {
    sim.advance(100);
    elastic = std::max(elastic, sim.energies().potential_elastic_erg);
    sim.positions(xy);
    for (std::size_t p = 0; p < grains.size(); ++p) lowest = std::min(lowest, xy[2 * p + 1]);
  }
  momentum(after, ignored);
  std::vector<double> unwrapped;
  sim.unwrappedPositions(unwrapped);
  int crossed = 0;
  for (std::size_t p = 0; p < grains.size(); ++p)
    crossed += unwrapped[2 * p] < 0.0 || unwrapped[2 * p] >= kPeriod;
  EXPECT_GT(crossed, 15) << "grains went through the seam";
  EXPECT_GT(elastic, 0.0) << "and touched";
  EXPECT_GT(lowest, 1.5) << "none reached the floor, whose contacts would change the momentum";
  EXPECT_NEAR(after, before, 1e-12 * scale) << "momentum before " << before << ", after " << after;
}

// A periodic box config: `width` cm, `grains` grains, an intruder of 2 cm.
std::string periodicToml(double width, int grains, const std::string& extra = "") {
  return "[box]\nwidth_cm = " + std::to_string(width) +
         "\nsides = \"periodic\"\namplitude_cm = 1.5\nfrequency_hz = 5.0\n[grains]\ncount = " +
         std::to_string(grains) +
         "\n[intruder]\nradius_cm = 2.0\n[run]\nmax_overlap_ratio = 0.9\n" + extra;
}

// Unwrapped positions after `steps` from the packing, pushed sideways so
// that grains cross the seam; with threads, steps in flight or not.
std::vector<double> shaken(const std::string& toml, int threads, int in_flight,
                           std::int64_t steps) {
  const Config c = parseConfig(toml, "periodic.toml");
  SimulationOptions o = simulationOptions(c, threads);
  o.steps_in_flight_per_thread = in_flight;
  o.steps_in_flight_from_grains = 1;
  System s = buildSystem(c);
  for (std::size_t p = 0; p < s.dynamic; ++p) s.vx_cm_per_s[p] = 30.0;
  Simulation sim(s, o);
  sim.advance(steps);
  std::vector<double> xy;
  sim.unwrappedPositions(xy);
  return xy;
}

TEST(PeriodicEngine, StepsInFlightAndThreadsGiveTheBytesOfOneStepAtATime) {
  const std::string toml = periodicToml(60.0, 400);
  // 0.3 s: past the memory order's resort (4096 steps), grains across the seam.
  const std::vector<double> one = shaken(toml, 1, 1, 6000);
  const Config c = parseConfig(toml, "periodic.toml");
  int crossed = 0;
  for (std::size_t p = 0; p < 401; ++p) crossed += one[2 * p] >= c.box.width_cm;
  EXPECT_GT(crossed, 20);
  EXPECT_EQ(shaken(toml, 1, 4, 6000), one);
  EXPECT_EQ(shaken(toml, 2, 4, 6000), one);
  EXPECT_EQ(shaken(toml, 2, 1, 6000), one);
}

TEST(PeriodicEngine, ARestoredCheckpointContinuesBitForBit) {
  const Config c = parseConfig(periodicToml(30.0, 150), "periodic.toml");
  const SimulationOptions o = simulationOptions(c, 1);
  System s = buildSystem(c);
  for (std::size_t p = 0; p < s.dynamic; ++p) s.vx_cm_per_s[p] = -30.0;
  Simulation original(s, o);
  original.advance(3000);
  Checkpoint saved;
  saved.config_toml = toToml(c);
  saved.trajectory_name = "periodic.h5";
  saved.system = original.system();
  saved.simulation = original.state();
  const std::string path = testing::outputDir() + "/periodic.checkpoint";
  saveCheckpoint(path, saved);
  const Checkpoint loaded = loadCheckpoint(path);
  EXPECT_TRUE(loaded.system.container.periodic);
  Simulation resumed(loaded.system, o);
  resumed.restore(loaded.simulation);
  // Through the resort at step 4096 and pair-list rebuilds.
  original.advance(3000);
  resumed.advance(3000);
  std::vector<double> a, b;
  original.unwrappedPositions(a);
  resumed.unwrappedPositions(b);
  EXPECT_EQ(a, b);
  int crossed = 0;
  for (std::size_t p = 0; p < s.dynamic; ++p) crossed += a[2 * p] < 0.0;
  EXPECT_GT(crossed, 10);
}

TEST(PeriodicEngine, ShakenBoxBalancesWorkDissipationAndEnergyOver100Periods) {
  RunRequest r;
  r.config = parseConfig(
      "[box]\nwidth_cm = 16.0\nsides = \"periodic\"\nfrequency_hz = 5.0\n[grains]\ncount = 80\n"
      "[intruder]\nradius_cm = 2.0\n[run]\nsettle_s = 1.0\nduration_s = 20.0\n"
      "max_overlap_ratio = 0.9\n[output]\nframes_per_period = 1\ncheckpoint_interval_s = 0\n",
      "periodic_audit.toml");
  r.output_path = testing::outputDir() + "/periodic_audit.h5";
  const RunSummary s = runSimulation(r);
  ASSERT_TRUE(s.failure.empty()) << s.failure;
  EXPECT_GT(s.wall_work_erg, 1e4) << "the floor drives the bed";
  EXPECT_LT(std::fabs(s.balance_error_erg), 1e-3 * s.wall_work_erg)
      << "ΔE " << s.energy_change_erg << ", work " << s.wall_work_erg << ", dissipated "
      << s.dissipated_erg;
  // The file says the box is periodic; the frames hold x wrapped into the
  // period.
  const traj::Reader t(r.output_path);
  EXPECT_TRUE(t.periodicX());
  EXPECT_EQ(t.boxWidth_cm(), 16.0);
  std::vector<double> xy;
  t.position_cm(t.frameCount() - 1, xy);
  for (std::size_t p = 0; p < t.particleCount(); ++p) {
    EXPECT_GE(xy[2 * p], 0.0);
    EXPECT_LT(xy[2 * p], 16.0);
  }
}

TEST(PeriodicEngine, OneAndTwoThreadsGiveIdenticalBytes) {
  const std::string dir = testing::outputDir();
  std::ofstream(dir + "/periodic_threads.toml")
      << periodicToml(16.0, 60, "settle_s = 0.5\nduration_s = 0.7\nseed = 7\n") +
             "[output]\nframes_per_period = 4\nforces = true\ncontacts = true\n";
  auto run = [&](int threads) {
    const std::string out = dir + "/periodic_thr_" + std::to_string(threads) + ".h5";
    std::filesystem::remove(out);
    const auto r =
        testing::runCommand(testing::shakebox() + " run " + dir + "/periodic_threads.toml -o " +
                            out + " -q --threads " + std::to_string(threads));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(out, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  const std::string one = run(1);
  EXPECT_FALSE(one.empty());
  EXPECT_TRUE(one == run(2));
}

// ---- bad input ------------------------------------------------------------

std::string configError(const std::string& toml) {
  try {
    buildSystem(parseConfig(toml, "bad.toml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PeriodicConfig, BadCombinationsAreClearErrors) {
  const std::string no_walls = configError("[box]\nsides = \"periodic\"\nwalls = false\n");
  EXPECT_NE(no_walls.find("box.walls"), std::string::npos) << no_walls;
  const std::string wide = configError(
      "[box]\nwidth_cm = 10.0\nsides = \"periodic\"\n"
      "[intruder]\nradius_cm = 3.0\n");
  EXPECT_NE(wide.find("intruder.radius_cm"), std::string::npos) << wide;
  EXPECT_NE(wide.find("box.width_cm / 2"), std::string::npos) << wide;
  const std::string small = configError(
      "[box]\nwidth_cm = 5.0\nsides = \"periodic\"\n"
      "[grains]\ncount = 3\n[intruder]\nradius_cm = 1.0\n");
  EXPECT_NE(small.find("too small for box.sides"), std::string::npos) << small;
  const std::string sides = configError("[box]\nsides = \"round\"\n");
  EXPECT_NE(sides.find("box.sides"), std::string::npos) << sides;
  EXPECT_NE(sides.find("periodic"), std::string::npos) << sides;
}

// Through the executable: each bad combination exits 2 with a message that
// names the key or file, and writes nothing.
TEST(PeriodicConfig, BadInputExitsTwoBeforeAnythingIsWritten) {
  const std::string dir = testing::outputDir() + "/periodic_bad";
  std::filesystem::create_directories(dir);
  const std::string grains_csv = dir + "/seam_overlap.csv", walls_csv = dir + "/walls.csv",
                    outside_csv = dir + "/outside.csv";
  // Two grains 0.2 cm apart across x = 0 = W (of 20 cm), one far away.
  std::ofstream(grains_csv) << "0.1,5,0,0,0,1,grain\n19.9,5,0,0,0,1,grain\n10,5,0,0,0,1,grain\n";
  std::ofstream(walls_csv) << "10,5,0,0,0,1,grain\n10,-1,0,0,0,1,wall\n";
  std::ofstream(outside_csv) << "10,5,0,0,0,1,grain\n20.5,5,0,0,0,1,grain\n";
  const std::string base = "[box]\nwidth_cm = 20.0\nsides = \"periodic\"\n";
  const std::string csv_run = "[grains]\ncount = 3\n[intruder]\nradius_cm = 0\n";
  struct Case {
    std::string name, toml, says;
  };
  const std::vector<Case> cases = {
      {"no_walls", base + "walls = false\n", "box.walls"},
      {"wide_intruder", base + "[intruder]\nradius_cm = 5.5\n", "box.width_cm / 2"},
      {"small_period",
       "[box]\nwidth_cm = 5.0\nsides = \"periodic\"\n[grains]\ncount = 3\n"
       "[intruder]\nradius_cm = 1.0\n",
       "too small for box.sides"},
      {"seam_overlap", base + csv_run + "[initial]\ncsv = \"" + grains_csv + "\"\n",
       "across the periodic seam"},
      {"csv_walls",
       base + "[grains]\ncount = 1\n[intruder]\nradius_cm = 0\n[initial]\ncsv = \"" + walls_csv +
           "\"\n",
       "holds wall particles"},
      {"outside",
       base + "[grains]\ncount = 2\n[intruder]\nradius_cm = 0\n[initial]\ncsv = \"" + outside_csv +
           "\"\n",
       "outside the periodic box"},
  };
  for (const Case& c : cases) {
    const std::string toml = dir + "/" + c.name + ".toml", out = dir + "/" + c.name + ".h5";
    std::ofstream(toml) << c.toml;
    std::filesystem::remove(out);
    const auto r = testing::runCommand(testing::shakebox() + " run " + toml + " -o " + out + " -q");
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.name << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.name << ": wrote " << out;
  }
}

// --from a packing made with side walls into a periodic box, and back:
// refused, naming box.sides and the value that fits the packing.
TEST(PeriodicConfig, FromAPackingOfTheOtherKindOfBoxIsRefused) {
  const std::string dir = testing::outputDir() + "/periodic_from";
  std::filesystem::create_directories(dir);
  const std::string small =
      "[box]\nwidth_cm = 20.0\n[grains]\ncount = 20\n[intruder]\nradius_cm = 0\n[run]\n"
      "settle_s = 0.05\nduration_s = 0\n";
  for (const std::string sides : {"walls", "periodic"}) {
    const std::string packing = dir + "/" + sides + ".h5";
    std::filesystem::remove(packing);
    std::ofstream(dir + "/packing.toml") << small;
    auto r = testing::runCommand(testing::shakebox() + " run " + dir + "/packing.toml -o " +
                                 packing + " -q --set box.sides=" + sides);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string other = sides == "walls" ? "periodic" : "walls";
    const std::string out = dir + "/from_" + sides + ".h5";
    std::filesystem::remove(out);
    r = testing::runCommand(testing::shakebox() + " run " + dir + "/packing.toml --from " +
                            packing + " -o " + out + " -q --set box.sides=" + other);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("--set box.sides=" + sides), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
}  // namespace shakebox
