#pragma once
// bench --in-turn: one thread against several, timed in turn. Two engines
// from the same packing take the same steps, a chunk at a time each, the
// order alternating from pair to pair (1, N, N, 1, 1, N, ...), so that each
// pair of chunks times the same steps of the motion under the same minute of
// the host. On a shared VM whose cores change speed by 15-30 % from minute to
// minute, runs minutes apart do not resolve a
// two-thread ratio; chunks seconds apart do.
#include <vector>

#include "core/drive.h"
#include "core/simulation.h"
#include "core/system.h"

namespace shakebox::app {

struct InTurnTimes {
  // Seconds of each chunk, pair by pair: one thread, then the other count.
  std::vector<double> one_s, many_s;
  // Whether both engines ended in the same state, to the bit (positions,
  // velocities, angles, spins): the engine's promise, checked here at the
  // size and thread count being timed.
  bool same_state = false;
};

// `one` and `many` differ in their thread count only. Each engine first
// takes `warm_up` untimed steps; then `steps` timed, `chunk` at a time.
InTurnTimes timeInTurn(const System& system, const SimulationOptions& one,
                       const SimulationOptions& many, const DriveSpec& drive, long warm_up,
                       long steps, long chunk);

// The pairs' ratios (one thread's time over the other's), in pair order.
std::vector<double> pairRatios(const InTurnTimes& times);

}  // namespace shakebox::app
