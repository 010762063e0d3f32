// The Verlet list never misses a contact: it must hold every pair that a
// brute-force O(N²) search finds within R_i + R_j + skin.
#include "core/neighbor.h"

#include "core/cpu.h"

#include <gtest/gtest.h>

#include <cstring>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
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
Cloud makeCloud(std::uint64_t seed, std::size_t grains, double big, double width = 40.0,
                double height = 40.0) {
  Rng rng(seed);
  Cloud c;
  for (std::size_t k = 0; k < grains; ++k) {
    c.x.push_back(rng.uniform(0, width));
    c.y.push_back(rng.uniform(0, height));
    c.r.push_back(rng.uniform(0.85, 1.15));
    c.fixed.push_back(0);
  }
  if (big > 0) {
    c.x.push_back(rng.uniform(0.25 * width, 0.75 * width));
    c.y.push_back(rng.uniform(0.25 * height, 0.75 * height));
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

// Whether the list must hold the pair (i, j): not both walls, and closer
// than R_i + R_j + skin.
bool mustList(const Cloud& c, std::uint32_t i, std::uint32_t j, double skin) {
  if (c.fixed[i] && c.fixed[j]) return false;
  const double reach = c.r[i] + c.r[j] + skin;
  const double dx = c.x[i] - c.x[j], dy = c.y[i] - c.y[j];
  return dx * dx + dy * dy < reach * reach;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> bruteForce(const Cloud& c, double skin) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < c.x.size(); ++i)
    for (std::uint32_t j = i + 1; j < c.x.size(); ++j)
      if (mustList(c, i, j, skin)) pairs.insert({i, j});
  return pairs;
}

// The cloud's list with that skin, built on `threads`.
NeighborList builtList(const Cloud& c, double skin, int threads) {
  NeighborList list;
  list.configure(c.r, c.fixed, skin);
  list.build(c.x.data(), c.y.data(), 0.0, threads);
  return list;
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

TEST(Neighbor, RebuildsWhenTheTwoLargestDisplacementsReachTheSkin) {
  Cloud c = makeCloud(7, 200, 4.0);
  NeighborList list;
  list.configure(c.r, c.fixed, 0.2);
  list.build(c.x.data(), c.y.data());
  EXPECT_FALSE(list.needsRebuild(c.x.data(), c.y.data()));
  // One particle alone may close a gap by almost the whole skin.
  c.x[17] += 0.199;
  EXPECT_FALSE(list.needsRebuild(c.x.data(), c.y.data()));
  c.x[17] += 0.002;
  EXPECT_TRUE(list.needsRebuild(c.x.data(), c.y.data()));
  // Two moving towards each other share it.
  c.x[17] -= 0.101;
  c.y[42] -= 0.099;
  EXPECT_FALSE(list.needsRebuild(c.x.data(), c.y.data()));
  c.y[42] -= 0.002;
  EXPECT_TRUE(list.needsRebuild(c.x.data(), c.y.data()));
  // Split into parts, the verdict is the same.
  NeighborList::Largest all;
  for (std::size_t lo = 0; lo < c.x.size(); lo += 37)
    all.add(
        list.largestDisplacements(c.x.data(), c.y.data(), 0.0, lo, std::min(c.x.size(), lo + 37)));
  EXPECT_TRUE(list.needsRebuild(all));
}

// The AVX2 displacement pass gives the portable one's two leaders bit for
// bit: any range (whole groups of four and a tail), a frame shift, and NaN
// positions (after which both keep the largest as the second largest too:
// a rebuild comes sooner, never later).
TEST(Neighbor, DisplacementsAreTheSameWithAndWithoutAvx2) {
  if (!cpuHasAvx2()) GTEST_SKIP() << "this CPU has no AVX2";
  Cloud c = makeCloud(11, 300, 4.0);
  NeighborList list;
  list.configure(c.r, c.fixed, 0.2);
  list.build(c.x.data(), c.y.data(), 0.25);
  Rng rng(5);
  for (std::size_t p = 0; p < c.x.size(); ++p) {
    c.x[p] += rng.uniform(-0.3, 0.3);
    c.y[p] += rng.uniform(-0.3, 0.3);
  }
  // The two largest come before the NaNs in their lanes (20 and 40 share
  // lane 0, 21 and 77 lane 1): a NaN taken for a maximum would lose them.
  // (random moves reach 0.18 cm² at most).
  c.x[20] += 1.0;
  c.y[21] += 0.9;
  c.x[40] = std::nan("");
  c.y[77] = std::nan("");
  auto same = [](const NeighborList::Largest& a, const NeighborList::Largest& b) {
    return std::memcmp(&a.first_cm2, &b.first_cm2, sizeof(double)) == 0 &&
           std::memcmp(&a.second_cm2, &b.second_cm2, sizeof(double)) == 0;
  };
  for (const auto& [lo, hi] : std::vector<std::pair<std::size_t, std::size_t>>{
           {0, c.x.size()}, {3, 250}, {41, 46}, {0, 3}, {100, 100}}) {
    const auto portable = list.largestDisplacements(c.x.data(), c.y.data(), 0.3, lo, hi, false);
    const auto avx2 = list.largestDisplacements(c.x.data(), c.y.data(), 0.3, lo, hi, true);
    EXPECT_TRUE(same(portable, avx2))
        << lo << ".." << hi << ": " << portable.first_cm2 << ", " << portable.second_cm2 << " vs "
        << avx2.first_cm2 << ", " << avx2.second_cm2;
    if (hi - lo > 8) {
      EXPECT_GT(portable.second_cm2, 0.0);
    }
  }
}

// No contact is missed under the rule: particles pushed towards each other
// by displacements just short of the rebuild threshold never overlap a pair
// that was not listed.
TEST(Neighbor, NoUnlistedPairTouchesBeforeTheRebuild) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Cloud c = makeCloud(seed, 400, seed % 2 ? 4.0 : 0.0);
    const double skin = 0.3;
    NeighborList list;
    list.configure(c.r, c.fixed, skin);
    list.build(c.x.data(), c.y.data());
    const auto before = listed(list);
    Rng rng(seed + 100);
    // Random moves of the dynamic particles, scaled so that the two largest
    // add up to just under the skin.
    std::vector<double> dx(c.x.size(), 0.0), dy(c.x.size(), 0.0);
    NeighborList::Largest moves;
    for (std::size_t p = 0; p < c.x.size(); ++p) {
      if (c.fixed[p]) continue;
      dx[p] = rng.uniform(-1, 1);
      dy[p] = rng.uniform(-1, 1);
      moves.add(dx[p] * dx[p] + dy[p] * dy[p]);
    }
    const double scale = 0.999 * skin / (std::sqrt(moves.first_cm2) + std::sqrt(moves.second_cm2));
    for (std::size_t p = 0; p < c.x.size(); ++p) {
      c.x[p] += scale * dx[p];
      c.y[p] += scale * dy[p];
    }
    ASSERT_FALSE(list.needsRebuild(c.x.data(), c.y.data()));
    for (const auto& pair : bruteForce(c, 0.0))
      EXPECT_TRUE(before.count(pair))
          << "seed " << seed << ": " << pair.first << "-" << pair.second;
  }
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

TEST(Neighbor, PairsAreInCanonicalOrderOnAnyThreadCount) {
  for (const double big : {0.0, 4.0, 12.0}) {
    const Cloud c = makeCloud(3, 600, big);
    const NeighborList one = builtList(c, 0.3, 1), two = builtList(c, 0.3, 2);
    ASSERT_GT(one.pairCount(), 0u);
    EXPECT_EQ(one.first(), two.first());
    EXPECT_EQ(one.second(), two.second());
    for (std::size_t k = 0; k < one.pairCount(); ++k) {
      const std::uint32_t i = one.first()[k], j = one.second()[k];
      EXPECT_LT(i, j) << "pair " << k;
      if (k > 0) {
        const std::uint32_t pi = one.first()[k - 1], pj = one.second()[k - 1];
        EXPECT_TRUE(pi < i || (pi == i && pj < j)) << "pair " << k << " out of order";
      }
    }
  }
}

// The grid runs along the cloud's shorter side first (a wide box's cells
// column by column, a tall one's row by row): the same pairs either way.
TEST(Neighbor, WideAndTallCloudsGiveTheBruteForcePairsOnAnyThreadCount) {
  for (const auto& [width, height] : {std::pair{200.0, 12.0}, std::pair{12.0, 200.0}}) {
    for (const double big : {0.0, 4.0}) {
      const Cloud c = makeCloud(7, 700, big, width, height);
      const NeighborList one = builtList(c, 0.3, 1), two = builtList(c, 0.3, 2);
      SCOPED_TRACE(std::to_string(width) + " x " + std::to_string(height) + " cm, intruder " +
                   std::to_string(big));
      ASSERT_GT(one.pairCount(), 700u);
      EXPECT_EQ(listed(one), bruteForce(c, 0.3));
      EXPECT_EQ(one.first(), two.first());
      EXPECT_EQ(one.second(), two.second());
    }
  }
}

// From 16384 particles the build's per-particle passes (the copies, the
// bounding box, the cells) go on the threads too; a sweep along x is the
// reference (a brute-force search of 20 000 grains is too slow for the
// sanitizer build).
TEST(Neighbor, ALargeCloudGivesTheSweptPairsOnAnyThreadCount) {
  const Cloud c = makeCloud(11, 20000, 4.0, 800.0, 25.0);
  const double skin = 0.3;
  std::vector<std::uint32_t> by_x(c.x.size());
  for (std::uint32_t p = 0; p < by_x.size(); ++p) by_x[p] = p;
  std::sort(by_x.begin(), by_x.end(), [&](auto a, auto b) { return c.x[a] < c.x[b]; });
  const double reach_max = 2.0 * *std::max_element(c.r.begin(), c.r.end()) + skin;
  std::set<std::pair<std::uint32_t, std::uint32_t>> swept;
  for (std::size_t a = 0; a < by_x.size(); ++a)
    for (std::size_t b = a + 1; b < by_x.size() && c.x[by_x[b]] - c.x[by_x[a]] < reach_max; ++b) {
      const std::uint32_t i = std::min(by_x[a], by_x[b]), j = std::max(by_x[a], by_x[b]);
      if (mustList(c, i, j, skin)) swept.insert({i, j});
    }
  const NeighborList one = builtList(c, skin, 1);
  ASSERT_GT(one.pairCount(), 20000u);
  EXPECT_EQ(listed(one), swept);
  for (const int threads : {2, 3}) {
    const NeighborList more = builtList(c, skin, threads);
    EXPECT_EQ(one.first(), more.first()) << threads << " threads";
    EXPECT_EQ(one.second(), more.second()) << threads << " threads";
  }
}

TEST(Neighbor, RestoreRefusesPairsOutOfOrder) {
  const Cloud c = makeCloud(5, 100, 0.0);
  NeighborList list;
  list.configure(c.r, c.fixed, 0.2);
  list.build(c.x.data(), c.y.data());
  NeighborList::State s = list.state();
  ASSERT_GT(s.first.size(), 2u);
  NeighborList copy;
  copy.configure(c.r, c.fixed, 0.2);
  EXPECT_NO_THROW(copy.restore(s));
  std::swap(s.first[0], s.second[0]);
  EXPECT_THROW(copy.restore(s), std::invalid_argument);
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
