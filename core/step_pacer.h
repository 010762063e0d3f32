#pragma once
// How many steps the engine may take before a run looks at its stop flag
// again: about a quarter of a second's worth, learnt from the stretches
// before. The steps themselves are the same however they are split
// (Simulation::advance), so that a signal is honoured within a second on a
// box of any size without changing a byte.
#include <algorithm>
#include <chrono>
#include <cstdint>

namespace shakebox {

class StepPacer {
 public:
  // At most `wanted`, and no more than the time budget allows.
  std::int64_t limit(std::int64_t wanted) {
    started_ = std::chrono::steady_clock::now();
    return std::max<std::int64_t>(1, std::min(wanted, allowed_));
  }
  // After a stretch of `steps` begun at the last limit().
  void took(std::int64_t steps) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    if (steps <= 0) return;
    // Grows at most fourfold a stretch, so that one quick stretch (a
    // rebuild-free one) does not license a long one.
    const double fits = seconds > 0.0 ? kBudget_s * static_cast<double>(steps) / seconds : 1e18;
    allowed_ = static_cast<std::int64_t>(
        std::clamp(fits, 1.0, 4.0 * static_cast<double>(std::max(steps, allowed_))));
  }

 private:
  static constexpr double kBudget_s = 0.25;
  std::int64_t allowed_ = 1;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace shakebox
