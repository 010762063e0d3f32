#pragma once
// report.md of a study: what was run, per quantity a table of the cases
// (n, mean, spread between realisations, standard error, interval; waiting
// times by survival analysis) with its figure, the failed runs with their
// messages, every run, and the machine.
#include <string>
#include <vector>

#include "study/cases.h"
#include "study/draw.h"
#include "study/results.h"

namespace shakebox::study {

struct ReportContext {
  std::string command;
  int workers = 1;
  double total_wall_s = 0.0;
  double simulate_wall_s = 0.0;
};

// Below this many runs with a value a case's spread is not judged.
inline constexpr std::size_t kFewRuns = 3;

void writeStudyReport(const std::string& path, const StudyPlan& plan, const StudyResults& results,
                      const std::vector<StudyFigure>& figures, const ReportContext& context);

// One cell of the tables: "12.3 ± 0.4 (n = 5, sd 0.9, 95 % [11.6, 13.1])".
std::string describeSummary(const QuantitySummary& q);

}  // namespace shakebox::study
