// Steps in flight over memory: a window of steps (Simulation::runWindow).
// The scheduler that lets the steps follow each other through memory, and
// why that gives the bytes of one step after another, is
// core/flight_scheduler.h; here are the stages it runs (a step's walls, a
// block's forces, the Gear pass of what they completed) and what a window
// is before and after it: its length, the pair list built ahead of need,
// the audit in step order, and the window taken again where it must be.
//
// What a window cannot know in advance: whether the pair list will still do
// for every step of it (the displacements grow as it runs) and whether a
// step fails (a runaway overlap, a state gone bad at the periodic check:
// both report the corrected state of that step). All are checked as or
// after it runs; where one is met, the window is taken again one step after
// another up to that step, which rebuilds the list or throws exactly where
// the steps alone would. The window's length is chosen from how fast the
// displacements grew, so that this is rare (where that leaves room for only
// a short window, the list is built at the window's start instead). It
// starts again from a copy of the Gear values that the first window since
// the last pair-list build took (its first step writes them as it goes),
// through the steps since then, again one by one: they had neither rebuilt
// the list nor failed, and do the same again. One copy per build rather
// than per window: at 10^6 grains the copy cost 2.8-4.6 % of a window's
// steps (windows without it timed against windows with it, alternating in
// one run), and the windows between builds share one.
#include "core/flight_scheduler.h"
#include "core/fpu.h"
#include "core/simulation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace shakebox {

namespace {
double displacementSum_cm(const NeighborList::Largest& l) {
  return std::sqrt(l.first_cm2) + std::sqrt(l.second_cm2);
}
bool finite(const NeighborList::Largest& l) {
  return std::isfinite(l.first_cm2) && std::isfinite(l.second_cm2);
}
}  // namespace

int Simulation::stepsInFlight() const {
  return shared_buffers_ ? static_cast<int>(pred_.size()) : 1;
}

std::int64_t Simulation::stepsTheSkinAllows(const NeighborList::Largest& leaders) const {
  if (!options_.window_lookahead) return kWindowMax;
  // The sum of the two largest displacements grows by at most 1.25 times
  // the fastest growth per step seen lately, or the window is taken again
  // (at 10^6 grains: none in 20 rebuilds with 1.25; 1.0 took one window in
  // five again, which cost a third of the speed; 2.0 made windows shorter,
  // −5 %).
  if (displacement_growth_cm_ < 0.0) return 8;
  if (displacement_growth_cm_ == 0.0) return kWindowMax;
  const double room_cm = neighbors_.skin_cm() - displacementSum_cm(leaders);
  return static_cast<std::int64_t>(
      std::floor(std::clamp(room_cm / (1.25 * displacement_growth_cm_), 0.0, 1e9)));
}

std::int64_t Simulation::windowLength(std::int64_t remaining) {
  // Shared buffers are made only where steps in flight apply (size, count
  // per thread) and the system can share them.
  if (!shared_buffers_ || options_.drag_per_s != 0.0 || check_after_step_ || !neighbors_.built())
    return 0;
  if (step_ > 0 && step_ % kResortEveryStep == 0) return 0;  // that step re-sorts memory
  // A window ends before the next re-sort.
  std::int64_t length =
      std::min({remaining, kWindowMax, kResortEveryStep - step_ % kResortEveryStep});
  if (length < 2) return 0;
  // The first step's pair-list test, as the step alone would make it.
  const int buffer = cur_;
  loadWalls(buffer, static_cast<double>(step_ + 1) * options_.dt_s);
  const Predicted& at = pred_[buffer];
  auto displacements = [&] {
    if (!dynamic_leaders_fresh_)
      dynamic_leaders_ =
          neighbors_.largestDisplacements(px_.data(), at.y, at.offset_cm, 0, dynamic_);
    dynamic_leaders_fresh_ = true;
    NeighborList::Largest all = dynamic_leaders_;
    all.add(neighbors_.largestDisplacements(px_.data(), at.y, at.offset_cm, dynamic_, n_));
    return all;
  };
  NeighborList::Largest leaders = displacements();
  if (!finite(leaders)) return 0;
  const bool must_build = neighbors_.needsRebuild(leaders);
  std::int64_t room = must_build ? 0 : stepsTheSkinAllows(leaders);
  // Where the skin has room for less than one thread's sweep of steps, the
  // list is built here, for a full window after it, rather than by the
  // steps alone that would follow the short window (each of them slower
  // than a step in a window: at 10^6 grains on two threads a step alone
  // took 1.5 times as long, and the build itself went into a step alone).
  // The trajectory does not depend on when the list is built (its order is
  // canonical: pair_order_test). Only once half the skin is used, so that a
  // passing overestimate of the growth cannot make every window build.
  const bool build_here =
      options_.early_rebuild &&
      (must_build || (room < std::min<std::int64_t>(length, options_.steps_in_flight_per_thread) &&
                      displacementSum_cm(leaders) > 0.5 * neighbors_.skin_cm()));
  if (must_build && !build_here) return 0;  // the step alone builds it
  if (build_here) {
    // A state gone bad is reported by the step alone (computeForces).
    if (!predictedStateOk(buffer)) return 0;
    buildPairList(buffer, /*ahead_of_need=*/!must_build);
    dynamic_leaders_fresh_ = false;
    leaders = displacements();
    room = stepsTheSkinAllows(leaders);
  }
  length = std::min(length, room);
  window_leaders_.assign(static_cast<std::size_t>(length) + 1, NeighborList::Largest{});
  window_leaders_[0] = leaders;
  return length >= 2 ? length : 0;
}

// The stages of one window's steps, which the scheduler calls
// (core/flight_scheduler.h): a step's walls, a block's forces, the Gear
// pass of the particles they completed, the step's end. Each step reads
// pred_[buffer] and sums into force_[buffer], buffer = (first + k) mod the
// buffers, as it would one step after another.
struct Simulation::WindowStages {
  struct ThreadScope {
    FlushSubnormals flush;  // each thread, so results match any thread count
  };

  WindowStages(Simulation& sim, std::int64_t window_steps, bool keep_last_of_call)
      : s(sim),
        first_step(sim.step_),
        steps(window_steps),
        first_buffer(sim.cur_),
        buffers(static_cast<std::int64_t>(sim.pred_.size())),
        in_flight(static_cast<std::size_t>(std::min(buffers, window_steps))),
        keep_last(keep_last_of_call) {}

  // A step keeps its corrected state where one at a time would: the last,
  // and those the periodic check reads. Those inside the window are checked
  // block by block as their Gear pass writes them (a later step in flight
  // writes each block only after that).
  bool checked(std::int64_t k) const { return (first_step + k + 1) % kCheckEvery == 0; }
  bool kept(std::int64_t k) const { return checked(k) || (keep_last && k + 1 == steps); }
  double offsetAt(std::int64_t step) const {
    return s.drive_.offset_cm(static_cast<double>(step) * s.options_.dt_s);
  }

  void start(std::int64_t k) {
    Slot& slot = slots[static_cast<std::size_t>(k) % in_flight];
    slot.buffer = static_cast<int>((first_buffer + k) % buffers);
    // The Gear pass of the step before zeroed the grains' sums unless it
    // kept its state (the scheduler orders it before this step's blocks).
    slot.zeroed = (k == 0 ? s.grain_sums_zero_ : s.gearZeroesSums(kept(k - 1))) ? s.dynamic_ : 0;
    if (k > 0) {
      s.loadWalls(slot.buffer, static_cast<double>(first_step + k + 1) * s.options_.dt_s);
      const Predicted& at = s.pred_[slot.buffer];
      s.window_wall_leaders_[static_cast<std::size_t>(k)] =
          s.neighbors_.largestDisplacements(s.px_.data(), at.y, at.offset_cm, s.dynamic_, s.n_);
    }
    s.zeroForces(slot.buffer, s.dynamic_, s.n_);
  }

  void forces(std::int64_t k, std::size_t b, std::size_t thread) {
    Slot& slot = slots[static_cast<std::size_t>(k) % in_flight];
    s.blockForces(slot.buffer, b, thread, s.window_worst_[static_cast<std::size_t>(k)],
                  slot.zeroed);
  }

  void correct(std::int64_t k, std::size_t begin, std::size_t end, std::size_t thread) {
    const int buffer = slots[static_cast<std::size_t>(k) % in_flight].buffer;
    if (k == 0 && copying) keepStart(begin, end);
    s.correctAndPredict(buffer, begin, end, kept(k));
    if (checked(k) && k + 1 < steps &&
        !s.correctedStateOk(begin, end, offsetAt(first_step + k + 1)))
      state_bad[thread] = 1;
    // The next step's pair-list test, on what was just written.
    const Predicted& ahead = s.pred_[s.next(buffer)];
    s.window_leaders_[static_cast<std::size_t>(k) + 1].add(s.neighbors_.largestDisplacements(
        s.px_.data(), ahead.y, offsetAt(first_step + k + 2), begin, end));
  }

  // Its powers, before its buffers are taken up again.
  void finish(std::int64_t k) {
    const int buffer = slots[static_cast<std::size_t>(k) % in_flight].buffer;
    s.window_power_[static_cast<std::size_t>(k)] = s.powersOf(buffer);
  }

  // The Gear values of [begin, end) at the window's start, for taking it
  // again (the first step copies them as it goes).
  void keepStart(std::size_t begin, std::size_t end) {
    for (std::size_t k = 0; k < s.window_start_.size(); ++k) {
      const std::vector<double>& from = s.gearValues(k);
      std::copy(from.data() + begin, from.data() + end, s.window_start_[k].data() + begin);
    }
  }

  bool stateBad() const {
    return std::any_of(state_bad.begin(), state_bad.end(), [](char b) { return b != 0; });
  }

  Simulation& s;
  const std::int64_t first_step, steps;
  const int first_buffer;
  const std::int64_t buffers;
  const std::size_t in_flight;
  const bool keep_last;
  bool copying = false;  // the first step copies the Gear values (beginWindow)
  // A cache line each, as the scheduler's: blocks of different steps are
  // taken by different threads, and `zeroed` moves with every block.
  struct alignas(64) Slot {
    int buffer = 0;
    std::size_t zeroed = 0;  // force sums zeroed up to here
  };
  std::array<Slot, kMaxStepsInFlight> slots{};
  // Per thread (at most one per step): a checked state gone bad.
  std::array<char, kWindowMax> state_bad{};
};

std::vector<double>& Simulation::gearValues(std::size_t k) {
  GearState& g = k < 6 ? gx_ : k < 12 ? gy_ : ga_;
  return g.r[k % 6];
}

// What taking the window again needs: the Gear values at the start of this
// window or of an earlier one since the list was built (the predicted state
// follows from them; the first step copies them as it goes), the clock, the
// audit. A bound on the steps between keeps taking a window again cheap.
bool Simulation::beginWindow(std::int64_t steps) {
  constexpr std::int64_t kStepsSinceStartMax = kWindowMax;
  WindowStart& at = window_start_at_;
  const bool copying = at.step < 0 || at.builds != neighbors_.builds() ||
                       at.state_changes != state_changes_ || at.step > step_ ||
                       step_ - at.step > kStepsSinceStartMax;
  if (copying) {
    for (auto& v : window_start_) v.resize(dynamic_);
    at = {step_, cur_, neighbors_.builds(), state_changes_, audit_, last_power_, have_last_power_};
  }
  window_worst_.assign(static_cast<std::size_t>(steps), WorstOverlap{});
  window_wall_leaders_.assign(static_cast<std::size_t>(steps), NeighborList::Largest{});
  window_power_.assign(static_cast<std::size_t>(steps), std::array<double, 3>{});
  const auto in_flight = static_cast<std::size_t>(std::min<std::int64_t>(pred_.size(), steps));
  if (flight_slots_ < in_flight) {
    flights_ = std::make_unique<Flight[]>(in_flight);
    flight_slots_ = in_flight;
  }
  return copying;
}

// The first step of the window a step alone would have rebuilt the list at,
// or failed at; `steps` where none would. The walls' displacements join
// the grains' here, step by step.
std::int64_t Simulation::firstStepToTakeAgain(std::int64_t steps) {
  for (std::int64_t k = 1; k < steps; ++k)
    window_leaders_[static_cast<std::size_t>(k)].add(
        window_wall_leaders_[static_cast<std::size_t>(k)]);
  for (std::int64_t k = 0; k < steps; ++k) {
    const auto& leaders = window_leaders_[static_cast<std::size_t>(k)];
    if (!finite(leaders) || neighbors_.needsRebuild(leaders) ||
        window_worst_[static_cast<std::size_t>(k)].ratio > options_.max_overlap_ratio)
      return k;
  }
  return steps;
}

// How fast the displacements grew over the window's first `steps` steps,
// remembered with a slow decay (and a fast rise where it was taken again).
void Simulation::rememberGrowth(std::int64_t steps, bool taken_again) {
  double growth = 0.0;
  for (std::int64_t k = 0; k < steps; ++k) {
    const double d0 = displacementSum_cm(window_leaders_[static_cast<std::size_t>(k)]),
                 d1 = displacementSum_cm(window_leaders_[static_cast<std::size_t>(k) + 1]);
    if (std::isfinite(d1 - d0)) growth = std::max(growth, d1 - d0);
  }
  displacement_growth_cm_ = std::max(growth, 0.9 * displacement_growth_cm_);
  if (taken_again) displacement_growth_cm_ = std::max(growth, 2.0 * displacement_growth_cm_);
}

// Back to the copy of the window's (or an earlier window's) start, then one
// step after another: the earlier windows' steps since the copy, then this
// window's `steps` (the periodic check reads the corrected state). Returns
// the largest overlap ratio of the window's steps.
double Simulation::takeAgain(const WindowStages& w, std::int64_t steps) {
  for (std::size_t k = 0; k < window_start_.size(); ++k)
    std::copy(window_start_[k].begin(), window_start_[k].end(), gearValues(k).begin());
  const WindowStart& at = window_start_at_;
  step_ = at.step;
  cur_ = at.buffer;
  audit_ = at.audit;
  last_power_ = at.last_power;
  have_last_power_ = at.have_last_power;
  loadDynamic(cur_, 0, dynamic_);
  grain_sums_zero_ = false;  // they hold this window's sums
  if (options_.observer != nullptr)
    options_.observer->windowEnds({steps, true, w.first_step - step_});
  while (step_ < w.first_step) stepKeeping((step_ + 1) % kCheckEvery == 0);
  double worst = 0.0;
  for (std::int64_t k = 0; k < steps; ++k) {
    stepKeeping(w.kept(k));
    worst = std::max(worst, max_overlap_ratio_);
  }
  return worst;
}

// The window's steps stand: the clock, the buffer and the state after its
// last step. Returns the largest overlap ratio of its steps.
double Simulation::keepWindow(const WindowStages& w) {
  step_ = w.first_step + w.steps;
  cur_ = static_cast<int>((w.first_buffer + w.steps) % w.buffers);
  grain_sums_zero_ = gearZeroesSums(w.kept(w.steps - 1));
  const WorstOverlap& last = window_worst_.back();
  max_overlap_ratio_ = last.ratio;
  worst_pair_ = last.pair;
  dynamic_leaders_ = window_leaders_.back();
  dynamic_leaders_fresh_ = true;
  if (options_.observer != nullptr) options_.observer->windowEnds({w.steps, false, 0});
  double worst = 0.0;
  for (const WorstOverlap& o : window_worst_) worst = std::max(worst, o.ratio);
  if (step_ % kCheckEvery == 0) checkState();
  return worst;
}

double Simulation::runWindow(std::int64_t steps, bool keep_last_of_call, std::int64_t& taken) {
  const FlushSubnormals flush;
  WindowStages stages(*this, steps, keep_last_of_call);
  stages.copying = beginWindow(steps);
  const FlightPlan plan{steps,    stages.in_flight,    block_reach_.size(), kParticleBlock,
                        dynamic_, block_reach_.data(), options_.threads};
  FlightScheduler<WindowStages>(plan, flights_.get(), stages).run();
  // The audit in step order.
  for (std::int64_t k = 0; k < steps; ++k) {
    const auto& p = window_power_[static_cast<std::size_t>(k)];
    power_ = {p[0], p[1], p[2], 0.0};
    accumulateAudit();
  }
  // Would a step alone have rebuilt the list, or failed? (Where the state
  // check failed, which step is not known: all of them.)
  const bool state_bad = stages.stateBad();
  const std::int64_t first_again = firstStepToTakeAgain(steps);
  const std::int64_t again_at = state_bad ? steps : first_again;
  const bool again = state_bad || again_at < steps;
  rememberGrowth(std::min(steps, again_at + 1), again);
  if (!again) {
    taken = steps;
    return keepWindow(stages);
  }
  // Step by step up to the one that rebuilds the list or fails; the steps
  // after it go back to windows.
  taken = state_bad ? steps : std::min(steps, again_at + 1);
  return takeAgain(stages, taken);
}

}  // namespace shakebox
