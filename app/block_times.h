#pragma once
// bench --block-times: where the windows' steps took their time, by the
// step's place in its sweep (core's Simulation::BlockTimes, summed over runs
// with its +=), printed as a table or as JSON.
#include <string>

#include "core/simulation.h"

namespace shakebox::app {

// The table (Markdown, indented under bench's lines), or a line saying that
// no step went in a window.
void printBlockTimes(const Simulation::BlockTimes& times);
// {"blocks_per_step": N, "window_steps": N, "places": [{"place": 0, "thread": 0,
// "own_blocks": N, "own_us_per_block": x, "other_blocks": N, "other_us_per_block": x}, ...],
// "outside_blocks": [fraction of each thread's time in the windows]}
std::string blockTimesJson(const Simulation::BlockTimes& times);

}  // namespace shakebox::app
