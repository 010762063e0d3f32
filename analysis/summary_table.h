#pragma once
// The summary.csv of `shakebox study` (one row per case: `case`, the axes'
// values, `runs`, `failed`, then per measured quantity Q the columns Q_n,
// Q_mean, Q_sd, Q_sem, Q_ci_low, Q_ci_high, and for waiting_s also
// _censored, _km_median, _km_ci_low, _km_ci_high, _risen_fraction, ...),
// read and compared for `shakebox compare`: each case's Q_mean with its
// standard error Q_sem between realisations (analysis/consistency.h). An
// empty cell is a value not measured (no standard error with n < 2, no mean
// of a waiting time when a run was censored): reported, not judged.
#include <map>
#include <string>
#include <vector>

#include "analysis/consistency.h"

namespace shakebox::analysis {

struct SummaryTable {
  std::string path;
  std::vector<std::string> columns;
  // Rows by the `case` column, in file order of first appearance.
  std::vector<std::string> cases;
  std::map<std::string, std::vector<std::string>> rows;  // cells, as in the file
};

// True when the file's first line is a header starting with `case` and
// holding at least one `_mean` and one `_sem` column. Never throws.
bool isSummaryCsv(const std::string& path);

// Throws analysis::Error naming the file (and line) when it cannot be read,
// a row has another number of cells than the header, or a case repeats.
SummaryTable readSummaryCsv(const std::string& path);

// Case by case (matched by the `case` column), quantity by quantity
// (`<Q>_mean` +- `<Q>_sem`, named "<Q> [<case>]"); the waiting time's
// Kaplan-Meier median and risen fraction are reported with their intervals,
// not judged (an interval is not a standard error).
NumbersComparison compareSummaries(const SummaryTable& expected, const SummaryTable& actual,
                                   const ConsistencyOptions& options);

}  // namespace shakebox::analysis
