#include "render/ticks.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace shakebox::render {

namespace {

// 10^e as the double nearest to it: exact up to 10^22, then std::pow.
double powerOfTen(int e) {
  if (e < 0 || e > 22) return std::pow(10.0, e);
  double p = 1.0;
  for (int i = 0; i < e; ++i) p *= 10.0;
  return p;
}

// n × 10^e rounded once: an integer times or divided by an exact power of ten,
// so that 3 × 10^-1 gives the same double as the literal 0.3.
double decimal(long long n, int e) {
  if (e >= 0) return static_cast<double>(n) * powerOfTen(e);
  if (-e <= 22) return static_cast<double>(n) / powerOfTen(-e);
  return static_cast<double>(n) * std::pow(10.0, e);
}

void requireRange(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) {
    std::ostringstream msg;
    msg << "axis range [" << lo << ", " << hi << "] is empty or not finite; it needs lo < hi";
    throw std::invalid_argument(msg.str());
  }
}

struct Step {
  int mantissa;
  int exponent;
  long long first;  // tick index range: values are i × step for i in [first, last]
  long long last;
};

Step chooseStep(double lo, double hi, int max_ticks) {
  if (max_ticks < 2) throw std::invalid_argument("max_ticks must be at least 2");
  const int e0 = static_cast<int>(std::floor(std::log10((hi - lo) / max_ticks))) - 1;
  for (int e = e0; e < e0 + 4; ++e) {
    for (const int m : {1, 2, 5}) {
      const double step = decimal(m, e);
      const double slack = 1e-9;  // a tick within 1e-9 steps of an end counts as inside
      if (std::fabs(lo / step) > 1e15 || std::fabs(hi / step) > 1e15) {
        std::ostringstream msg;
        msg << "axis range [" << lo << ", " << hi
            << "] is too narrow for its magnitude to be labelled in double precision";
        throw std::invalid_argument(msg.str());
      }
      const auto first = static_cast<long long>(std::ceil(lo / step - slack));
      const auto last = static_cast<long long>(std::floor(hi / step + slack));
      if (last - first + 1 <= max_ticks) return {m, e, first, last};
    }
  }
  return {1, e0 + 4, 0, -1};  // not reached: the step at e0 + 3 exceeds the range
}

}  // namespace

double TickSet::step() const {
  return decimal(mantissa, exponent);
}

TickSet niceTicks(double lo, double hi, int max_ticks) {
  requireRange(lo, hi);
  const Step s = chooseStep(lo, hi, max_ticks);
  TickSet ticks;
  ticks.mantissa = s.mantissa;
  ticks.exponent = s.exponent;
  double largest = 0.0;
  for (long long i = s.first; i <= s.last; ++i) {
    ticks.values.push_back(decimal(i * s.mantissa, s.exponent));
    largest = std::max(largest, std::fabs(ticks.values.back()));
  }
  // Scientific scaling when plain labels would need more than 5 digits or
  // more than 4 decimals.
  if (largest >= 1e6 || s.exponent < -4) {
    ticks.scale_exponent =
        largest > 0.0 ? static_cast<int>(std::floor(std::log10(largest))) : s.exponent;
  }
  return ticks;
}

std::pair<double, double> niceRange(double lo, double hi, int max_ticks) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi < lo) requireRange(lo, hi);
  if (hi == lo) {
    const double pad = lo != 0.0 ? 0.1 * std::fabs(lo) : 1.0;
    lo -= pad;
    hi += pad;
  }
  const Step s = chooseStep(lo, hi, max_ticks);
  const double step = decimal(s.mantissa, s.exponent);
  const auto first = static_cast<long long>(std::floor(lo / step + 1e-9));
  const auto last = static_cast<long long>(std::ceil(hi / step - 1e-9));
  return {decimal(first * s.mantissa, s.exponent), decimal(last * s.mantissa, s.exponent)};
}

std::string tickLabel(const TickSet& ticks, std::size_t i) {
  return i < ticks.labels.size() ? ticks.labels[i] : formatTick(ticks.values[i], ticks);
}

std::string formatTick(double value, const TickSet& ticks) {
  const int shown_exponent = ticks.exponent - ticks.scale_exponent;
  const int decimals = shown_exponent < 0 ? -shown_exponent : 0;
  const double shown =
      ticks.scale_exponent != 0 ? value / std::pow(10.0, ticks.scale_exponent) : value;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, std::fabs(shown));
  bool zero = true;
  for (const char* c = buffer; *c != '\0'; ++c) zero = zero && (*c == '0' || *c == '.');
  return (shown < 0.0 && !zero ? "\u2212" : "") + std::string(buffer);
}

double niceFloor(double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument("niceFloor needs a positive finite value, got " +
                                std::to_string(value));
  }
  const int e = static_cast<int>(std::floor(std::log10(value)));
  for (const int m : {5, 2, 1}) {
    const double candidate = decimal(m, e);
    if (candidate <= value * (1.0 + 1e-12)) return candidate;
  }
  return decimal(5, e - 1);
}

}  // namespace shakebox::render
