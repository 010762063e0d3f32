// Convection rolls on synthetic velocity fields with a known number of
// rolls: the stream function psi = sin(n pi x / W) sin(pi y / H) (n rolls
// between walls; vy = -dpsi/dx ~ cos(n pi x / W)) and its periodic
// counterpart (vy ~ cos(2 pi m x / W), 2m rolls), clean and with noise.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/error.h"
#include "analysis/rolls.h"

namespace shakebox::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

struct Synthetic {
  double width_cm = 120.0;
  double height_cm = 60.0;
  double cell_cm = 2.0;
  double amplitude_cm_per_s = 1.0;
  double noise_cm_per_s = 0.0;          // Gaussian, independent per cell
  std::function<double(double)> shape;  // vy(x) / amplitude
  unsigned seed = 7;
};

VelocityField field(const Synthetic& s) {
  VelocityField f;
  for (double x = 0; x <= s.width_cm + 1e-9; x += s.cell_cm) f.x_edges_cm.push_back(x);
  for (double y = 0; y <= s.height_cm + 1e-9; y += s.cell_cm) f.y_edges_cm.push_back(y);
  f.cell_cm = s.cell_cm;
  f.min_count = 5;
  const std::size_t n = f.nx() * f.ny();
  f.vx_cm_per_s.assign(n, 0.0);
  f.vy_cm_per_s.assign(n, 0.0);
  f.count.assign(n, 100);
  f.mask.assign(n, 0);
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> noise(0.0, s.noise_cm_per_s > 0 ? s.noise_cm_per_s : 1.0);
  for (std::size_t j = 0; j < f.ny(); ++j)
    for (std::size_t i = 0; i < f.nx(); ++i) {
      const double x = 0.5 * (f.x_edges_cm[i] + f.x_edges_cm[i + 1]);
      const double y = 0.5 * (f.y_edges_cm[j] + f.y_edges_cm[j + 1]);
      double vy = s.amplitude_cm_per_s * s.shape(x) * std::sin(kPi * y / s.height_cm);
      if (s.noise_cm_per_s > 0) vy += noise(rng);
      f.vy_cm_per_s[f.index(i, j)] = vy;
    }
  return f;
}

RollOptions midHeight(const Synthetic& s, bool periodic = false) {
  RollOptions o;
  o.line_y_cm = 0.5 * s.height_cm;
  o.band_cm = 0.2 * s.height_cm;
  o.periodic = periodic;
  return o;
}

Synthetic walls(int rolls, double noise) {
  Synthetic s;
  s.noise_cm_per_s = noise;
  s.shape = [=, w = s.width_cm](double x) { return std::cos(rolls * kPi * x / w); };
  return s;
}

Synthetic periodic(int pairs, double noise, double shift_cm) {
  Synthetic s;
  s.noise_cm_per_s = noise;
  s.shape = [=, w = s.width_cm](double x) {
    return std::cos(2 * pairs * kPi * (x - shift_cm) / w);
  };
  return s;
}

// n rolls, each W/n wide to within `tolerance_cm`: a cell of the 2 cm grid
// on a clean field; on a noisy one two cells, the scatter of the lobes'
// weighted centres (about 1 cm each at 0.3-0.5 A of noise per cell).
void expectRolls(const Rolls& r, std::size_t n, double width_cm, const std::string& what,
                 double tolerance_cm = 2.0) {
  EXPECT_EQ(r.count, n) << what;
  ASSERT_EQ(r.widths_cm.size(), n) << what;
  ASSERT_EQ(r.centres_cm.size(), n) << what;
  for (double w : r.widths_cm) EXPECT_NEAR(w, width_cm / double(n), tolerance_cm) << what;
  // The rolls tile the line.
  EXPECT_NEAR(r.mean_width_cm, width_cm / double(n), 1e-9) << what;
  EXPECT_EQ(r.mode_rolls, n) << what;
}

TEST(Rolls, CountsOneTwoAndFourRollsBetweenWalls) {
  for (int n : {1, 2, 4}) {
    const Synthetic s = walls(n, 0.0);
    const Rolls r = measureRolls(field(s), midHeight(s));
    expectRolls(r, static_cast<std::size_t>(n), s.width_cm, "clean, n = " + std::to_string(n));
    // The roll centres are the zeros of cos(n pi x / W): (k + 1/2) W / n.
    for (std::size_t k = 0; k < r.centres_cm.size(); ++k)
      EXPECT_NEAR(r.centres_cm[k], (static_cast<double>(k) + 0.5) * s.width_cm / n, 0.05) << n;
    EXPECT_GT(r.mode_power_fraction, 0.99);
    EXPECT_EQ(r.stderr_cm_per_s > 0.0, true);  // the rows differ by sin(pi y / H)
  }
}

TEST(Rolls, CountsThemThroughNoiseAsLargeAsThePeakFlowInOneCell) {
  // Noise of sd 0.5 A per cell: single cells cross zero at random, the
  // band's rows and the threshold keep the count.
  for (int n : {1, 2, 4})
    for (unsigned seed : {1u, 2u, 3u}) {
      Synthetic s = walls(n, 0.5);
      s.seed = seed;
      const Rolls r = measureRolls(field(s), midHeight(s));
      expectRolls(r, static_cast<std::size_t>(n), s.width_cm,
                  "noisy, n = " + std::to_string(n) + ", seed " + std::to_string(seed), 4.0);
      // The pooled standard error sees the noise: 0.5 / sqrt(6 rows).
      EXPECT_NEAR(r.stderr_cm_per_s, 0.5 / std::sqrt(6.0), 0.05);
    }
}

TEST(Rolls, WithoutTheThresholdNoiseWouldMakeRolls) {
  // The same noisy field counted with no threshold: spurious sign changes.
  Synthetic s = walls(2, 0.5);
  RollOptions o = midHeight(s);
  o.noise_sigmas = 0.0;
  o.relative_floor = 0.0;
  EXPECT_GT(measureRolls(field(s), o).count, 2u);
}

TEST(Rolls, PureNoiseHasNoRolls) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    Synthetic s = walls(2, 0.5);
    s.amplitude_cm_per_s = 0.0;
    s.seed = seed;
    const Rolls r = measureRolls(field(s), midHeight(s));
    EXPECT_EQ(r.count, 0u) << seed;
    EXPECT_EQ(r.mean_width_cm, 0.0);
  }
}

TEST(Rolls, PeriodicLinesCountAroundTheCircle) {
  // 2m rolls, with a lobe across the seam (shift 0: the upflow straddles x = 0).
  for (int m : {1, 2})
    for (double shift : {0.0, 7.0}) {
      const Synthetic s = periodic(m, 0.3, shift);
      const Rolls r = measureRolls(field(s), midHeight(s, true));
      expectRolls(r, static_cast<std::size_t>(2 * m), s.width_cm,
                  "periodic, m = " + std::to_string(m) + ", shift " + std::to_string(shift), 4.0);
    }
  // Up at x = 30, down at x = 90, zeros at 60 and at the seam: two rolls on
  // the circle; read as if between walls the zero at the seam is a wall, and
  // one roll is left.
  const Synthetic s = periodic(1, 0.0, 30.0);
  EXPECT_EQ(measureRolls(field(s), midHeight(s, true)).count, 2u);
  EXPECT_EQ(measureRolls(field(s), midHeight(s, false)).count, 1u);
}

TEST(Rolls, UnequalRollsHaveTheirOwnWidths) {
  // Between walls: down at both walls, up peaking at x = 40, zeros at 20
  // and 80. The up-lobe's |vy|-weighted centre, by hand: (40/pi)^2 (1 + pi/2)
  // + 40 (80/pi) + (80/pi)^2 (pi/2 - 1) over 40/pi + 80/pi, = 47.27 cm.
  Synthetic s;
  s.shape = [](double x) {
    return x < 40.0 ? -std::cos(kPi * x / 40.0) : std::cos(kPi * (x - 40.0) / 80.0);
  };
  const Rolls r = measureRolls(field(s), midHeight(s));
  ASSERT_EQ(r.count, 2u);
  EXPECT_NEAR(r.centres_cm[0], 20.0, 0.2);
  EXPECT_NEAR(r.centres_cm[1], 80.0, 0.2);
  // The discrete centre differs from the integral's by the 2 cm cells and
  // the columns below the threshold left out of the lobe.
  EXPECT_NEAR(r.widths_cm[0], 47.27, 1.0);
  EXPECT_NEAR(r.widths_cm[1], 120.0 - 47.27, 1.0);
  EXPECT_EQ(r.max_width_cm, r.widths_cm[1]);
}

TEST(Rolls, MaskedCellsAreLeftOutAndBadInputIsNamed) {
  Synthetic s = walls(2, 0.0);
  VelocityField f = field(s);
  // Mask a whole column at x = 30 cm (a roll centre's neighbour).
  for (std::size_t j = 0; j < f.ny(); ++j) f.mask[f.index(15, j)] = 1;
  const Rolls r = measureRolls(f, midHeight(s));
  EXPECT_EQ(r.x_cm.size(), f.nx() - 1);
  EXPECT_EQ(r.count, 2u);
  RollOptions o = midHeight(s);
  o.line_y_cm = 90.0;
  EXPECT_THROW(measureRolls(f, o), Error);
  o.line_y_cm = 0.0;
  EXPECT_THROW(measureRolls(f, o), Error);
  f.mask.assign(f.mask.size(), 1);
  EXPECT_THROW(measureRolls(f, midHeight(s)), Error);
}

}  // namespace
}  // namespace shakebox::analysis
