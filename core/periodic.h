#pragma once
// Periodic side boundaries (box.sides = "periodic"): the engine keeps every
// grain's x unwrapped, as its Gear values carry it, and wraps it into the
// period only where a place in the box is meant: the pair search, the
// memory order, and what it reports (docs/beyond-the-paper.md, "Periodic
// sides").
#include <cmath>

namespace shakebox {

// x wrapped into [0, period): x − n·period for the integer n that puts it
// there (a NaN stays NaN). Rounding can put x − period·floor(x / period) a
// hair outside; it is brought back, so that the result is always in range.
inline double wrapIntoPeriod(double x_cm, double period_cm) {
  double w = x_cm - period_cm * std::floor(x_cm / period_cm);
  if (w < 0.0) w += period_cm;
  if (w >= period_cm) w -= period_cm;
  return w;
}

// The image of x: the n of x ≈ wrapIntoPeriod(x) + n·period.
inline long imageOf(double x_cm, double period_cm) {
  return std::lround((x_cm - wrapIntoPeriod(x_cm, period_cm)) / period_cm);
}

}  // namespace shakebox
