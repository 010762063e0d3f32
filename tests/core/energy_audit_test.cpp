// The energy audit: the dissipation a contact reports is the mechanical
// energy the pair loses, and in a shaken box the walls' work, the
// dissipation and the change of energy balance.
#include <gtest/gtest.h>

#include <cmath>

#include "core/config.h"
#include "core/run.h"
#include "core/simulation.h"
#include "test_systems.h"

namespace shakebox {
namespace {

using testing::Body;
using testing::makeSystem;

double mechanical(const Energies& e) {
  return e.kinetic_translational_erg + e.kinetic_rotational_erg + e.potential_gravitational_erg +
         e.potential_elastic_erg;
}

SimulationOptions freeSpace(bool clamp) {
  SimulationOptions o;
  o.law.clamp_normal = clamp;
  o.g_cm_per_s2 = 0.0;
  o.dt_s = 5e-6;
  return o;
}

// Runs two disks through one collision and returns (energy lost, audit).
std::pair<double, EnergyAudit> collide(const std::vector<Body>& bodies,
                                       const SimulationOptions& o) {
  Simulation sim(makeSystem(bodies), o);
  const double before = mechanical(sim.energies());
  for (int k = 0; k < static_cast<int>(0.1 / o.dt_s); ++k) sim.step();
  EXPECT_EQ(sim.energies().potential_elastic_erg, 0.0) << "the collision is over";
  return {before - mechanical(sim.energies()), sim.audit()};
}

TEST(EnergyAudit, HeadOnCollisionDissipatesWhatTheNormalDampingReports) {
  for (bool clamp : {false, true}) {
    const auto [lost, audit] =
        collide({{-1.05, 0, 60, 0, 0, 1.0}, {1.05, 0, -60, 0, 0, 1.0}}, freeSpace(clamp));
    EXPECT_GT(lost, 0.1 * 2 * 0.5 * 2 * M_PI * 3600) << "γ_N takes a good part";
    EXPECT_NEAR(audit.dissipated_normal_erg, lost, 1e-6 * lost) << "clamp " << clamp;
    EXPECT_EQ(audit.dissipated_shear_erg, 0.0);
    EXPECT_EQ(audit.wall_work_erg, 0.0);
  }
}

TEST(EnergyAudit, ObliqueCollisionWithSpinSplitsNormalAndShearLosses) {
  const auto [lost, audit] =
      collide({{-1.0, 0.4, 80, 0, 30, 1.0}, {1.0, -0.4, -40, 0, -10, 1.2}}, freeSpace(false));
  EXPECT_GT(audit.dissipated_shear_erg, 1e-3 * lost) << "the shear part is there";
  EXPECT_NEAR(audit.dissipated_normal_erg + audit.dissipated_shear_erg, lost, 1e-6 * lost);
}

TEST(EnergyAudit, AFixedWallDoesNoWorkAndTheQuadratureConvergesAtSecondOrder) {
  // A spinning grain bouncing on a wall particle of infinite mass at rest.
  // The force has kinks where the contact closes and opens, so the
  // trapezoidal sum of the dissipation is second-order accurate, not exact.
  double error[2];
  for (int k = 0; k < 2; ++k) {
    SimulationOptions o = freeSpace(false);
    o.dt_s = k == 0 ? 5e-6 : 2.5e-6;
    const auto [lost, audit] =
        collide({{0, 2.05, 0, -50, 5, 1.0}, {0, 0, 0, 0, 0, 1.0, true, -1.0}}, o);
    EXPECT_EQ(audit.wall_work_erg, 0.0);
    EXPECT_GT(audit.dissipated_shear_erg, 1e-4 * lost) << "the spin slips on the wall";
    error[k] = std::fabs(audit.dissipated_erg() - lost) / lost;
  }
  std::printf("relative audit error %.3g at dt = 5e-6 s, %.3g at 2.5e-6 s\n", error[0], error[1]);
  EXPECT_LT(error[0], 1e-5);
  EXPECT_LT(error[1], error[0] / 3.0) << "second order";
}

// The paper's box, shrunk to run in a few seconds: 200 grains, an intruder,
// 3 Hz for 10 periods. The issue asks for 1e-3 of the work over 100 periods
// of the paper scenario (measured there: docs/running.md); here 10 periods.
TEST(EnergyAudit, ShakenBoxBalancesWorkDissipationAndEnergy) {
  RunRequest r;
  r.config = parseConfig(
      "[box]\nwidth_cm = 24.0\nfrequency_hz = 3.0\n[grains]\ncount = 200\n"
      "[intruder]\nradius_cm = 2.0\n[run]\nsettle_s = 2.0\nduration_s = 3.3333333\n"
      "max_overlap_ratio = 0.9\n[output]\ncheckpoint_interval_s = 0\n",
      "audit.toml");
  r.output_path = std::string(SHAKEBOX_TEST_OUTPUT_DIR) + "/energy_audit.h5";
  const RunSummary s = runSimulation(r);
  ASSERT_TRUE(s.failure.empty()) << s.failure;
  EXPECT_GT(s.wall_work_erg, 1e4) << "the walls drive the bed";
  EXPECT_GT(s.dissipated_erg, 0.5 * s.wall_work_erg);
  EXPECT_LT(std::fabs(s.balance_error_erg), 1e-3 * s.wall_work_erg)
      << "ΔE " << s.energy_change_erg << ", work " << s.wall_work_erg << ", dissipated "
      << s.dissipated_erg;
  std::printf("10 periods at 3 Hz, 200 grains: balance error %.3g of the work\n",
              s.relativeBalanceError());
}

}  // namespace
}  // namespace shakebox
