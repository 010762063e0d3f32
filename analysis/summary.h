#pragma once
// Human-readable one-line summaries of analysis results, shared by
// `shakebox analyze` (after a run) and `shakebox inspect` (of a file).
#include <string>
#include <vector>

#include "analysis/results.h"

namespace shakebox::analysis {

// One line per measurement present (window, surface, field, flux, intruder,
// force ring, ramp), without notes and warnings.
std::vector<std::string> describe(const AnalysisResults& results);

// printf into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace shakebox::analysis
