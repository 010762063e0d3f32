// shakebox figures [--profile quick|paper] [-o DIR] [--jobs N] [--only fig3,...] [--check DIR]
//                  [--plan [--ranks N]]
// The main job: recipes -> runs (cached) -> analyses -> figures -> report.md;
// with --check, then compares the figures and analysis files with DIR's.
// Under mpirun or srun the runs go over the ranks (app/ranks.h,
// docs/mpi.md); rank 0 analyses and draws as without MPI.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "app/commands.h"
#include "app/compare_files.h"
#include "app/json.h"
#include "app/ranks.h"
#include "figures/claims.h"
#include "figures/draw.h"
#include "figures/plan.h"
#include "figures/report.h"
#include "figures/study.h"
#include "files/error.h"
#include "files/identity.h"
#include "study/plan_text.h"

namespace shakebox::app {

namespace {

struct FiguresArgs {
  std::string profile = "quick";
  std::string output = "figures-out";
  int jobs = 0;
  std::vector<std::string> only;
  std::string recipes_dir = SHAKEBOX_FIGURES_DIR;
  std::string check_dir;  // expected figures and analysis files, when --check
  bool plan_only = false;
  int ranks = 0;  // --plan --ranks N
  compare::Options compare;
  bool json = false;
};

// The runs each figure needs; --only also takes recipe names themselves.
const std::map<std::string, std::vector<std::string>>& figureRecipes() {
  static const std::map<std::string, std::vector<std::string>> m = {
      {"fig1",
       {"window_f2.6_none", "window_f2.6_r4.0", "window_f2.8_none", "window_f2.8_r4.0",
        "window_f3.0_none", "window_f3.0_r4.0"}},
      {"fig2", {"window_f2.8_none"}},
      {"fig3",
       {"window_f2.6_none", "window_f2.6_r4.0", "window_f2.8_none", "window_f2.8_r4.0",
        "window_f3.0_none", "window_f3.0_r4.0"}},
      {"fig4", {"rise_r2.0", "rise_r3.0"}},
      {"ring", {"window_f2.6_r4.0", "window_f2.8_r4.0"}},
      {"stress", {"window_f2.6_r4.0", "window_f2.8_r4.0"}},
      {"waiting", {"rise_r2.0", "rise_r2.5", "rise_r3.0", "rise_r3.5", "rise_r4.0"}},
      {"ramp", {"ramp_none", "ramp_none_disk"}},
      {"onset", {"onset_r4.0", "onset_r4.0_low"}},
      {"width", {"scan_w40", "rise_r4.0", "scan_w80"}},
  };
  return m;
}

// -o is a folder of figures' own (made when missing): not a file, and not
// the folder of recipes it reads.
void checkOutputFolder(const FiguresArgs& args) {
  std::error_code ec;
  if (args.output.empty()) throw files::Error("-o: the output folder is empty");
  if (std::filesystem::exists(args.output, ec) && !std::filesystem::is_directory(args.output, ec))
    throw files::Error("-o " + args.output +
                       " is a file: figures writes a folder (figures, report.md, cache/, "
                       "analysis/); give a folder's name");
  files::refuseOverlaps({{"--recipes", args.recipes_dir},
                         {"the recipes", args.recipes_dir + "/recipes"},
                         {"the profiles", args.recipes_dir + "/profiles"}},
                        {{"-o", args.output}});
}

void execute(const FiguresArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const std::unique_ptr<Ranks> ranks = Ranks::join("shakebox figures", args.jobs);
  const bool master = !ranks || ranks->master();
  const int workers = ranks ? ranks->workers()
                      : args.jobs > 0
                          ? args.jobs
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  figures::Plan plan;
  eachRank(ranks.get(), [&] {
    if (args.ranks > 0 && !args.plan_only) {
      sayError("shakebox figures", "--ranks " + std::to_string(args.ranks) +
                                       " only predicts and needs --plan; to run on N ranks: "
                                       "mpirun -np N shakebox figures ...");
      throw CommandExit{2};
    }
    if (master && !args.check_dir.empty() &&
        !compare::checkFolderUsable("shakebox figures", args.check_dir, args.output)) {
      throw CommandExit{2};
    }
    std::vector<std::string> recipes;
    for (const std::string& item : args.only) {
      std::stringstream list(item);
      for (std::string name; std::getline(list, name, ',');) {
        if (name.empty()) continue;
        const auto& m = figureRecipes();
        if (auto it = m.find(name); it != m.end()) {
          recipes.insert(recipes.end(), it->second.begin(), it->second.end());
        } else {
          recipes.push_back(name);  // a recipe name; makePlan checks it
        }
      }
    }
    try {
      checkOutputFolder(args);
      plan = figures::makePlan(args.recipes_dir, args.profile, args.output + "/cache", recipes);
    } catch (const ConfigError& e) {
      sayError("shakebox figures", e.what());
      throw CommandExit{2};
    } catch (const files::Error& e) {
      sayError("shakebox figures", e.what());
      throw CommandExit{2};
    }
  });
  if (args.plan_only) {
    if (!master) return;
    std::printf("figures, profile %s -> %s\n\n%s", args.profile.c_str(), args.output.c_str(),
                study::planText(plan, workers).c_str());
    const int predict_ranks = args.ranks > 0 ? args.ranks : ranks ? ranks->size() : 0;
    if (predict_ranks > 0) std::printf("%s", ranksPlanText(plan, predict_ranks).c_str());
    return;
  }
  if (ranks)
    ranks->checkCacheWritable("shakebox figures", args.output + "/cache");
  else
    std::filesystem::create_directories(args.output + "/cache");
  std::size_t runs = 0;
  for (const auto& j : plan.jobs) runs += j.kind == figures::Job::Kind::Run;
  if (master)
    std::fprintf(stderr,
                 "shakebox figures: profile %s, %zu jobs (%zu packings, %zu runs), %d at a "
                 "time%s -> %s\n",
                 args.profile.c_str(), plan.jobs.size(), plan.jobs.size() - runs, runs, workers,
                 ranks ? ranks->description().c_str() : "", args.output.c_str());
  std::mutex log_mutex;
  auto log = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(log_mutex);
    std::fprintf(stderr, "%s\n", line.c_str());
  };
  std::vector<study::JobOutcome> outcomes;
  if (ranks) {
    outcomes = ranks->run("shakebox figures", plan, log);
    if (!master) return;
  } else {
    study::PoolOptions pool;
    pool.workers = workers;
    pool.log = log;
    outcomes = study::runPlan(plan, pool);
  }
  log("analysing...");
  const figures::Study study = figures::analysePlan(plan, outcomes, args.output + "/analysis", log);
  log("drawing...");
  const auto drawn = figures::drawFigures(study, args.output);
  figures::ReportContext ctx;
  ctx.figures_dir = args.recipes_dir;
  ctx.command = (ranks ? "mpirun -np " + std::to_string(ranks->size()) + " " : std::string()) +
                "shakebox figures --profile " + args.profile + " -o " + args.output +
                (ranks ? std::string() : " --jobs " + std::to_string(workers));
  ctx.workers = workers;
  ctx.total_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  figures::writeReport(args.output + "/report.md", study, drawn, ctx);
  std::size_t failed = 0;
  for (const auto& o : outcomes) failed += !o.ok;
  const auto claims = figures::evaluateClaims(study);
  // The summary, on stdout as every command's: the figures, the claims'
  // verdicts and the report.
  if (args.json) {
    Json j;
    j.begin('{').field("output", args.output).field("report", args.output + "/report.md");
    j.field("profile", args.profile).field("jobs", plan.jobs.size()).field("workers", workers);
    j.field("failed_jobs", failed).field("wall_seconds", ctx.total_wall_s);
    j.key("figures").begin('[');
    for (const auto& f : drawn) {
      j.begin('{').field("file", f.file).field("drawn", f.drawn);
      if (!f.drawn) j.field("why_not", f.why_not);
      j.end('}');
    }
    j.end(']').key("claims").begin('[');
    for (const auto& c : claims)
      j.begin('{')
          .field("number", c.number)
          .field("verdict", figures::verdictName(c.verdict))
          .field("why", c.why)
          .end('}');
    j.end(']').end('}');
    std::printf("%s\n", j.str().c_str());
  } else {
    for (const auto& f : drawn)
      std::printf("%s\n", (f.drawn ? "  " + args.output + "/" + f.file
                                   : "  not drawn: " + f.file + " (" + f.why_not + ")")
                              .c_str());
    for (const auto& c : claims)
      std::printf("  claim %d: %s (%s)\n", c.number, figures::verdictName(c.verdict),
                  c.why.c_str());
    std::printf(
        "shakebox figures: %s/report.md written in %.0f s%s\n", args.output.c_str(),
        ctx.total_wall_s,
        failed ? (", " + std::to_string(failed) + " job(s) failed: see the report").c_str() : "");
  }
  std::fflush(stdout);
  const int code = args.check_dir.empty()
                       ? 0
                       : compare::runCheck("shakebox figures --check", args.check_dir, args.output,
                                           args.compare);
  if (failed) throw CommandExit{3};
  if (code != 0) throw CommandExit{code};
}

}  // namespace

void addFiguresCommand(CLI::App& app) {
  auto args = std::make_shared<FiguresArgs>();
  auto* cmd = app.add_subcommand("figures", "Recompute the paper's figures and write a report");
  cmd->add_option("--profile", args->profile,
                  "quick (default, minutes) or paper (the paper's statistics)");
  cmd->add_option("-o,--output", args->output,
                  "Output folder (figures, report.md, cache/, analysis/)");
  cmd->add_option("--jobs", args->jobs, "Runs in parallel (default: the core count)")
      ->check(CLI::Range(1, 256));
  cmd->add_option(
      "--only", args->only,
      "Only these figures (fig1..fig4, ring, stress, waiting, ramp, onset, width) or recipes, "
      "comma-separated");
  cmd->add_option("--recipes", args->recipes_dir, "Folder with recipes/ and profiles/");
  addCheckOptions(*cmd, args->check_dir, args->compare);
  cmd->add_flag("--json", args->json,
                "The summary (figures, claims' verdicts, report) as one JSON object on stdout");
  cmd->add_flag("--plan", args->plan_only,
                "Print the runs, their cost and the estimated time, and exit without running");
  cmd->add_option("--ranks", args->ranks,
                  "With --plan: also the makespan predicted on this many MPI ranks (rank 0 hands "
                  "out, the others run; docs/mpi.md)")
      ->check(CLI::Range(1, 1000000));
  cmd->callback([args] { execute(*args); });
}

}  // namespace shakebox::app
