#pragma once
// A study's tables: results.csv (one row per run), summary.csv (one row per
// case) and summary.h5 (the same, with each column's unit and definition as
// attributes, the study file and the statistics' methods at the root). Empty
// CSV cells are values not measured; "inf" is an interval end beyond every
// run.
#include <string>
#include <vector>

#include "study/cases.h"
#include "study/results.h"

namespace shakebox::study {

// The columns of summary.csv for one quantity, in order: _n, _mean, _sd,
// _sem, _ci_low, _ci_high; for waiting_s also _censored, _km_median,
// _km_ci_low, _km_ci_high, _risen_fraction, _risen_ci_low, _risen_ci_high.
struct Column {
  std::string name;
  std::string unit;
  std::string description;
  std::vector<double> values;  // one per case
};
std::vector<Column> summaryColumns(const StudyResults& results);

void writeResultsCsv(const std::string& path, const StudyPlan& plan, const StudyResults& results);
void writeSummaryCsv(const std::string& path, const StudyPlan& plan, const StudyResults& results);
void writeSummaryH5(const std::string& path, const StudyPlan& plan, const StudyResults& results);

// A number as written in the tables: %.10g, "" for NaN, "inf"/"-inf".
std::string cellNumber(double v);
// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& text);

}  // namespace shakebox::study
