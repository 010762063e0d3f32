// shakebox run CONFIG.toml -o traj.h5 [--set section.key=value]... [--from state.h5]
//              [--threads N] [--resume] [--read-pipes] [--quiet] [--json]
// The summary goes to stdout (one JSON object with --json); progress, notes,
// warnings and errors go to stderr.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/json.h"
#include "app/progress.h"
#include "core/config.h"
#include "core/cpu.h"
#include "core/run.h"
#include "files/error.h"
#include "traj/error.h"

namespace shakebox::app {

namespace {

struct RunArgs {
  std::string config_path;
  std::string output_path;
  std::vector<std::string> overrides;
  std::string from_path;
  int threads = 1;
  bool resume = false;
  bool read_pipes = false;
  bool quiet = false;
  bool json = false;
};

// SIGINT and SIGTERM ask the run to stop (within about a quarter second,
// wherever it is: reading its inputs, settling, shaking): it saves a
// checkpoint, closes the trajectory, and the command exits 130. A second
// signal ends the process at once.
std::atomic<bool> g_stop{false};
extern "C" void requestStop(int signal) {
  if (g_stop.load()) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_stop.store(true);
}

struct StopOnSignals {
  StopOnSignals() {
    g_stop.store(false);
    previous_int = std::signal(SIGINT, requestStop);
    previous_term = std::signal(SIGTERM, requestStop);
  }
  ~StopOnSignals() {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
  }
  void (*previous_int)(int);
  void (*previous_term)(int);
};

// Below this many grains a run on several threads was slower than on one
// (bench, 2-core Zen 5 VM, 2026-12-14, two threads against one: 950 grains
// 0.50-0.53x, 1900 0.65-0.75x, 3800 0.85-0.97x, 7600 1.14-1.30x): the run
// says so, and leaves the choice to the user.
constexpr std::size_t kThreadsPayFromGrains = 5000;

// More threads than the CPUs this process may use wait for each other at
// every step, for whole time slices (bench on the 2-core Zen 5 VM,
// 2026-12-15: the paper box on three threads at 0.17-0.22x of its speed on
// one, on four 0.13-0.14x; 10^5 grains on four 0.8x of two, 10^6 0.9x). The
// results are the same on any thread count, so the run takes one thread per
// CPU and says so.
int threadsForTheCpus(int asked) {
  const std::size_t cpus = allowedCpus().size();
  if (cpus == 0 || static_cast<std::size_t>(asked) <= cpus) return asked;
  std::fprintf(stderr,
               "shakebox run: note: --threads %d, but this process may use %zu CPU%s: running on "
               "%zu thread%s (more threads than CPUs wait for each other at every step: the "
               "paper box ran at a fifth of one thread's speed, docs/running.md, \"Threads\"); the "
               "results are the same\n",
               asked, cpus, cpus == 1 ? "" : "s", cpus, cpus == 1 ? "" : "s");
  return static_cast<int>(cpus);
}

// The summary as one JSON object; the Python module's run() returns the same
// keys (python/bind_run.cpp summaryDict; a test compares them).
std::string summaryJson(const RunSummary& s, const RunRequest& request) {
  Json j;
  j.begin('{');
  j.field("output", request.output_path).field("threads", request.threads);
  j.field("particles", s.particles).field("grains", s.grains).field("walls", s.walls);
  j.field("intruder", s.intruder);
  j.field("settle_steps", static_cast<long long>(s.settle_steps));
  j.field("shake_steps", static_cast<long long>(s.shake_steps));
  j.field("shaken_s", static_cast<double>(s.shake_steps) * request.config.run.dt_s);
  j.field("settle_s", s.settle_s).field("settled", s.settled);
  j.field("settle_ke_per_grain_erg", s.settle_ke_per_grain_erg);
  j.field("frames", s.frames).field("neighbor_builds", s.neighbor_builds);
  j.field("max_overlap_ratio", s.max_overlap_ratio).field("wall_seconds", s.wall_seconds);
  j.field("energy_change_erg", s.energy_change_erg).field("wall_work_erg", s.wall_work_erg);
  j.field("dissipated_erg", s.dissipated_erg).field("balance_error_erg", s.balance_error_erg);
  j.field("relative_balance_error", s.relativeBalanceError());
  j.field("resumed_at_step", static_cast<long long>(s.resumed_at_step));
  j.field("already_complete", s.already_complete).field("resume_note", s.resume_note);
  j.field("checkpoints", s.checkpoints).field("interrupted", s.interrupted);
  j.field("failure", s.failure);
  return j.end('}').str();
}

[[noreturn]] void interruptedWhileReading(const std::exception& e) {
  std::fprintf(stderr, "shakebox run: %s; nothing was written\n", e.what());
  throw CommandExit{130};
}

// The summary's account of settling.
std::string settlingText(const RunArgs& args, const RunSummary& s) {
  if (!args.from_path.empty()) return "started from " + args.from_path;
  if (s.settle_steps == 0) return "no settling";
  char text[200];
  if (!s.failure.empty() && s.stage == "settling")
    std::snprintf(text, sizeof text, "FAILED while settling, after %.3g s (KE/grain %.2g erg)",
                  s.settle_s, s.settle_ke_per_grain_erg);
  else if (s.interrupted && s.stage == "settling")
    std::snprintf(text, sizeof text, "stopped while settling, after %.3g s", s.settle_s);
  else
    std::snprintf(text, sizeof text, "%s after %.2f s (KE/grain %.2g erg)",
                  s.settled ? "settled" : "NOT settled", s.settle_s, s.settle_ke_per_grain_erg);
  return text;
}

// What an interrupted run leaves, and how to go on.
void reportInterrupted(const RunArgs& args, const RunSummary& s) {
  if (s.stage == "resuming") {
    std::fprintf(stderr,
                 "shakebox run: interrupted while rebuilding the trajectory to resume it; %s and "
                 "its checkpoint are as they were: run the same command again\n",
                 s.trajectory_path.empty() ? args.output_path.c_str() : s.trajectory_path.c_str());
    return;
  }
  std::fprintf(stderr, "shakebox run: interrupted while %s; %s holds %zu frames%s\n",
               s.stage.c_str(), s.trajectory_path.c_str(), s.frames,
               s.checkpoints > 0 ? "; continue with the same command and --resume"
                                 : " (stopped before shaking began: no checkpoint yet; --resume "
                                   "starts again from the beginning)");
  if (s.trajectory_path != args.output_path)
    std::fprintf(stderr,
                 "shakebox run: %s, from an earlier run, is left as it was until this one "
                 "completes\n",
                 args.output_path.c_str());
}

void execute(const RunArgs& args) {
  // Installed first: a signal while the config or a CSV is read is honoured too.
  const StopOnSignals signals;
  const files::InputOptions input{&g_stop, args.read_pipes};
  RunRequest request;
  try {
    request.config = loadConfig(args.config_path, args.overrides, input);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "shakebox run: error: %s\n", e.what());
    throw CommandExit{2};
  } catch (const files::Interrupted& e) {
    interruptedWhileReading(e);
  }
  request.output_path = args.output_path;
  request.from_path = args.from_path;
  const int threads = threadsForTheCpus(args.threads);
  request.threads = threads;
  request.resume = args.resume;
  request.stop = &g_stop;
  request.allow_special_inputs = args.read_pipes;
  ProgressLine line("shakebox run", progressMode(args.quiet));
  const auto start = std::chrono::steady_clock::now();
  request.progress = [&](const RunProgress& p) {
    line.update(p.stage, p.time_s, p.total_s, p.steps,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  };
  // A bad config, and an output that cannot be written (or a --from file
  // that cannot be read), are bad input: exit 2.
  auto badInput = [&](const std::exception& e) {
    line.finish();
    std::fprintf(stderr, "shakebox run: error: %s\n", e.what());
    return CommandExit{2};
  };
  RunSummary s;
  try {
    s = runSimulation(request);
  } catch (const traj::WriteError& e) {
    line.finish();
    std::fprintf(stderr, "shakebox run: error: %s\n", e.what());
    exitAfterFailedWrite(2);
  } catch (const ConfigError& e) {
    throw badInput(e);
  } catch (const traj::Error& e) {
    throw badInput(e);
  } catch (const files::Error& e) {
    throw badInput(e);
  }
  line.finish();
  if (s.interrupted && s.stage == "reading") {
    std::fprintf(stderr, "shakebox run: %s; nothing was written\n", s.interruption.c_str());
    throw CommandExit{130};
  }
  if (args.json) {
    std::printf("%s\n", summaryJson(s, request).c_str());
    std::fflush(stdout);
  }
  // Human-readable summary lines: stdout; unless --json, which replaces them.
  std::FILE* const summary = args.json ? nullptr : stdout;
  for (const std::string& note : s.notes)
    std::fprintf(stderr, "shakebox run: note: %s\n", note.c_str());
  if (!s.resume_note.empty())
    std::fprintf(stderr, "shakebox run: --resume: %s\n", s.resume_note.c_str());
  if (s.already_complete) {
    if (summary != nullptr)
      std::fprintf(summary,
                   "shakebox run: --resume: %s is complete (%lld shaking steps, %zu frames); "
                   "nothing to do (raise run.duration_s to extend it)\n",
                   args.output_path.c_str(), static_cast<long long>(s.shake_steps), s.frames);
    return;
  }
  if (s.resumed_at_step >= 0 && summary != nullptr)
    std::fprintf(summary, "shakebox run: resumed at shaking step %lld (t = %.6g s)\n",
                 static_cast<long long>(s.resumed_at_step),
                 static_cast<double>(s.resumed_at_step) * request.config.run.dt_s);
  const double steps = static_cast<double>(s.settle_steps + s.shake_steps);
  const double rate =
      s.wall_seconds > 0 ? steps * static_cast<double>(s.particles) / s.wall_seconds : 0;
  const std::string settle = settlingText(args, s);
  if (summary != nullptr)
    std::fprintf(summary,
                 "shakebox run: %zu particles (%zu grains, %s, %zu wall); %s; shook %.3g s in %lld "
                 "steps (largest overlap %.2g R); %zu frames -> %s; %.1f s wall, %.3g "
                 "particle-steps/s on %d "
                 "thread%s\n",
                 s.particles, s.grains, s.intruder ? "1 intruder" : "no intruder", s.walls,
                 settle.c_str(), static_cast<double>(s.shake_steps) * request.config.run.dt_s,
                 static_cast<long long>(s.shake_steps), s.max_overlap_ratio, s.frames,
                 s.trajectory_path.c_str(), s.wall_seconds, rate, threads, threads == 1 ? "" : "s");
  if (s.replaced && summary != nullptr)
    std::fprintf(summary, "shakebox run: replaced the earlier %s, now that this run is complete\n",
                 args.output_path.c_str());
  if (threads > 1 && s.grains < kThreadsPayFromGrains)
    std::fprintf(stderr,
                 "shakebox run: note: %zu grains on %d threads; below about %zu grains the "
                 "threads' hand-overs cost more than they share out (the paper box ran at about "
                 "half the speed of one thread on two, docs/running.md, \"Threads\"): "
                 "--threads 1 is likely faster; the results are the same\n",
                 s.grains, threads, kThreadsPayFromGrains);
  if ((s.shake_steps > 0 || s.resumed_at_step >= 0) && summary != nullptr)
    std::fprintf(summary,
                 "shakebox run: energy audit while shaking: walls did %.6g erg of work, %.6g erg "
                 "dissipated, energy changed by %.6g erg; balance error %.3g erg = %.2g of the "
                 "work\n",
                 s.wall_work_erg, s.dissipated_erg, s.energy_change_erg, s.balance_error_erg,
                 s.relativeBalanceError());
  if (s.interrupted) {
    reportInterrupted(args, s);
    throw CommandExit{130};
  }
  if (!s.failure.empty()) {
    std::fprintf(stderr,
                 "shakebox run: stopped while %s: %s\nshakebox run: %s holds the %zu frames "
                 "written before the failure\n",
                 s.stage.c_str(), s.failure.c_str(), s.trajectory_path.c_str(), s.frames);
    if (s.trajectory_path != args.output_path)
      std::fprintf(stderr, "shakebox run: %s, from an earlier run, is left as it was\n",
                   args.output_path.c_str());
    throw CommandExit{3};
  }
}

}  // namespace

void addRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Simulate one scenario and write an H5MD trajectory");
  cmd->add_option("config", args->config_path, "Config file (TOML); every key is in docs/config.md")
      ->required();
  cmd->add_option("-o,--output", args->output_path, "Trajectory file to write (.h5)")->required();
  cmd->add_option("--set", args->overrides, "Override a key: section.key=value (repeatable)");
  cmd->add_option("--from", args->from_path,
                  "Start from the last frame of this trajectory (e.g. a settled packing); "
                  "skips placement and settling");
  cmd->add_option("--threads", args->threads,
                  "Threads for the force loop, at most one per CPU this process may use "
                  "(results do not depend on it)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--resume", args->resume,
                "Continue from OUTPUT.checkpoint (written every output.checkpoint_interval_s "
                "and on SIGINT/SIGTERM); starts from the beginning when there is none");
  cmd->add_flag("--read-pipes", args->read_pipes,
                "Also read a FIFO (named pipe, <(...)) or character device as the config or "
                "initial.csv (read as it comes; SIGINT still stops it); regular files only "
                "otherwise");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress (the final summary is always printed)");
  cmd->add_flag("--json", args->json,
                "The summary as one JSON object on stdout (the keys of Python's shakebox.run)");
  cmd->callback([args] { execute(*args); });
}

}  // namespace shakebox::app
