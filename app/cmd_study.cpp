// shakebox study STUDY.toml -o DIR [--jobs N] [--plan [--ranks N]] [--check EXPECTED]
// Ensembles and parameter sweeps: the study file's cases x seeds -> runs
// (planned, cached, resumed) -> analyses -> results.csv, summary.csv,
// summary.h5, figures and report.md (docs/studies.md); with --check, then
// compares them with EXPECTED's (app/compare_files.h, docs/compare.md).
// Under mpirun or srun the runs go over the ranks (app/ranks.h,
// docs/mpi.md); rank 0 analyses and writes as without MPI.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "app/commands.h"
#include "app/compare_files.h"
#include "app/ranks.h"
#include "study/cases.h"
#include "study/draw.h"
#include "study/plan_text.h"
#include "study/pool.h"
#include "study/report.h"
#include "study/results.h"
#include "study/spec.h"
#include "study/write.h"

namespace shakebox::app {

namespace {

namespace fs = std::filesystem;

struct StudyArgs {
  std::string study_path;
  std::string output;
  int jobs = 0;
  bool plan_only = false;
  int ranks = 0;          // --plan --ranks N
  std::string check_dir;  // expected results, when --check
  compare::Options compare;
};

[[noreturn]] void refuseStudy(const std::string& message) {
  sayError("shakebox study", message);
  throw CommandExit{2};
}

bool samePath(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

bool inside(const fs::path& file, const fs::path& dir) {
  std::error_code ec;
  const fs::path f = fs::weakly_canonical(file, ec), d = fs::weakly_canonical(dir, ec);
  const auto [end, rest] = std::mismatch(d.begin(), d.end(), f.begin(), f.end());
  return end == d.end();
}

// The study writes DIR/{results.csv, summary.csv, summary.h5, report.md,
// <quantity>.png} and under DIR/cache and DIR/analysis: none of them may be
// one of its inputs.
void checkOutputs(const study::StudyPlan& sp, const std::string& out) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    refuseStudy("-o " + out + ": exists and is not a folder");
  std::vector<std::pair<std::string, std::string>> inputs = {{sp.spec.path, "the study file"}};
  if (!sp.spec.config_path.empty()) inputs.push_back({sp.spec.config_path, "its config"});
  for (const study::Job& j : sp.plan.jobs)
    if (!j.config.initial.csv.empty()) inputs.push_back({j.config.initial.csv, "initial.csv"});
  std::vector<std::string> files = {"results.csv", "summary.csv", "summary.h5", "report.md"};
  for (const auto& q : study::studyQuantities(sp)) files.push_back(q.name + ".png");
  for (const auto& [input, what] : inputs) {
    for (const std::string& f : files)
      if (samePath(input, fs::path(out) / f))
        refuseStudy("-o " + out + ": the study would write " + (fs::path(out) / f).string() +
                    ", which is " + what + " (" + input + "); choose another output folder");
    for (const char* sub : {"cache", "analysis"})
      if (inside(input, fs::path(out) / sub))
        refuseStudy("-o " + out + ": " + what + " (" + input + ") lies in " +
                    (fs::path(out) / sub).string() + ", which the study writes into");
  }
}

void printPlan(const study::StudyPlan& sp, int workers) {
  std::printf("study %s (%s): %zu case(s) x %zu seed(s)\n\n%s", sp.spec.name.c_str(),
              sp.spec.path.c_str(), sp.cases.size(), sp.spec.seeds.size(),
              study::planText(sp.plan, workers).c_str());
}

void execute(const StudyArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const std::unique_ptr<Ranks> ranks = Ranks::join("shakebox study", args.jobs);
  const bool master = !ranks || ranks->master();
  const int workers = ranks ? ranks->workers()
                      : args.jobs > 0
                          ? args.jobs
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  study::StudyPlan sp;
  eachRank(ranks.get(), [&] {
    if (args.ranks > 0 && !args.plan_only)
      refuseStudy("--ranks " + std::to_string(args.ranks) +
                  " only predicts and needs --plan; to run on N ranks: mpirun -np N shakebox "
                  "study ...");
    try {
      sp = study::makeStudyPlan(study::loadStudySpec(args.study_path), args.output);
    } catch (const ConfigError& e) {
      refuseStudy(e.what());
    }
    checkOutputs(sp, args.output);
    if (master && !args.check_dir.empty() &&
        !compare::checkFolderUsable("shakebox study", args.check_dir, args.output))
      throw CommandExit{2};
  });
  if (args.plan_only) {
    if (!master) return;
    printPlan(sp, workers);
    const int predict_ranks = args.ranks > 0 ? args.ranks : ranks ? ranks->size() : 0;
    if (predict_ranks > 0) std::printf("%s", ranksPlanText(sp.plan, predict_ranks).c_str());
    return;
  }
  eachRank(ranks.get(), [&] {
    if (!master) return;  // one check of the shared folder
    try {
      study::checkDiskSpace(sp.plan, args.output);
    } catch (const ConfigError& e) {
      refuseStudy(e.what());
    }
  });
  if (ranks) {
    ranks->checkCacheWritable("shakebox study", sp.plan.cache_dir);
  } else {
    std::error_code ec;
    fs::create_directories(sp.plan.cache_dir, ec);
    if (ec)
      refuseStudy("-o " + args.output + ": cannot create " + sp.plan.cache_dir + ": " +
                  ec.message());
  }
  std::mutex log_mutex;
  auto log = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(log_mutex);
    std::fprintf(stderr, "%s\n", line.c_str());
  };
  std::size_t runs = 0;
  for (const auto& j : sp.plan.jobs) runs += j.kind == study::Job::Kind::Run;
  if (master)
    std::fprintf(stderr,
                 "shakebox study: %s, %zu case(s) x %zu seed(s): %zu jobs (%zu packings, %zu "
                 "runs), %d at a time%s -> %s\n",
                 sp.spec.name.c_str(), sp.cases.size(), sp.spec.seeds.size(), sp.plan.jobs.size(),
                 sp.plan.jobs.size() - runs, runs, workers,
                 ranks ? ranks->description().c_str() : "", args.output.c_str());
  std::vector<study::JobOutcome> outcomes;
  if (ranks) {
    outcomes = ranks->run("shakebox study", sp.plan, log);
    if (!master) return;
  } else {
    study::PoolOptions pool;
    pool.workers = workers;
    pool.log = log;
    outcomes = study::runPlan(sp.plan, pool);
  }
  const double simulate_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log("analysing...");
  const study::StudyResults res =
      study::collectResults(sp, outcomes, args.output + "/analysis", log);
  const std::string out = args.output;
  study::writeResultsCsv(out + "/results.csv", sp, res);
  study::writeSummaryCsv(out + "/summary.csv", sp, res);
  study::writeSummaryH5(out + "/summary.h5", sp, res);
  log("drawing...");
  const auto figures = study::drawStudy(sp, res, out);
  for (const auto& f : figures)
    log(f.drawn ? "  " + out + "/" + f.file : "  not drawn: " + f.file + " (" + f.why_not + ")");
  study::ReportContext ctx;
  ctx.command = ranks ? "mpirun -np " + std::to_string(ranks->size()) + " shakebox study " +
                            args.study_path + " -o " + out
                      : "shakebox study " + args.study_path + " -o " + out + " --jobs " +
                            std::to_string(workers);
  ctx.workers = workers;
  ctx.simulate_wall_s = simulate_s;
  ctx.total_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  study::writeStudyReport(out + "/report.md", sp, res, figures, ctx);
  std::size_t failed = 0;
  for (const auto& r : res.runs) failed += !r.ok;
  std::fprintf(
      stderr, "shakebox study: %s/report.md written in %.1f s%s\n", out.c_str(), ctx.total_wall_s,
      failed ? (", " + std::to_string(failed) + " run(s) failed: see the report").c_str() : "");
  const int code = args.check_dir.empty() ? 0
                                          : compare::runCheck("shakebox study --check",
                                                              args.check_dir, out, args.compare);
  if (failed) throw CommandExit{3};
  if (code != 0) throw CommandExit{code};
}

}  // namespace

void addStudyCommand(CLI::App& app) {
  auto args = std::make_shared<StudyArgs>();
  auto* cmd = app.add_subcommand(
      "study", "Run an ensemble or parameter study and aggregate it (docs/studies.md)");
  cmd->add_option("study", args->study_path, "The study file (TOML)")->required();
  cmd->add_option("-o,--output", args->output,
                  "Output folder (results.csv, summary.csv, summary.h5, report.md, figures, "
                  "cache/, analysis/)")
      ->required();
  cmd->add_option("--jobs", args->jobs, "Runs in parallel (default: the core count)")
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--plan", args->plan_only,
                "Print the runs, their cost and the estimated time, and exit without running");
  cmd->add_option("--ranks", args->ranks,
                  "With --plan: also the makespan predicted on this many MPI ranks (rank 0 hands "
                  "out, the others run; docs/mpi.md)")
      ->check(CLI::Range(1, 1000000));
  addCheckOptions(*cmd, args->check_dir, args->compare);
  cmd->callback([args] { execute(*args); });
}

}  // namespace shakebox::app
