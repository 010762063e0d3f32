#pragma once
// Steps in flight over memory: the scheduler of a window
// (Simulation::runWindow, core/simulation_pipeline.cpp).
//
// A wide box's state does not fit in the caches: one step after another
// streams every array through memory once per step. Here several steps
// follow each other through memory, each a block or two behind the one
// before it, so that what a step's Gear pass has just written is still in
// cache when the next step reads it. With threads, each takes a run of the
// steps in flight (a sweep of its own), and a thread whose steps must wait
// takes blocks of the leading step of another's run (the one whose data come
// from memory whoever reads it). The first step of a thread's run reads what
// the last of another thread's run has just written, from the other core's
// cache: timed, that costs as much as the leading step's reading from
// memory, so each thread takes a whole sweep's worth of steps, not a share
// of one sweep.
//
// Why the bytes are those of one step after another: block b's pairs (first
// particle in block b, the second after it) read the predicted state of
// particles [0, reach[b]) and add to their sums; once blocks 0 … b are done,
// block b's particles have all their forces, and the Gear pass takes them
// to the next step. The next step starts block b once the step before it
// has taken [0, reach[b]) to it. A step's blocks go in order, one thread at
// a time (its `busy` flag), and each does the same operations on the same
// operands whichever thread does it.
//
// The scheduler knows steps by number and blocks by index; what a step
// does is the Stages':
//   struct ThreadScope;  made on each thread of a parallel window while it
//                        takes steps (the engine's floating-point mode);
//   void start(std::int64_t k);  step k takes its slot (k % in_flight):
//                        its walls, its buffers. Serial for the first
//                        in_flight steps, then from the thread that ended
//                        step k − in_flight.
//   void forces(std::int64_t k, std::size_t b, std::size_t thread);
//                        block b's pair forces;
//   void correct(std::int64_t k, std::size_t begin, std::size_t end,
//                std::size_t thread);  the Gear pass of particles
//                        [begin, end), whose forces are complete;
//   void finish(std::int64_t k);  after step k's last block.
// No allocation, no virtual call, no clock.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace shakebox {

// A window's shape, as the scheduler sees it.
struct FlightPlan {
  std::int64_t steps = 0;               // the window's steps: 0 … steps − 1
  std::size_t in_flight = 0;            // slots: steps at once, ≤ steps
  std::size_t blocks = 0;               // blocks per step
  std::size_t particles_per_block = 0;  // the particles a block's Gear pass may take
  std::size_t dynamic = 0;              // the Gear pass takes particles [0, dynamic)
  // Block b of a step may go once the step before has taken particles
  // [0, reach[b]) to it; non-decreasing in b.
  const std::size_t* reach = nullptr;
  int threads = 1;
};

// A slot: the step it holds, how far that step's Gear pass has gone and
// its next block. With threads, the step after it reads `k` and `geared`
// while this one runs; a thread takes a block only while holding `busy`
// (acquire), and lets go of it (release) once the block is done.
struct alignas(64) Flight {
  std::atomic<std::int64_t> k{-1};  // step of the window; `steps`: done, nothing after it
  std::atomic<std::size_t> geared{0};
  std::atomic<std::size_t> block{0};
  std::atomic<int> busy{0};
};

template <class Stages>
class FlightScheduler {
 public:
  // `flights` holds at least plan.in_flight slots.
  FlightScheduler(const FlightPlan& plan, Flight* flights, Stages& stages)
      : plan_(plan), flights_(flights), stages_(stages) {}

  // Takes every step of the window, on plan.threads threads (at most one
  // per step); returns once all are done.
  void run() {
    for (std::size_t slot = 0; slot < plan_.in_flight; ++slot) flights_[slot].k.store(-1);
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(plan_.in_flight); ++k) start(k);
    const auto threads =
        static_cast<std::size_t>(std::clamp<std::int64_t>(plan_.threads, 1, plan_.steps));
    if (threads == 1) return takeSteps(0, 1);
#pragma omp parallel num_threads(static_cast <int>(threads))
    {
      [[maybe_unused]] const typename Stages::ThreadScope scope;
      const auto thread = static_cast<std::size_t>(omp_get_thread_num());
      if (static_cast<std::size_t>(omp_get_num_threads()) == threads)
        takeSteps(thread, threads);
      else if (thread == 0)
        takeSteps(0, 1);
    }
  }

 private:
  Flight& slotOf(std::int64_t k) const {
    return flights_[static_cast<std::size_t>(k) % plan_.in_flight];
  }

  // Step k takes over its slot from step k − in_flight, which is done.
  void start(std::int64_t k) {
    Flight& f = slotOf(k);
    f.block.store(0, std::memory_order_relaxed);
    stages_.start(k);
    f.geared.store(0, std::memory_order_relaxed);
    f.k.store(k, std::memory_order_release);
  }

  // Whether step k may take block b: the step before it has taken the
  // particles that block reads to step k (or is done).
  bool mayTake(std::int64_t k, std::size_t b) const {
    if (k == 0) return true;
    const Flight& before = slotOf(k - 1);
    const std::int64_t held = before.k.load(std::memory_order_acquire);
    if (held > k - 1) return true;
    return held == k - 1 && before.geared.load(std::memory_order_acquire) >= plan_.reach[b];
  }

  // Whether the step in f (k, read with it) has a block left that may go.
  bool ready(const Flight& f, std::int64_t k) const {
    if (k < 0 || k >= plan_.steps) return false;
    const std::size_t b = f.block.load(std::memory_order_relaxed);
    return b < plan_.blocks && mayTake(k, b);
  }

  bool unfinished() const {
    for (std::size_t slot = 0; slot < plan_.in_flight; ++slot) {
      const std::int64_t k = flights_[slot].k.load(std::memory_order_relaxed);
      if (k >= 0 && k < plan_.steps &&
          flights_[slot].block.load(std::memory_order_relaxed) < plan_.blocks)
        return true;
    }
    return false;
  }

  // The youngest step of the thread's own slots [lo, hi) that may go on,
  // else the oldest of the others' (the leading step); null if none. Its
  // step number in `pick_k`.
  Flight* pick(std::size_t lo, std::size_t hi, std::int64_t& pick_k) const {
    Flight* chosen = nullptr;
    for (const bool own : {true, false}) {
      for (std::size_t slot = 0; slot < plan_.in_flight; ++slot) {
        if ((slot >= lo && slot < hi) != own) continue;
        Flight& f = flights_[slot];
        const std::int64_t k = f.k.load(std::memory_order_acquire);
        if (f.busy.load(std::memory_order_relaxed) != 0 || !ready(f, k)) continue;
        if (chosen == nullptr || (own ? k > pick_k : k < pick_k)) {
          chosen = &f;
          pick_k = k;
        }
      }
      if (chosen != nullptr) return chosen;
    }
    return nullptr;
  }

  // The next block of step k (its slot f held): forces, then the Gear pass
  // of the particles they completed.
  void takeBlock(Flight& f, std::int64_t k, std::size_t thread) {
    const std::size_t b = f.block.load(std::memory_order_relaxed);
    stages_.forces(k, b, thread);
    const std::size_t geared = f.geared.load(std::memory_order_relaxed);
    const std::size_t end = std::min((b + 1) * plan_.particles_per_block, plan_.dynamic);
    if (end > geared) {
      stages_.correct(k, geared, end, thread);
      f.geared.store(end, std::memory_order_release);
    }
    f.block.store(b + 1, std::memory_order_relaxed);
    if (b + 1 < plan_.blocks) return;
    // Done: a step in_flight later takes the slot.
    stages_.finish(k);
    if (k + static_cast<std::int64_t>(plan_.in_flight) < plan_.steps)
      start(k + static_cast<std::int64_t>(plan_.in_flight));
    else
      f.k.store(plan_.steps, std::memory_order_release);
  }

  // One thread's part: the steps of slots [lo, hi) (one thread: all), the
  // youngest of them that may go on first so that they keep close, and a
  // block of another's where none of its own may.
  void takeSteps(std::size_t thread, std::size_t threads) {
    const std::size_t lo = thread * plan_.in_flight / threads,
                      hi = (thread + 1) * plan_.in_flight / threads;
    while (unfinished()) {
      std::int64_t k = -1;
      Flight* f = pick(lo, hi, k);
      if (f == nullptr || f->busy.exchange(1, std::memory_order_acquire) != 0) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
        continue;
      }
      // Taken: still that step, with a block that may go? (Another thread
      // may have taken a block of it, or finished it, since.)
      if (f->k.load(std::memory_order_relaxed) == k && ready(*f, k)) takeBlock(*f, k, thread);
      f->busy.store(0, std::memory_order_release);
    }
  }

  const FlightPlan& plan_;
  Flight* flights_;
  Stages& stages_;
};

}  // namespace shakebox
