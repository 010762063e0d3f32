#pragma once
// What shakebox-bench times: the paper scenario (950 grains, walls,
// intruder R1 = 4 cm, f = 2.8 Hz, A = 2 cm, dt = 5e-5 s) from a settled
// packing, and wider boxes made of that packing side by side (the same layer
// height, the width grown) for the cost per particle-step against size.
#include <string>

#include "core/config.h"
#include "core/system.h"

namespace shakebox::bench {

// The scenario's config (the paper's defaults otherwise), with side walls
// or periodic sides.
Config benchConfig(Sides sides = Sides::Walls);

// Steps of one drive period (7143 at 2.8 Hz and 5e-5 s).
long stepsPerPeriod(const Config& config);

// The settled paper box: the last frame of `from_path` where given, else the
// generated packing settled with the box at rest for up to `settle_s`
// (untimed), so that the timed steps see the contact network of a real
// packing, not a falling lattice. Throws ConfigError on bad input.
System settledBox(const Config& config, const std::string& from_path, double settle_s);

// `box` repeated side by side to about `grains` grains (the intruder in the
// first copy only); the box itself where that is one copy. A periodic box
// is not repeated (throws ConfigError).
System wideBox(const System& box, const Config& config, long grains);

}  // namespace shakebox::bench
