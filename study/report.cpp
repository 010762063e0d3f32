#include "study/report.h"

#include <sys/utsname.h>

#include <cmath>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "shakebox/version.h"
#include "study/beyond.h"
#include "study/number_text.h"
#include "study/write.h"

namespace shakebox::study {

namespace {

std::string cell(const std::string& text) {
  std::string out;
  for (char ch : text)
    out += ch == '|' ? std::string("\\|") : ch == '\n' ? " " : std::string(1, ch);
  return out;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

std::string interval(double lo, double hi, const std::string& unit) {
  if (std::isnan(lo) || std::isnan(hi)) return "–";
  if (std::isinf(lo) && std::isinf(hi)) return "beyond every run";
  const std::string high = std::isinf(hi) ? "> every run" : reportNumber(hi);
  const std::string low = std::isinf(lo) ? "> every run" : reportNumber(lo);
  return "[" + low + ", " + high + "]" + (unit == "1" ? "" : " " + unit);
}

void quantityTable(std::ostringstream& md, const StudyPlan& sp, const StudyResults& res,
                   std::size_t q) {
  const Quantity& quantity = res.quantities[q];
  const bool survival = res.cases.front().quantities[q].survival;
  md << "### " << quantity.name << (quantity.unit == "1" ? "" : " (" + quantity.unit + ")")
     << "\n\n"
     << quantity.description << ".\n\n";
  md << "| case |";
  for (const Axis& a : sp.spec.axes) md << " " << cell(a.key) << " |";
  if (survival)
    md << " n | risen (95 % interval) | Kaplan–Meier median | its 95 % interval | mean ± sem |\n";
  else
    md << " n | mean | sd | sem | 95 % bootstrap interval |\n";
  md << "|---|";
  for (std::size_t a = 0; a < sp.spec.axes.size(); ++a) md << "---|";
  md << (survival ? "---|---|---|---|---|\n" : "---|---|---|---|---|\n");
  std::size_t few = 0;
  for (const CaseSummary& cs : res.cases) {
    const Case& c = sp.cases[cs.case_index];
    const QuantitySummary& s = cs.quantities[q];
    md << "| " << cell(c.name) << " |";
    for (std::size_t a = 0; a < sp.spec.axes.size(); ++a)
      md << " " << cell(sp.spec.axes[a].values[c.value[a]].label) << " |";
    if (survival) {
      md << " " << s.km.n << " | " << s.km.events << "/" << s.km.n << " = "
         << reportNumber(s.km.event_fraction, 2) << " "
         << interval(s.risen_ci.low, s.risen_ci.high, "1") << " | "
         << (s.km.n == 0    ? std::string("–")
             : s.km.reached ? reportNumber(s.km.median) + " s"
                            : "not reached (half or more did not rise)")
         << " | " << interval(s.km.ci_low, s.km.ci_high, "s") << " | "
         << (s.km.censored > 0 ? std::string("not defined (censored runs)")
             : s.summary.n > 0
                 ? reportNumber(s.summary.mean) + " ± " + reportNumber(s.summary.sem, 2) + " s"
                 : std::string("–"))
         << " |\n";
    } else {
      md << " " << s.summary.n << " | " << reportNumber(s.summary.mean) << " | "
         << reportNumber(s.summary.sd, 2) << " | " << reportNumber(s.summary.sem, 2) << " | "
         << interval(s.summary.ci_low, s.summary.ci_high, quantity.unit) << " |\n";
    }
    few += (survival ? s.km.n : s.summary.n) < kFewRuns;
  }
  md << "\n";
  if (few > 0)
    md << "**n too small:** " << few << " of " << res.cases.size() << " case(s) have fewer than "
       << kFewRuns
       << " runs with a value: their spread between realisations is not known well enough to "
          "judge a difference (SPEC §6); add seeds.\n\n";
}

}  // namespace

std::string describeSummary(const QuantitySummary& q) {
  if (q.survival) {
    std::string t = std::to_string(q.km.events) + "/" + std::to_string(q.km.n) + " rose";
    if (q.km.reached)
      t += ", median " + reportNumber(q.km.median) + " s " +
           interval(q.km.ci_low, q.km.ci_high, "s");
    else if (q.km.n > 0)
      t += ", median not reached";
    return t;
  }
  if (q.summary.n == 0) return "not measured";
  if (q.summary.n == 1) return reportNumber(q.summary.mean) + " (n = 1: one run)";
  return reportNumber(q.summary.mean) + " ± " + reportNumber(q.summary.sem, 2) +
         " (n = " + std::to_string(q.summary.n) + ", sd " + reportNumber(q.summary.sd, 2) +
         ", 95 % " + interval(q.summary.ci_low, q.summary.ci_high, q.quantity.unit) + ")";
}

void writeStudyReport(const std::string& path, const StudyPlan& sp, const StudyResults& res,
                      const std::vector<StudyFigure>& figures, const ReportContext& ctx) {
  std::ostringstream md;
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  std::size_t pairs = 0, packings = 0, failed = 0;
  for (const StudyRun& r : sp.runs) pairs += r.pair;
  for (const Job& j : sp.plan.jobs) packings += j.kind == Job::Kind::Packing;
  for (const RunRecord& r : res.runs) failed += !r.ok;

  md << "# Study: " << sp.spec.name << "\n\n";
  if (!sp.spec.description.empty()) md << sp.spec.description << "\n\n";
  md << "Study file `" << sp.spec.path << "`, made " << date << ". " << sp.cases.size()
     << " case(s) × " << sp.spec.seeds.size() << " seed(s) = " << res.runs.size() << " run(s)";
  if (pairs) md << ", " << pairs << " paired run(s) without the intruder for ring_excess";
  md << "; " << packings
     << " settled packing(s) shared between the cases that differ only after "
        "settling; "
     << sp.plan.jobs.size() << " simulation jobs in all.\n\n";
  md << "Axes: ";
  if (sp.spec.axes.empty()) md << "none (an ensemble of one case)";
  if (sp.spec.linked_cases > 0)
    md << sp.spec.linked_cases << " linked cases ([[cases]]), each setting its keys together: ";
  for (std::size_t a = 0; a < sp.spec.axes.size(); ++a) {
    const bool last_linked =
        sp.spec.axes[a].linked && (a + 1 == sp.spec.axes.size() || !sp.spec.axes[a + 1].linked);
    md << (a ? "; " : "") << "`" << sp.spec.axes[a].key << "` = ";
    for (std::size_t v = 0; v < sp.spec.axes[a].values.size(); ++v)
      md << (v ? ", " : "") << sp.spec.axes[a].values[v].label;
    if (last_linked && a + 1 < sp.spec.axes.size()) md << ", crossed with [axes]";
  }
  md << ". Seeds: ";
  for (std::size_t s = 0; s < sp.spec.seeds.size(); ++s) md << (s ? ", " : "") << sp.spec.seeds[s];
  md << ". Strobe window: periods from " << sp.spec.window.skip_periods << ", "
     << (sp.spec.window.average_periods > 0 ? std::to_string(sp.spec.window.average_periods)
                                            : std::string("all the rest"))
     << ".\n\n";
  if (failed)
    md << "**" << failed << " run(s) failed**; the others are aggregated without them (see "
       << "Failed runs).\n\n";

  md << beyondSection(sp, res);
  md << "## Results\n\nPer case over its seeds: mean, sd = standard deviation between "
        "realisations (n − 1), sem = sd/√n, and the 95 % percentile-bootstrap interval of the "
        "mean (exact for n ≤ 9). Waiting times by Kaplan–Meier: a run in which the intruder did "
        "not rise is censored at its length, never averaged as if it had risen then. The "
        "numbers are in `summary.csv` and `summary.h5`, every run's in `results.csv`.\n\n";
  for (std::size_t q = 0; q < res.quantities.size(); ++q) {
    quantityTable(md, sp, res, q);
    for (const StudyFigure& f : figures)
      if (f.file == res.quantities[q].name + ".png") {
        if (f.drawn)
          md << "![" << f.title << "](" << f.file << ")\n\n";
        else
          md << "(no figure: " << f.why_not << ")\n\n";
      }
  }

  if (failed) {
    md << "## Failed runs\n\n| run | message |\n|---|---|\n";
    for (const RunRecord& r : res.runs)
      if (!r.ok) md << "| " << cell(r.name) << " | " << cell(r.failure) << " |\n";
    md << "\n";
  }

  md << "## Runs\n\n| run | seed | status | wall time of its simulation |";
  for (const Quantity& q : res.quantities) md << " " << q.name << " |";
  md << "\n|---|---|---|---|";
  for (std::size_t q = 0; q < res.quantities.size(); ++q) md << "---|";
  md << "\n";
  for (const RunRecord& r : res.runs) {
    md << "| " << cell(r.name) << " | " << r.seed << " | " << (r.ok ? "ok" : "FAILED") << " | "
       << wallTimeText(r.wall_s, r.cached, r.wall_recorded) << " |";
    for (const Quantity& q : res.quantities) {
      const auto it = r.values.find(q.name);
      if (it == r.values.end() || std::isnan(it->second.value))
        md << " – |";
      else
        md << " " << (it->second.censored ? "> " : "") << reportNumber(it->second.value, 4) << " |";
    }
    md << "\n";
  }
  bool warned = false;
  for (const RunRecord& r : res.runs)
    for (const auto& w : r.warnings) {
      if (!warned) md << "\nAnalysis warnings:\n\n";
      warned = true;
      md << "- " << r.name << ": " << w << "\n";
    }

  utsname u{};
  uname(&u);
  md << "\n## Machine and versions\n\n"
     << "- shakebox " << kVersion << " (" << kGitVersion << "), " << kBuildFlags << "\n"
     << "- " << cpuModel() << ", " << std::thread::hardware_concurrency() << " hardware threads, "
     << u.sysname << " " << u.release << "\n"
     << "- " << ctx.workers << " runs in parallel, one thread each; simulating "
     << reportNumber(ctx.simulate_wall_s) << " s, analysing " << reportNumber(res.analysis_s)
     << " s, in all " << reportNumber(ctx.total_wall_s) << " s\n"
     << "- made by: `" << ctx.command << "`\n\n"
     << "## The study file\n\n```toml\n"
     << sp.spec.text << (sp.spec.text.empty() || sp.spec.text.back() == '\n' ? "" : "\n")
     << "```\n";

  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    out << md.str();
    if (!out) throw std::runtime_error(path + ": cannot write the report");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot rename " + partial + " to it");
}

}  // namespace shakebox::study
