// Binary collisions in the full engine against the analytic solution of the
// linear spring–dashpot (../shared/VALIDATION.md), and the conservation laws
// of free collisions.
#include <gtest/gtest.h>

#include <cmath>

#include "core/simulation.h"
#include "test_systems.h"

namespace shakebox {
namespace {

using testing::makeSystem;

struct Measured {
  double contact_time_s;
  double restitution;
};

// Head-on collision of two R = 1 paper grains approaching at v0 each; the
// contact lasts while the normal force is non-zero.
Measured headOn(bool clamp, double dt_s) {
  const double v0 = 20.0;
  System s = makeSystem({{-1.0 - 1e-3, 0, v0, 0, 0, 1.0}, {1.0 + 1e-3, 0, -v0, 0, 0, 1.0}});
  SimulationOptions o;
  o.law = ContactLaw{3.0e6, 100.0, 1.0, 0.5, clamp};
  o.g_cm_per_s2 = 0.0;
  o.dt_s = dt_s;
  Simulation sim(s, o);
  std::vector<double> f, v;
  double start = -1, end = -1;
  for (int k = 0; k < 200000 && end < 0; ++k) {
    sim.step();
    sim.contactForces(f);
    // Forces are evaluated at t_k (the predicted state of step k).
    const bool touching = f[0] != 0.0;
    const double t = sim.time_s();
    if (touching && start < 0) start = t;
    if (!touching && start >= 0) end = t;
  }
  EXPECT_GT(end, 0) << "the collision never ended";
  for (int k = 0; k < 100; ++k) sim.step();
  sim.velocities(v);
  // Each step brackets the true start and end by one Δt; take the midpoints.
  return {end - start, (v[2] - v[0]) / (2.0 * v0)};
}

double analyticUnclampedTime() {
  const double meff = M_PI, w0sq = 3.0e6 / meff, beta = 50.0;
  return M_PI / std::sqrt(w0sq - beta * beta);
}

TEST(Collision, NormalRestitutionMatchesAnalyticUnclamped) {
  const double meff = M_PI, beta = 50.0, w = std::sqrt(3.0e6 / meff - beta * beta);
  const Measured m = headOn(false, 1e-6);
  EXPECT_NEAR(m.contact_time_s, analyticUnclampedTime(), 0.005 * analyticUnclampedTime());
  const double e = std::exp(-beta * M_PI / w);
  EXPECT_NEAR(m.restitution, e, 0.005 * e);
  EXPECT_NEAR(e, 0.85, 0.01);  // VALIDATION.md's example
}

TEST(Collision, NormalRestitutionMatchesAnalyticClamped) {
  // With F_N >= 0 the contact ends when ω0² ξ + γ_N ξ̇ = 0, i.e.
  // tan ωt = −2βω / (ω0² − 2β²) (Schwager & Pöschel 2007).
  const double meff = M_PI, beta = 50.0, w0sq = 3.0e6 / meff, w = std::sqrt(w0sq - beta * beta);
  const double tc = (M_PI - std::atan(2.0 * beta * w / (w0sq - 2.0 * beta * beta))) / w;
  const double e =
      std::exp(-beta * tc) * std::fabs(w * std::cos(w * tc) - beta * std::sin(w * tc)) / w;
  const Measured m = headOn(true, 1e-6);
  EXPECT_NEAR(m.contact_time_s, tc, 0.005 * tc);
  EXPECT_NEAR(m.restitution, e, 0.005 * e);
  EXPECT_LT(tc, analyticUnclampedTime());
  EXPECT_GT(e, std::exp(-beta * M_PI / w));
}

TEST(Collision, PaperTimeStepResolvesTheContact) {
  // At Δt = 5e-5 s the contact spans ≈ 64 steps; restitution within 1%.
  const Measured m = headOn(false, 5e-5);
  EXPECT_NEAR(m.contact_time_s / 5e-5, analyticUnclampedTime() / 5e-5, 1.5);
  const double w = std::sqrt(3.0e6 / M_PI - 2500.0);
  EXPECT_NEAR(m.restitution, std::exp(-50.0 * M_PI / w), 0.01);
}

double elasticEnergyError(double dt_s) {
  System s = makeSystem({{-1.2, 0.3, 30, 0, 0, 1.0}, {1.2, 0, -30, 0, 0, 1.1}});
  SimulationOptions o;
  o.law = ContactLaw{3.0e6, 0.0, 0.0, 0.5, false};
  o.g_cm_per_s2 = 0.0;
  o.dt_s = dt_s;
  Simulation sim(s, o);
  const double e0 = sim.energies().kinetic_translational_erg;
  const auto steps = static_cast<long>(std::llround(0.02 / dt_s));
  for (long k = 0; k < steps; ++k) sim.step();
  const Energies after = sim.energies();
  EXPECT_EQ(after.potential_elastic_erg, 0.0) << "still in contact";
  return std::fabs(after.kinetic_translational_erg - e0) / e0;
}

TEST(Collision, ElasticCollisionConservesEnergyAndConverges) {
  // The force switches on with a kink at first touch, which limits the
  // order of any multistep scheme; measured here rather than assumed.
  const double e1 = elasticEnergyError(2e-5), e2 = elasticEnergyError(1e-5),
               e3 = elasticEnergyError(5e-6);
  std::printf("elastic collision, relative energy error: %.3g, %.3g, %.3g (orders %.2f, %.2f)\n",
              e1, e2, e3, std::log2(e1 / e2), std::log2(e2 / e3));
  EXPECT_LT(e1, 1e-3);
  EXPECT_LT(e3, e2);
  EXPECT_LT(e2, e1);
  EXPECT_GT(std::log2(e1 / e3) / 2.0, 1.0);
}

TEST(Collision, ObliqueCollisionWithSpinConservesAngularMomentum) {
  System s = makeSystem({{-1.1, 0.4, 40, 0, 25, 1.0}, {1.1, -0.3, -35, 5, -10, 1.1}});
  SimulationOptions o;
  o.law = ContactLaw{3.0e6, 100.0, 30.0, 0.5, false};
  o.g_cm_per_s2 = 0.0;
  o.dt_s = 2e-6;
  Simulation sim(s, o);
  auto angularMomentum = [&] {
    std::vector<double> x, v, w;
    sim.positions(x);
    sim.velocities(v);
    sim.spins(w);
    double L = 0;
    for (std::size_t p = 0; p < 2; ++p) {
      const double m = s.mass_g[p], I = 1.0 / s.inv_inertia_per_g_cm2[p];
      L += m * (x[2 * p] * v[2 * p + 1] - x[2 * p + 1] * v[2 * p]) + I * w[p];
    }
    return L;
  };
  auto energy = [&] {
    const Energies e = sim.energies();
    return e.kinetic_translational_erg + e.kinetic_rotational_erg + e.potential_elastic_erg;
  };
  // The lever arm of the contact point is R − ξ/2, not R, so the contact
  // changes L by exactly −∫ ξ F_S dt; a wrong torque sign would change it by
  // order ∫ R F_S dt instead. Integrate both along the run.
  const double L0 = angularMomentum(), E0 = energy();
  double predicted = 0.0, lever = 0.0, max_energy = E0;
  std::vector<double> x, v, w;
  for (int k = 0; k < 5000; ++k) {
    sim.positions(x);
    sim.velocities(v);
    sim.spins(w);
    const ContactForce f = contactForce(o.law, {x[0], x[1], v[0], v[1], w[0], 1.0},
                                        {x[2], x[3], v[2], v[3], w[1], 1.1},
                                        1.0 / (s.inv_mass_per_g[0] + s.inv_mass_per_g[1]));
    predicted -= f.overlap_cm * f.shear_dyn * o.dt_s;
    lever += 1.0 * std::fabs(f.shear_dyn) * o.dt_s;
    sim.step();
    max_energy = std::max(max_energy, energy());
  }
  const double change = angularMomentum() - L0;
  std::printf("ΔL = %.4g, predicted −∫ξF_S dt = %.4g, ∫R|F_S| dt = %.4g (g cm²/s)\n", change,
              predicted, lever);
  EXPECT_GT(std::fabs(predicted), 0.0);
  EXPECT_NEAR(change, predicted, 0.05 * std::fabs(predicted));
  EXPECT_LT(std::fabs(change), 0.1 * lever);
  // Dissipative contacts never create energy.
  EXPECT_LE(max_energy, E0 * (1.0 + 1e-9));
  EXPECT_LT(energy(), E0);
}

TEST(Collision, DiskOnFixedFloorEndsRollingAtTwoThirds) {
  // A disk sliding on a fixed floor ends rolling at 2v0/3 whatever γ_S and μ
  // (angular momentum about the contact point is conserved). The floor is one
  // wall particle so large (R = 1e6 cm) that it is flat over the path (a 1e4 cm one
  // already adds 0.1 cm/s by rolling downhill).
  const double v0 = 30.0, big = 1.0e6;
  const double sag = 2.0 * M_PI * 981.0 / 3.0e6;  // static overlap m g / Y
  System s = makeSystem({{0.0, 1.0 - sag, v0, 0, 0, 1.0}, {0.0, -big, 0, 0, 0, big, true, -1.0}});
  SimulationOptions o;
  o.law = ContactLaw{3.0e6, 100.0, 20.0, 0.5, false};
  o.g_cm_per_s2 = 981.0;
  o.dt_s = 2e-5;
  Simulation sim(s, o);
  for (int k = 0; k < 20000; ++k) sim.step();  // 0.4 s; the slip dies within ~0.2 s
  std::vector<double> v, w;
  sim.velocities(v);
  sim.spins(w);
  EXPECT_NEAR(v[0], 2.0 * v0 / 3.0, 1e-3 * v0);
  EXPECT_NEAR(v[1], 0.0, 1e-3 * v0);
  // Rolling without slip: Ω R = −v (clockwise for motion in +x).
  EXPECT_NEAR(w[0] * 1.0, -v[0], 1e-3 * v0);
}

}  // namespace
}  // namespace shakebox
