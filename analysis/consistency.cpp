#include "analysis/consistency.h"

#include <cmath>
#include <limits>
#include <utility>

#include "analysis/summary.h"

namespace shakebox::analysis {

namespace {

// |a - b| / sigma, +inf for a difference with no uncertainty at all.
double shiftInSigmas(double difference, double sigma) {
  if (sigma > 0.0) return difference / sigma;
  if (difference == 0.0) return 0.0;
  return difference > 0.0 ? std::numeric_limits<double>::infinity()
                          : -std::numeric_limits<double>::infinity();
}

bool finite(const Measured& m) {
  return std::isfinite(m.value) && (!m.has_sigma || std::isfinite(m.sigma));
}

}  // namespace

const char* agreementName(Agreement a) {
  switch (a) {
    case Agreement::Consistent:
      return "consistent";
    case Agreement::Moved:
      return "moved";
    case Agreement::NotJudged:
      return "not judged";
    case Agreement::OneSided:
      return "one side only";
  }
  return "?";
}

QuantityComparison compareQuantity(std::string name, std::string unit, const Measured& expected,
                                   const Measured& actual, const ConsistencyOptions& options) {
  QuantityComparison q;
  q.name = std::move(name);
  q.unit = std::move(unit);
  q.expected = expected;
  q.actual = actual;
  if (!finite(expected) || !finite(actual)) {
    q.agreement = Agreement::NotJudged;
    q.note = "a value is not a finite number";
    return q;
  }
  if (!expected.has_sigma || !actual.has_sigma) {
    q.agreement = Agreement::NotJudged;
    if (q.note.empty()) {
      q.note = !expected.has_sigma && !actual.has_sigma ? "no uncertainty in either file"
               : !expected.has_sigma                    ? "no uncertainty in the expected file"
                                                        : "no uncertainty in the actual file";
    }
    return q;
  }
  q.combined_sigma = std::hypot(expected.sigma, actual.sigma);
  q.shift_sigmas = shiftInSigmas(actual.value - expected.value, q.combined_sigma);
  q.agreement =
      std::fabs(q.shift_sigmas) <= options.sigmas ? Agreement::Consistent : Agreement::Moved;
  return q;
}

QuantityComparison oneSided(std::string name, std::string unit, bool in_expected,
                            const Measured& value) {
  QuantityComparison q;
  q.name = std::move(name);
  q.unit = std::move(unit);
  q.in_expected = in_expected;
  q.in_actual = !in_expected;
  (in_expected ? q.expected : q.actual) = value;
  q.agreement = Agreement::OneSided;
  q.note = in_expected ? "missing in the actual result" : "not in the expected result";
  return q;
}

ProfileComparison compareProfile(std::string name, std::string unit, std::string coordinate,
                                 const ProfileData& expected, const ProfileData& actual,
                                 const ConsistencyOptions& options) {
  ProfileComparison p;
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.coordinate = std::move(coordinate);
  p.min_consistent_fraction = options.min_consistent_fraction;
  const std::size_t n = expected.value.size();
  if (n != actual.value.size()) {
    p.note =
        format("%zu lines expected, %zu actual: not compared line by line", n, actual.value.size());
    p.agreement = Agreement::Moved;
    return p;
  }
  if (!expected.has_sigma || !actual.has_sigma) {
    p.note = !expected.has_sigma && !actual.has_sigma ? "no uncertainty in either file"
             : !expected.has_sigma                    ? "no uncertainty in the expected file"
                                                      : "no uncertainty in the actual file";
    p.agreement = Agreement::NotJudged;
    return p;
  }
  p.shift_sigmas.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double a = expected.value[k], b = actual.value[k];
    const double sa = expected.sigma[k], sb = actual.sigma[k];
    if (a == 0.0 && b == 0.0 && sa == 0.0 && sb == 0.0) {
      ++p.empty_lines;
      continue;
    }
    const double shift = shiftInSigmas(b - a, std::hypot(sa, sb));
    p.shift_sigmas[k] = shift;
    ++p.lines;
    if (std::fabs(shift) <= options.sigmas) ++p.consistent;
    if (p.lines == 1 || std::fabs(shift) > std::fabs(p.largest_shift_sigmas)) {
      p.largest_shift_sigmas = shift;
      p.largest_shift_line = k;
      p.largest_shift_at = k < expected.coordinate_values.size() ? expected.coordinate_values[k]
                                                                 : static_cast<double>(k);
    }
  }
  if (p.lines == 0) {
    p.note = "every line is zero with zero uncertainty on both sides";
    p.agreement = Agreement::Consistent;
    p.consistent_fraction = 1.0;
    return p;
  }
  p.consistent_fraction = static_cast<double>(p.consistent) / static_cast<double>(p.lines);
  p.agreement = p.consistent_fraction >= options.min_consistent_fraction ? Agreement::Consistent
                                                                         : Agreement::Moved;
  return p;
}

bool NumbersComparison::passed() const {
  return count(Agreement::Moved) == 0 && count(Agreement::OneSided) == 0;
}

std::size_t NumbersComparison::count(Agreement a) const {
  std::size_t n = 0;
  for (const auto& q : quantities) n += q.agreement == a;
  for (const auto& p : profiles) n += p.agreement == a;
  return n;
}

std::vector<std::string> NumbersComparison::moved() const {
  std::vector<std::string> out;
  for (const auto& p : profiles) {
    if (p.agreement != Agreement::Moved) continue;
    if (p.lines == 0) {
      out.push_back(p.name + " (" + p.note + ")");
      continue;
    }
    out.push_back(format("%s (%zu of %zu lines consistent, largest %+.1f sigma at %s = %.3g)",
                         p.name.c_str(), p.consistent, p.lines, p.largest_shift_sigmas,
                         p.coordinate.c_str(), p.largest_shift_at));
  }
  for (const auto& q : quantities) {
    if (q.agreement == Agreement::Moved) {
      out.push_back(format("%s (%+.1f sigma)", q.name.c_str(), q.shift_sigmas));
    } else if (q.agreement == Agreement::OneSided) {
      out.push_back(q.name + " (" + q.note + ")");
    }
  }
  return out;
}

}  // namespace shakebox::analysis
