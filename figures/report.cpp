#include "figures/report.h"

#include <sys/utsname.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include "figures/ensemble.h"
#include "figures/stress_ring.h"
#include "shakebox/version.h"
#include "study/number_text.h"

namespace shakebox::figures {

namespace {

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

// Table cells: pipes escaped, one line.
std::string cell(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '|')
      out += "\\|";
    else
      out += ch == '\n' ? ' ' : ch;
  }
  return out;
}

// "window runs 5 seeds, rise runs 8, ramp runs 3; scan_w40 3 ...": the
// profile's seed rules as they apply.
std::string seedsText(const Profile& p) {
  std::string t;
  const bool uniform = p.length_seeds.empty() && p.recipe_seeds.empty() && p.onset_seeds == p.seeds;
  if (uniform) return std::to_string(p.seeds.size()) + " seed(s) per case";
  t = std::to_string(p.seeds.size()) + " seed(s) per case";
  if (p.onset_seeds != p.seeds)
    t += ", " + std::to_string(p.onset_seeds.size()) + " near the onset";
  for (const auto& [length, seeds] : p.length_seeds)
    t += ", " + length + " runs " + std::to_string(seeds.size());
  for (const auto& [recipe, seeds] : p.recipe_seeds)
    t += ", " + recipe + " " + std::to_string(seeds.size());
  return t;
}

}  // namespace

void writeReport(const std::string& path, const Study& study,
                 const std::vector<DrawnFigure>& figures, const ReportContext& ctx) {
  std::ostringstream md;
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  md << "# shakebox: Pöschel & Herrmann (1995) recomputed\n\n"
     << "Profile **" << study.profile.name << "** (window: skip " << study.profile.skip_periods
     << " periods, average " << study.profile.average_periods << "; rise runs "
     << num(study.profile.rise_s) << " s; ramp branches " << num(study.profile.ramp_s) << " s; "
     << seedsText(study.profile) << "), made " << date << ".\n\n";
  if (study.profile.name == "quick")
    md << "The quick profile runs every case briefly and with one packing seed: its numbers show "
          "that the pipeline works and where the physics is heading, not the paper's statistics. "
          "Near the onset two realisations can differ several fold (SPEC §6); `--profile paper` "
          "uses the paper's windows and several seeds.\n\n";

  md << "## Claims\n\n| # | the paper | shakebox | verdict | why |\n|---|---|---|---|---|\n";
  for (const Claim& c : evaluateClaims(study))
    md << "| " << c.number << " | " << cell(c.paper) << " | " << cell(c.ours) << " | **"
       << verdictName(c.verdict) << "** | " << cell(c.why) << " |\n";
  md << "\nClaims are judged on ensembles (SPEC §6): with several packing seeds a value is the "
        "mean over them ± its standard error between realisations (sd/√n), with n, the standard "
        "deviation between realisations and the 95 % bootstrap interval of the mean; waiting "
        "times are Kaplan–Meier medians over the seeds, a run in which the intruder did not rise "
        "being censored at its length. One run's ± is its error within the run (over blocks of "
        "periods). A claim with fewer than "
     << kMinRealisations
     << " realisations per case is not decided: its verdict is inconclusive, and its why says "
        "what the runs alone point to.\n\n";
  md << ringPressureDiscussion(study);

  const WidthScan scan = evaluateWidthScan(study);
  md << "## Box width (SPEC §4)\n\nR₁ = 4 cm at f = 3.2 Hz, 950 grains:\n\n"
     << "| W (cm) | intruder | peak Φ (particles/period) | surface height (cm) "
        "|\n|---|---|---|---|\n";
  for (const auto& row : scan.rows) {
    md << "| " << num(row.width_cm) << " | ";
    if (row.runs == 0) {
      md << "not measured | | |\n";
      continue;
    }
    md << cell(row.text) << " | " << num(row.peak_phi) << " | " << num(row.surface_cm) << " |\n";
  }
  if (scan.best_width_cm > 0) {
    md << "\nBest match to the paper: **W = " << num(scan.best_width_cm) << " cm** (" << scan.why
       << "). The engine's default is W = 60 cm"
       << (scan.best_width_cm == 60.0 ? ", which this measurement supports.\n\n"
                                      : "; this measurement points elsewhere, so the default is "
                                        "open to change once the paper profile confirms it.\n\n");
  } else {
    md << "\nNo width decided: " << scan.why << ". The engine keeps W = 60 cm.\n\n";
  }

  const MassRuleComparison mass = compareMassRules(study);
  md << "## Mass rule (SPEC §1)\n\nOnset = rising transition of the frequency ramp: printed rule "
        "m = 2πR²ρ "
     << (mass.paper_found ? num(mass.paper_onset_hz) + " Hz (mean of " +
                                std::to_string(mass.paper_runs) + " run(s))"
                          : std::string("not found"))
     << ", disk rule m = πR²ρ "
     << (mass.disk_found ? num(mass.disk_onset_hz) + " Hz (mean of " +
                               std::to_string(mass.disk_runs) + " run(s))"
                         : std::string("not found"))
     << "; the paper's onset lies between 2.6 and 2.8 Hz. Verdict: " << mass.verdict << ".\n\n";

  md << "## Figures\n\n";
  for (const DrawnFigure& f : figures) {
    if (f.drawn) {
      md << "### " << f.title << "\n\n![" << f.title << "](" << f.file << ")\n\n";
    } else {
      md << "### " << f.title << "\n\nnot drawn: " << f.why_not << "\n\n";
    }
  }

  md << "## Runs\n\n| run | seed | f (Hz) | R₁ (cm) | W (cm) | wall time of its simulation "
        "| largest overlap (of R) | status |\n|---|---|---|---|---|---|---|---|\n";
  for (const RunResult& r : study.runs)
    md << "| " << r.recipe << " | " << r.seed << " | " << num(r.frequency_hz) << " | "
       << num(r.intruder_radius_cm) << " | " << num(r.width_cm) << " | "
       << study::wallTimeText(r.wall_s, r.cached, r.wall_recorded) << " | "
       << (r.cached ? std::string("-") : num(r.max_overlap_ratio, 2)) << " | "
       << (r.ok ? std::string("ok") : cell("FAILED: " + r.failure)) << " |\n";
  bool any_warning = false;
  for (const RunResult& r : study.runs)
    for (const auto& w : r.results.warnings) {
      if (!any_warning) md << "\nAnalysis warnings:\n\n";
      any_warning = true;
      md << "- " << r.recipe << "@s" << r.seed << ": " << w << "\n";
    }

  if (study.all("ramp_none").size() < kMinRealisations)
    md << "\n## Not measured yet\n\n"
       << "- Run-to-run spread of the onset: " << study.all("ramp_none").size()
       << " ramp run(s) in this profile, " << kMinRealisations
       << " needed (`--profile paper` runs them).\n";
  md << "\n";

  {
    std::ifstream decisions(ctx.figures_dir + "/decisions.md");
    if (decisions) {
      std::string text((std::istreambuf_iterator<char>(decisions)), {});
      if (text.rfind("# ", 0) == 0) text = "#" + text;  // one level down
      md << text << "\n";
    }
  }

  utsname u{};
  uname(&u);
  md << "## Machine and versions\n\n"
     << "- shakebox " << kVersion << " (" << kGitVersion << "), " << kBuildFlags << "\n"
     << "- " << cpuModel() << ", " << std::thread::hardware_concurrency() << " hardware threads, "
     << u.sysname << " " << u.release << "\n"
     << "- " << ctx.workers << " runs in parallel, one thread each; total wall time "
     << num(ctx.total_wall_s) << " s\n";
  if (!ctx.gl_renderer.empty()) md << "- GL renderer: " << ctx.gl_renderer << "\n";
  md << "- made by: `" << ctx.command << "`\n";

  std::ofstream out(path);
  out << md.str();
  if (!out) throw std::runtime_error(path + ": cannot write the report");
}

}  // namespace shakebox::figures
