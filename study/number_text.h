#pragma once
// How the study's reports print a number: `digits` significant digits, "–"
// for a missing value, "∞" / "−∞" for an unbounded interval end.
#include <string>

namespace shakebox::study {

std::string reportNumber(double v, int digits = 3);

}  // namespace shakebox::study
