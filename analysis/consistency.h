#pragma once
// Statistical comparison of two sets of measured numbers (an expected and an
// actual result), for `shakebox compare`: each quantity with its uncertainty
// is consistent when |a - b| <= k sqrt(sa^2 + sb^2); a profile (Φ(D)) is
// compared line by line and passes when a large enough fraction of its lines
// is consistent. A quantity whose files carry no uncertainty is reported with
// its values and never judged: no uncertainty is invented for it.
#include <cstddef>
#include <string>
#include <vector>

namespace shakebox::analysis {

struct ConsistencyOptions {
  // k: how many combined standard errors a difference may reach.
  double sigmas = 3.0;
  // A profile passes when at least this fraction of its compared lines is
  // consistent. With Gaussian errors and k = 3, 0.3 % of the lines of an
  // unchanged profile fall outside; the standard errors themselves are
  // estimated from a few blocks (5 by default: a t distribution with 4
  // degrees of freedom puts about 4 % beyond 3), and neighbouring lines are
  // correlated (the same grains cross them), so their failures come in runs.
  // 0.9 leaves room for both; a real shift moves most lines of the region it
  // touches.
  double min_consistent_fraction = 0.9;
};

enum class Agreement {
  Consistent,  // within k sigma
  Moved,       // beyond k sigma
  NotJudged,   // no uncertainty on one side or both: values reported only
  OneSided,    // present in one of the two results only
};
const char* agreementName(Agreement a);  // "consistent", "moved", "not judged", "one side only"

// A value with its standard uncertainty, when the result has one.
struct Measured {
  double value = 0.0;
  double sigma = 0.0;
  bool has_sigma = false;
};

struct QuantityComparison {
  std::string name;  // e.g. "force_ring.whole.mean_force_dyn", "peak_flux (case f=2.8)"
  std::string unit;
  bool in_expected = true, in_actual = true;
  Measured expected, actual;
  double combined_sigma = 0.0;  // sqrt(sa^2 + sb^2), when both have one
  // |a - b| / combined_sigma; +inf when that is 0 and the values differ.
  double shift_sigmas = 0.0;
  Agreement agreement = Agreement::NotJudged;
  std::string note;  // why not judged, or what the uncertainty is
};

// Judges one quantity. `note` is kept unless the judgement adds a reason.
QuantityComparison compareQuantity(std::string name, std::string unit, const Measured& expected,
                                   const Measured& actual, const ConsistencyOptions& options);
// A quantity present in one result only.
QuantityComparison oneSided(std::string name, std::string unit, bool in_expected,
                            const Measured& value);

struct ProfileComparison {
  std::string name;  // e.g. "flux.phi"
  std::string unit;
  std::string coordinate;  // what the lines are indexed by, e.g. "D (cm)"
  Agreement agreement = Agreement::NotJudged;
  std::size_t lines = 0;        // compared (empty lines excluded)
  std::size_t consistent = 0;   // of those
  std::size_t empty_lines = 0;  // zero with zero uncertainty on both sides: nothing measured
  double consistent_fraction = 0.0;
  double min_consistent_fraction = 0.0;  // the threshold applied
  double largest_shift_sigmas = 0.0;
  std::size_t largest_shift_line = 0;
  double largest_shift_at = 0.0;     // coordinate of that line (expected side)
  std::vector<double> shift_sigmas;  // per line, signed (actual - expected); 0 on empty lines
  std::string note;
};

// Line k of `expected` against line k of `actual` (the same number of lines
// on both sides, or the comparison is not made and the note says why).
// `coordinate_values` label the lines (expected side) in the report.
struct ProfileData {
  std::vector<double> coordinate_values;
  std::vector<double> value;
  std::vector<double> sigma;
  bool has_sigma = false;
};
ProfileComparison compareProfile(std::string name, std::string unit, std::string coordinate,
                                 const ProfileData& expected, const ProfileData& actual,
                                 const ConsistencyOptions& options);

// The comparison of two results: every quantity and profile, and notes on
// what could not be compared.
struct NumbersComparison {
  std::vector<QuantityComparison> quantities;
  std::vector<ProfileComparison> profiles;
  std::vector<std::string> notes;
  // No quantity or profile moved or one-sided.
  bool passed() const;
  // Names of what moved, with by how much ("flux.phi (31 of 80 lines
  // consistent, largest 9.2 sigma at D = 12.1 cm)", "x (+4.1 sigma)").
  std::vector<std::string> moved() const;
  std::size_t count(Agreement a) const;  // quantities and profiles together
};

}  // namespace shakebox::analysis
