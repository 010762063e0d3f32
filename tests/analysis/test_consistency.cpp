// The statistical comparison of `shakebox compare` (analysis/consistency.h,
// analysis/compare_results.h) on synthetic numbers with answers known by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/compare_results.h"
#include "analysis/consistency.h"

namespace shakebox::analysis {
namespace {

const ConsistencyOptions kDefault{};

Measured m(double value, double sigma) {
  return {value, sigma, true};
}

TEST(Consistency, DefaultsAreThreeSigmaAndNinetyPercentOfLines) {
  EXPECT_EQ(kDefault.sigmas, 3.0);
  EXPECT_EQ(kDefault.min_consistent_fraction, 0.9);
}

TEST(Consistency, QuantityWithinAndBeyondKCombinedSigmas) {
  // Combined sigma sqrt(3^2 + 4^2) = 5: a difference of 15 is exactly 3 sigma.
  QuantityComparison q = compareQuantity("x", "cm", m(10.0, 3.0), m(25.0, 4.0), kDefault);
  EXPECT_DOUBLE_EQ(q.combined_sigma, 5.0);
  EXPECT_DOUBLE_EQ(q.shift_sigmas, 3.0);
  EXPECT_EQ(q.agreement, Agreement::Consistent);
  q = compareQuantity("x", "cm", m(10.0, 3.0), m(25.5, 4.0), kDefault);
  EXPECT_DOUBLE_EQ(q.shift_sigmas, 3.1);
  EXPECT_EQ(q.agreement, Agreement::Moved);
  q = compareQuantity("x", "cm", m(25.5, 3.0), m(10.0, 4.0), kDefault);
  EXPECT_DOUBLE_EQ(q.shift_sigmas, -3.1);  // signed: actual minus expected
  EXPECT_EQ(q.agreement, Agreement::Moved);
  ConsistencyOptions k5;
  k5.sigmas = 5.0;
  EXPECT_EQ(compareQuantity("x", "cm", m(10.0, 3.0), m(25.5, 4.0), k5).agreement,
            Agreement::Consistent);
}

TEST(Consistency, ZeroUncertaintyNeedsEqualValues) {
  QuantityComparison q = compareQuantity("n", "1", m(4.0, 0.0), m(4.0, 0.0), kDefault);
  EXPECT_EQ(q.agreement, Agreement::Consistent);
  EXPECT_EQ(q.shift_sigmas, 0.0);
  q = compareQuantity("n", "1", m(4.0, 0.0), m(4.5, 0.0), kDefault);
  EXPECT_EQ(q.agreement, Agreement::Moved);
  EXPECT_TRUE(std::isinf(q.shift_sigmas));
}

TEST(Consistency, NoUncertaintyIsReportedNotJudged) {
  const Measured bare{1.0, 0.0, false};
  QuantityComparison q = compareQuantity("w", "s", bare, m(100.0, 0.1), kDefault);
  EXPECT_EQ(q.agreement, Agreement::NotJudged);
  EXPECT_EQ(q.note, "no uncertainty in the expected file");
  q = compareQuantity("w", "s", bare, bare, kDefault);
  EXPECT_EQ(q.agreement, Agreement::NotJudged);
  EXPECT_EQ(q.note, "no uncertainty in either file");
  NumbersComparison c;
  c.quantities.push_back(q);
  EXPECT_TRUE(c.passed());  // reported, never a failure
  EXPECT_TRUE(c.moved().empty());
}

ProfileData profile(std::vector<double> v, double sigma) {
  ProfileData p;
  for (std::size_t k = 0; k < v.size(); ++k) p.coordinate_values.push_back(0.5 + double(k));
  p.sigma.assign(v.size(), sigma);
  p.value = std::move(v);
  p.has_sigma = true;
  return p;
}

TEST(Consistency, ProfileCountsConsistentLinesAndNamesTheLargestShift) {
  std::vector<double> a(20, 1.0), b(20, 1.0);
  // sigma 1 per side: combined sqrt(2); lines 5 and 6 shifted by 10 and -6.
  b[5] = 11.0;
  b[6] = -5.0;
  const ProfileComparison p = compareProfile("flux.phi", "particles per period", "D (cm)",
                                             profile(a, 1.0), profile(b, 1.0), kDefault);
  EXPECT_EQ(p.lines, 20u);
  EXPECT_EQ(p.consistent, 18u);
  EXPECT_DOUBLE_EQ(p.consistent_fraction, 0.9);
  EXPECT_EQ(p.agreement, Agreement::Consistent);  // 90 % is enough
  EXPECT_EQ(p.largest_shift_line, 5u);
  EXPECT_DOUBLE_EQ(p.largest_shift_at, 5.5);
  EXPECT_NEAR(p.largest_shift_sigmas, 10.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(p.shift_sigmas[6], -6.0 / std::sqrt(2.0), 1e-12);
  // A third line beyond: 85 % < 90 %, the profile moved.
  b[7] = 6.0;
  const ProfileComparison q =
      compareProfile("flux.phi", "", "D (cm)", profile(a, 1.0), profile(b, 1.0), kDefault);
  EXPECT_EQ(q.consistent, 17u);
  EXPECT_EQ(q.agreement, Agreement::Moved);
  NumbersComparison c;
  c.profiles.push_back(q);
  ASSERT_EQ(c.moved().size(), 1u);
  EXPECT_EQ(c.moved()[0],
            "flux.phi (17 of 20 lines consistent, largest +7.1 sigma at D (cm) = 5.5)");
  EXPECT_FALSE(c.passed());
}

TEST(Consistency, EmptyLinesAreLeftOutOfTheFraction) {
  // Above the surface nothing crosses: zero with zero error on both sides.
  std::vector<double> a = {2.0, 2.0, 0.0, 0.0}, b = {2.0, 9.0, 0.0, 0.0};
  ProfileData pa = profile(a, 1.0), pb = profile(b, 1.0);
  pa.sigma[2] = pa.sigma[3] = pb.sigma[2] = pb.sigma[3] = 0.0;
  const ProfileComparison p = compareProfile("phi", "", "D", pa, pb, kDefault);
  EXPECT_EQ(p.empty_lines, 2u);
  EXPECT_EQ(p.lines, 2u);
  EXPECT_EQ(p.consistent, 1u);
  EXPECT_EQ(p.agreement, Agreement::Moved);
}

TEST(Consistency, ProfilesOfDifferentLengthOrWithoutErrors) {
  ProfileComparison p =
      compareProfile("phi", "", "D", profile({1, 2, 3}, 1.0), profile({1, 2}, 1.0), kDefault);
  EXPECT_EQ(p.agreement, Agreement::Moved);
  EXPECT_NE(p.note.find("3 lines expected, 2 actual"), std::string::npos) << p.note;
  ProfileData bare = profile({1, 2, 3}, 0.0);
  bare.has_sigma = false;
  p = compareProfile("phi", "", "D", profile({1, 2, 3}, 1.0), bare, kDefault);
  EXPECT_EQ(p.agreement, Agreement::NotJudged);
  EXPECT_EQ(p.note, "no uncertainty in the actual file");
}

// Two independent draws of the same Gaussian profile (errors known) pass; the
// same with a shift of 5 sigma over half the lines fails. The threshold is
// what decides: the test fails if either verdict is wrong.
TEST(Consistency, NoisyProfilesPassUnlessShifted) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> truth(80), a(80), b(80), shifted(80);
  for (std::size_t k = 0; k < 80; ++k) {
    truth[k] = 30.0 * std::sin(M_PI * double(k) / 80.0);
    a[k] = truth[k] + noise(rng);
    b[k] = truth[k] + noise(rng);
    shifted[k] = b[k] + (k >= 40 ? 5.0 * std::sqrt(2.0) : 0.0);
  }
  const auto same = compareProfile("phi", "", "D", profile(a, 1.0), profile(b, 1.0), kDefault);
  EXPECT_EQ(same.agreement, Agreement::Consistent) << same.consistent << " of " << same.lines;
  const auto moved =
      compareProfile("phi", "", "D", profile(a, 1.0), profile(shifted, 1.0), kDefault);
  EXPECT_EQ(moved.agreement, Agreement::Moved) << moved.consistent << " of " << moved.lines;
  EXPECT_LT(moved.consistent_fraction, 0.7);
}

AnalysisResults withFluxAndRing() {
  AnalysisResults r;
  r.grains = 100;
  r.box_width_cm = 20.0;
  r.window.periods = 10;
  r.has_flux = true;
  r.flux.height_cm = {1.0, 2.0, 3.0};
  r.flux.phi_particles_per_period = {4.0, 5.0, 0.0};
  r.flux.phi_stderr_particles_per_period = {0.5, 0.5, 0.0};
  r.flux.has_stderr = true;
  r.flux.blocks = 5;
  r.flux.surface.mean_cm = 3.2;
  r.has_force_ring = true;
  r.force_ring.blocks = 5;
  r.force_ring.whole = {100.0, 2.0, 50.0, 1.0, 10.0, 10};
  r.force_ring.lower = r.force_ring.upper = r.force_ring.whole;
  r.has_intruder = true;
  r.intruder.rose = true;
  r.intruder.waiting_time_s = 4.0;
  return r;
}

TEST(CompareAnalyses, SameResultsPassAndUnjudgedQuantitiesSaySo) {
  const AnalysisResults r = withFluxAndRing();
  const NumbersComparison c = compareAnalyses(r, r, kDefault);
  EXPECT_TRUE(c.passed());
  EXPECT_EQ(c.count(Agreement::Moved), 0u);
  ASSERT_EQ(c.profiles.size(), 1u);
  EXPECT_EQ(c.profiles[0].name, "flux.phi");
  EXPECT_EQ(c.profiles[0].empty_lines, 1u);
  bool saw_waiting = false;
  for (const auto& q : c.quantities) {
    if (q.name != "intruder.waiting_time_s") continue;
    saw_waiting = true;
    EXPECT_EQ(q.agreement, Agreement::NotJudged);
    EXPECT_NE(q.note.find("no uncertainty"), std::string::npos) << q.note;
  }
  EXPECT_TRUE(saw_waiting);
  // Six ring values (force, temperature in three regions), all judged.
  std::size_t ring = 0;
  for (const auto& q : c.quantities) ring += q.name.rfind("force_ring.", 0) == 0;
  EXPECT_EQ(ring, 6u);
}

TEST(CompareAnalyses, AShiftedRingForceIsNamedWithItsSigmas) {
  const AnalysisResults e = withFluxAndRing();
  AnalysisResults a = e;
  a.force_ring.upper.mean_force_dyn = 100.0 + 4.0 * 2.0 * std::sqrt(2.0);  // +4 sigma
  const NumbersComparison c = compareAnalyses(e, a, kDefault);
  EXPECT_FALSE(c.passed());
  ASSERT_EQ(c.moved().size(), 1u);
  EXPECT_EQ(c.moved()[0], "force_ring.upper.mean_force_dyn (+4.0 sigma)");
}

TEST(CompareAnalyses, AMeasurementOnOneSideOnlyFails) {
  const AnalysisResults e = withFluxAndRing();
  AnalysisResults a = e;
  a.has_force_ring = false;
  const NumbersComparison c = compareAnalyses(e, a, kDefault);
  EXPECT_FALSE(c.passed());
  ASSERT_EQ(c.moved().size(), 1u);
  EXPECT_EQ(c.moved()[0], "force_ring (missing in the actual result)");
}

TEST(CompareAnalyses, ContinuumFieldsAreReportedNotJudged) {
  AnalysisResults e = withFluxAndRing();
  e.has_fields = true;
  e.fields.x_cm = {0.5, 1.5};
  e.fields.y_cm = {0.5};
  e.fields.density_g_per_cm2 = {1.0, 2.0};
  e.fields.pressure_dyn_per_cm = {10.0, 20.0};
  e.fields.mask = {0, 0};
  AnalysisResults a = e;
  a.fields.density_g_per_cm2 = {1.0, 2.5};
  a.fields.mask = {1, 0};  // only the second cell counts
  const NumbersComparison c = compareAnalyses(e, a, kDefault);
  EXPECT_TRUE(c.passed());
  ASSERT_EQ(c.profiles.size(), 2u);
  EXPECT_EQ(c.profiles[1].name, "fields");
  EXPECT_EQ(c.profiles[1].agreement, Agreement::NotJudged);
  EXPECT_NE(c.profiles[1].note.find("over 1 cells unmasked on both sides the density differs by "
                                    "0.5 g/cm2 RMS (0.5 at most)"),
            std::string::npos)
      << c.profiles[1].note;
  a.has_fields = false;
  EXPECT_FALSE(compareAnalyses(e, a, kDefault).passed());
}

TEST(CompareAnalyses, FluxWithoutBlockErrorsIsNotJudged) {
  AnalysisResults e = withFluxAndRing();
  e.flux.has_stderr = false;
  e.flux.blocks = 1;
  const NumbersComparison c = compareAnalyses(e, withFluxAndRing(), kDefault);
  EXPECT_EQ(c.profiles[0].agreement, Agreement::NotJudged);
  EXPECT_EQ(c.profiles[0].note, "no uncertainty in the expected file");
}

}  // namespace
}  // namespace shakebox::analysis
