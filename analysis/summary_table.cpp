#include "analysis/summary_table.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>

#include "analysis/error.h"
#include "analysis/summary.h"

namespace shakebox::analysis {

namespace {

// One CSV line into fields; a quoted field may hold commas and doubled quotes
// (what the study writes). Line breaks inside quotes are not used there.
std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The quantities of a header: every Q with both Q_mean and Q_sem, in order.
std::vector<std::string> quantities(const std::vector<std::string>& columns) {
  const std::set<std::string> names(columns.begin(), columns.end());
  std::vector<std::string> out;
  for (const std::string& c : columns) {
    if (!endsWith(c, "_mean")) continue;
    const std::string q = c.substr(0, c.size() - 5);
    if (names.count(q + "_sem")) out.push_back(q);
  }
  return out;
}

// A cell as a number: NaN for an empty cell; "inf" and "-inf" as written.
double cellValue(const SummaryTable& t, const std::string& row, const std::string& column) {
  const auto it = std::find(t.columns.begin(), t.columns.end(), column);
  if (it == t.columns.end()) return std::nan("");
  const std::string& cell = t.rows.at(row)[static_cast<std::size_t>(it - t.columns.begin())];
  if (cell.empty()) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end == cell.c_str() || *end != '\0') {
    throw Error(t.path + ": case '" + row + "', column " + column + ": '" + cell +
                "' is not a number");
  }
  return v;
}

// Q_mean +- Q_sem of one case; no sigma when the sem is empty or n < 2.
Measured meanWithSem(const SummaryTable& t, const std::string& row, const std::string& q) {
  const double mean = cellValue(t, row, q + "_mean");
  const double sem = cellValue(t, row, q + "_sem");
  const double n = cellValue(t, row, q + "_n");
  const bool has = std::isfinite(sem) && (std::isnan(n) || n >= 2.0);
  return Measured{mean, has ? sem : 0.0, has};
}

std::string interval(const SummaryTable& t, const std::string& row, const std::string& low,
                     const std::string& high) {
  return format("[%.4g, %.4g]", cellValue(t, row, low), cellValue(t, row, high));
}

void compareQuantityOfCase(const SummaryTable& e, const SummaryTable& a, const std::string& row,
                           const std::string& q, const ConsistencyOptions& options,
                           NumbersComparison& out) {
  const std::string name = q + " [" + row + "]";
  const Measured me = meanWithSem(e, row, q), ma = meanWithSem(a, row, q);
  if (std::isnan(me.value) || std::isnan(ma.value)) {
    QuantityComparison c = compareQuantity(name, "", me, ma, options);
    c.agreement = Agreement::NotJudged;
    c.note = q == "waiting_s" ? "no mean: a run was censored (see the Kaplan-Meier median)"
                              : "not measured on one side or both";
    out.quantities.push_back(std::move(c));
    return;
  }
  QuantityComparison c = compareQuantity(name, "", me, ma, options);
  if (c.agreement != Agreement::NotJudged) {
    c.note = format("mean +- standard error over %.0f and %.0f runs", cellValue(e, row, q + "_n"),
                    cellValue(a, row, q + "_n"));
  } else {
    c.note = "standard error needs two runs or more";
  }
  out.quantities.push_back(std::move(c));
}

// The waiting time's survival numbers, reported with their intervals.
void reportSurvival(const SummaryTable& e, const SummaryTable& a, const std::string& row,
                    NumbersComparison& out) {
  const std::vector<std::string>& cols = e.columns;
  if (std::find(cols.begin(), cols.end(), "waiting_s_km_median") == cols.end()) return;
  QuantityComparison km =
      compareQuantity("waiting_s_km_median [" + row + "]", "s",
                      Measured{cellValue(e, row, "waiting_s_km_median"), 0.0, false},
                      Measured{cellValue(a, row, "waiting_s_km_median"), 0.0, false}, {});
  km.note = "95 % intervals " + interval(e, row, "waiting_s_km_ci_low", "waiting_s_km_ci_high") +
            " and " + interval(a, row, "waiting_s_km_ci_low", "waiting_s_km_ci_high") +
            " (an interval, not a standard error)";
  out.quantities.push_back(std::move(km));
  QuantityComparison risen =
      compareQuantity("waiting_s_risen_fraction [" + row + "]", "1",
                      Measured{cellValue(e, row, "waiting_s_risen_fraction"), 0.0, false},
                      Measured{cellValue(a, row, "waiting_s_risen_fraction"), 0.0, false}, {});
  risen.note = "Wilson 95 % intervals " +
               interval(e, row, "waiting_s_risen_ci_low", "waiting_s_risen_ci_high") + " and " +
               interval(a, row, "waiting_s_risen_ci_low", "waiting_s_risen_ci_high");
  out.quantities.push_back(std::move(risen));
}

}  // namespace

bool isSummaryCsv(const std::string& path) {
  std::ifstream in(path);
  std::string header;
  if (!in || !std::getline(in, header)) return false;
  const std::vector<std::string> columns = splitCsvLine(header);
  return !columns.empty() && columns[0] == "case" && !quantities(columns).empty();
}

SummaryTable readSummaryCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the summary table");
  SummaryTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line)) throw Error(path + ": empty file, no header line");
  t.columns = splitCsvLine(line);
  if (t.columns[0] != "case" || quantities(t.columns).empty()) {
    throw Error(path +
                ": not a study summary (the header must start with 'case' and hold "
                "<quantity>_mean and <quantity>_sem columns)");
  }
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> cells = splitCsvLine(line);
    if (cells.size() != t.columns.size()) {
      throw Error(format("%s: line %zu has %zu cells, the header %zu", path.c_str(), number,
                         cells.size(), t.columns.size()));
    }
    if (t.rows.count(cells[0])) {
      throw Error(format("%s: line %zu repeats case '%s'", path.c_str(), number, cells[0].c_str()));
    }
    t.cases.push_back(cells[0]);
    t.rows[cells[0]] = std::move(cells);
  }
  return t;
}

NumbersComparison compareSummaries(const SummaryTable& expected, const SummaryTable& actual,
                                   const ConsistencyOptions& options) {
  NumbersComparison out;
  const std::vector<std::string> qe = quantities(expected.columns), qa = quantities(actual.columns);
  for (const std::string& q : qe) {
    if (std::find(qa.begin(), qa.end(), q) == qa.end()) {
      out.quantities.push_back(oneSided(q, "", true, {}));
    }
  }
  for (const std::string& q : qa) {
    if (std::find(qe.begin(), qe.end(), q) == qe.end()) {
      out.quantities.push_back(oneSided(q, "", false, {}));
    }
  }
  for (const std::string& row : expected.cases) {
    if (!actual.rows.count(row)) {
      out.quantities.push_back(oneSided("case " + row, "", true, {}));
      continue;
    }
    for (const std::string& q : qe) {
      if (std::find(qa.begin(), qa.end(), q) != qa.end()) {
        compareQuantityOfCase(expected, actual, row, q, options, out);
      }
    }
    if (std::find(qa.begin(), qa.end(), "waiting_s") != qa.end()) {
      reportSurvival(expected, actual, row, out);
    }
  }
  for (const std::string& row : actual.cases) {
    if (!expected.rows.count(row)) out.quantities.push_back(oneSided("case " + row, "", false, {}));
  }
  return out;
}

}  // namespace shakebox::analysis
