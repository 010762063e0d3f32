#include "core/schedule.h"

#include <cmath>

namespace shakebox {

bool Schedule::due(double value) const {
  // A relative tolerance so that a target that falls exactly on a step is
  // not pushed to the next one by rounding.
  return value >= static_cast<double>(next) * interval * (1.0 - 1e-12) - 1e-12;
}

void Schedule::passed(double value) {
  // Computed, not counted up, so that a tiny interval cannot stall the run.
  const double estimate = std::floor((value + 1e-12) / (interval * (1.0 - 1e-12)));
  if (std::isfinite(estimate) && estimate - 1.0 > static_cast<double>(next + 1))
    next = static_cast<std::int64_t>(estimate) - 1;
  else
    ++next;
  while (due(value)) ++next;
}

}  // namespace shakebox
