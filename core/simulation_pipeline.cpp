// Steps in flight over memory (Simulation::runWindow).
//
// A wide box's state does not fit in the caches: one step after another
// streams every array through memory once per step. Here up to
// steps_in_flight steps follow each other through memory, each a slice or
// two behind the one before it, on one thread, so that what a step's Gear
// pass has just written is still in cache when the next step reads it.
//
// Why the bytes are those of one step after another: slice c's pairs (first
// particle in slice c, the second after it) read the predicted state of
// particles [c·kSlice, slice_reach_[c]) and add to their sums; once slices
// 0 … c are done, slice c's particles have all their forces, and the Gear
// pass takes them to the next step. The next step starts slice c once the
// step before it has taken [0, slice_reach_[c]) to it; everything a slice
// does per particle is in the same order, with the same operands, as in a
// step alone, and the dissipation is still summed block by block. Each
// particle's x, v_x, spin and Gear values are read by the steps in turn, each
// between the previous step's Gear pass and its own, so one array serves
// them all; y, v_y (the walls' differ from step to step) and the force sums
// have one buffer per step in flight, taken up again only once its step is
// done.
//
// What a window cannot know in advance: whether the pair list will still do
// for every step of it (the displacements grow as it runs) and whether a
// step fails (a runaway overlap reports the corrected state of the step).
// Both are checked once it has run; where either is met, the window is taken
// again from a copy of the Gear values at its start, one step after another,
// which rebuilds the list or throws exactly where the steps alone would. The
// window's length is chosen from how fast the displacements grew, so that
// this is rare.
#include "core/fpu.h"
#include "core/simulation.h"

#include <algorithm>
#include <cmath>

namespace shakebox {

namespace {
double displacementSum_cm(const NeighborList::Largest& l) {
  return std::sqrt(l.first_cm2) + std::sqrt(l.second_cm2);
}
bool finite(const NeighborList::Largest& l) {
  return std::isfinite(l.first_cm2) && std::isfinite(l.second_cm2);
}
}  // namespace

std::int64_t Simulation::windowLength(std::int64_t remaining) {
  const std::size_t from = options_.steps_in_flight_from_grains;
  if (from == 0 || options_.steps_in_flight < 2 || !shared_buffers_ || dynamic_ < from ||
      options_.threads > 1 || options_.drag_per_s != 0.0 || check_after_step_ ||
      !neighbors_.built())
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
  if (!dynamic_leaders_fresh_)
    dynamic_leaders_ = neighbors_.largestDisplacements(px_.data(), at.y, at.offset_cm, 0, dynamic_);
  dynamic_leaders_fresh_ = true;
  NeighborList::Largest leaders = dynamic_leaders_;
  leaders.add(neighbors_.largestDisplacements(px_.data(), at.y, at.offset_cm, dynamic_, n_));
  if (!finite(leaders) || neighbors_.needsRebuild(leaders)) return 0;
  if (options_.window_lookahead) {
    // The sum of the two largest displacements grows by at most 1.25 times
    // the fastest growth per step seen lately, or the window is taken again
    // (at 10^6 grains: none in 20 rebuilds with 1.25; 1.0 took one window in
    // five again, which cost a third of the speed; 2.0 made windows shorter,
    // −5 %).
    const double room_cm = neighbors_.skin_cm() - displacementSum_cm(leaders);
    if (displacement_growth_cm_ < 0.0)
      length = std::min<std::int64_t>(length, 8);
    else if (displacement_growth_cm_ > 0.0)
      length = std::min(length, static_cast<std::int64_t>(std::floor(
                                    std::min(1e9, room_cm / (1.25 * displacement_growth_cm_)))));
  }
  window_leaders_.assign(static_cast<std::size_t>(length) + 1, NeighborList::Largest{});
  window_leaders_[0] = leaders;
  return length >= 2 ? length : 0;
}

double Simulation::runWindow(std::int64_t steps, bool keep_last_of_call) {
  const FlushSubnormals flush;
  const std::int64_t first_step = step_;
  const int first_buffer = cur_;
  const auto buffers = static_cast<std::int64_t>(pred_.size());
  // A step keeps its corrected state where one at a time would: the last,
  // and those the periodic check reads. Those inside the window are checked
  // slice by slice as their Gear pass writes them (a later step in flight
  // writes each slice only after that).
  auto checked = [&](std::int64_t k) { return (first_step + k + 1) % kCheckEvery == 0; };
  auto kept = [&](std::int64_t k) { return checked(k) || (keep_last_of_call && k + 1 == steps); };
  bool state_bad = false;
  const double dt = options_.dt_s;
  // What taking the window again needs: the Gear values (the predicted state
  // follows from them; the first step copies them as it goes), the clock,
  // the audit.
  for (auto& v : window_start_) v.resize(dynamic_);
  auto keepStart = [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = 0; k < 6; ++k) {
      std::copy(gx_.r[k].begin() + static_cast<std::ptrdiff_t>(begin),
                gx_.r[k].begin() + static_cast<std::ptrdiff_t>(end),
                window_start_[k].begin() + static_cast<std::ptrdiff_t>(begin));
      std::copy(gy_.r[k].begin() + static_cast<std::ptrdiff_t>(begin),
                gy_.r[k].begin() + static_cast<std::ptrdiff_t>(end),
                window_start_[6 + k].begin() + static_cast<std::ptrdiff_t>(begin));
      std::copy(ga_.r[k].begin() + static_cast<std::ptrdiff_t>(begin),
                ga_.r[k].begin() + static_cast<std::ptrdiff_t>(end),
                window_start_[12 + k].begin() + static_cast<std::ptrdiff_t>(begin));
    }
  };
  const EnergyAudit audit = audit_;
  const std::array<double, 4> last_power = last_power_;
  const bool have_last_power = have_last_power_;
  window_worst_.assign(static_cast<std::size_t>(steps), WorstOverlap{});

  const std::size_t slices = slice_reach_.size();
  auto start = [&](Flight& f, std::int64_t k) {
    f = Flight{k, static_cast<int>((first_buffer + k) % buffers), 0, 0, 0, 0.0, 0.0};
    const std::int64_t step = first_step + k;
    if (k > 0) {
      loadWalls(f.buffer, static_cast<double>(step + 1) * dt);
      const Predicted& at = pred_[f.buffer];
      window_leaders_[static_cast<std::size_t>(k)].add(
          neighbors_.largestDisplacements(px_.data(), at.y, at.offset_cm, dynamic_, n_));
    }
    Forces& force = force_[f.buffer];
    for (double* v : {force.x, force.y, force.torque}) std::fill(v + dynamic_, v + n_, 0.0);
  };
  auto advanceSlice = [&](Flight& f) {
    const std::size_t c = f.slice;
    Forces& force = force_[f.buffer];
    const std::size_t reach = std::max(f.zeroed, slice_reach_[c]);
    for (double* v : {force.x, force.y, force.torque}) std::fill(v + f.zeroed, v + reach, 0.0);
    f.zeroed = reach;
    pairForces(f.buffer, slice_start_[c], slice_start_[c + 1],
               window_worst_[static_cast<std::size_t>(f.k)], f.normal, f.shear);
    if ((c + 1) % kSlicesPerBlock == 0 || c + 1 == slices) {
      block_normal_[f.buffer][c / kSlicesPerBlock] = f.normal;
      block_shear_[f.buffer][c / kSlicesPerBlock] = f.shear;
      f.normal = f.shear = 0.0;
    }
    const std::size_t end = std::min((c + 1) * kSlice, dynamic_);
    if (end > f.geared) {
      if (f.k == 0) keepStart(f.geared, end);
      correctAndPredict(f.buffer, f.geared, end, kept(f.k));
      if (checked(f.k) && f.k + 1 < steps)
        state_bad =
            state_bad ||
            !correctedStateOk(f.geared, end,
                              drive_.offset_cm(static_cast<double>(first_step + f.k + 1) * dt));
      // The next step's pair-list test, on what was just written.
      const Predicted& ahead = pred_[next(f.buffer)];
      const double offset = drive_.offset_cm(static_cast<double>(first_step + f.k + 2) * dt);
      window_leaders_[static_cast<std::size_t>(f.k) + 1].add(
          neighbors_.largestDisplacements(px_.data(), ahead.y, offset, f.geared, end));
      f.geared = end;
    }
    ++f.slice;
  };

  // flights_[0] is the oldest step in flight; each later one follows the one
  // before it. The youngest that can go on does, so that they keep close.
  const auto in_flight = static_cast<std::size_t>(std::min(buffers, steps));
  flights_.resize(in_flight);
  std::size_t active = in_flight;
  for (std::size_t f = 0; f < in_flight; ++f) start(flights_[f], static_cast<std::int64_t>(f));
  std::int64_t started = static_cast<std::int64_t>(in_flight);
  while (active > 0) {
    std::size_t f = active - 1;
    while (f > 0 && (flights_[f].slice == slices ||
                     flights_[f - 1].geared < slice_reach_[flights_[f].slice]))
      --f;
    advanceSlice(flights_[f]);
    while (active > 0 && flights_[0].slice == slices) {
      // The oldest step is done: its powers, before its buffers are reused.
      stepPowers(flights_[0].buffer);
      power_[3] = 0.0;
      accumulateAudit();
      for (std::size_t g = 1; g < active; ++g) flights_[g - 1] = flights_[g];
      if (started < steps)
        start(flights_[active - 1], started++);
      else
        --active;
    }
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
  window_stats_.steps += steps;
  if (again) {
    ++window_stats_.taken_again;
    displacement_growth_cm_ = std::max(growth, 2.0 * displacement_growth_cm_);
    for (std::size_t k = 0; k < 6; ++k) {
      std::copy(window_start_[k].begin(), window_start_[k].end(), gx_.r[k].begin());
      std::copy(window_start_[6 + k].begin(), window_start_[6 + k].end(), gy_.r[k].begin());
      std::copy(window_start_[12 + k].begin(), window_start_[12 + k].end(), ga_.r[k].begin());
    }
    step_ = first_step;
    cur_ = first_buffer;
    audit_ = audit;
    last_power_ = last_power;
    have_last_power_ = have_last_power;
    loadDynamic(cur_, 0, dynamic_);
    double worst = 0.0;
    for (std::int64_t k = 0; k < steps; ++k) {
      stepKeeping(kept(k));
      worst = std::max(worst, max_overlap_ratio_);
    }
    return worst;
  }

  step_ = first_step + steps;
  cur_ = static_cast<int>((first_buffer + steps) % buffers);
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
