#pragma once
// How the study's reports print a number: `digits` significant digits, "–"
// for a missing value, "∞" / "−∞" for an unbounded interval end.
#include <string>

namespace shakebox::study {

std::string reportNumber(double v, int digits = 3);

// A run's wall time in a runs table: "12.5 s" simulated by this call,
// "12.5 s (cached: an earlier call)" when recorded by an earlier one, else
// "cached".
std::string wallTimeText(double wall_s, bool cached, bool recorded);

}  // namespace shakebox::study
