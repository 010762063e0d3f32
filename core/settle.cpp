// Settling with the box at rest (core/run.h: settle).
#include <algorithm>
#include <cmath>

#include "core/frame_contacts.h"
#include "core/run.h"
#include "core/step_pacer.h"

namespace shakebox {

namespace {

// Drag rate of the preparation stage: terminal speed g/drag ≈ 50 cm/s. At
// 10/s a grain caught in a floor corner once reached an overlap of 0.5 R.
constexpr double kSettleDrag_per_s = 20.0;

}  // namespace

SettleResult settle(Simulation& sim, const RunConfig& run,
                    const std::function<void(const RunProgress&)>& progress,
                    const std::atomic<bool>* stop, std::vector<PairContact>* contacts) {
  SettleResult result;
  const auto settle_steps = static_cast<std::int64_t>(std::llround(run.settle_s / run.dt_s));
  const std::int64_t check_every = std::max<std::int64_t>(1, std::llround(0.05 / run.dt_s));
  const std::int64_t first = sim.stepCount();
  bool dragged = true;
  sim.setDrag(kSettleDrag_per_s);
  StepPacer pacer;
  while (sim.stepCount() - first < settle_steps) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      result.interrupted = true;
      break;
    }
    // Nothing looks at the state between the checks and progress reports.
    const std::int64_t done_before = sim.stepCount() - first;
    const std::int64_t until_check = check_every - done_before % check_every;
    const std::int64_t until_report = kRunProgressEvery - done_before % kRunProgressEvery;
    const std::int64_t steps =
        pacer.limit(std::min({until_check, until_report, settle_steps - done_before}));
    advanceRecordingContacts(sim, steps, contacts);
    pacer.took(steps);
    const std::int64_t done = sim.stepCount() - first;
    if (done % check_every == 0) {
      result.ke_per_grain_erg = sim.meanKineticEnergyPerDynamic_erg();
      if (result.ke_per_grain_erg < run.settle_ke_per_grain_erg) {
        if (!dragged) {
          result.settled = true;
          break;
        }
        // At rest under the drag: now relax under the paper's law alone, so
        // that the saved state is its own equilibrium.
        dragged = false;
        sim.setDrag(0.0);
      }
    }
    if (progress && done % kRunProgressEvery == 0)
      progress({"settling", static_cast<double>(done) * run.dt_s, run.settle_s, done, 0});
  }
  sim.setDrag(0.0);
  result.steps = sim.stepCount() - first;
  result.time_s = static_cast<double>(result.steps) * run.dt_s;
  if (!result.settled) result.ke_per_grain_erg = sim.meanKineticEnergyPerDynamic_erg();
  sim.checkState();
  return result;
}

}  // namespace shakebox
