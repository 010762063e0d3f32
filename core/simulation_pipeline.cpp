// Steps in flight over memory (Simulation::runWindow).
//
// A wide box's state does not fit in the caches: one step after another
// streams every array through memory once per step. Here several steps
// follow each other through memory, each a block or two behind the one
// before it, so that what a step's Gear pass has just written is still in
// cache when the next step reads it. With threads, each takes a run of the
// steps in flight (steps_in_flight_per_thread of them), and a thread whose
// steps must wait takes blocks of the leading step (see takeSteps). The
// first step of a thread's run reads what the last of another thread's run
// has just written, from the other core's cache: timed, that costs as much
// as the leading step's reading from memory (10^5 grains, 2 threads: 44-54
// against 27-38 thousand cycles per block for the others), so each thread
// takes a whole sweep's worth of steps, not a share of one sweep (8 in
// flight split 4 + 4 ran 0.95x of 8 + 8 at 10^5 grains, 0.91x at 2·10^5).
//
// Why the bytes are those of one step after another: block b's pairs (first
// particle in block b, the second after it) read the predicted state of
// particles [b·kParticleBlock, block_reach_[b]) and add to their sums; once
// blocks 0 … b are done, block b's particles have all their forces, and the
// Gear pass takes them to the next step. The next step starts block b once
// the step before it has taken [0, block_reach_[b]) to it; everything a
// block does per particle is in the same order, with the same operands, as
// in a step alone. Each
// particle's x, v_x, spin and Gear values are read by the steps in turn, each
// between the previous step's Gear pass and its own, so one array serves
// them all; so do the grains' y, v_y and force sums, whose buffers (one per
// step in flight) share the grains' part and differ in the walls' (their y
// and v_y change from step to step), each taken up again only once its step
// is done.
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
#include "core/fpu.h"
#include "core/simulation.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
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
// Adds from[i] to to[i], to grown (with zeros) to from's length first.
template <typename T>
void addEach(std::vector<T>& to, const std::vector<T>& from) {
  if (to.size() < from.size()) to.resize(from.size());
  for (std::size_t i = 0; i < from.size(); ++i) to[i] += from[i];
}
}  // namespace

void Simulation::timeBlocks(bool on) {
  timing_blocks_ = on;
  place_times_.clear();
  block_times_ = {};
}

Simulation::BlockTimes& Simulation::BlockTimes::operator+=(const BlockTimes& o) {
  addEach(places, o.places);
  addEach(window_s, o.window_s);
  addEach(block_s, o.block_s);
  window_steps += o.window_steps;
  if (o.blocks_per_step > 0) blocks_per_step = o.blocks_per_step;
  if (o.particles_per_block > 0) particles_per_block = o.particles_per_block;
  return *this;
}

Simulation::BlockTimes Simulation::blockTimes() const {
  BlockTimes times = block_times_;
  // Each thread's places, its own marked with its number (Place::+=).
  for (const auto& own : place_times_) addEach(times.places, own);
  return times;
}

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
    buildPairList(buffer);
    if (!must_build) ++window_stats_.builds_ahead;
    dynamic_leaders_fresh_ = false;
    leaders = displacements();
    room = stepsTheSkinAllows(leaders);
  }
  length = std::min(length, room);
  window_leaders_.assign(static_cast<std::size_t>(length) + 1, NeighborList::Largest{});
  window_leaders_[0] = leaders;
  return length >= 2 ? length : 0;
}

double Simulation::runWindow(std::int64_t steps, bool keep_last_of_call, std::int64_t& taken) {
  const FlushSubnormals flush;
  const std::int64_t first_step = step_;
  const int first_buffer = cur_;
  const auto buffers = static_cast<std::int64_t>(pred_.size());
  // A step keeps its corrected state where one at a time would: the last,
  // and those the periodic check reads. Those inside the window are checked
  // block by block as their Gear pass writes them (a later step in flight
  // writes each block only after that).
  auto checked = [&](std::int64_t k) { return (first_step + k + 1) % kCheckEvery == 0; };
  auto kept = [&](std::int64_t k) { return checked(k) || (keep_last_of_call && k + 1 == steps); };
  const double dt = options_.dt_s;
  // What taking the window again needs: the Gear values at the start of
  // this window or of an earlier one since the list was built (the predicted
  // state follows from them; the first step copies them as it goes), the
  // clock, the audit. A bound on the steps between keeps taking a window
  // again cheap.
  constexpr std::int64_t kStepsSinceStartMax = kWindowMax;
  WindowStart& at_start = window_start_at_;
  const bool copying = at_start.step < 0 || at_start.builds != neighbors_.builds() ||
                       at_start.state_changes != state_changes_ || at_start.step > first_step ||
                       first_step - at_start.step > kStepsSinceStartMax;
  if (copying) {
    for (auto& v : window_start_) v.resize(dynamic_);
    at_start = {first_step, first_buffer, neighbors_.builds(), state_changes_,
                audit_,     last_power_,  have_last_power_};
  }
  const std::array<std::vector<double>*, 18> gear = {
      &gx_.r[0], &gx_.r[1], &gx_.r[2], &gx_.r[3], &gx_.r[4], &gx_.r[5],
      &gy_.r[0], &gy_.r[1], &gy_.r[2], &gy_.r[3], &gy_.r[4], &gy_.r[5],
      &ga_.r[0], &ga_.r[1], &ga_.r[2], &ga_.r[3], &ga_.r[4], &ga_.r[5]};
  auto keepStart = [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = 0; k < gear.size(); ++k)
      std::copy(gear[k]->data() + begin, gear[k]->data() + end, window_start_[k].data() + begin);
  };
  window_worst_.assign(static_cast<std::size_t>(steps), WorstOverlap{});

  const std::size_t blocks = block_reach_.size();
  const auto in_flight = static_cast<std::size_t>(std::min(buffers, steps));
  // Only windows of all the steps in flight are timed: a shorter one's
  // places are not those of the others.
  const bool timing = timing_blocks_ && static_cast<std::int64_t>(in_flight) == buffers;
  if (flight_slots_ < in_flight) {
    flights_ = std::make_unique<Flight[]>(in_flight);
    flight_slots_ = in_flight;
  }
  window_wall_leaders_.assign(static_cast<std::size_t>(steps), NeighborList::Largest{});
  window_power_.assign(static_cast<std::size_t>(steps), std::array<double, 3>{});
  // Step k lives in slot k % in_flight, taking it over from step k −
  // in_flight once that one is done.
  auto start = [&](std::int64_t k) {
    Flight& f = flights_[static_cast<std::size_t>(k) % in_flight];
    f.buffer = static_cast<int>((first_buffer + k) % buffers);
    f.block.store(0, std::memory_order_relaxed);
    // The Gear pass of the step before zeroed the grains' sums unless it
    // kept its state (mayTake orders it before this step's blocks).
    f.zeroed = (k == 0 ? grain_sums_zero_ : gearZeroesSums(kept(k - 1))) ? dynamic_ : 0;
    const std::int64_t step = first_step + k;
    if (k > 0) {
      loadWalls(f.buffer, static_cast<double>(step + 1) * dt);
      const Predicted& at = pred_[f.buffer];
      window_wall_leaders_[static_cast<std::size_t>(k)] =
          neighbors_.largestDisplacements(px_.data(), at.y, at.offset_cm, dynamic_, n_);
    }
    zeroForces(f.buffer, dynamic_, n_);
    f.geared.store(0, std::memory_order_relaxed);
    f.k.store(k, std::memory_order_release);
  };
  // Whether step k may take block b: the step before it has taken the
  // grains that block reads to step k (or is done).
  auto mayTake = [&](std::int64_t k, std::size_t b) {
    if (k == 0) return true;
    const Flight& before = flights_[static_cast<std::size_t>(k - 1) % in_flight];
    const std::int64_t held = before.k.load(std::memory_order_acquire);
    if (held > k - 1) return true;
    return held == k - 1 && before.geared.load(std::memory_order_acquire) >= block_reach_[b];
  };
  auto advanceBlock = [&](Flight& f, std::int64_t k, std::size_t thread, bool& state_bad_here) {
    const std::size_t b = f.block.load(std::memory_order_relaxed);
    blockForces(f.buffer, b, thread, window_worst_[static_cast<std::size_t>(k)], f.zeroed);
    const std::size_t geared = f.geared.load(std::memory_order_relaxed);
    const std::size_t end = std::min((b + 1) * kParticleBlock, dynamic_);
    if (end > geared) {
      if (k == 0 && copying) keepStart(geared, end);
      correctAndPredict(f.buffer, geared, end, kept(k));
      if (checked(k) && k + 1 < steps)
        state_bad_here =
            state_bad_here ||
            !correctedStateOk(geared, end,
                              drive_.offset_cm(static_cast<double>(first_step + k + 1) * dt));
      // The next step's pair-list test, on what was just written.
      const Predicted& ahead = pred_[next(f.buffer)];
      const double offset = drive_.offset_cm(static_cast<double>(first_step + k + 2) * dt);
      window_leaders_[static_cast<std::size_t>(k) + 1].add(
          neighbors_.largestDisplacements(px_.data(), ahead.y, offset, geared, end));
      f.geared.store(end, std::memory_order_release);
    }
    f.block.store(b + 1, std::memory_order_relaxed);
  };
  // Each thread takes the steps of a run of slots (one thread: all), the
  // youngest of them that may go on first, so that they keep close; a step
  // done hands its slot to the step in_flight later. A thread none of whose
  // steps may go takes a block of the oldest step of another run that may
  // (the leading step, whose data comes from memory whoever reads it: the
  // thread that has it would otherwise carry more than its share). A thread
  // takes a block only while it holds its step's `busy` flag, so the blocks
  // of a step go in order, and each does the same operations on the same
  // operands whichever thread does it.
  using Clock = std::chrono::steady_clock;
  auto takeSteps = [&](std::size_t thread, std::size_t threads, bool& state_bad_here) {
    const std::size_t lo = thread * in_flight / threads, hi = (thread + 1) * in_flight / threads;
    const Clock::time_point entered = timing ? Clock::now() : Clock::time_point{};
    double in_blocks_s = 0.0;
    if (timing)
      for (std::size_t p = lo; p < hi; ++p)
        place_times_[thread][p].thread = static_cast<int>(thread);
    auto leave = [&] {
      if (!timing) return;
      block_times_.window_s[thread] +=
          std::chrono::duration<double>(Clock::now() - entered).count();
      block_times_.block_s[thread] += in_blocks_s;
    };
    // Whether the step in f (k, read with it) has a block left and may take it.
    auto ready = [&](const Flight& f, std::int64_t k) {
      if (k < 0 || k >= steps) return false;
      const std::size_t b = f.block.load(std::memory_order_relaxed);
      return b < blocks && mayTake(k, b);
    };
    for (;;) {
      bool unfinished = false;
      for (std::size_t slot = 0; slot < in_flight && !unfinished; ++slot) {
        const std::int64_t k = flights_[slot].k.load(std::memory_order_relaxed);
        unfinished =
            k >= 0 && k < steps && flights_[slot].block.load(std::memory_order_relaxed) < blocks;
      }
      if (!unfinished) return leave();
      // The youngest own step that may go, else the oldest of the others'.
      Flight* pick = nullptr;
      std::int64_t pick_k = -1;
      bool pick_own = false;
      for (const bool own : {true, false}) {
        pick_own = own;
        for (std::size_t slot = 0; slot < in_flight; ++slot) {
          if ((slot >= lo && slot < hi) != own) continue;
          Flight& f = flights_[slot];
          const std::int64_t k = f.k.load(std::memory_order_acquire);
          if (f.busy.load(std::memory_order_relaxed) != 0 || !ready(f, k)) continue;
          if (pick == nullptr || (own ? k > pick_k : k < pick_k)) {
            pick = &f;
            pick_k = k;
          }
        }
        if (pick != nullptr) break;
      }
      if (pick == nullptr || pick->busy.exchange(1, std::memory_order_acquire) != 0) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
        continue;
      }
      // Taken: still that step, with a block that may go? (Another thread
      // may have taken a block of it, or finished it, since.)
      if (pick->k.load(std::memory_order_relaxed) != pick_k || !ready(*pick, pick_k)) {
        pick->busy.store(0, std::memory_order_release);
        continue;
      }
      const Clock::time_point began = timing ? Clock::now() : Clock::time_point{};
      advanceBlock(*pick, pick_k, thread, state_bad_here);
      if (timing) {
        const double s = std::chrono::duration<double>(Clock::now() - began).count();
        in_blocks_s += s;
        BlockTimes::Place& place =
            place_times_[thread][static_cast<std::size_t>(pick_k) % in_flight];
        (pick_own ? place.own_blocks : place.other_blocks) += 1;
        (pick_own ? place.own_s : place.other_s) += s;
      }
      if (pick->block.load(std::memory_order_relaxed) == blocks) {
        // Done: its powers, before its buffers are taken up again.
        window_power_[static_cast<std::size_t>(pick_k)] = powersOf(pick->buffer);
        if (pick_k + static_cast<std::int64_t>(in_flight) < steps)
          start(pick_k + static_cast<std::int64_t>(in_flight));
        else
          pick->k.store(steps, std::memory_order_release);  // done, and nothing after it
      }
      pick->busy.store(0, std::memory_order_release);
    }
  };
  for (std::size_t slot = 0; slot < in_flight; ++slot) flights_[slot].k.store(-1);
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(in_flight); ++k) start(k);
  const auto threads =
      static_cast<std::size_t>(std::clamp<std::int64_t>(options_.threads, 1, steps));
  if (timing) {
    if (place_times_.size() < threads) place_times_.resize(threads);
    for (std::size_t t = 0; t < threads; ++t)
      if (place_times_[t].size() < in_flight) place_times_[t].resize(in_flight);
    for (auto* v : {&block_times_.window_s, &block_times_.block_s})
      if (v->size() < threads) v->resize(threads, 0.0);
    block_times_.window_steps += steps;
    block_times_.blocks_per_step = blocks;
    block_times_.particles_per_block = kParticleBlock;
  }
  bool state_bad = false;
  if (threads > 1) {
    std::vector<char> bad(threads, 0);
#pragma omp parallel num_threads(static_cast <int>(threads))
    {
      const FlushSubnormals flush_here;
      const auto thread = static_cast<std::size_t>(omp_get_thread_num());
      bool bad_here = false;
      if (static_cast<std::size_t>(omp_get_num_threads()) == threads)
        takeSteps(thread, threads, bad_here);
      else if (thread == 0)
        takeSteps(0, 1, bad_here);
      bad[thread] = bad_here;
    }
    for (const char b : bad) state_bad = state_bad || b;
  } else {
    takeSteps(0, 1, state_bad);
  }
  // The audit in step order.
  for (std::int64_t k = 0; k < steps; ++k) {
    const auto& p = window_power_[static_cast<std::size_t>(k)];
    power_ = {p[0], p[1], p[2], 0.0};
    accumulateAudit();
    if (k > 0)
      window_leaders_[static_cast<std::size_t>(k)].add(
          window_wall_leaders_[static_cast<std::size_t>(k)]);
  }

  // Would a step alone have rebuilt the list, or failed?
  bool again = state_bad;
  std::int64_t again_at = steps;
  for (std::int64_t k = 0; k < steps && !again; ++k) {
    const auto& leaders = window_leaders_[static_cast<std::size_t>(k)];
    if (!finite(leaders) || neighbors_.needsRebuild(leaders) ||
        window_worst_[static_cast<std::size_t>(k)].ratio > options_.max_overlap_ratio) {
      again = true;
      again_at = k;
    }
  }
  // How fast the displacements grew, remembered with a slow decay.
  double growth = 0.0;
  for (std::int64_t k = 0; k < std::min(steps, again_at + 1); ++k) {
    const double d0 = displacementSum_cm(window_leaders_[static_cast<std::size_t>(k)]),
                 d1 = displacementSum_cm(window_leaders_[static_cast<std::size_t>(k) + 1]);
    if (std::isfinite(d1 - d0)) growth = std::max(growth, d1 - d0);
  }
  displacement_growth_cm_ = std::max(growth, 0.9 * displacement_growth_cm_);

  ++window_stats_.windows;
  if (again) {
    ++window_stats_.taken_again;
    displacement_growth_cm_ = std::max(growth, 2.0 * displacement_growth_cm_);
    for (std::size_t k = 0; k < gear.size(); ++k)
      std::copy(window_start_[k].begin(), window_start_[k].end(), gear[k]->begin());
    step_ = at_start.step;
    cur_ = at_start.buffer;
    audit_ = at_start.audit;
    last_power_ = at_start.last_power;
    have_last_power_ = at_start.have_last_power;
    loadDynamic(cur_, 0, dynamic_);
    grain_sums_zero_ = false;  // they hold this window's sums
    // The earlier windows' steps since the copy, again (the periodic check
    // as before: it reads the corrected state).
    window_stats_.replayed += first_step - step_;
    while (step_ < first_step) stepKeeping((step_ + 1) % kCheckEvery == 0);
    // Step by step up to the one that rebuilds the list or fails (where the
    // state check failed, which step is not known: all of them); the steps
    // after it go back to windows.
    taken = state_bad ? steps : std::min(steps, again_at + 1);
    double worst = 0.0;
    for (std::int64_t k = 0; k < taken; ++k) {
      stepKeeping(kept(k));
      worst = std::max(worst, max_overlap_ratio_);
    }
    return worst;
  }
  taken = steps;
  window_stats_.steps += steps;

  step_ = first_step + steps;
  cur_ = static_cast<int>((first_buffer + steps) % buffers);
  grain_sums_zero_ = gearZeroesSums(kept(steps - 1));
  const WorstOverlap& last = window_worst_.back();
  max_overlap_ratio_ = last.ratio;
  worst_pair_ = last.pair;
  dynamic_leaders_ = window_leaders_.back();
  dynamic_leaders_fresh_ = true;
  double worst = 0.0;
  for (const WorstOverlap& w : window_worst_) worst = std::max(worst, w.ratio);
  if (step_ % kCheckEvery == 0) checkState();
  return worst;
}

}  // namespace shakebox
