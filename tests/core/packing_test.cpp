// Static packings (../shared/VALIDATION.md): the stack of disks carries k·m g
// at its k-th contact, and a settled bed rests with its whole weight on the
// walls and no shear force on them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "core/config.h"
#include "core/contact.h"
#include "core/packing.h"
#include "core/run.h"
#include "test_systems.h"
#include "traj/reader.h"

namespace shakebox {
namespace {

TEST(Packing, StackOfDisksCarriesWeightAbove) {
  const int n = 10;
  const double m = 2.0 * M_PI, g = 981.0, Y = 3.0e6, big = 1.0e6;
  std::vector<testing::Body> bodies;
  for (int k = 0; k < n; ++k) bodies.push_back({0.0, 1.0 + 2.0 * k, 0, 0, 0, 1.0});
  // A flat floor: one fixed wall disk of radius 1e6 cm touching y = 0.
  bodies.push_back({0.0, -big, 0, 0, 0, big, true, -1.0});
  const System s = testing::makeSystem(bodies);
  SimulationOptions o;
  o.law = ContactLaw{Y, 100.0, 1.0, 0.5, false};
  o.g_cm_per_s2 = g;
  o.dt_s = 5e-5;
  Simulation sim(s, o);
  // The stack's slowest mode decays over seconds under γ_N alone; a drag
  // (which leaves the equilibrium unchanged) brings it to rest, then the
  // paper's law alone for a last 0.2 s.
  sim.setDrag(30.0);
  for (int k = 0; k < 60000; ++k) sim.step();
  sim.setDrag(0.0);
  for (int k = 0; k < 4000; ++k) sim.step();
  std::vector<double> xy;
  sim.positions(xy);
  // Contact k from the top (k = 1 between the two top disks) carries k m g.
  for (int k = 1; k < n; ++k) {
    const int upper = n - k, lower = n - k - 1;
    const double overlap = 2.0 - (xy[2 * upper + 1] - xy[2 * lower + 1]);
    EXPECT_NEAR(overlap, k * m * g / Y, 1e-4 * k * m * g / Y) << "contact " << k;
  }
  const double bottom = 1.0 - xy[1];  // against the flat floor at y = 0
  EXPECT_NEAR(bottom, n * m * g / Y, 1e-4 * n * m * g / Y);
}

class SettledBed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Config c;
    c.grains.count = 150;
    c.box.width_cm = 20.0;
    c.run.settle_s = 10.0;
    c.run.duration_s = 0.0;
    c.output.forces = true;
    // Box at rest: frame 0 is the settled state itself (with a drive, the
    // walls of frame 0 already move up at 2πfA, the start of the shaking).
    c.box.amplitude_cm = 0.0;
    // One file per process: ctest runs these tests in parallel processes,
    // each of which makes the bed.
    path_ = std::string(SHAKEBOX_TEST_OUTPUT_DIR) + "/settled_bed-" + std::to_string(::getpid()) +
            ".h5";
    RunRequest request;
    request.config = c;
    request.output_path = path_;
    summary_ = runSimulation(request);
    config_ = c;
  }
  static std::string path_;
  static RunSummary summary_;
  static Config config_;
};
std::string SettledBed::path_;
RunSummary SettledBed::summary_;
Config SettledBed::config_;

TEST_F(SettledBed, ComesToRest) {
  EXPECT_TRUE(summary_.failure.empty()) << summary_.failure;
  EXPECT_TRUE(summary_.settled);
  EXPECT_LT(summary_.settle_ke_per_grain_erg, config_.run.settle_ke_per_grain_erg);
  EXPECT_EQ(summary_.frames, 1u);
}

TEST_F(SettledBed, OverlapsAreSmall) {
  traj::Reader r(path_);
  std::vector<double> xy;
  r.position_cm(0, xy);
  const auto& R = r.radius_cm();
  double worst = 0;
  for (std::size_t i = 0; i < R.size(); ++i)
    for (std::size_t j = i + 1; j < R.size(); ++j) {
      const double d = std::hypot(xy[2 * i] - xy[2 * j], xy[2 * i + 1] - xy[2 * j + 1]);
      worst = std::max(worst, (R[i] + R[j] - d) / std::min(R[i], R[j]));
    }
  // A bed ~12 grains deep: the bottom contacts carry ~12 m g, ξ/R ≈ 3%.
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(worst, 0.08);
}

TEST_F(SettledBed, WallsCarryTheWholeWeight) {
  traj::Reader r(path_);
  std::vector<double> xy, f;
  r.position_cm(0, xy);
  r.force_dyn(0, f);
  const auto& species = r.species();
  const auto& mass = r.mass_g();
  double weight = 0, floor_fy = 0, side_fy = 0;
  for (std::size_t p = 0; p < species.size(); ++p) {
    if (species[p] != 2) {
      weight += mass[p] * config_.gravity.g_cm_per_s2;
      continue;
    }
    // Floor particles sit at y = −wall_radius; side walls above them.
    if (xy[2 * p + 1] < 0.0) {
      floor_fy += f[2 * p + 1];
    } else {
      side_fy += f[2 * p + 1];
    }
  }
  // The grains push down: the walls feel −M g in total.
  EXPECT_NEAR(-(floor_fy + side_fy), weight, 1e-3 * weight);
  // Walls made of disks have pockets whose normal forces point partly
  // upward, so the side walls carry some weight through geometry alone
  // (measured: a few to ~15 % in this 20 cm box, depending on the packing).
  std::printf("side walls carry %.2f%% of the weight (floor %.2f%%)\n", -100 * side_fy / weight,
              -100 * floor_fy / weight);
}

TEST_F(SettledBed, WallsCarryNoShearAtRest) {
  // VALIDATION.md: at rest the side walls carry no weight through friction,
  // since the shear force is viscous. Recompute every grain–wall contact of
  // the saved state and sum its shear force.
  traj::Reader r(path_);
  std::vector<double> xy, v, w;
  r.position_cm(0, xy);
  r.velocity_cm_per_s(0, v);
  r.omega_rad_per_s(0, w);
  const auto& R = r.radius_cm();
  const auto& species = r.species();
  const auto& mass = r.mass_g();
  const ContactLaw law{config_.contact.stiffness_g_per_s2, config_.contact.gamma_n_per_s,
                       config_.contact.gamma_s_per_s, config_.contact.mu, false};
  double weight = 0, shear = 0, normal = 0;
  for (std::size_t i = 0; i < R.size(); ++i) {
    if (species[i] == 2) continue;
    weight += mass[i] * config_.gravity.g_cm_per_s2;
    for (std::size_t j = 0; j < R.size(); ++j) {
      if (species[j] != 2) continue;
      const ContactForce f =
          contactForce(law, {xy[2 * i], xy[2 * i + 1], v[2 * i], v[2 * i + 1], w[i], R[i]},
                       {xy[2 * j], xy[2 * j + 1], v[2 * j], v[2 * j + 1], 0.0, R[j]},
                       mass[i] * mass[j] / (mass[i] + mass[j]));
      shear += std::fabs(f.shear_dyn);
      normal += std::fabs(f.normal_dyn);
    }
  }
  EXPECT_GT(normal, 0.5 * weight);
  EXPECT_LT(shear, 1e-4 * weight);
}

}  // namespace
}  // namespace shakebox
