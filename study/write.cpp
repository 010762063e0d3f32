#include "study/write.h"

#include <cmath>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "analysis/h5.h"
#include "shakebox/version.h"

namespace shakebox::study {

namespace {

namespace h5 = analysis::h5;

// Written aside and renamed: a table under its final name is complete.
void writeText(const std::string& path, const std::string& text) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(path + ": cannot write");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot rename " + partial + " to it");
}

std::string axisUnit(const std::string& key) {
  for (const auto& [suffix, unit] :
       std::vector<std::pair<std::string, std::string>>{{"_cm_per_s2", "cm/s^2"},
                                                        {"_g_per_cm2", "g/cm^2"},
                                                        {"_g_per_s2", "g/s^2"},
                                                        {"_per_s", "1/s"},
                                                        {"_erg", "erg"},
                                                        {"_hz", "Hz"},
                                                        {"_cm", "cm"},
                                                        {"_s", "s"}})
    if (key.size() > suffix.size() &&
        key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      return unit;
  return "1";
}

const char* kStatistics =
    "per case over the runs (packing seeds) that gave a value: n; mean; sd = sample standard "
    "deviation (n - 1) between realisations; sem = sd / sqrt(n); ci = 95 % percentile bootstrap "
    "interval of the mean (every resample enumerated for n <= 9, else 20000 resamples drawn by "
    "std::mt19937_64 seeded 20260101). waiting_s: Kaplan-Meier with runs that did not rise "
    "censored at their length; median = first time S <= 1/2 (empty when not reached); its "
    "interval from the pointwise 95 % log(-log S) band with Greenwood's variance (Brookmeyer & "
    "Crowley), inf when beyond every run; risen fraction with Wilson's 95 % interval; the "
    "moments of waiting_s are left empty when a run is censored.";

}  // namespace

std::string cellNumber(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[40];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char ch : text) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::vector<Column> summaryColumns(const StudyResults& res) {
  std::vector<Column> out;
  for (std::size_t q = 0; q < res.quantities.size(); ++q) {
    const Quantity& quantity = res.quantities[q];
    const std::string& n = quantity.name;
    auto add = [&](const std::string& suffix, const std::string& unit, const std::string& what,
                   auto get) {
      Column c{n + suffix, unit, what + " of " + n + " (" + quantity.description + ")", {}};
      for (const CaseSummary& cs : res.cases) c.values.push_back(get(cs.quantities[q]));
      out.push_back(std::move(c));
    };
    const std::string& u = quantity.unit;
    add("_n", "1", "number of runs with a value",
        [](const QuantitySummary& s) { return static_cast<double>(s.summary.n); });
    add("_mean", u, "mean over the runs", [](const QuantitySummary& s) { return s.summary.mean; });
    add("_sd", u, "standard deviation between realisations (n - 1)",
        [](const QuantitySummary& s) { return s.summary.sd; });
    add("_sem", u, "standard error of the mean, sd / sqrt(n)",
        [](const QuantitySummary& s) { return s.summary.sem; });
    add("_ci_low", u, "lower end of the 95 % bootstrap interval of the mean",
        [](const QuantitySummary& s) { return s.summary.ci_low; });
    add("_ci_high", u, "upper end of the 95 % bootstrap interval of the mean",
        [](const QuantitySummary& s) { return s.summary.ci_high; });
    if (n != "waiting_s") continue;
    add("_censored", "1", "number of runs in which the intruder did not rise (censored)",
        [](const QuantitySummary& s) { return static_cast<double>(s.km.censored); });
    add("_km_median", u, "Kaplan-Meier median (empty: not reached within the runs)",
        [](const QuantitySummary& s) { return s.km.median; });
    add("_km_ci_low", u, "lower end of the 95 % interval of the Kaplan-Meier median",
        [](const QuantitySummary& s) { return s.km.ci_low; });
    add("_km_ci_high", u, "upper end of the 95 % interval of the Kaplan-Meier median",
        [](const QuantitySummary& s) { return s.km.ci_high; });
    add("_risen_fraction", "1", "fraction of the runs in which the intruder rose",
        [](const QuantitySummary& s) { return s.km.event_fraction; });
    add("_risen_ci_low", "1", "lower end of the Wilson 95 % interval of the risen fraction",
        [](const QuantitySummary& s) { return s.risen_ci.low; });
    add("_risen_ci_high", "1", "upper end of the Wilson 95 % interval of the risen fraction",
        [](const QuantitySummary& s) { return s.risen_ci.high; });
  }
  return out;
}

void writeResultsCsv(const std::string& path, const StudyPlan& sp, const StudyResults& res) {
  std::ostringstream csv;
  csv << "run,case";
  for (const Axis& a : sp.spec.axes) csv << "," << csvField(a.key);
  csv << ",seed,status";
  bool waiting = false;
  for (const Quantity& q : res.quantities) {
    csv << "," << q.name;
    waiting = waiting || q.name == "waiting_s";
  }
  if (waiting) csv << ",waiting_s_censored";
  csv << ",message\n";
  for (const RunRecord& r : res.runs) {
    const Case& c = sp.cases[r.case_index];
    csv << csvField(r.name) << "," << csvField(c.name);
    for (std::size_t a = 0; a < sp.spec.axes.size(); ++a)
      csv << "," << csvField(sp.spec.axes[a].values[c.value[a]].label);
    csv << "," << r.seed << "," << (r.ok ? "ok" : "failed");
    for (const Quantity& q : res.quantities) {
      const auto it = r.values.find(q.name);
      csv << "," << (it == r.values.end() ? "" : cellNumber(it->second.value));
    }
    if (waiting) {
      const auto it = r.values.find("waiting_s");
      csv << ","
          << (it == r.values.end() || std::isnan(it->second.value)
                  ? ""
                  : (it->second.censored ? "1" : "0"));
    }
    std::string message = r.failure;
    for (const auto& w : r.warnings) message += (message.empty() ? "" : "; ") + w;
    csv << "," << csvField(message) << "\n";
  }
  writeText(path, csv.str());
}

void writeSummaryCsv(const std::string& path, const StudyPlan& sp, const StudyResults& res) {
  const std::vector<Column> columns = summaryColumns(res);
  std::ostringstream csv;
  csv << "case";
  for (const Axis& a : sp.spec.axes) csv << "," << csvField(a.key);
  csv << ",runs,failed";
  for (const Column& c : columns) csv << "," << c.name;
  csv << "\n";
  for (std::size_t k = 0; k < res.cases.size(); ++k) {
    const Case& c = sp.cases[res.cases[k].case_index];
    csv << csvField(c.name);
    for (std::size_t a = 0; a < sp.spec.axes.size(); ++a)
      csv << "," << csvField(sp.spec.axes[a].values[c.value[a]].label);
    csv << "," << res.cases[k].runs << "," << res.cases[k].failed;
    for (const Column& col : columns) csv << "," << cellNumber(col.values[k]);
    csv << "\n";
  }
  writeText(path, csv.str());
}

void writeSummaryH5(const std::string& path, const StudyPlan& sp, const StudyResults& res) {
  const std::string partial = path + ".partial";
  {
    h5::Handle file = h5::createFile(partial);
    const h5::Location root{file.get(), path, "/"};
    char date[64];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    h5::setAttribute(root, "format", "shakebox study summary");
    h5::setAttribute(root, "format_version", 1);
    h5::setAttribute(root, "creator",
                     std::string("shakebox ") + kVersion + " (" + kGitVersion + ")");
    h5::setAttribute(root, "created", date);
    h5::setAttribute(root, "study_name", sp.spec.name);
    h5::setAttribute(root, "study_file", sp.spec.path);
    h5::setAttribute(root, "study_toml", sp.spec.text);
    h5::setAttribute(root, "statistics", kStatistics);
    h5::setAttribute(root, "confidence_level", 0.95);
    h5::setAttribute(root, "bootstrap_seed", kBootstrapSeed);
    h5::setAttribute(root, "bootstrap_resamples", static_cast<std::uint64_t>(kBootstrapResamples));
    h5::setAttribute(root, "bootstrap_exact_max_n", static_cast<std::uint64_t>(kExactBootstrapMax));
    std::vector<std::string> measures;
    for (Measure m : sp.spec.measures) measures.push_back(info(m).name);
    h5::setAttribute(root, "measures", measures);
    std::vector<std::string> axes;
    for (const Axis& a : sp.spec.axes) axes.push_back(a.key);
    h5::setAttribute(root, "axes", axes);
    std::vector<std::int64_t> seeds(sp.spec.seeds.begin(), sp.spec.seeds.end());
    h5::writeDataset(root, "seeds", seeds, "1");

    // Cases: one entry per case in every dataset of /cases and /summary.
    h5::Handle cases_group = h5::createGroup(root, "cases");
    const h5::Location cases{cases_group.get(), path, "/cases"};
    h5::setAttribute(cases, "description",
                     "one entry per case: its name and the value of each axis (config keys)");
    std::vector<std::string> names;
    std::vector<std::int64_t> runs, failed;
    for (const CaseSummary& cs : res.cases) {
      names.push_back(sp.cases[cs.case_index].name);
      runs.push_back(static_cast<std::int64_t>(cs.runs));
      failed.push_back(static_cast<std::int64_t>(cs.failed));
    }
    h5::writeStrings(cases, "name", names);
    h5::writeDataset(cases, "runs", runs, "1");
    h5::setAttribute(cases, "runs", "description", "runs planned (seeds)");
    h5::writeDataset(cases, "failed", failed, "1");
    h5::setAttribute(cases, "failed", "description", "runs that failed (simulation or analysis)");
    for (std::size_t a = 0; a < sp.spec.axes.size(); ++a) {
      const Axis& axis = sp.spec.axes[a];
      if (axis.numeric()) {
        std::vector<double> v;
        for (const CaseSummary& cs : res.cases)
          v.push_back(axis.values[sp.cases[cs.case_index].value[a]].number);
        h5::writeDataset(cases, axis.key, v, axisUnit(axis.key));
      } else {
        std::vector<std::string> v;
        for (const CaseSummary& cs : res.cases)
          v.push_back(axis.values[sp.cases[cs.case_index].value[a]].label);
        h5::writeStrings(cases, axis.key, v);
      }
      h5::setAttribute(cases, axis.key, "description", "config key " + axis.key + " (an axis)");
    }

    h5::Handle summary_group = h5::createGroup(root, "summary");
    const h5::Location summary{summary_group.get(), path, "/summary"};
    h5::setAttribute(summary, "description",
                     std::string("one entry per case (as /cases); NaN: not measured, +inf: an "
                                 "interval end beyond every run. ") +
                         kStatistics);
    for (const Column& c : summaryColumns(res)) {
      h5::writeDataset(summary, c.name, c.values, c.unit);
      h5::setAttribute(summary, c.name, "description", c.description);
    }

    // Runs: one entry per run.
    h5::Handle runs_group = h5::createGroup(root, "runs");
    const h5::Location rl{runs_group.get(), path, "/runs"};
    h5::setAttribute(rl, "description",
                     "one entry per run: its case (index into /cases), seed, status, every "
                     "quantity (NaN: not measured) and, for waiting_s, whether it was censored");
    std::vector<std::string> run_names, status, message;
    std::vector<std::int64_t> case_index, seed, censored;
    for (const RunRecord& r : res.runs) {
      run_names.push_back(r.name);
      status.push_back(r.ok ? "ok" : "failed");
      message.push_back(r.failure);
      case_index.push_back(static_cast<std::int64_t>(r.case_index));
      seed.push_back(static_cast<std::int64_t>(r.seed));
      const auto w = r.values.find("waiting_s");
      censored.push_back(w != r.values.end() && w->second.censored ? 1 : 0);
    }
    h5::writeStrings(rl, "name", run_names);
    h5::writeStrings(rl, "status", status);
    h5::writeStrings(rl, "message", message);
    h5::writeDataset(rl, "case", case_index, "1");
    h5::writeDataset(rl, "seed", seed, "1");
    for (const Quantity& q : res.quantities) {
      std::vector<double> v;
      for (const RunRecord& r : res.runs) {
        const auto it = r.values.find(q.name);
        v.push_back(it == r.values.end() ? std::nan("") : it->second.value);
      }
      h5::writeDataset(rl, q.name, v, q.unit);
      h5::setAttribute(rl, q.name, "description", q.description);
      if (q.name == "waiting_s") {
        h5::writeDataset(rl, "waiting_s_censored", censored, "1");
        h5::setAttribute(rl, "waiting_s_censored", "description",
                         "1: the intruder did not rise; waiting_s is then the run's length");
      }
    }
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot rename " + partial + " to it");
}

}  // namespace shakebox::study
