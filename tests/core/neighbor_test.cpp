// The Verlet list never misses a contact: it must hold every pair that a
// brute-force O(N²) search finds within R_i + R_j + skin.
#include "core/neighbor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

#include "core/rng.h"

namespace shakebox {
namespace {

struct Cloud {
  std::vector<double> x, y, r;
  std::vector<std::uint8_t> fixed;
};

// Polydisperse grains in a box, a row of fixed wall particles, and one
// intruder of radius `big` (0 = none).
Cloud makeCloud(std::uint64_t seed, std::size_t grains, double big) {
  Rng rng(seed);
  Cloud c;
  const double width = 40.0, height = 40.0;
  for (std::size_t k = 0; k < grains; ++k) {
    c.x.push_back(rng.uniform(0, width));
    c.y.push_back(rng.uniform(0, height));
    c.r.push_back(rng.uniform(0.85, 1.15));
    c.fixed.push_back(0);
  }
  if (big > 0) {
    c.x.push_back(rng.uniform(10, 30));
    c.y.push_back(rng.uniform(10, 30));
    c.r.push_back(big);
    c.fixed.push_back(0);
  }
  for (double x = -1; x <= width + 1; x += 2.0) {
    c.x.push_back(x);
    c.y.push_back(-1);
    c.r.push_back(1.0);
    c.fixed.push_back(1);
  }
  return c;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> bruteForce(const Cloud& c, double skin) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < c.x.size(); ++i)
    for (std::uint32_t j = i + 1; j < c.x.size(); ++j) {
      if (c.fixed[i] && c.fixed[j]) continue;
      const double reach = c.r[i] + c.r[j] + skin;
      const double dx = c.x[i] - c.x[j], dy = c.y[i] - c.y[j];
      if (dx * dx + dy * dy < reach * reach) pairs.insert({i, j});
    }
  return pairs;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> listed(const NeighborList& list) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t k = 0; k < list.pairCount(); ++k) {
    const std::uint32_t a = list.first()[k], b = list.second()[k];
    EXPECT_TRUE(pairs.insert({std::min(a, b), std::max(a, b)}).second) << "pair listed twice";
  }
  return pairs;
}

class NeighborAgainstBruteForce : public ::testing::TestWithParam<double> {};

TEST_P(NeighborAgainstBruteForce, FindsExactlyTheBruteForcePairs) {
  const double big = GetParam();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Cloud c = makeCloud(seed, 500, big);
    NeighborList list;
    list.configure(c.r, c.fixed, 0.2);
    list.build(c.x.data(), c.y.data());
    EXPECT_EQ(listed(list), bruteForce(c, 0.2)) << "seed " << seed << ", intruder " << big;
  }
}

INSTANTIATE_TEST_SUITE_P(IntruderRadius, NeighborAgainstBruteForce,
                         ::testing::Values(0.0, 2.0, 4.0, 12.0));

TEST(Neighbor, RebuildsBeforeAnyParticleMovesHalfTheSkin) {
  Cloud c = makeCloud(7, 200, 4.0);
  NeighborList list;
  list.configure(c.r, c.fixed, 0.2);
  list.build(c.x.data(), c.y.data());
  EXPECT_FALSE(list.needsRebuild(c.x.data(), c.y.data()));
  c.x[17] += 0.099;
  EXPECT_FALSE(list.needsRebuild(c.x.data(), c.y.data()));
  c.x[17] += 0.002;
  EXPECT_TRUE(list.needsRebuild(c.x.data(), c.y.data()));
}

TEST(Neighbor, CommonVerticalShiftNeedsNoRebuild) {
  Cloud c = makeCloud(8, 200, 4.0);
  NeighborList list;
  list.configure(c.r, c.fixed, 0.2);
  list.build(c.x.data(), c.y.data(), 0.5);
  for (double& y : c.y) y += 3.0;  // everything moves with the box
  EXPECT_FALSE(list.needsRebuild(c.x.data(), c.y.data(), 3.5));
  EXPECT_TRUE(list.needsRebuild(c.x.data(), c.y.data(), 0.5));
  c.y[5] += 0.2;  // one particle moves relative to the rest
  EXPECT_TRUE(list.needsRebuild(c.x.data(), c.y.data(), 3.5));
}

TEST(Neighbor, IncidenceListsEveryPairOnBothSidesInOrder) {
  const Cloud c = makeCloud(3, 300, 4.0);
  NeighborList list;
  list.configure(c.r, c.fixed, 0.2);
  list.build(c.x.data(), c.y.data());
  const auto& off = list.incidenceOffset();
  const auto& inc = list.incidence();
  ASSERT_EQ(inc.size(), 2 * list.pairCount());
  for (std::size_t p = 0; p + 1 < off.size(); ++p)
    for (std::uint32_t e = off[p]; e < off[p + 1]; ++e) {
      const std::uint32_t k = inc[e] >> 1;
      const std::uint32_t who = (inc[e] & 1u) ? list.second()[k] : list.first()[k];
      EXPECT_EQ(who, p);
      if (e > off[p]) {
        EXPECT_LT(inc[e - 1] >> 1, k);
      }
    }
}

TEST(Neighbor, FarFlungParticleKeepsTheGridSmall) {
  Cloud c = makeCloud(4, 100, 0.0);
  c.y[0] = 1e7;  // a grain thrown far away must not allocate a huge grid
  NeighborList list;
  list.configure(c.r, c.fixed, 0.2);
  list.build(c.x.data(), c.y.data());
  EXPECT_EQ(listed(list), bruteForce(c, 0.2));
}

}  // namespace
}  // namespace shakebox
