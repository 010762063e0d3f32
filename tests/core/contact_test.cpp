// The contact law against values computed by hand from SPEC §2.
#include "core/contact.h"

#include <gtest/gtest.h>

#include <cmath>

namespace shakebox {
namespace {

const ContactLaw kPaper{3.0e6, 100.0, 1.0, 0.5, false};

TEST(Contact, NoForceWhenApart) {
  const ContactForce f = contactForce(kPaper, {0, 0, 0, 0, 0, 1}, {2.5, 0, 0, 0, 0, 1}, 1.0);
  EXPECT_EQ(f.fx_dyn, 0.0);
  EXPECT_EQ(f.fy_dyn, 0.0);
  EXPECT_EQ(f.overlap_cm, 0.0);
}

TEST(Contact, NormalForceIsStiffnessTimesOverlapMinusDamping) {
  // i at (1.9, 0) approaching j at the origin with 10 cm/s: n = (1, 0),
  // ξ = 0.1 cm, v·n = −10 cm/s, m_eff = 2 g:
  // F_N = 3e6·0.1 − 100·2·(−10) = 300000 + 2000 = 302000 dyn.
  const ContactForce f = contactForce(kPaper, {1.9, 0, -10, 0, 0, 1}, {0, 0, 0, 0, 0, 1}, 2.0);
  EXPECT_NEAR(f.overlap_cm, 0.1, 1e-15);
  EXPECT_NEAR(f.normal_dyn, 302000.0, 1e-6);
  EXPECT_NEAR(f.fx_dyn, 302000.0, 1e-6);
  EXPECT_NEAR(f.fy_dyn, 0.0, 1e-12);
  EXPECT_EQ(f.shear_dyn, 0.0);
}

TEST(Contact, ShearOpposesSlipAndTorquesShareSign) {
  // j below i: n = (0, 1), t = (−1, 0). i moves in −x at 4 cm/s: v·t = 4,
  // spins Ω_i = 1, Ω_j = 0.5 rad/s with R = 1: v_t = 4 − (1 + 0.5) = 2.5.
  // ξ = 0.05, F_N = 3e6·0.05 = 150000; viscous γ_S m_eff |v_t| = 1·3·2.5 = 7.5
  // < μ F_N, so F_S = −7.5 dyn; force on i = F_S t = (7.5, 0) plus F_N n.
  const ContactForce f = contactForce(kPaper, {0, 1.95, -4, 0, 1.0, 1}, {0, 0, 0, 0, 0.5, 1}, 3.0);
  EXPECT_NEAR(f.slip_cm_per_s, 2.5, 1e-12);
  EXPECT_NEAR(f.shear_dyn, -7.5, 1e-12);
  EXPECT_NEAR(f.fx_dyn, 7.5, 1e-9);
  EXPECT_NEAR(f.fy_dyn, 150000.0, 1e-6);
  EXPECT_NEAR(f.torque_i_dyn_cm, 7.5, 1e-12);  // −R_i F_S
  EXPECT_NEAR(f.torque_j_dyn_cm, 7.5, 1e-12);  // −R_j F_S, same sign
}

TEST(Contact, CoulombCapBindsAtLargeSlip) {
  // F_N = 3e6·0.001 = 3000 dyn, μ F_N = 1500; viscous 1·1·5000 = 5000 → capped.
  const ContactForce f = contactForce(kPaper, {0, 1.999, 5000, 0, 0, 1}, {0, 0, 0, 0, 0, 1}, 1.0);
  // v·t = 5000·(−1) = −5000 → slip negative → F_S = +1500.
  EXPECT_NEAR(f.slip_cm_per_s, -5000.0, 1e-9);
  EXPECT_NEAR(f.shear_dyn, 1500.0, 1e-6);
}

TEST(Contact, CounterRotatingEqualDisksDoNotSlip) {
  const ContactForce gears =
      contactForce(kPaper, {2.0 - 0.01, 0, 0, 0, 3.0, 1}, {0, 0, 0, 0, -3.0, 1}, 1.0);
  EXPECT_EQ(gears.slip_cm_per_s, 0.0);
  EXPECT_EQ(gears.shear_dyn, 0.0);
  const ContactForce same =
      contactForce(kPaper, {2.0 - 0.01, 0, 0, 0, 3.0, 1}, {0, 0, 0, 0, 3.0, 1}, 1.0);
  EXPECT_NEAR(same.slip_cm_per_s, -6.0, 1e-12);
  EXPECT_GT(same.shear_dyn, 0.0);
}

TEST(Contact, NewtonsThirdLaw) {
  const ContactBody a{0.3, 0.2, 5, -3, 2, 1.1}, b{1.9, 1.0, -1, 4, -7, 0.9};
  const ContactForce ab = contactForce(kPaper, a, b, 2.5);
  const ContactForce ba = contactForce(kPaper, b, a, 2.5);
  EXPECT_NEAR(ab.fx_dyn, -ba.fx_dyn, 1e-9 * std::fabs(ab.fx_dyn));
  EXPECT_NEAR(ab.fy_dyn, -ba.fy_dyn, 1e-9 * std::fabs(ab.fy_dyn));
  EXPECT_NEAR(ab.torque_i_dyn_cm, ba.torque_j_dyn_cm, 1e-9);
  EXPECT_NEAR(ab.torque_j_dyn_cm, ba.torque_i_dyn_cm, 1e-9);
}

TEST(Contact, ShearNeverDoesPositiveWork) {
  for (double vt : {-300.0, -1.0, 0.5, 20.0, 800.0}) {
    const ContactForce f = contactForce(kPaper, {0, 1.98, -vt, 0, 0, 1}, {0, 0, 0, 0, 0, 1}, 3.0);
    EXPECT_LE(f.shear_dyn * f.slip_cm_per_s, 0.0) << "v_t = " << vt;
  }
}

TEST(Contact, ClampKeepsNormalForceNonNegative) {
  ContactLaw clamped = kPaper;
  clamped.clamp_normal = true;
  // Separating fast with tiny overlap: unclamped F_N turns attractive.
  const ContactBody i{1.9999, 0, 100, 0, 0, 1}, j{0, 0, 0, 0, 0, 1};
  EXPECT_LT(contactForce(kPaper, i, j, 5.0).normal_dyn, 0.0);
  EXPECT_EQ(contactForce(clamped, i, j, 5.0).normal_dyn, 0.0);
}

TEST(Contact, ContactTimeOfPaperGrains) {
  // VALIDATION.md: two R = 1 grains, paper mass rule: m_eff = π g, t_c ≈ 3.2 ms.
  const double tc = contactTime_s(kPaper, M_PI);
  EXPECT_NEAR(tc, M_PI / std::sqrt(3.0e6 / M_PI - 2500.0), 1e-15);
  EXPECT_NEAR(tc, 3.2e-3, 0.05e-3);
}

}  // namespace
}  // namespace shakebox
