// shakebox-bench: whole-step throughput of the engine on the paper scenario
// (bench/scenario.h), in particle-steps per second (every particle counted,
// the walls included, as LAMMPS counts atoms), with the resident memory per
// particle. Each case (a box size on a thread count) is a Google Benchmark
// with manual time: every repetition builds a fresh engine from the same
// settled packing, takes --warm-up untimed shaken steps and times --steps
// more, so the repetitions time the same steps of the same motion. Google
// Benchmark's flags (--benchmark_filter, --benchmark_repetitions,
// --benchmark_enable_random_interleaving, --benchmark_out, ...) work as
// usual; docs/speed.md says how to read and record the numbers.
//
// Why every size times the same stretch of the motion (by default one drive
// period after 200 untimed steps): a step's cost follows the phase of the
// drive (the bed pressed onto the floor or flying), and the first period
// after settling is dearer than later ones (a denser bed).
#include <benchmark/benchmark.h>
#include <time.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/memory.h"
#include "bench/scenario.h"
#include "bench/table.h"
#include "core/config.h"
#include "core/run.h"
#include "core/simulation.h"
#include "core/step_observer.h"

namespace shakebox::bench {
namespace {

// Each case's repetitions add up to at least this many grain-steps unless
// --runs says how many.
constexpr double kGrainStepBudget = 2.4e8;

struct Options {
  std::vector<long> grains{950};
  std::vector<int> threads{1};
  long steps = 0;  // 0: one drive period
  long warm_up = 200;
  long runs = 0;  // 0: as many as make kGrainStepBudget
  std::string from_path;
  double settle_s = 5.0;
  double skin_cm = 0.0;     // 0: the engine's default
  int steps_in_flight = 0;  // 0: the engine's default
  bool periodic = false;    // --sides periodic: the paper box without side walls
  bool json = false;
};

// The settled box, made (or read) before any case runs, so that bad input
// is refused first; wider boxes made of it when a case first needs them.
class Boxes {
 public:
  explicit Boxes(const Options& o)
      : config_(benchConfig(o.periodic ? Sides::Periodic : Sides::Walls)),
        settled_(settledBox(config_, o.from_path, o.settle_s)) {}
  const Config& config() const { return config_; }
  const System& of(long grains) {
    auto at = wide_.find(grains);
    if (at == wide_.end()) at = wide_.emplace(grains, wideBox(settled_, config_, grains)).first;
    return at->second;
  }

 private:
  Config config_;
  System settled_;
  std::map<long, System> wide_;
};

// What the engine lets a harness watch (core/step_observer.h): the counts,
// and the time the pair-list builds take (the clock read here, around each
// build, never inside a step's loops).
struct BuildTimer : StepCounts {
  double build_s = 0.0;
  std::chrono::steady_clock::time_point started;
  void pairListBuildStarts() override { started = std::chrono::steady_clock::now(); }
  void pairListBuildEnds(bool ahead_of_need) override {
    build_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    StepCounts::pairListBuildEnds(ahead_of_need);
  }
};

// The process's CPU time, s (all its threads): on a loaded machine the
// wall clock times the other programs too, the CPU time this one alone.
double processCpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Timed {
  double wall_s = 0.0, cpu_s = 0.0;
};

Timed secondsOf(Simulation& sim, long steps) {
  const double cpu_start = processCpu_s();
  const auto start = std::chrono::steady_clock::now();
  sim.advance(steps);
  Timed t;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  t.cpu_s = processCpu_s() - cpu_start;
  return t;
}

// One repetition: a fresh engine, its warm-up, the timed steps, the
// counters.
void timeOnce(benchmark::State& state, const System& system, SimulationOptions options,
              const Config& config, long grains, const Options& o, long steps) {
  BuildTimer watched;
  options.observer = &watched;
  releaseFreeHeap();
  const double memory_before = residentBytes();
  Simulation sim(system, options);
  sim.restartClock(driveSpec(config));
  sim.advance(o.warm_up);  // caches, pair-list capacity
  const double bytes = residentBytes() - memory_before;
  const BuildTimer before = watched;
  const Timed timed = secondsOf(sim, steps);
  const double seconds = timed.wall_s;
  state.SetIterationTime(seconds);
  const double particles = static_cast<double>(system.size());
  auto& c = state.counters;
  c["particle_steps_per_s"] = static_cast<double>(steps) * particles / seconds;
  // By CPU time (comparable on a loaded machine; the threads' CPU summed),
  // and per grain-step (boxes of the same grains with and without side walls).
  c["particle_steps_per_cpu_s"] = static_cast<double>(steps) * particles / timed.cpu_s;
  c["grain_steps_per_cpu_s"] =
      static_cast<double>(steps) * static_cast<double>(grains) / timed.cpu_s;
  c["steps_per_s"] = static_cast<double>(steps) / seconds;
  c["particles"] = particles;
  c["dynamic"] = static_cast<double>(system.dynamic);
  c["grains"] = static_cast<double>(grains);
  c["threads"] = options.threads;
  c["steps"] = static_cast<double>(steps);
  c["warm_up"] = static_cast<double>(o.warm_up);
  c["bytes_per_particle"] = bytes / particles;
  c["pair_list_builds"] = static_cast<double>(watched.builds - before.builds);
  c["pair_list_build_s"] = watched.build_s - before.build_s;
  c["steps_in_flight"] = sim.stepsInFlight();
  c["windows"] = static_cast<double>(watched.windows - before.windows);
  c["steps_in_windows"] = static_cast<double>(watched.steps - before.steps);
  c["windows_taken_again"] = static_cast<double>(watched.taken_again - before.taken_again);
  c["builds_ahead_of_need"] = static_cast<double>(watched.builds_ahead - before.builds_ahead);
}

void timeCase(benchmark::State& state, Boxes& boxes, const Options& o, long grains, int threads) {
  try {
    const Config& config = boxes.config();
    const System& system = boxes.of(grains);
    SimulationOptions options = simulationOptions(config, threads);
    if (o.skin_cm > 0.0) options.skin_cm = o.skin_cm;
    if (o.steps_in_flight > 0) options.steps_in_flight_per_thread = o.steps_in_flight;
    const long steps = o.steps > 0 ? o.steps : stepsPerPeriod(config);
    for (auto _ : state) timeOnce(state, system, options, config, grains, o, steps);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

long runsOf(const Options& o, long grains, const Config& config) {
  if (o.runs > 0) return o.runs;
  const double steps = static_cast<double>(o.steps > 0 ? o.steps : stepsPerPeriod(config));
  return std::max(
      1L, static_cast<long>(std::ceil(kGrainStepBudget / (steps * static_cast<double>(grains)))));
}

double smallest(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}
double largest(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

void registerCases(Boxes& boxes, const Options& o) {
  for (const long grains : o.grains)
    for (const int threads : o.threads) {
      const std::string name = std::string(o.periodic ? "periodic_box" : "paper_box") +
                               "/grains:" + std::to_string(grains) +
                               "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(name.c_str(),
                                   [&boxes, &o, grains, threads](benchmark::State& state) {
                                     timeCase(state, boxes, o, grains, threads);
                                   })
          ->UseManualTime()
          ->Iterations(1)
          ->Repetitions(static_cast<int>(runsOf(o, grains, boxes.config())))
          ->ComputeStatistics("min", smallest)
          ->ComputeStatistics("max", largest)
          ->Unit(benchmark::kSecond);
    }
}

void addOptions(CLI::App& app, Options& o) {
  app.add_option("--grains", o.grains,
                 "Box sizes, grains (comma-separated): the settled paper box repeated side by "
                 "side to about this many (default 950: the box itself)")
      ->delimiter(',')
      ->check(CLI::Range(1L, 10000000L));
  app.add_option("--threads", o.threads, "Thread counts (comma-separated; default 1)")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024));
  app.add_option("--steps", o.steps,
                 "Timed steps of each run (default: one drive period, 7143 steps)")
      ->check(CLI::Range(1L, 100000000L));
  app.add_option("--warm-up", o.warm_up, "Untimed shaken steps before the timed ones (default 200)")
      ->check(CLI::Range(0L, 100000000L));
  app.add_option("--runs", o.runs,
                 "Runs of each case, each a fresh engine from the same packing through the same "
                 "steps (default: as many as make 2.4e8 grain-steps)")
      ->check(CLI::Range(1L, 1000000L));
  app.add_option("--from", o.from_path, "Settled packing to start from (skips settling)");
  app.add_option("--settle-s", o.settle_s,
                 "Untimed settling of the generated packing, s (default 5)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--skin-cm", o.skin_cm,
                 "Pair-list skin, cm (default: the engine's; results do not depend on it)")
      ->check(CLI::Range(0.01, 10.0));
  app.add_option("--steps-in-flight", o.steps_in_flight,
                 "Steps one thread takes at a time in one sweep over memory in wide boxes "
                 "(default: the engine's; 1: one at a time; results do not depend on it)")
      ->check(CLI::Range(1, 16));
  app.add_option_function<std::string>(
         "--sides", [&o](const std::string& sides) { o.periodic = sides == "periodic"; },
         "Side boundaries: walls (default) or periodic (the same grains, x wrapping round; one "
         "box only)")
      ->check(CLI::IsMember({"walls", "periodic"}));
  app.add_flag("--json", o.json, "Google Benchmark's JSON on stdout instead of the console table");
}

// --help: this program's options, then Google Benchmark's.
const CLI::App* help_app = nullptr;
void printHelp() {
  if (help_app != nullptr) std::printf("%s\n", help_app->help().c_str());
  benchmark::PrintDefaultHelp();
}

int run(int argc, char** argv) {
  CLI::App app{
      "shakebox-bench: whole-step throughput on the paper scenario (particle-steps/s). Google "
      "Benchmark's --benchmark_* flags are accepted too."};
  Options o;
  addOptions(app, o);
  help_app = &app;
  benchmark::Initialize(&argc, argv, printHelp);  // takes the --benchmark_* flags out of argv
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help exits 0; a bad command line is bad input
  }
  Boxes boxes(o);
  registerCases(boxes, o);
  CollectingReporter reporter(o.json ? std::make_unique<benchmark::JSONReporter>()
                                     : std::unique_ptr<benchmark::BenchmarkReporter>(
                                           benchmark::CreateDefaultDisplayReporter()));
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  if (!o.json && o.grains.size() * o.threads.size() > 1) reporter.printTable(stdout);
  return reporter.failures() > 0 ? 1 : 0;
}

}  // namespace
}  // namespace shakebox::bench

int main(int argc, char** argv) {
  try {
    return shakebox::bench::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shakebox-bench: error: %s\n", e.what());
    return 2;
  }
}
