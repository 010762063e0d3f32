// The chunked pair loop (core/pair_kernel.h): the AVX2 selection and law give
// the portable ones' bits, and the portable law is the contact law itself.
#include "core/pair_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "core/contact.h"
#include "core/cpu.h"
#include "core/rng.h"

namespace shakebox {
namespace {

// Particles scattered densely enough that about half the listed pairs touch,
// and every pair (i < j) among them listed.
struct Scene {
  std::vector<double> x, y, vx, vy, spin, radius;
  std::vector<std::uint32_t> first, second;
  std::vector<double> m_eff;
  PairKernelInput input() const {
    return {x.data(), y.data(), vx.data(), vy.data(), spin.data(), radius.data(), m_eff.data()};
  }
};

Scene makeScene(std::uint64_t seed, std::size_t n, double side_cm) {
  Scene s;
  Rng rng(seed);
  for (std::size_t p = 0; p < n; ++p) {
    s.x.push_back(rng.uniform(0.0, side_cm));
    s.y.push_back(rng.uniform(0.0, side_cm));
    s.vx.push_back(rng.uniform(-30.0, 30.0));
    s.vy.push_back(rng.uniform(-30.0, 30.0));
    s.spin.push_back(rng.uniform(-50.0, 50.0));
    s.radius.push_back(rng.uniform(0.4, 0.6));
  }
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) {
      const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const double reach = s.radius[i] + s.radius[j] + 0.8;
      if (dx * dx + dy * dy < reach * reach) {
        s.first.push_back(i);
        s.second.push_back(j);
        s.m_eff.push_back(rng.uniform(0.2, 3.0));
      }
    }
  return s;
}

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Each output column of the first `count` pairs, bit for bit; where `nan_ok`,
// two NaNs count as the same (the two paths may carry different payloads).
void expectSameOutputs(TouchingChunk& a, TouchingChunk& b, std::size_t count, bool nan_ok = false) {
  for (std::size_t t = 0; t < count; ++t) {
    const double* columns_a[] = {a.fx_dyn(),
                                 a.fy_dyn(),
                                 a.torque_i_dyn_cm(),
                                 a.torque_j_dyn_cm(),
                                 a.normal_power_erg_per_s(),
                                 a.shear_power_erg_per_s()};
    const double* columns_b[] = {b.fx_dyn(),
                                 b.fy_dyn(),
                                 b.torque_i_dyn_cm(),
                                 b.torque_j_dyn_cm(),
                                 b.normal_power_erg_per_s(),
                                 b.shear_power_erg_per_s()};
    for (std::size_t k = 0; k < 6; ++k) {
      const double u = columns_a[k][t], v = columns_b[k][t];
      if (nan_ok && std::isnan(u) && std::isnan(v)) continue;
      EXPECT_TRUE(sameBits(u, v)) << "pair " << t << " column " << k << ": " << u << " vs " << v;
    }
  }
}

// Selects the touching pairs of the whole list into one chunk per path.
std::size_t selectAll(const Scene& s, TouchingChunk& c, bool avx2) {
  return selectTouching(s.input(), s.first.data(), s.second.data(), 0, s.first.size(), c, avx2);
}

TEST(PairKernel, SelectionIsTheSameWithAndWithoutAvx2) {
  if (!cpuHasAvx2()) GTEST_SKIP() << "this CPU has no AVX2";
  Scene s = makeScene(3, 160, 9.0);
  // One pair exactly at contact (d² = (R_i + R_j)²: not touching) and one
  // coincident (d² = 0: touching).
  s.radius[s.first[0]] = 0.5;
  s.radius[s.second[0]] = 0.25;
  s.x[s.first[0]] = 2.0;
  s.x[s.second[0]] = 2.75;  // all exact in binary
  s.y[s.second[0]] = s.y[s.first[0]];
  s.x[s.second[5]] = s.x[s.first[5]];
  s.y[s.second[5]] = s.y[s.first[5]];
  ASSERT_GT(s.first.size(), 400u);
  TouchingChunk a(s.first.size()), b(s.first.size());
  // Ranges with whole groups of four and tails, starting anywhere.
  for (std::size_t begin : {0u, 1u, 3u, 6u})
    for (std::size_t end : {begin, begin + 1, begin + 7, s.first.size()}) {
      const std::size_t m_portable =
          selectTouching(s.input(), s.first.data(), s.second.data(), begin, end, a, false);
      const std::size_t m_avx2 =
          selectTouching(s.input(), s.first.data(), s.second.data(), begin, end, b, true);
      ASSERT_EQ(m_portable, m_avx2) << begin << " .. " << end;
      for (std::size_t t = 0; t < m_portable; ++t) {
        EXPECT_EQ(a.pair()[t], b.pair()[t]);
        EXPECT_EQ(a.i()[t], b.i()[t]);
        EXPECT_EQ(a.j()[t], b.j()[t]);
      }
    }
  const std::size_t m = selectAll(s, a, false);
  // The selection is the touching test itself, in list order.
  std::size_t expected = 0;
  for (std::size_t k = 0; k < s.first.size(); ++k) {
    const std::uint32_t i = s.first[k], j = s.second[k];
    const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
    const double reach = s.radius[i] + s.radius[j];
    if (dx * dx + dy * dy < reach * reach) {
      ASSERT_LT(expected, m);
      EXPECT_EQ(a.pair()[expected], k);
      ++expected;
    }
  }
  EXPECT_EQ(expected, m);
  EXPECT_NE(a.pair()[0], 0u);  // the pair at contact is out
  EXPECT_GT(m, s.first.size() / 5);
  EXPECT_LT(m, s.first.size() * 4 / 5);
}

// The portable law over a chunk is contactForceTouching and the dissipation
// functions of contact.h, pair by pair, and it meets the largest overlap
// ratio at its first pair.
TEST(PairKernel, ThePortableLoopIsTheContactLaw) {
  const Scene s = makeScene(4, 120, 8.0);
  TouchingChunk c(s.first.size());
  const std::size_t m = selectAll(s, c, false);
  ASSERT_GT(m, 50u);
  ContactLaw law;
  WorstOverlap worst;
  touchingForces(law, s.input(), c, m, worst, false);
  double largest = 0.0;
  std::uint32_t at = 0;
  for (std::size_t t = 0; t < m; ++t) {
    const std::uint32_t i = c.i()[t], j = c.j()[t];
    const ContactBody bi{s.x[i], s.y[i], s.vx[i], s.vy[i], s.spin[i], s.radius[i]};
    const ContactBody bj{s.x[j], s.y[j], s.vx[j], s.vy[j], s.spin[j], s.radius[j]};
    const ContactForce f = contactForce(law, bi, bj, s.m_eff[c.pair()[t]]);
    EXPECT_TRUE(sameBits(c.fx_dyn()[t], f.fx_dyn));
    EXPECT_TRUE(sameBits(c.fy_dyn()[t], f.fy_dyn));
    EXPECT_TRUE(sameBits(c.torque_i_dyn_cm()[t], f.torque_i_dyn_cm));
    EXPECT_TRUE(sameBits(c.torque_j_dyn_cm()[t], f.torque_j_dyn_cm));
    EXPECT_TRUE(sameBits(c.normal_power_erg_per_s()[t], normalDissipation_erg_per_s(law, f)));
    EXPECT_TRUE(sameBits(c.shear_power_erg_per_s()[t], shearDissipation_erg_per_s(f)));
    const double ratio = f.overlap_cm / std::min(s.radius[i], s.radius[j]);
    if (ratio > largest) {
      largest = ratio;
      at = c.pair()[t];
    }
  }
  EXPECT_GT(largest, 0.0);
  EXPECT_TRUE(sameBits(worst.ratio, largest));
  EXPECT_EQ(worst.pair, at);
}

// The AVX2 law gives the portable bits: normal clamp off and on, any count
// (whole groups and tails), coincident centres, slips of exactly ±0
// (counter-rotating equal disks), the viscous force exactly at the Coulomb
// cap, and NaN velocities (NaN where the portable loop has NaN).
TEST(PairKernel, TheLawIsTheSameWithAndWithoutAvx2) {
  if (!cpuHasAvx2()) GTEST_SKIP() << "this CPU has no AVX2";
  Scene s = makeScene(5, 200, 10.0);
  TouchingChunk a(s.first.size()), b(s.first.size());
  std::size_t m = selectAll(s, a, false);
  ASSERT_GT(m, 100u);
  // One pair made coincident, one rolling without slip (found again by
  // their particles after the selection is redone).
  const std::pair<std::uint32_t, std::uint32_t> coincident{a.i()[2], a.j()[2]},
      rolling{a.i()[9], a.j()[9]};
  s.x[coincident.second] = s.x[coincident.first];
  s.y[coincident.second] = s.y[coincident.first];
  s.vx[rolling.second] = s.vx[rolling.first];
  s.vy[rolling.second] = s.vy[rolling.first];
  s.spin[rolling.second] = -s.spin[rolling.first];
  s.radius[rolling.second] = s.radius[rolling.first];
  m = selectAll(s, a, false);
  ASSERT_EQ(m, selectAll(s, b, true));
  auto placeOf = [&](std::pair<std::uint32_t, std::uint32_t> p) {
    for (std::size_t t = 0; t < m; ++t)
      if (a.i()[t] == p.first && a.j()[t] == p.second) return t;
    return m;
  };
  const std::size_t at_coincident = placeOf(coincident), at_rolling = placeOf(rolling);
  ASSERT_LT(at_coincident, m);
  ASSERT_LT(at_rolling, m);
  std::vector<double> unclamped_fx;
  for (const bool clamp : {false, true}) {
    ContactLaw law;
    law.clamp_normal = clamp;
    law.gamma_n_per_s = 3000.0;  // strong damping: many pairs with F_N < 0
    for (std::size_t count : {m, m - 1, m - 2, m - 3, std::size_t{3}, std::size_t{0}}) {
      WorstOverlap wa, wb;
      touchingForces(law, s.input(), a, count, wa, false);
      touchingForces(law, s.input(), b, count, wb, true);
      expectSameOutputs(a, b, count);
      EXPECT_TRUE(sameBits(wa.ratio, wb.ratio));
      EXPECT_EQ(wa.pair, wb.pair);
    }
    // The coincident pair gives zeros, its shear power −0 (as −F_S·v_t of
    // zeros), in both.
    EXPECT_TRUE(sameBits(b.fx_dyn()[at_coincident], 0.0));
    EXPECT_TRUE(sameBits(b.shear_power_erg_per_s()[at_coincident], -0.0));
    // The clamp changes some pairs (F_N < 0 is exercised).
    if (!clamp) {
      unclamped_fx.assign(b.fx_dyn(), b.fx_dyn() + m);
    } else {
      std::size_t changed = 0;
      for (std::size_t t = 0; t < m; ++t) changed += b.fx_dyn()[t] != unclamped_fx[t] ? 1 : 0;
      EXPECT_GT(changed, 5u);
    }
  }
  // Rolling without slip: F_S = ±0, no torque.
  EXPECT_EQ(b.torque_i_dyn_cm()[at_rolling], 0.0);
  EXPECT_EQ(b.shear_power_erg_per_s()[at_rolling], 0.0);
  // The viscous shear at the Coulomb cap (to rounding): γ_S m_eff |v_t| =
  // μ |F_N| for pair 13, μ chosen from the pair's own numbers.
  {
    ContactLaw law;
    const std::uint32_t i = a.i()[13], j = a.j()[13];
    const ContactBody bi{s.x[i], s.y[i], s.vx[i], s.vy[i], s.spin[i], s.radius[i]};
    const ContactBody bj{s.x[j], s.y[j], s.vx[j], s.vy[j], s.spin[j], s.radius[j]};
    const ContactForce f = contactForce(law, bi, bj, s.m_eff[a.pair()[13]]);
    law.mu = law.gamma_s_per_s * s.m_eff[a.pair()[13]] * std::fabs(f.slip_cm_per_s) /
             std::fabs(f.normal_dyn);
    WorstOverlap wa, wb;
    touchingForces(law, s.input(), a, m, wa, false);
    touchingForces(law, s.input(), b, m, wb, true);
    expectSameOutputs(a, b, m);
  }
  // NaN velocities: NaN results in the same places.
  s.vx[a.i()[20]] = std::nan("");
  s.spin[a.j()[31]] = std::nan("");
  for (const bool clamp : {false, true}) {
    ContactLaw law;
    law.clamp_normal = clamp;  // a NaN F_N stays NaN under the clamp
    WorstOverlap wa, wb;
    touchingForces(law, s.input(), a, m, wa, false);
    touchingForces(law, s.input(), b, m, wb, true);
    expectSameOutputs(a, b, m, true);
    for (std::size_t t = 0; t < m; ++t)
      EXPECT_EQ(std::isnan(a.fx_dyn()[t]), std::isnan(b.fx_dyn()[t])) << t;
    EXPECT_TRUE(std::isnan(b.fx_dyn()[20]));
  }
}

// The largest overlap ratio is met at its first pair, also where several
// pairs share it and where it comes late in a group of four; a NaN overlap
// (NaN position) is never the largest.
TEST(PairKernel, TheWorstOverlapIsItsFirstPair) {
  for (const bool avx2 : {false, true}) {
    if (avx2 && !cpuHasAvx2()) continue;
    // Twelve equal disks in pairs along x, each pair on its own row.
    Scene s;
    for (std::uint32_t k = 0; k < 12; ++k) {
      const double overlap_cm = k == 6 || k == 9 ? 0.3 : 0.01 * (k + 1);
      for (int side = 0; side < 2; ++side) {
        s.x.push_back(side * (1.0 - overlap_cm));
        s.y.push_back(10.0 * k);
        s.vx.push_back(0.0);
        s.vy.push_back(0.0);
        s.spin.push_back(0.0);
        s.radius.push_back(0.5);
      }
      s.first.push_back(2 * k);
      s.second.push_back(2 * k + 1);
      s.m_eff.push_back(0.5);
    }
    TouchingChunk c(16);
    const std::size_t m = selectAll(s, c, avx2);
    ASSERT_EQ(m, 12u);
    ContactLaw law;
    WorstOverlap worst;
    touchingForces(law, s.input(), c, m, worst, avx2);
    EXPECT_EQ(worst.pair, 6u) << "avx2 " << avx2;
    EXPECT_NEAR(worst.ratio, 0.6, 1e-12);
    // Met again, a chunk that only ties does not move it; a later larger one
    // does.
    touchingForces(law, s.input(), c, m, worst, avx2);
    EXPECT_EQ(worst.pair, 6u);
    WorstOverlap later{0.59, 0};
    touchingForces(law, s.input(), c, m, later, avx2);
    EXPECT_EQ(later.pair, 6u);
    WorstOverlap larger{0.7, 99};
    touchingForces(law, s.input(), c, m, larger, avx2);
    EXPECT_EQ(larger.pair, 99u);
    // A NaN position in the chunk as selected: pair 6's ratio is NaN and
    // never the worst.
    s.x[13] = std::nan("");
    WorstOverlap with_nan;
    touchingForces(law, s.input(), c, m, with_nan, avx2);
    EXPECT_EQ(with_nan.pair, 9u);
  }
  // Combined out of order, the larger wins and a tie goes to the earlier.
  WorstOverlap w{0.2, 40};
  w.add({0.2, 50});
  EXPECT_EQ(w.pair, 40u);
  w.add({0.2, 30});
  EXPECT_EQ(w.pair, 30u);
  w.add({0.1, 1});
  EXPECT_EQ(w.pair, 30u);
  w.add({0.3, 60});
  EXPECT_EQ(w.pair, 60u);
}

TEST(PairKernel, AChunkRefusesMorePairsThanItHolds) {
  const Scene s = makeScene(6, 60, 6.0);
  TouchingChunk c(8);
  EXPECT_THROW(selectTouching(s.input(), s.first.data(), s.second.data(), 0, 9, c, false),
               std::invalid_argument);
  WorstOverlap w;
  EXPECT_THROW(touchingForces(ContactLaw{}, s.input(), c, 9, w, false), std::invalid_argument);
  EXPECT_NO_THROW(touchingForces(ContactLaw{}, s.input(), c, 8, w, false));
}

}  // namespace
}  // namespace shakebox
