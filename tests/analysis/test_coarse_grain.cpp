#include "analysis/coarse_grain.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/cg_kernel.h"
#include "analysis/error.h"
#include "tests/analysis/synthetic.h"

namespace shakebox::analysis {
namespace {

using Eigen::Matrix2d;
using Eigen::Vector2d;

// A grid of one cell centred at (x, y): the fields at that point.
CgGrid pointGrid(double x, double y) {
  return makeGrid(x - 0.05, x + 0.05, y - 0.05, y + 0.05, 0.1);
}

// Lucy kernel of support c.
CgKernel lucyWithSupport(double c_cm) {
  return CgKernel(KernelShape::Lucy, c_cm / std::sqrt(56.0 / 5.0));
}

// The Gaussian's prefactor: cut at 3w, normalised over that disk.
double gaussianNorm(double w) {
  return 1.0 / (2.0 * M_PI * w * w * (1.0 - std::exp(-4.5)));
}

// ∫ over a grid's cells of f(cell) · cell area.
template <typename T, typename F>
T integrate(const CgGrid& g, const std::vector<T>& values, F&& pick) {
  T sum = pick(values[0]) * 0.0;
  for (std::size_t c = 0; c < g.cells(); ++c) sum += pick(values[c]);
  return sum * (g.cell_cm * g.cell_cm);
}

TEST(CgKernel, RadialIntegralIsOne) {
  // ∫₀^c φ(r) 2πr dr by Simpson's rule on r, where both kernels are smooth.
  for (KernelShape shape : {KernelShape::Gaussian, KernelShape::Lucy})
    for (double w : {0.4, 1.0, 2.7}) {
      const CgKernel k(shape, w);
      const int n = 20000;
      const double h = k.cutoff_cm() / n;
      double sum = 0.0;
      for (int i = 0; i <= n; ++i) {
        const double r = i * h;
        // Just inside the cut: the Gaussian's value up to it.
        const double value =
            k(std::min(r, k.cutoff_cm() * (1 - 1e-15)) * std::min(r, k.cutoff_cm() * (1 - 1e-15)));
        const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
        sum += weight * value * 2.0 * M_PI * r;
      }
      EXPECT_NEAR(sum * h / 3.0, 1.0, 1e-10) << kernelShapeName(shape) << " w = " << w;
    }
}

TEST(CgKernel, WidthIsTheStandardDeviationPerAxisForBothShapes) {
  // ⟨x²⟩ = ½ ∫ r² φ dA = w² for the Lucy kernel; the Gaussian's cut at 3w
  // takes 5 % of its variance away: [1 − 5.5 e^{−4.5}] / [1 − e^{−4.5}].
  for (KernelShape shape : {KernelShape::Gaussian, KernelShape::Lucy}) {
    const CgKernel k(shape, 1.0);
    const int n = 20000;
    const double h = k.cutoff_cm() / n;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = (i + 0.5) * h;
      sum += k(r * r) * M_PI * r * r * r * h;
    }
    EXPECT_NEAR(sum, shape == KernelShape::Lucy ? 1.0 : 0.94945, 1e-5) << kernelShapeName(shape);
  }
  EXPECT_NEAR(CgKernel(KernelShape::Lucy, 1.0).cutoff_cm(), 3.3466, 1e-4);
  EXPECT_DOUBLE_EQ(CgKernel(KernelShape::Gaussian, 1.5).cutoff_cm(), 4.5);
}

TEST(CgKernel, LineIntegralMatchesQuadratureOfPointValues) {
  testing::Noise noise(7);
  for (KernelShape shape : {KernelShape::Gaussian, KernelShape::Lucy}) {
    const CgKernel k(shape, 0.9);
    for (int trial = 0; trial < 40; ++trial) {
      const double px = 3.0 * noise.next(), py = 3.0 * noise.next();
      const double bx = 2.5 * noise.next(), by = 2.5 * noise.next();
      // Midpoint rule along the segment: the Gaussian's jump at its cut
      // limits it to ~1e-7 of φ(0) at this many points.
      const int n = 200000;
      double sum = 0.0;
      for (int i = 0; i < n; ++i) {
        const double s = (i + 0.5) / n;
        const double dx = px - s * bx, dy = py - s * by;
        sum += k(dx * dx + dy * dy);
      }
      EXPECT_NEAR(k.lineIntegral(px, py, bx, by), sum / n, 1e-6 * k(0.0))
          << kernelShapeName(shape) << " trial " << trial;
      // The same segment from its other end.
      EXPECT_NEAR(k.lineIntegral(px - bx, py - by, -bx, -by), k.lineIntegral(px, py, bx, by),
                  1e-13 * k(0.0));
    }
    EXPECT_DOUBLE_EQ(k.lineIntegral(0.3, 0.4, 0.0, 0.0), k(0.25));
    EXPECT_EQ(k.lineIntegral(10.0, 0.0, 1.0, 0.0), 0.0);  // beyond the cut
  }
}

TEST(CgKernel, RefusesBadWidthAndNames) {
  EXPECT_THROW(CgKernel(KernelShape::Gaussian, 0.0), Error);
  EXPECT_THROW(CgKernel(KernelShape::Lucy, NAN), Error);
  EXPECT_EQ(parseKernelShape("gauss"), KernelShape::Gaussian);
  EXPECT_EQ(parseKernelShape("lucy"), KernelShape::Lucy);
  try {
    parseKernelShape("tophat");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gauss, lucy"), std::string::npos);
  }
}

// Particle i at (1, 0), j at (−1, 0), a normal force of 100 dyn pushing i
// along +x: f bᵀ = (100, 0)ᵀ (2, 0) = [[200, 0], [0, 0]] dyn cm.
struct Pair {
  CgParticles particles;
  std::vector<CgContact> contacts;
  Pair() {
    particles.add(1.0, 0.0, 0.0, 0.0, 2.0);
    particles.add(-1.0, 0.0, 0.0, 0.0, 2.0);
    contacts.push_back({0, 1, 100.0, 0.0, 2.0, 0.0});
  }
};

TEST(CoarseGrain, SinglePairStressAtPointsByHand) {
  const Pair pair;
  // Gaussian w = 1 (cut at 3): at the midpoint the segment t ∈ [−1, 1]:
  // ∫₀¹ φ ds = A √(2π) erf(1/√2) / 2; one cm above it, times e^{−1/2}.
  const CgKernel gauss(KernelShape::Gaussian, 1.0);
  const double on_line =
      gaussianNorm(1.0) * std::sqrt(2.0 * M_PI) * std::erf(1.0 / std::sqrt(2.0)) / 2.0;
  for (auto [y, factor] : {std::pair{0.0, 1.0}, std::pair{1.0, std::exp(-0.5)}}) {
    const CgSums s = coarseGrain(pair.particles, pair.contacts, pointGrid(0.0, y), gauss);
    const Matrix2d sigma = s.contact_stress_dyn_per_cm[0];
    EXPECT_NEAR(sigma(0, 0), 200.0 * on_line * factor, 1e-12);
    EXPECT_EQ(sigma(0, 1), 0.0);
    EXPECT_EQ(sigma(1, 0), 0.0);
    EXPECT_EQ(sigma(1, 1), 0.0);
    // Both at rest: no kinetic stress; density 2 m φ(√(1 + y²)).
    EXPECT_TRUE(s.kinetic_stress_dyn_per_cm[0].isZero(0.0));
    EXPECT_NEAR(s.density_g_per_cm2[0], 2.0 * 2.0 * gauss(1.0 + y * y), 1e-15);
  }
  // Lucy of support 2 at the midpoint: (5/4π) ∫_{−1}^{1} (1 − 6t²/4 + 8|t|³/8
  // − 3t⁴/16) dt / 2 = (5/4π) · 1.425 / 2.
  const CgSums lucy =
      coarseGrain(pair.particles, pair.contacts, pointGrid(0.0, 0.0), lucyWithSupport(2.0));
  EXPECT_NEAR(lucy.contact_stress_dyn_per_cm[0](0, 0), 200.0 * 5.0 / (4.0 * M_PI) * 1.425 / 2.0,
              1e-12);
  // Beyond the support (2 cm from the line): nothing.
  const CgSums far =
      coarseGrain(pair.particles, pair.contacts, pointGrid(0.0, 2.01), lucyWithSupport(2.0));
  EXPECT_EQ(far.contact_stress_dyn_per_cm[0](0, 0), 0.0);
}

// Equal disks at the corners of a triangle of side 2: A (0, 0), B (2, 0),
// C (1, √3), pushed apart by normal forces 30 (AB), 20 (BC) and 10 (CA) dyn,
// and a shear force F_S = 4 dyn on AB. Hand sums of f bᵀ (dyn cm):
//   AB: n = (A − B)/2 = (−1, 0), t = (0, −1), f on A = 30 n + 4 t = (−30, −4),
//       b = (−2, 0): [[60, 0], [8, 0]]
//   BC: n = (1, −√3)/2, f = 20 n, b = 2n: 40 n nᵀ = [[10, −10√3], [−10√3, 30]]
//   CA: n = (1, √3)/2,  f = 10 n, b = 2n: 20 n nᵀ = [[5, 5√3], [5√3, 15]]
//   sum [[75, −5√3], [8 − 5√3, 45]]
struct Triangle {
  CgParticles particles;
  std::vector<CgContact> contacts;
  Matrix2d hand_sum;
  Triangle() {
    const double r3 = std::sqrt(3.0);
    particles.add(0.0, 0.0, 0.0, 0.0, 1.0);  // A
    particles.add(2.0, 0.0, 0.0, 0.0, 1.0);  // B
    particles.add(1.0, r3, 0.0, 0.0, 1.0);   // C
    contacts.push_back({0, 1, -30.0, -4.0, -2.0, 0.0});
    contacts.push_back({1, 2, 10.0, -10.0 * r3, 1.0, -r3});
    contacts.push_back({2, 0, 5.0, 5.0 * r3, 1.0, r3});
    hand_sum << 75.0, -5.0 * r3, 8.0 - 5.0 * r3, 45.0;
  }
};

TEST(CoarseGrain, ThreeParticlesStressAtCentroidByHand) {
  const Triangle tri;
  // The centroid is 1/√3 from each side, at the middle of each: every
  // contact has the same weight λ = A e^{−1/6} √(2π) erf(1/√2) / 2 there
  // (Gaussian w = 1, the chord inside the cut longer than the sides).
  const CgKernel gauss(KernelShape::Gaussian, 1.0);
  const double lambda = gaussianNorm(1.0) * std::exp(-1.0 / 6.0) * std::sqrt(2.0 * M_PI) *
                        std::erf(1.0 / std::sqrt(2.0)) / 2.0;
  const CgSums s =
      coarseGrain(tri.particles, tri.contacts, pointGrid(1.0, 1.0 / std::sqrt(3.0)), gauss);
  EXPECT_TRUE(s.contact_stress_dyn_per_cm[0].isApprox(lambda * tri.hand_sum, 1e-13))
      << s.contact_stress_dyn_per_cm[0] << "\nvs\n"
      << lambda * tri.hand_sum;
}

TEST(CoarseGrain, StressIntegratesToTheSumOfForceTimesBranch) {
  // ∫ σᶜ dA = Σ f bᵀ (∫ φ = 1 along every line) on a grid that holds every
  // support, to the accuracy of the cells' midpoint rule. The Lucy kernel is
  // C² and vanishes at its edge: 1e-6 on cells of w/4. The Gaussian jumps by
  // e^{−4.5} of its peak at its cut, which the cells resolve only to a cell:
  // an error of first order in the cell, 4e-4 of the largest entry on cells
  // of w/4 (measured), halved on cells of w/8.
  const Triangle tri;
  auto error = [&](KernelShape shape, double cell) {
    const CgKernel k(shape, 0.8);
    const double reach = k.cutoff_cm() + 0.5;
    const CgGrid g = makeGrid(-reach, 2.0 + reach, -reach, std::sqrt(3.0) + reach, cell);
    const CgSums s = coarseGrain(tri.particles, tri.contacts, g, k);
    const Matrix2d total =
        integrate(g, s.contact_stress_dyn_per_cm, [](const Matrix2d& m) { return m; });
    return (total - tri.hand_sum).cwiseAbs().maxCoeff() / 75.0;
  };
  EXPECT_LT(error(KernelShape::Lucy, 0.2), 1e-6);
  const double coarse = error(KernelShape::Gaussian, 0.2), fine = error(KernelShape::Gaussian, 0.1);
  EXPECT_LT(coarse, 6e-4);
  EXPECT_LT(fine, 0.7 * coarse);
}

TEST(CoarseGrain, FabricOfSquareLatticeIsIsotropic) {
  // 9 × 9 disks 2 cm apart, each touching its four neighbours.
  CgParticles p;
  std::vector<CgContact> contacts;
  const int n = 9;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.add(2.0 * i, 2.0 * j, 0.0, 0.0, 1.0);
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * n + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (i + 1 < n) contacts.push_back({at(i + 1, j), at(i, j), 10.0, 0.0, 2.0, 0.0});
      if (j + 1 < n) contacts.push_back({at(i, j + 1), at(i, j), 0.0, 10.0, 0.0, 2.0});
    }
  for (KernelShape shape : {KernelShape::Gaussian, KernelShape::Lucy}) {
    const CgKernel k(shape, 1.5);
    // How closely a kernel of 1.5 cm smooths the lattice's 2 cm period away
    // (measured): the Lucy kernel to 2e-4 of the mean, the Gaussian, whose
    // cut at 3w is a jump, to 1e-2.
    const double smooth = shape == KernelShape::Lucy ? 5e-4 : 2e-2;
    // At the centre, and at an interior point off the symmetry axes where
    // every particle in reach has its four contacts: the fabric is exactly
    // isotropic at both.
    for (auto [x, y] : {std::pair{8.0, 8.0}, std::pair{7.3, 9.1}}) {
      const CgFields f = deriveFields(coarseGrain(p, contacts, pointGrid(x, y), k), 0.0);
      EXPECT_NEAR(f.fabric[0](0, 0), 0.5, 1e-12);
      EXPECT_NEAR(f.fabric[0](1, 1), 0.5, 1e-12);
      EXPECT_NEAR(f.fabric[0](0, 1), 0.0, 1e-12);
      EXPECT_NEAR(f.fabric_anisotropy[0], 0.0, 1e-12);
      // Four contact ends per particle, one particle per 4 cm²; an isotropic
      // compression of pressure 10 dyn · 2 cm / 4 cm² = 5 dyn/cm.
      EXPECT_NEAR(f.contact_density_per_cm2[0], 1.0, smooth);
      EXPECT_NEAR(f.pressure_dyn_per_cm[0], 5.0, 5.0 * smooth);
      EXPECT_NEAR(f.shear_stress_dyn_per_cm[0], 0.0, 5.0 * smooth);
    }
  }
}

TEST(CoarseGrain, FabricOfColumnIsUniaxial) {
  // Ten disks stacked, each resting on the one below; the bottom one on the
  // floor (a boundary contact whose point is 1 cm below its centre).
  CgParticles p;
  std::vector<CgContact> contacts;
  for (int k = 0; k < 10; ++k) p.add(0.0, 1.0 + 2.0 * k, 0.0, 0.0, 1.0);
  contacts.push_back({0, kCgBoundary, 0.0, 10.0, 0.0, 1.0});
  for (std::uint32_t k = 1; k < 10; ++k) contacts.push_back({k, k - 1, 0.0, 10.0 - k, 0.0, 2.0});
  const CgFields f = deriveFields(
      coarseGrain(p, contacts, makeGrid(-3, 3, 0, 20, 1.0), CgKernel(KernelShape::Lucy, 1.0)), 0.0);
  for (std::size_t c = 0; c < f.grid.cells(); ++c) {
    if (f.contact_density_per_cm2[c] == 0.0) continue;
    EXPECT_NEAR(f.fabric[c](0, 0), 0.0, 1e-15);
    EXPECT_NEAR(f.fabric[c](1, 1), 1.0, 1e-15);
    EXPECT_NEAR(f.fabric_anisotropy[c], 1.0, 1e-12);
    // Compression along y only: σ₁ = σ_yy along the vertical axis, σ₂ = 0.
    if (f.stress_dyn_per_cm[c](1, 1) > 1e-6) {
      EXPECT_NEAR(std::fabs(f.principal_angle_rad[c]), 0.5 * M_PI, 1e-12);
      EXPECT_NEAR(f.principal_stress_dyn_per_cm[c](1), 0.0, 1e-12);
    }
  }
}

TEST(CoarseGrain, ColumnUnderGravityCarriesTheWeightAboveToTheFloor) {
  // The column of FabricOfColumnIsUniaxial in static balance: each disk of
  // mass m weighs m g, and the contact below disk k carries (10 − k) m g; the
  // floor carries 10 m g. With a Lucy kernel of support 0.4 cm, σ_yy summed
  // across the width at a height 0.5 cm or more from any centre and from the
  // floor's contact point is exactly the weight above it (∂_y σ_yy = −ρ g).
  const double m = 2.0, g = 981.0;
  CgParticles p;
  std::vector<CgContact> contacts;
  for (int k = 0; k < 10; ++k) p.add(0.0, 1.0 + 2.0 * k, 0.0, 0.0, m);
  contacts.push_back({0, kCgBoundary, 0.0, 10.0 * m * g, 0.0, 1.0});
  for (std::uint32_t k = 1; k < 10; ++k)
    contacts.push_back({k, k - 1, 0.0, (10.0 - k) * m * g, 0.0, 2.0});
  const CgKernel k = lucyWithSupport(0.4);
  for (int above = 0; above <= 10; ++above) {
    // Height 0.5 (between the floor point and disk 0), then 2, 4, ... 18 (between disks).
    const double y = above == 0 ? 0.5 : 2.0 * above;
    const CgGrid row = makeGrid(-1.0, 1.0, y - 0.005, y + 0.005, 0.01);
    const CgSums s = coarseGrain(p, contacts, row, k);
    double across = 0.0;
    for (std::size_t c = 0; c < row.cells(); ++c) across += s.contact_stress_dyn_per_cm[c](1, 1);
    across *= row.cell_cm;
    const double weight_above = (above == 0 ? 10.0 : 10.0 - above) * m * g;
    EXPECT_NEAR(across, weight_above, 1e-6 * 10.0 * m * g) << "at y = " << y;
  }
}

TEST(CoarseGrain, MomentumIntegratesToSumOfMomenta) {
  // Random grains in a 20 × 10 cm box; a grid that holds every support.
  testing::Noise noise(11);
  CgParticles p;
  Vector2d total = Vector2d::Zero();
  double mass = 0.0;
  for (int i = 0; i < 60; ++i) {
    const double m = 1.0 + 0.5 * noise.next();
    p.add(10.0 + 10.0 * noise.next(), 5.0 + 5.0 * noise.next(), 30.0 * noise.next(),
          30.0 * noise.next(), m);
    total += m * Vector2d(p.vx_cm_per_s.back(), p.vy_cm_per_s.back());
    mass += m;
  }
  for (KernelShape shape : {KernelShape::Gaussian, KernelShape::Lucy}) {
    const CgKernel k(shape, 1.0);
    const double reach = k.cutoff_cm() + 1.0;
    const CgGrid g = makeGrid(-reach, 20.0 + reach, -reach, 10.0 + reach, 0.25);
    const CgSums s = coarseGrain(p, {}, g, k);
    const Vector2d integral =
        integrate(g, s.momentum_g_per_cm_s, [](const Vector2d& v) { return v; });
    const double rho_integral = integrate(g, s.density_g_per_cm2, [](double v) { return v; });
    // Midpoint rule, cells of w/4: see MassIntegral below for the tolerance.
    const double tolerance = shape == KernelShape::Gaussian ? 5e-4 : 1e-6;
    EXPECT_LT((integral - total).norm(), tolerance * mass * 30.0) << kernelShapeName(shape);
    EXPECT_NEAR(rho_integral, mass, tolerance * mass) << kernelShapeName(shape);
  }
  // A kernel far wider than the box: the velocity field is the centre of
  // mass's everywhere (φ differs across the box by 1e-8 of itself).
  const CgKernel wide(KernelShape::Gaussian, 1e5);
  const CgFields f = deriveFields(coarseGrain(p, {}, makeGrid(0, 20, 0, 10, 5.0), wide), 0.0);
  for (std::size_t c = 0; c < f.grid.cells(); ++c)
    EXPECT_LT((f.velocity_cm_per_s[c] - total / mass).norm(), 1e-4) << c;
}

TEST(CoarseGrain, KineticStressAndTemperatureByHand) {
  // Masses 1 and 3 moving at (4, 0) and (0, 0) under a kernel far wider than
  // their distance: V = (1, 0); Σ m (v − V)(v − V)ᵀ = 1·9 + 3·1 = 12 along
  // xx; temperature 12 / 4 = 3 cm²/s².
  CgParticles p;
  p.add(0.0, 0.0, 4.0, 0.0, 1.0);
  p.add(0.01, 0.0, 0.0, 0.0, 3.0);
  const CgKernel wide(KernelShape::Gaussian, 1e4);
  const CgSums s = coarseGrain(p, {}, pointGrid(0.005, 0.0), wide);
  const double phi = wide(0.005 * 0.005);
  EXPECT_NEAR(s.kinetic_stress_dyn_per_cm[0](0, 0), 12.0 * phi, 1e-9 * phi);
  EXPECT_NEAR(s.kinetic_stress_dyn_per_cm[0](1, 1), 0.0, 1e-20);
  const CgFields f = deriveFields(s, 0.0);
  EXPECT_NEAR(f.temperature_cm2_per_s2[0], 3.0, 1e-9);
  EXPECT_NEAR(f.velocity_cm_per_s[0](0), 1.0, 1e-9);
}

TEST(CoarseGrain, MassIntegralOverTheBoxLosesOnlyWhatCrossesItsEdges) {
  // A loose lattice of grains of random mass in a 60 × 40 cm box. On a grid
  // holding every support the density integrates to the mass; on the box
  // alone it does too when every grain is a kernel's reach from the edges.
  // Tolerances: the cells' midpoint rule (cells of w/2) over each grain's
  // kernel. The Lucy kernel is C² and vanishes at its edge: ~1e-6. The
  // Gaussian jumps by e^{−4.5} of its peak at its cut, which the cells see
  // as a ragged edge: a few 1e-4 per grain, averaging down over many.
  testing::Noise noise(5);
  CgParticles p;
  double mass = 0.0;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 12; ++i) {
      const double m = 2.0 + noise.next();
      p.add(8.0 + 4.0 * i + 0.5 * noise.next(), 8.0 + 3.0 * j + 0.5 * noise.next(), 0.0, 0.0, m);
      mass += m;
    }
  for (KernelShape shape : {KernelShape::Gaussian, KernelShape::Lucy}) {
    const CgKernel k(shape, 1.0);
    const double tolerance = shape == KernelShape::Gaussian ? 5e-4 : 2e-6;
    const CgGrid box = makeGrid(0.0, 60.0, 0.0, 40.0, 0.5);
    const CgSums s = coarseGrain(p, {}, box, k);
    EXPECT_NEAR(integrate(box, s.density_g_per_cm2, [](double v) { return v; }), mass,
                tolerance * mass)
        << kernelShapeName(shape);
  }
  // A grain 1 cm from the floor under a kernel of 1 cm loses what lies below
  // the floor: Φ(−1) = 15.9 % for a whole Gaussian, 15.6 % for one cut at 3w
  // and renormalised (0.84395 kept, by a fine quadrature).
  CgParticles low;
  low.add(30.0, 1.0, 0.0, 0.0, 1.0);
  const CgGrid box = makeGrid(0.0, 60.0, 0.0, 40.0, 0.1);
  const double kept = integrate(
      box, coarseGrain(low, {}, box, CgKernel(KernelShape::Gaussian, 1.0)).density_g_per_cm2,
      [](double v) { return v; });
  EXPECT_NEAR(kept, 0.84395, 5e-4);
}

TEST(CoarseGrain, SumsOverFramesAverage) {
  const Pair pair;
  const CgGrid g = makeGrid(-3, 3, -3, 3, 1.0);
  const CgKernel k(KernelShape::Gaussian, 1.0);
  CgSums two = coarseGrain(pair.particles, pair.contacts, g, k);
  std::vector<CgContact> doubled = pair.contacts;
  doubled[0].fx_dyn *= 3.0;
  two += coarseGrain(pair.particles, doubled, g, k);
  EXPECT_EQ(two.frames, 2u);
  const CgFields f = deriveFields(two, 0.0);
  const CgFields one = deriveFields(coarseGrain(pair.particles, pair.contacts, g, k), 0.0);
  for (std::size_t c = 0; c < g.cells(); ++c) {
    EXPECT_NEAR(f.contact_stress_dyn_per_cm[c](0, 0), 2.0 * one.contact_stress_dyn_per_cm[c](0, 0),
                1e-12);
    EXPECT_NEAR(f.density_g_per_cm2[c], one.density_g_per_cm2[c], 1e-15);
  }
  EXPECT_THROW(two += CgSums(makeGrid(-3, 3, -3, 3, 0.5)), Error);
}

TEST(CoarseGrain, RefusesBadContactsAndGrids) {
  Pair pair;
  const CgGrid g = makeGrid(-3, 3, -3, 3, 1.0);
  const CgKernel k(KernelShape::Gaussian, 1.0);
  pair.contacts[0].j = 5;
  EXPECT_THROW(coarseGrain(pair.particles, pair.contacts, g, k), Error);
  pair.contacts[0].j = 1;
  pair.contacts[0].bx_cm = 0.0;
  EXPECT_THROW(coarseGrain(pair.particles, pair.contacts, g, k), Error);
  pair.contacts[0].bx_cm = 2.0;
  pair.particles.x_cm[0] = NAN;
  EXPECT_THROW(coarseGrain(pair.particles, pair.contacts, g, k), Error);
  EXPECT_THROW(makeGrid(0, 1, 0, 1, 0.0), Error);
  EXPECT_THROW(makeGrid(1, 1, 0, 1, 0.1), Error);
  EXPECT_THROW(deriveFields(CgSums(g), 0.1), Error);  // no frame
  const CgGrid cut = makeGrid(0, 1.05, 0, 1, 0.5);
  EXPECT_EQ(cut.nx, 3u);
  EXPECT_EQ(cut.ny, 2u);
}

TEST(CoarseGrain, PrincipalStressesAndAngle) {
  // A compression of 3 along 30° and 1 across it.
  const double a = M_PI / 6.0;
  const Vector2d e1(std::cos(a), std::sin(a)), e2(-std::sin(a), std::cos(a));
  const Matrix2d s = 3.0 * e1 * e1.transpose() + 1.0 * e2 * e2.transpose();
  const Principal p = principalOf(s);
  EXPECT_NEAR(p.values(0), 3.0, 1e-12);
  EXPECT_NEAR(p.values(1), 1.0, 1e-12);
  EXPECT_NEAR(p.angle_rad, a, 1e-12);
  const Principal q = principalOf(3.0 * e2 * e2.transpose() + 1.0 * e1 * e1.transpose());
  EXPECT_NEAR(q.angle_rad, a - M_PI / 2.0, 1e-12);  // folded into (−π/2, π/2]
}

}  // namespace
}  // namespace shakebox::analysis
