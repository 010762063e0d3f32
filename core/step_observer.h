#pragma once
// What a measurement harness may watch of a Simulation's steps: the
// pair-list builds and the windows of steps in flight. An observer is
// passed in SimulationOptions::observer; the product passes none, and the
// engine then does nothing for it (no clock is read anywhere in the step).
// The callbacks come once per build and once per window, from the thread
// that calls advance(), never from inside a step's loops; what they do
// changes no result.
#include <cstdint>

namespace shakebox {

// How one window of steps in flight went (core/simulation_pipeline.cpp).
struct WindowReport {
  std::int64_t steps = 0;  // steps the window took in flight
  // Where a step alone would have rebuilt the pair list or failed inside
  // it: the window is taken again one step after another, `replayed` steps
  // of earlier windows first (from the copy of the state an earlier window
  // took), then its own up to that step.
  bool taken_again = false;
  std::int64_t replayed = 0;
};

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  // Around each build of the pair list and the arrays that follow it;
  // `ahead_of_need`: built at a window's start where the skin had room for
  // only a short window, before a step alone would have needed it.
  virtual void pairListBuildStarts() {}
  virtual void pairListBuildEnds(bool /*ahead_of_need*/) {}
  virtual void windowEnds(const WindowReport& /*window*/) {}
};

// Counts what it observes (tests, shakebox-bench).
struct StepCounts : StepObserver {
  std::int64_t builds = 0, builds_ahead = 0;
  // Windows, the steps they took in flight (not those taken again), the
  // windows taken again and the earlier windows' steps taken once more.
  std::int64_t windows = 0, steps = 0, taken_again = 0, replayed = 0;

  void pairListBuildEnds(bool ahead_of_need) override {
    ++builds;
    builds_ahead += ahead_of_need ? 1 : 0;
  }
  void windowEnds(const WindowReport& w) override {
    ++windows;
    if (w.taken_again) {
      ++taken_again;
      replayed += w.replayed;
    } else {
      steps += w.steps;
    }
  }
};

}  // namespace shakebox
