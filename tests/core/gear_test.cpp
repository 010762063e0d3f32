// Gear's predictor–corrector on oscillators with exact solutions: the error,
// and the order at which it falls with Δt.
#include "core/gear.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace shakebox {
namespace {

// x'' = −ω² x − γ x', x(0) = 1, x'(0) = 0, integrated to T; returns |x − exact|.
double oscillatorError(double dt, double gamma, const GearCoefficients& c) {
  const double w0 = 2.0 * M_PI, T = 2.0;
  GearState s;
  s.resize(1);
  auto accel = [&](double x, double v) { return -w0 * w0 * x - gamma * v; };
  s.r[0][0] = 1.0;
  s.r[1][0] = 0.0;
  s.r[2][0] = 0.5 * dt * dt * accel(1.0, 0.0);
  // Exact higher derivatives at t = 0 keep the start-up error out of the
  // measurement: x''' = −ω² x' − γ x'' and so on.
  double d[6] = {1.0, 0.0, accel(1.0, 0.0), 0, 0, 0};
  for (int k = 3; k < 6; ++k) d[k] = -w0 * w0 * d[k - 2] - gamma * d[k - 1];
  double scale = dt * dt / 2.0;
  for (int k = 3; k < 6; ++k) {
    scale *= dt / k;
    s.r[k][0] = d[k] * scale;
  }
  const auto steps = static_cast<long>(std::llround(T / dt));
  for (long n = 0; n < steps; ++n) {
    gearPredict(s);
    const double a = accel(s.r[0][0], s.r[1][0] / dt);
    gearCorrect(s, &a, dt, c);
  }
  const double beta = 0.5 * gamma, w = std::sqrt(w0 * w0 - beta * beta);
  const double exact = std::exp(-beta * T) * (std::cos(w * T) + beta / w * std::sin(w * T));
  return std::fabs(s.r[0][0] - exact);
}

double order(double gamma, const GearCoefficients& c) {
  // dt = 1e-2 and 5e-3 (60–120 steps per period): far from round-off.
  return std::log2(oscillatorError(1e-2, gamma, c) / oscillatorError(5e-3, gamma, c));
}

TEST(Gear, HarmonicOscillatorIsAccurate) {
  EXPECT_LT(oscillatorError(1e-3, 0.0, GearCoefficients::velocityDependent()), 1e-10);
}

TEST(Gear, DampedOscillatorIsAccurate) {
  EXPECT_LT(oscillatorError(1e-3, 1.5, GearCoefficients::velocityDependent()), 1e-10);
}

TEST(Gear, VelocityDependentSetIsFifthOrder) {
  const auto c = GearCoefficients::velocityDependent();
  const double harmonic = order(0.0, c), damped = order(1.5, c);
  std::printf("global order, c0 = 3/16: harmonic %.2f, damped %.2f\n", harmonic, damped);
  EXPECT_NEAR(harmonic, 5.0, 0.3);
  EXPECT_NEAR(damped, 5.0, 0.3);
}

TEST(Gear, PositionOnlySetIsSeventhOrderWithoutDamping) {
  // c0 = 3/20 cancels one more error term when the force depends on
  // position only; with damping it falls back to fifth order.
  const auto c = GearCoefficients::positionOnly();
  const double harmonic = order(0.0, c), damped = order(1.5, c);
  std::printf("global order, c0 = 3/20: harmonic %.2f, damped %.2f\n", harmonic, damped);
  EXPECT_NEAR(harmonic, 7.0, 0.4);
  EXPECT_NEAR(damped, 5.0, 0.3);
}

TEST(Gear, SetsAgreeWithinFactorTwoOnDampedOscillator) {
  // VALIDATION.md asks for the comparison on a damped oscillator. Measured:
  // both sets are fifth order there and c0 = 3/20 is not worse (about 0.65x
  // the error of 3/16 at γ = 1.5/s). SPEC §3 names 3/16 and the engine keeps
  // it; the comparison is reported, not hidden.
  for (double dt : {1e-2, 5e-3}) {
    const double e316 = oscillatorError(dt, 1.5, GearCoefficients::velocityDependent());
    const double e320 = oscillatorError(dt, 1.5, GearCoefficients::positionOnly());
    std::printf("damped, dt = %g: error c0 = 3/16 %.3g, c0 = 3/20 %.3g\n", dt, e316, e320);
    EXPECT_LT(e320 / e316, 2.0);
    EXPECT_GT(e320 / e316, 0.25);
  }
}

// The engine's pass on random values (subnormals and signed zeros among
// them) with every choice of outputs, drag and zeroing, once per instruction
// set: the bytes must not depend on which one the CPU has, nor on whether
// the forces are zeroed as they are read (which must leave +0.0 in each
// force of the range and touch nothing outside it).
TEST(Gear, EveryInstructionSetGivesTheSameBytes) {
  const std::size_t n = 1003;  // not a multiple of any vector width
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto randomValues = [&](double scale) {
    std::vector<double> v(n);
    for (auto& x : v) x = scale * u(rng);
    v[3] = 1e-310;  // subnormal
    v[4] = -0.0;
    return v;
  };
  GearState start;
  start.resize(n);
  for (int k = 0; k < 6; ++k) start.r[static_cast<std::size_t>(k)] = randomValues(std::pow(0.1, k));
  const std::vector<double> force = randomValues(1e4), inv_mass = randomValues(1.0);
  const std::vector<GearIsa> isas = gearIsasSupported();
  std::printf("instruction sets on this CPU:");
  for (GearIsa isa : isas) std::printf(" %s", gearIsaName(isa));
  std::printf("\n");
  // By combination of outputs and drag, from the first pass that had it.
  std::vector<std::vector<double>> reference[8];
  for (int combination = 0; combination < 16; ++combination) {
    const bool value = combination & 1, corrected = combination & 2, zero = combination & 8;
    const double drag = combination & 4 ? 0.3 : 0.0;
    for (GearIsa isa : isas) {
      GearState s = start;
      std::vector<double> r(n, 0.0), cv(n, 0.0), cr(n, 0.0), pv(n, 0.0), f = force;
      GearForcing forcing{f.data(),
                          inv_mass.data(),
                          981.0,
                          drag,
                          r.data(),
                          corrected ? cv.data() : nullptr,
                          corrected ? cr.data() : nullptr,
                          value ? pv.data() : nullptr};
      forcing.zero_force = zero;
      gearCorrectThenPredict(s, forcing, 5e-5, GearCoefficients::velocityDependent(), 1, n, isa);
      EXPECT_EQ(std::memcmp(&f[0], &force[0], sizeof(double)), 0) << "outside the range";
      for (std::size_t i = 1; i < n; ++i) {
        const double expected = zero ? 0.0 : force[i];
        ASSERT_EQ(std::memcmp(&f[i], &expected, sizeof(double)), 0)
            << gearIsaName(isa) << ", combination " << combination << ", force " << i;
      }
      std::vector<std::vector<double>> out(s.r.begin(), s.r.end());
      for (const auto* v : {&r, &cv, &cr, &pv}) out.push_back(*v);
      std::vector<std::vector<double>>& ref = reference[combination & 7];
      if (ref.empty()) {
        ref = out;
        continue;
      }
      for (std::size_t a = 0; a < out.size(); ++a)
        EXPECT_EQ(std::memcmp(out[a].data(), ref[a].data(), n * sizeof(double)), 0)
            << gearIsaName(isa) << " differs from baseline (no zeroing) in output " << a
            << ", combination " << combination;
    }
  }
}

}  // namespace
}  // namespace shakebox
