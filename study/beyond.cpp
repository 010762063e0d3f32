#include "study/beyond.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "study/number_text.h"
#include "study/report.h"

namespace shakebox::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kListedPairs = 12;

std::string withUnit(const std::string& text, const std::string& unit) {
  return unit == "1" ? text : text + " " + unit;
}

std::string intervalText(const BeyondRow& r, const std::string& unit) {
  if (std::isnan(r.low) || std::isnan(r.high)) return "–";
  if (std::isinf(r.low)) return "beyond every run";
  std::string text = "[";
  text.append(reportNumber(r.low)).append(", ");
  text.append(std::isinf(r.high) ? std::string("> every run") : reportNumber(r.high)).append("]");
  return withUnit(text, unit);
}

bool hasInterval(const BeyondRow& r) {
  return !std::isnan(r.low) && !std::isnan(r.high);
}

bool overlap(const BeyondRow& a, const BeyondRow& b) {
  return a.low <= b.high && b.low <= a.high;
}

BeyondRow rowOf(const CaseSummary& cs, std::size_t q) {
  const QuantitySummary& s = cs.quantities[q];
  BeyondRow r;
  r.case_index = cs.case_index;
  r.runs = cs.runs - cs.failed;
  r.low = r.high = kNaN;
  if (s.survival) {
    r.n = s.km.n;
    r.censored = s.km.censored;
    r.estimated = s.km.reached;
    r.value = s.km.median;
    // One run's Kaplan-Meier "interval" is its own time: no interval, as for
    // the mean of one value.
    if (s.km.n > 1) {
      r.low = s.km.ci_low;
      r.high = s.km.ci_high;
    }
  } else {
    r.n = s.summary.n;
    r.left_out = r.runs - std::min(r.runs, s.summary.n);
    r.estimated = s.summary.n > 0;
    r.value = s.summary.mean;
    if (s.summary.n > 1) {
      r.low = s.summary.ci_low;
      r.high = s.summary.ci_high;
    }
  }
  return r;
}

// "R=2 (n = 1), R=4 (n = 2)": the cases `which` with a count of each.
template <class Count>
std::string caseList(const StudyPlan& sp, const std::vector<BeyondRow>& rows,
                     const std::vector<std::size_t>& which, const std::string& what, Count count) {
  std::string out;
  for (std::size_t k = 0; k < which.size(); ++k) {
    const BeyondRow& r = rows[which[k]];
    out += (k ? ", " : "") + sp.cases[r.case_index].name + " (" + what + " = " +
           std::to_string(count(r)) + ")";
  }
  return out;
}

std::size_t nOf(const BeyondRow& r) {
  return r.n;
}
std::size_t shortOf(const BeyondRow& r) {
  return r.censored + r.left_out;
}

void addCaveats(const StudyPlan& sp, const StudyResults& res, bool survival, BeyondFindings& f) {
  const auto& rows = f.rows;
  std::size_t failed = 0;
  for (const RunRecord& r : res.runs) failed += !r.ok;
  if (failed)
    f.caveats.push_back(std::to_string(failed) +
                        " run(s) failed and are not counted (see Failed runs).");
  std::vector<std::size_t> few, short_of, unmeasured;
  std::size_t censored = 0, left_out = 0, n_all = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (rows[k].n < kFewRuns) few.push_back(k);
    if (rows[k].censored + rows[k].left_out > 0) short_of.push_back(k);
    if (!rows[k].estimated) unmeasured.push_back(k);
    censored += rows[k].censored;
    left_out += rows[k].left_out;
    n_all += rows[k].n + rows[k].left_out;
  }
  if (!few.empty())
    f.caveats.push_back(
        "**n too small** in " + caseList(sp, rows, few, "n", nOf) + ": with fewer than " +
        std::to_string(kFewRuns) +
        " values a case's spread between realisations is not known (with 2 or 3 the interval "
        "is the range of the values): no conclusion rests on " +
        (few.size() == 1 ? "it" : "them") + "; add seeds.");
  if (survival && censored > 0)
    f.caveats.push_back(std::to_string(censored) + " of " + std::to_string(n_all) +
                        " runs did not rise within the run (" +
                        caseList(sp, rows, short_of, "censored", shortOf) +
                        "): they are censored at the run's length (Kaplan–Meier); where half "
                        "or more did not rise the median is not reached and the data give only "
                        "a lower bound.");
  if (!survival && left_out > 0)
    f.caveats.push_back(std::to_string(left_out) + " of " + std::to_string(n_all) +
                        " analysed runs gave no value (" +
                        caseList(sp, rows, short_of, "left out", shortOf) +
                        "; for a rise speed: did not reach the top within the run): they are "
                        "left out and counted here, so the mean is over the others only and "
                        "leans towards the cases' faster realisations.");
  if (unmeasured.size() == rows.size()) {
    f.caveats.push_back("No case gives an estimate: the data answer nothing yet.");
    return;
  }
  if (rows.size() < 2) {
    f.caveats.push_back("One case: there is nothing to compare it with.");
    return;
  }
  if (f.compared_pairs == 0) {
    f.caveats.push_back(
        "No two cases both have a 95 % interval: the data cannot tell the cases apart.");
  } else if (f.separated.empty()) {
    f.caveats.push_back(
        "The 95 % intervals of every pair of cases that have one overlap: these data do not "
        "tell the cases apart (which does not show that they are alike).");
  } else {
    std::string pairs;
    for (std::size_t k = 0; k < f.separated.size() && k < kListedPairs; ++k)
      pairs += (k ? "; " : "") + sp.cases[rows[f.separated[k].first].case_index].name + " and " +
               sp.cases[rows[f.separated[k].second].case_index].name;
    if (f.separated.size() > kListedPairs)
      pairs += "; and " + std::to_string(f.separated.size() - kListedPairs) + " more";
    f.caveats.push_back(
        std::to_string(f.separated.size()) + " of " + std::to_string(f.compared_pairs) +
        " pairs of cases have 95 % intervals that do not overlap (a conservative sign of a "
        "difference, not a test of any one model): " +
        pairs + ". Every other pair overlaps: not told apart by these data.");
  }
}

}  // namespace

BeyondFindings beyondFindings(const StudyPlan& sp, const StudyResults& res) {
  BeyondFindings f;
  if (!sp.spec.beyond.present() || res.cases.empty()) return f;
  std::size_t q = res.quantities.size();
  for (std::size_t k = 0; k < res.quantities.size(); ++k)
    if (res.quantities[k].name == sp.spec.beyond.headline) q = k;
  if (q == res.quantities.size()) return f;
  f.headline_of_first = &res.cases.front().quantities[q];
  for (const CaseSummary& cs : res.cases) f.rows.push_back(rowOf(cs, q));
  for (std::size_t a = 0; a < f.rows.size(); ++a)
    for (std::size_t b = a + 1; b < f.rows.size(); ++b) {
      if (!hasInterval(f.rows[a]) || !hasInterval(f.rows[b])) continue;
      ++f.compared_pairs;
      if (!overlap(f.rows[a], f.rows[b])) f.separated.emplace_back(a, b);
    }
  addCaveats(sp, res, f.headline_of_first->survival, f);
  return f;
}

std::string beyondSection(const StudyPlan& sp, const StudyResults& res) {
  const BeyondFindings f = beyondFindings(sp, res);
  if (f.headline_of_first == nullptr) return "";
  const QuantitySummary& head = *f.headline_of_first;
  const Quantity& quantity = head.quantity;
  const bool survival = head.survival;
  std::ostringstream md;
  md << "## Beyond the paper\n\n"
     << "**The paper's question:** " << sp.spec.beyond.question << "\n\n"
     << "**Headline measurement:** `" << quantity.name << "`"
     << (quantity.unit == "1" ? "" : " (" + quantity.unit + ")") << ": " << quantity.description
     << ". "
     << (survival ? "Per case the Kaplan–Meier median with its 95 % interval "
                    "(Brookmeyer–Crowley), n the runs, censored those that did not rise."
                  : "Per case the mean over the seeds with its 95 % bootstrap interval, n the "
                    "runs with a value, left out the analysed runs without one.")
     << "\n\n| case |";
  for (const Axis& a : sp.spec.axes) md << " " << a.key << " |";
  md << " n | " << (survival ? "median" : "mean") << " | 95 % interval | "
     << (survival ? "censored" : "left out") << " |\n|---|";
  for (std::size_t a = 0; a < sp.spec.axes.size(); ++a) md << "---|";
  md << "---|---|---|---|\n";
  for (const BeyondRow& r : f.rows) {
    const Case& c = sp.cases[r.case_index];
    md << "| " << c.name << " |";
    for (std::size_t a = 0; a < sp.spec.axes.size(); ++a)
      md << " " << sp.spec.axes[a].values[c.value[a]].label << " |";
    const std::string value = r.estimated ? withUnit(reportNumber(r.value), quantity.unit)
                              : survival && r.n > 0
                                  ? std::string("not reached (half or more did not rise)")
                                  : std::string("–");
    md << " " << r.n << " | " << value << " | " << intervalText(r, quantity.unit) << " | "
       << (survival ? r.censored : r.left_out) << " |\n";
  }
  md << "\n**What these data allow:**\n\n";
  for (const std::string& c : f.caveats) md << "- " << c << "\n";
  md << "\nThe figure `" << quantity.name << ".png` (Results) shows every realisation.\n\n";
  return md.str();
}

}  // namespace shakebox::study
