#include "core/schedule.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace shakebox {

namespace {
constexpr double kLastIndex = 0x1p62;
}

Schedule::Schedule(double interval, double finest, std::int64_t next)
    : interval_(std::max(interval, finest)), next_(next) {}

bool Schedule::due(double value) const {
  // A relative tolerance so that a target that falls exactly on a step is
  // not pushed to the next one by rounding.
  return value >= static_cast<double>(next_) * interval_ * (1.0 - 1e-12) - 1e-12;
}

void Schedule::passed(double value) {
  // Computed, not counted up, so that a small interval cannot stall the run.
  const double estimate = std::floor((value + 1e-12) / (interval_ * (1.0 - 1e-12)));
  if (!(estimate < kLastIndex))
    throw std::overflow_error("schedule: the target after " + std::to_string(value) +
                              " at an interval of " + std::to_string(interval_) +
                              " has an index beyond 2^62");
  if (estimate - 1.0 > static_cast<double>(next_ + 1))
    next_ = static_cast<std::int64_t>(estimate) - 1;
  else
    ++next_;
  // The estimate is within a target or two of the answer.
  while (due(value)) ++next_;
}

}  // namespace shakebox
