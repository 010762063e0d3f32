// The engine keeps particles in a memory order of its own (by position,
// re-sorted every kResortEveryStep steps) and reports everything by id: the
// order is the documented one, it follows the grains as they mix, a
// checkpoint carries it, and the numbering of the input does not matter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <vector>

#include "core/config.h"
#include "core/memory_order.h"
#include "core/packing.h"
#include "core/run.h"
#include "core/simulation.h"

namespace shakebox {
namespace {

TEST(SpatialOrder, AWideCloudGoesColumnByColumnBottomToTop) {
  // Six points in a 4 cm x 1 cm cloud, strips 1 cm wide.
  const std::vector<double> x{3.5, 0.2, 0.7, 2.1, 0.4, 3.2};
  const std::vector<double> y{0.1, 0.9, 0.3, 0.5, 0.1, 0.8};
  SpatialOrder sorter;
  const auto& order = sorter.sort(x.data(), y.data(), x.size(), 1.0);
  // Strip 0: ids 4 (y 0.1), 2 (0.3), 1 (0.9); strip 1: 3; strip 3: 0 (0.1), 5 (0.8).
  EXPECT_EQ(order, (std::vector<std::uint32_t>{4, 2, 1, 3, 0, 5}));
}

TEST(SpatialOrder, ATallCloudGoesRowByRowLeftToRight) {
  const std::vector<double> x{0.9, 0.1, 0.5, 0.3};
  const std::vector<double> y{0.2, 3.9, 0.7, 3.1};
  SpatialOrder sorter;
  const auto& order = sorter.sort(x.data(), y.data(), x.size(), 1.0);
  // Row 0: ids 2 (x 0.5), 0 (0.9); row 2: 3; row 3: 1.
  EXPECT_EQ(order, (std::vector<std::uint32_t>{2, 0, 3, 1}));
}

TEST(SpatialOrder, TiesKeepTheCurrentOrderAndBadStatesChangeNothing) {
  // Ids 1 and 2 share strip 0 and height; 0 is in strip 2.
  const std::vector<double> x{2.5, 0.5, 0.5};
  const std::vector<double> y{0.3, 0.3, 0.3};
  SpatialOrder sorter;
  EXPECT_EQ(sorter.sort(x.data(), y.data(), 3, 1.0), (std::vector<std::uint32_t>{1, 2, 0}));
  const std::vector<double> nan_y{0.5, std::nan(""), 0.2};
  EXPECT_TRUE(isIdentity(sorter.sort(x.data(), nan_y.data(), 3, 1.0)));
}

// 150 grains and an intruder dropped from their lattice into a 20 cm box
// shaken at Γ = 1.5, as in pair_order_test.
const Config& shakenConfig() {
  static const Config c = parseConfig(
      "[box]\nwidth_cm = 20.0\namplitude_cm = 1.5\nfrequency_hz = 5.0\n[grains]\ncount = 150\n"
      "[intruder]\nradius_cm = 3.0\n[run]\nmax_overlap_ratio = 0.9\n",
      "memory_order.toml");
  return c;
}
System shakenBox() {
  return buildSystem(shakenConfig());
}
SimulationOptions shakenOptions() {
  return simulationOptions(shakenConfig(), 1);
}

// The same grains numbered in another order: old grain p becomes
// new_of_old[p] (walls keep their ids).
System renumbered(const System& s, const std::vector<std::uint32_t>& new_of_old) {
  std::vector<std::size_t> from(s.dynamic);
  for (std::size_t p = 0; p < s.dynamic; ++p) from[new_of_old[p]] = p;
  return renumberedGrains(s, from);
}

bool sameBytes(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// 2.5 re-sorts: the grains fall, land, collide and slide.
constexpr std::int64_t kSteps = 2 * kResortEveryStep + kResortEveryStep / 2;

TEST(MemoryOrder, TheNumberingOfTheInputChangesNoBit) {
  const System s = shakenBox();
  std::vector<std::uint32_t> reversed(s.dynamic), scattered(s.dynamic);
  for (std::size_t p = 0; p < s.dynamic; ++p) {
    reversed[p] = static_cast<std::uint32_t>(s.dynamic - 1 - p);
    scattered[p] = static_cast<std::uint32_t>((p * 37) % s.dynamic);  // 37 is prime to 151
  }
  ASSERT_EQ(s.dynamic, 151u);
  Simulation reference(s, shakenOptions());
  reference.advance(kSteps);
  std::vector<double> xy_ref, v_ref, f_ref;
  reference.positions(xy_ref);
  reference.velocities(v_ref);
  reference.contactForces(f_ref);
  ASSERT_GT(reference.audit().dissipated_erg(), 0.0) << "the grains collide";
  for (const auto* numbering : {&reversed, &scattered}) {
    Simulation sim(renumbered(s, *numbering), shakenOptions());
    sim.advance(kSteps);
    std::vector<double> xy, v, f;
    sim.positions(xy);
    sim.velocities(v);
    sim.contactForces(f);
    // Back to the reference's ids.
    std::vector<double> xy_back(xy.size()), v_back(v.size()), f_back(f.size());
    for (std::size_t id = 0; id < s.size(); ++id) {
      const std::size_t now = id < s.dynamic ? (*numbering)[id] : id;
      for (int c = 0; c < 2; ++c) {
        xy_back[2 * id + c] = xy[2 * now + c];
        v_back[2 * id + c] = v[2 * now + c];
        f_back[2 * id + c] = f[2 * now + c];
      }
    }
    EXPECT_TRUE(sameBytes(xy_back, xy_ref));
    EXPECT_TRUE(sameBytes(v_back, v_ref));
    EXPECT_TRUE(sameBytes(f_back, f_ref));
    EXPECT_EQ(sim.audit().dissipated_erg(), reference.audit().dissipated_erg());
  }
}

TEST(MemoryOrder, NeighboursStayCloseInMemoryWhateverTheNumbering) {
  const System s = shakenBox();
  std::vector<std::uint32_t> scattered(s.dynamic);
  for (std::size_t p = 0; p < s.dynamic; ++p)
    scattered[p] = static_cast<std::uint32_t>((p * 37) % s.dynamic);
  Simulation sim(renumbered(s, scattered), shakenOptions());
  sim.step();
  // 151 grains in a 20 cm box, strips of one diameter: about 8 per strip
  // (6 at the median here); the scattered numbering itself puts listed
  // partners ~50 ids apart.
  const long at_start = sim.neighbors().medianGap(sim.system().dynamic);
  EXPECT_LE(at_start, 20);
  std::vector<std::uint32_t> ids = sim.idOfPlace();
  sim.advance(kSteps);
  EXPECT_NE(sim.idOfPlace(), ids) << "the grains moved, the order followed";
  EXPECT_LE(sim.neighbors().medianGap(sim.system().dynamic), 20);
  // Every id once, the walls in place.
  ids = sim.idOfPlace();
  std::sort(ids.begin(), ids.end());
  std::vector<std::uint32_t> all(s.size());
  std::iota(all.begin(), all.end(), 0u);
  EXPECT_EQ(ids, all);
  for (std::size_t p = s.dynamic; p < s.size(); ++p) EXPECT_EQ(sim.idOfPlace()[p], p);
}

TEST(MemoryOrder, ARestoredStateCarriesTheOrderAcrossReSorts) {
  const System s = shakenBox();
  Simulation original(s, shakenOptions());
  original.advance(kResortEveryStep + 100);
  const SimulationState saved = original.state();
  std::vector<std::uint32_t> identity(s.size());
  std::iota(identity.begin(), identity.end(), 0u);
  ASSERT_NE(saved.id_of_place, identity) << "the test needs a non-trivial order";
  original.advance(kResortEveryStep * 3 / 2);

  Simulation resumed(s, shakenOptions());
  resumed.restore(saved);
  resumed.advance(kResortEveryStep * 3 / 2);
  std::vector<double> a, b;
  original.positions(a);
  resumed.positions(b);
  EXPECT_TRUE(sameBytes(a, b));
  original.contactForces(a);
  resumed.contactForces(b);
  EXPECT_TRUE(sameBytes(a, b));
  EXPECT_EQ(original.idOfPlace(), resumed.idOfPlace());
}

TEST(MemoryOrder, RestoreRefusesAnOrderThatIsNoPermutation) {
  const System s = shakenBox();
  Simulation sim(s, shakenOptions());
  SimulationState bad = sim.state();
  bad.id_of_place[1] = bad.id_of_place[0];
  EXPECT_THROW(sim.restore(bad), std::invalid_argument);
  bad = sim.state();
  std::swap(bad.id_of_place[0], bad.id_of_place.back());  // a wall among the grains
  EXPECT_THROW(sim.restore(bad), std::invalid_argument);
  bad = sim.state();
  bad.id_of_place.pop_back();
  EXPECT_THROW(sim.restore(bad), std::invalid_argument);
}

}  // namespace
}  // namespace shakebox
