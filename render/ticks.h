#pragma once
// Axis ticks at round numbers: steps of 1, 2 or 5 times a power of ten.
#include <string>
#include <utility>
#include <vector>

namespace shakebox::render {

struct TickSet {
  std::vector<double> values;  // ascending; each the double nearest to its decimal value
  int mantissa = 1;            // step = mantissa × 10^exponent, mantissa in {1, 2, 5}
  int exponent = 0;
  // Labels show value / 10^scale_exponent; non-zero for very large or very
  // small numbers, the axis then says "×10^n".
  int scale_exponent = 0;
  // Texts shown instead of the numbers, one per value (explicit ticks of a
  // categorical axis); empty: formatTick.
  std::vector<std::string> labels;
  double step() const;
};

// The ticks inside [lo, hi] with the smallest 1-2-5 step that gives at most
// max_ticks of them. Throws std::invalid_argument naming the range when it is
// empty (hi <= lo) or not finite, or when max_ticks < 2.
TickSet niceTicks(double lo, double hi, int max_ticks = 7);

// [lo, hi] widened outward to the nearest ticks of niceTicks's step; a range of
// zero width is first widened around its value.
std::pair<double, double> niceRange(double lo, double hi, int max_ticks = 7);

// Fixed decimals from the step (0.05 → two), a true minus sign (U+2212), no "−0".
std::string formatTick(double value, const TickSet& ticks);

// The label of tick i: labels[i] when given, else formatTick.
std::string tickLabel(const TickSet& ticks, std::size_t i);

// The largest 1-2-5 number not above `value` (> 0), e.g. 0.37 → 0.2, 7 → 5.
double niceFloor(double value);

}  // namespace shakebox::render
