// shakebox bench [--threads N] [--json] [--steps S] [--warm-up W] [--runs K] [--from settled.h5]
//                [--grains N] [--steps-in-flight N] [--order settled|rows|shuffled]
//                [--scaling [--sizes N,N,...] [--repeats R] [--particle-steps P]]
// Whole-step throughput on the paper scenario: 950 grains, walls, intruder
// R1 = 4 cm, f = 2.8 Hz, Δt = 5e-5 s, from a settled packing. With --grains
// the settled box is repeated side by side (same layer height, width grown)
// for the scaling study; --scaling runs it over several sizes, each in a
// process of its own (so that its memory is its own), and prints the table.
//
// Why --scaling times the same stretch of the motion for every size: the
// cost of a step follows the phase of the drive (the paper box, one
// thread, in 250-step pieces: 4.6·10^7 particle-steps/s while the bed is
// pressed onto the floor, 9.0·10^7 while it flies), and the first period
// after settling is dearer than later ones (a denser bed). A fixed budget of
// particle-steps gave the paper box 29 periods and 10^6 grains their first
// 280 steps: unlike stretches. Timed alike, 10^6 grains cost 1.25x the paper
// box per particle-step over steps 201-1200 and 1.67x over a whole period
// (Zen 5 VM, one thread, 2026-12-13): the small box gains more where few
// grains touch, since all its state is in L2.
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "analysis/stats.h"
#include "analysis/summary.h"
#include "app/block_times.h"
#include "app/commands.h"
#include "app/host_probe.h"
#include "app/threads_in_turn.h"
#include "core/config.h"
#include "core/packing.h"
#include "core/run.h"
#include "core/simulation.h"

namespace shakebox::app {

namespace {

std::string formatSkin(double skin_cm) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", skin_cm);
  return text;
}

// What a bench times by default: enough steps for this many particle-steps.
constexpr double kParticleStepBudget = 2.4e8;

struct BenchArgs {
  int threads = 1;
  bool json = false;
  long steps = 0;     // 0: about 2.4e8 particle-steps, at least 100 (--scaling: one period)
  long warm_up = -1;  // untimed shaken steps first; -1: min(1000, steps / 5), at least 20
                      // (--scaling: kScalingWarmUp)
  long runs = 1;      // each a fresh engine from the same packing
  double particle_steps = kParticleStepBudget;  // --scaling: each size's runs add up to this
  std::string from_path;
  double settle_s = 5.0;
  long grains = 0;          // 0: the paper box itself
  double skin_cm = 0.0;     // 0: the engine's default
  int steps_in_flight = 0;  // 0: the engine's default
  bool scaling = false;
  std::vector<long> sizes{950, 10000, 100000, 1000000};
  int repeats = 1;  // rounds of --scaling
  std::string order = "settled";
  int cpu = -1;  // -1: wherever the kernel puts it (see scalingCpu)
  bool block_times = false;
  bool in_turn = false;  // one thread and --threads threads timed in turn
  long chunk_steps = 0;  // --in-turn: steps per chunk; 0: a sixth of the timed steps
};

struct Measured {
  double particle_steps_per_s = 0, bytes_per_particle = 0;
  long particles = 0, dynamic = 0;
  double ratio_in_turn = 0;  // --in-turn: one thread's time over the other count's
};

// The scenario every bench times (the paper's defaults otherwise).
Config benchConfig() {
  Config c;
  c.intruder.radius_cm = 4.0;
  c.box.frequency_hz = 2.8;
  // As the figure recipes (figures/recipes/base.toml): the paper's soft bed
  // lands on the floor with overlaps near 0.5 R at this frequency.
  c.run.max_overlap_ratio = 0.9;
  return c;
}

// Steps of one drive period (7143 at 2.8 Hz and 5e-5 s).
double stepsPerPeriod(const Config& c) {
  return 1.0 / (c.box.frequency_hz * c.run.dt_s);
}

// --scaling: what every size times unless told otherwise, the same for all
// sizes — one drive period after 200 untimed steps.
constexpr long kScalingWarmUp = 200;
long scalingSteps(const BenchArgs& args) {
  return args.steps > 0 ? args.steps : std::lround(stepsPerPeriod(benchConfig()));
}
long scalingWarmUp(const BenchArgs& args) {
  return args.warm_up >= 0 ? args.warm_up : kScalingWarmUp;
}
// Runs of `grains` that add up to at least --particle-steps (counting
// grains, which is near enough for a budget).
long scalingRuns(const BenchArgs& args, long grains) {
  const double per_run = static_cast<double>(scalingSteps(args)) * static_cast<double>(grains);
  return std::max(1L, static_cast<long>(std::ceil(args.particle_steps / per_run)));
}

double jsonNumber(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\": ";
  const auto at = json.find(quoted);
  if (at == std::string::npos)
    throw std::runtime_error("bench --scaling: no " + key + " in " + json);
  return std::stod(json.substr(at + quoted.size()));
}

std::string shellQuoted(const std::string& text) {
  std::string q = "'";
  for (const char ch : text) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Says why this process may not run on `cpu`, where it may not.
void checkCpuAllowed(int cpu) {
  const std::vector<int> allowed = allowedCpus();
  if (std::find(allowed.begin(), allowed.end(), cpu) == allowed.end()) {
    std::string list;
    for (const int c : allowed) {
      if (!list.empty()) list += ',';
      list += std::to_string(c);
    }
    throw std::invalid_argument("bench --cpu " + std::to_string(cpu) +
                                ": not a CPU this process may run on (allowed: " + list + ")");
  }
}

// Runs this process on `cpu` only, or says why it cannot.
void pinTo(int cpu) {
  checkCpuAllowed(cpu);
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0)
    throw std::runtime_error("bench --cpu " + std::to_string(cpu) + ": sched_setaffinity failed");
}

// The CPU of --scaling's one-thread runs: --cpu, else the first allowed.
int scalingCpu(const BenchArgs& args) {
  if (args.cpu >= 0) return args.cpu;
  const std::vector<int> allowed = allowedCpus();
  return allowed.empty() ? -1 : allowed.front();
}

// This executable's `bench --json` for `grains` on `threads` threads with
// --scaling's other settings, `steps` timed steps in `runs` runs, on `cpu`
// where it is one; in_turn: `bench --in-turn` instead (one run).
std::string childCommand(const BenchArgs& args, long grains, int threads, long steps, long runs,
                         int cpu, bool in_turn = false) {
  char exe[4096];
  const ssize_t length = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (length <= 0) throw std::runtime_error("bench --scaling: cannot find this executable");
  exe[length] = '\0';
  std::string command = shellQuoted(exe) + " bench --json --threads " + std::to_string(threads) +
                        " --settle-s " + std::to_string(args.settle_s);
  if (grains != 950) command += " --grains " + std::to_string(grains);
  command +=
      " --steps " + std::to_string(steps) + " --warm-up " + std::to_string(scalingWarmUp(args));
  if (in_turn) {
    command += " --in-turn";
    if (args.chunk_steps > 0) command += " --chunk-steps " + std::to_string(args.chunk_steps);
  } else {
    command += " --runs " + std::to_string(runs);
  }
  if (args.skin_cm > 0.0) command += " --skin-cm " + formatSkin(args.skin_cm);
  if (args.steps_in_flight > 0)
    command += " --steps-in-flight " + std::to_string(args.steps_in_flight);
  if (!args.from_path.empty()) command += " --from " + shellQuoted(args.from_path);
  command += " --order " + args.order;
  if (cpu >= 0) command += " --cpu " + std::to_string(cpu);
  return command;
}

// A child started (it runs while the caller goes on), and its result.
FILE* startChild(const std::string& command) {
  FILE* child = popen(command.c_str(), "r");
  if (child == nullptr) throw std::runtime_error("bench --scaling: cannot run " + command);
  return child;
}
Measured resultOf(FILE* child, const std::string& command) {
  std::string out;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, child) != nullptr) out += buffer;
  if (pclose(child) != 0) throw std::runtime_error("bench --scaling: failed: " + command);
  Measured m;
  m.particle_steps_per_s = jsonNumber(out, "particle_steps_per_s");
  if (out.find("\"in_turn\": true") != std::string::npos)
    m.ratio_in_turn = jsonNumber(out, "ratio");
  else
    m.bytes_per_particle = jsonNumber(out, "bytes_per_particle");
  m.particles = std::lround(jsonNumber(out, "particles"));
  m.dynamic = std::lround(jsonNumber(out, "dynamic"));
  return m;
}

// One size on `threads` threads, in a child process (one thread: on
// scalingCpu(), so that every round and size runs on the same CPU; the CPUs
// of a VM can differ in speed). With --in-turn, more than one thread is
// timed in turn with one thread in that child (its rate is the other
// count's, with the ratio of the two).
Measured measureInChild(const BenchArgs& args, long grains, int threads) {
  const bool in_turn = args.in_turn && threads > 1;
  const std::string command = childCommand(args, grains, threads, scalingSteps(args),
                                           in_turn ? 1 : scalingRuns(args, grains),
                                           threads == 1 ? scalingCpu(args) : -1, in_turn);
  return resultOf(startChild(command), command);
}

// How fast two CPUs are when both work: the same one-thread run on each at
// once (the largest size up to 10^5 grains, up to 1000 steps: some
// seconds), the second's rate over the first's. Two threads go at the pace
// of the slower; on the Zen 5 VM the second CPU ran 0.85-1.17x the first
// from one minute to the next (10^5 grains, 2026-12-15), and a thread's own
// blocks took 20-30 % longer than the other's on whichever was slow.
struct CpuBalance {
  long grains = 0, steps = 0;
  double ratio = 0.0;
};
CpuBalance cpuBalance(const BenchArgs& args, int cpu_a, int cpu_b) {
  CpuBalance balance;
  balance.grains = std::min(*std::max_element(args.sizes.begin(), args.sizes.end()), 100000L);
  balance.steps = std::min(scalingSteps(args), 1000L);
  const std::string a = childCommand(args, balance.grains, 1, balance.steps, 1, cpu_a),
                    b = childCommand(args, balance.grains, 1, balance.steps, 1, cpu_b);
  FILE* child_a = startChild(a);
  FILE* child_b = startChild(b);
  const Measured on_b = resultOf(child_b, b);
  const Measured on_a = resultOf(child_a, a);
  balance.ratio = on_b.particle_steps_per_s / on_a.particle_steps_per_s;
  return balance;
}

std::string cpuModel() {
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

std::string threeFigures(double v) {
  return analysis::format("%.3g", v);
}
// Two decimals, or two figures below 0.1: on a loaded host two threads can
// run a thousand times slower than one, and 0.00 would read as nothing.
std::string ratioText(double v) {
  return analysis::format(v != 0.0 && std::fabs(v) < 0.1 ? "%.2g" : "%.2f", v);
}

// A table cell: the median, and with several rounds the smallest and largest.
std::string cell(const std::vector<double>& values, std::string (*text)(double)) {
  std::string c = text(analysis::percentile(values, 0.5));
  if (values.size() > 1)
    c += " [" + text(*std::min_element(values.begin(), values.end())) + "–" +
         text(*std::max_element(values.begin(), values.end())) + "]";
  return c;
}

// The scaling table (docs/speed.md): each size on one thread and on --threads threads,
// and the cost per particle-step against the first size; also per grain-step
// (dynamic particles only), since the wall particles, cheap to step, are a
// fifth of the paper box and 3 % of the widest. With --repeats,
// rounds over all sizes one after another, so that a host that is slower
// for a while slows every size alike; the ratios are taken within a round
// (paired), then their median.
//
// Each later size's cost is against the first size timed again just before
// and just after its one-thread run (the geometric mean of the two): on the
// Zen 5 VM the paper box ran at 3.5-4.0e7 in one round and 5.3-5.5e7 a few
// minutes later, same binary, same CPU, while 10^6 grains ran the same, so
// a reference timed minutes earlier could move the cost by 1.4x.
void scaling(const BenchArgs& args) {
  const bool two = args.threads > 1;
  std::printf(
      "shakebox bench --scaling: %s, %u hardware threads; particle-steps/s; grains numbered "
      "%s",
      cpuModel().c_str(), std::thread::hardware_concurrency(), args.order.c_str());
  if (const int cpu = scalingCpu(args); cpu >= 0) std::printf("; one thread on CPU %d", cpu);
  if (args.repeats > 1)
    std::printf("; medians of %d rounds [smallest–largest], ratios within a round", args.repeats);
  const long steps = scalingSteps(args), warm_up = scalingWarmUp(args);
  std::printf(
      "\nevery size times the same stretch of the motion: shaken steps %ld to %ld (%.3g × the "
      "drive period) after %ld untimed, in runs from the same settled packing (",
      warm_up + 1, warm_up + steps, static_cast<double>(steps) / stepsPerPeriod(benchConfig()),
      warm_up);
  for (std::size_t s = 0; s < args.sizes.size(); ++s)
    std::printf("%s%ld grains: %ld", s ? ", " : "", args.sizes[s],
                scalingRuns(args, args.sizes[s]));
  std::printf(")\n\n");
  const double bandwidth_before = triadGBps();
  const std::vector<int> cpus = allowedCpus();
  const bool two_cpus = two && cpus.size() >= 2;
  const CpuBalance balance_before = two_cpus ? cpuBalance(args, cpus[0], cpus[1]) : CpuBalance{};
  const std::size_t sizes = args.sizes.size();
  std::vector<std::vector<Measured>> one(sizes), many(sizes);
  // reference[s][round]: the first size's one-thread rate around size s's.
  std::vector<std::vector<double>> reference(sizes);
  std::vector<double> bracket_rates;
  auto timeReference = [&] {
    const double rate = measureInChild(args, args.sizes.front(), 1).particle_steps_per_s;
    bracket_rates.push_back(rate);
    return rate;
  };
  for (int round = 1; round <= args.repeats; ++round) {
    // The first size's latest one-thread rate, and whether nothing has run
    // since.
    double latest_reference = 0.0;
    bool reference_fresh = false;
    for (std::size_t s = 0; s < sizes; ++s) {
      std::fprintf(stderr, "shakebox bench --scaling: round %d of %d, %ld grains...\n", round,
                   args.repeats, args.sizes[s]);
      if (s == 0) {
        one[s].push_back(measureInChild(args, args.sizes[s], 1));
        latest_reference = one[s].back().particle_steps_per_s;
        reference[s].push_back(latest_reference);
      } else {
        const double before = reference_fresh ? latest_reference : timeReference();
        one[s].push_back(measureInChild(args, args.sizes[s], 1));
        latest_reference = timeReference();
        reference[s].push_back(std::sqrt(before * latest_reference));
      }
      reference_fresh = !two;
      if (two) many[s].push_back(measureInChild(args, args.sizes[s], args.threads));
    }
  }
  std::printf(
      "| grains (particles; dynamic) | 1 thread |%s cost per particle-step vs %ld grains | "
      "cost per grain-step | bytes per particle |\n",
      two ? (" " + std::to_string(args.threads) + " threads | ratio |").c_str() : "",
      args.sizes.front());
  std::printf("|---|---|%s---|---|---|\n", two ? "---|---|" : "");
  auto grainsPerParticle = [](const Measured& m) {
    return static_cast<double>(m.dynamic) / static_cast<double>(m.particles);
  };
  for (std::size_t s = 0; s < sizes; ++s) {
    std::vector<double> rate_one, rate_many, ratio, cost, grain_cost, bytes;
    for (std::size_t r = 0; r < one[s].size(); ++r) {
      rate_one.push_back(one[s][r].particle_steps_per_s);
      cost.push_back(reference[s][r] / one[s][r].particle_steps_per_s);
      grain_cost.push_back(cost.back() * grainsPerParticle(one[0][r]) /
                           grainsPerParticle(one[s][r]));
      bytes.push_back(one[s][r].bytes_per_particle);
      if (two) {
        rate_many.push_back(many[s][r].particle_steps_per_s);
        ratio.push_back(args.in_turn
                            ? many[s][r].ratio_in_turn
                            : many[s][r].particle_steps_per_s / one[s][r].particle_steps_per_s);
      }
    }
    std::printf("| %ld (%ld; %ld) | %s |", args.sizes[s], one[s].front().particles,
                one[s].front().dynamic, cell(rate_one, threeFigures).c_str());
    if (two)
      std::printf(" %s | %s |", cell(rate_many, threeFigures).c_str(),
                  cell(ratio, ratioText).c_str());
    std::printf(" %s | %s | %.0f |\n", cell(cost, ratioText).c_str(),
                cell(grain_cost, ratioText).c_str(), analysis::percentile(bytes, 0.5));
  }
  if (two && args.in_turn)
    std::printf(
        "\n%d threads and ratio: one thread and %d threads timed in turn in one process (bench "
        "--in-turn: the same steps, %s at a time, the order alternating), the ratio of their "
        "whole times\n",
        args.threads, args.threads,
        args.chunk_steps > 0 ? (std::to_string(args.chunk_steps) + " steps").c_str()
                             : "a sixth of them");
  if (!bracket_rates.empty())
    std::printf(
        "\ncost: against %ld grains timed on one thread just before and just after each other "
        "size's one-thread run (the geometric mean of the two); %ld grains timed so %zu time%s: "
        "%s\n",
        args.sizes.front(), args.sizes.front(), bracket_rates.size(),
        bracket_rates.size() == 1 ? "" : "s", cell(bracket_rates, threeFigures).c_str());
  std::printf(
      "\none core's memory bandwidth (triad, best of 3): %.1f GB/s before, %.1f GB/s after; on a "
      "shared host it varies, and the largest sizes may follow it\n",
      bandwidth_before, triadGBps());
  if (two_cpus) {
    std::printf(
        "the same one-thread run (%ld grains, %ld steps) on CPU %d and CPU %d at once: CPU %d at "
        "%s× CPU %d's rate before the table, %s× after (threads go at the slower one's "
        "pace)\n",
        balance_before.grains, balance_before.steps, cpus[0], cpus[1], cpus[1],
        ratioText(balance_before.ratio).c_str(), cpus[0],
        ratioText(cpuBalance(args, cpus[0], cpus[1]).ratio).c_str());
    // The steps in flight hand each grain's data from one core to the other
    // once per sweep: where the state is beyond the caches, the hand-over's
    // cost bounds what threads gain.
    const double ns = coreRoundTripNs(cpus[0], cpus[1]);
    if (std::isnan(ns))
      std::printf("a cache line between two cores: not measured (CPUs %d and %d not available)\n",
                  cpus[0], cpus[1]);
    else
      std::printf(
          "a cache line written in turn by CPU %d and CPU %d: %.0f ns per round trip (median of 5 "
          "runs of 10^5)\n",
          cpus[0], cpus[1], ns);
  }
}

// Resident memory of the process's own data, a page mapped at several places
// counted once (the engine maps its shared buffers once per step in flight):
// the proportional set size of its anonymous and shared-memory pages. Not
// the file-backed pages (code, libraries): their share falls as other
// processes map the same libraries, so the whole proportional set size of a
// small box could shrink while its engine was built (ctest -j2: -2034 bytes
// per particle at 950 grains). The whole proportional set size where the
// kernel does not split it, the resident set where it gives neither.
double residentBytes() {
  std::ifstream rollup("/proc/self/smaps_rollup");
  double pss_kb = -1, anon_kb = -1, shmem_kb = -1;  // each set only by its own line
  for (std::string line; std::getline(rollup, line);) {
    std::sscanf(line.c_str(), "Pss: %lf", &pss_kb);
    std::sscanf(line.c_str(), "Pss_Anon: %lf", &anon_kb);
    std::sscanf(line.c_str(), "Pss_Shmem: %lf", &shmem_kb);
  }
  if (anon_kb >= 0 && shmem_kb >= 0) return 1024.0 * (anon_kb + shmem_kb);
  if (pss_kb >= 0) return 1024.0 * pss_kb;
  std::ifstream statm("/proc/self/statm");
  double pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// Renumbers the dynamic particles: "rows" sorts them by rows of 2 cm across
// the whole width, then by x (as a wide box's lattice would number them);
// "shuffled" in random order (seed 1), the limit a long shaken run's mixing
// drifts towards; "settled" keeps the numbering, box by box. The engine
// sorts them in memory by position whatever their ids (core/memory_order.h):
// the timings show that it does.
void renumber(System& system, const std::string& order) {
  std::vector<std::size_t> from(system.dynamic);
  std::iota(from.begin(), from.end(), std::size_t{0});
  if (order == "shuffled") {
    std::mt19937_64 rng(1);
    std::shuffle(from.begin(), from.end(), rng);
  } else if (order == "rows") {
    std::stable_sort(from.begin(), from.end(), [&](std::size_t a, std::size_t b) {
      const double row_a = std::floor(system.y_cm[a] / 2.0),
                   row_b = std::floor(system.y_cm[b] / 2.0);
      return row_a != row_b ? row_a < row_b : system.x_cm[a] < system.x_cm[b];
    });
  } else {
    return;
  }
  system = renumberedGrains(system, from);
}

// One timed run: a fresh engine from `system`, `warm_up` untimed steps, then
// `steps` timed ones; the resident memory after the warm-up where asked.
struct TimedRun {
  double seconds = 0, bytes_after_warm_up = 0;
  double build_s = 0;  // of `seconds`, in pair-list builds
  std::size_t builds = 0, pairs = 0;
  long median_gap = 0;
  int steps_in_flight = 1;
  Simulation::WindowStats windows;
  Simulation::BlockTimes block_times;  // of the timed steps, where asked
};

TimedRun timeRun(const System& system, const SimulationOptions& options, const Config& c,
                 long warm_up, long steps, bool measure_memory, bool time_blocks) {
  Simulation sim(system, options);
  sim.restartClock(driveSpec(c));
  sim.advance(warm_up);  // caches, pair list capacity
  TimedRun r;
  if (measure_memory) r.bytes_after_warm_up = residentBytes();
  const std::size_t builds_before = sim.neighbors().builds();
  const Simulation::WindowStats windows_before = sim.windowStats();
  const double build_s_before = sim.pairListBuildSeconds();
  if (time_blocks) sim.timeBlocks(true);
  const auto start = std::chrono::steady_clock::now();
  sim.advance(steps);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (time_blocks) r.block_times = sim.blockTimes();
  r.builds = sim.neighbors().builds() - builds_before;
  r.build_s = sim.pairListBuildSeconds() - build_s_before;
  r.windows = sim.windowStats().since(windows_before);
  r.pairs = sim.neighbors().pairCount();
  r.median_gap = sim.neighbors().medianGap(system.dynamic);
  r.steps_in_flight = sim.stepsInFlight();
  return r;
}

// --in-turn: both engines' rates, the pairs' ratios and whether both ended
// in the same state (a different state is an error: the engine promises the
// same bytes on any thread count).
void reportInTurn(const BenchArgs& args, const System& system, const SimulationOptions& options,
                  const Config& c, int copies, long steps, long warm_up) {
  SimulationOptions one = options;
  one.threads = 1;
  const long chunk = args.chunk_steps > 0 ? args.chunk_steps : std::max(1L, (steps + 5) / 6);
  const InTurnTimes t = timeInTurn(system, one, options, driveSpec(c), warm_up, steps, chunk);
  const std::vector<double> ratios = pairRatios(t);
  const double particles = static_cast<double>(system.size());
  const double one_s = std::accumulate(t.one_s.begin(), t.one_s.end(), 0.0),
               many_s = std::accumulate(t.many_s.begin(), t.many_s.end(), 0.0);
  const double one_rate = static_cast<double>(steps) * particles / one_s,
               many_rate = static_cast<double>(steps) * particles / many_s;
  const double median = analysis::percentile(ratios, 0.5);
  const double smallest = *std::min_element(ratios.begin(), ratios.end()),
               largest = *std::max_element(ratios.begin(), ratios.end());
  if (args.json) {
    std::string list;
    for (const double r : ratios) {
      char text[32];
      std::snprintf(text, sizeof text, "%s%.6g", list.empty() ? "" : ", ", r);
      list += text;
    }
    std::printf(
        "{\"in_turn\": true, \"particles\": %zu, \"dynamic\": %zu, \"copies\": %d, "
        "\"threads\": %d, \"steps\": %ld, \"warm_up\": %ld, \"chunk_steps\": %ld, "
        "\"pairs\": %zu, \"one_thread_particle_steps_per_s\": %.6g, "
        "\"particle_steps_per_s\": %.6g, \"ratio\": %.6g, \"ratio_median\": %.6g, "
        "\"ratio_min\": %.6g, \"ratio_max\": %.6g, \"ratios\": [%s], \"same_state\": %s}\n",
        system.size(), system.dynamic, copies, options.threads, steps, warm_up, chunk,
        ratios.size(), one_rate, many_rate, one_s / many_s, median, smallest, largest, list.c_str(),
        t.same_state ? "true" : "false");
  } else {
    std::printf(
        "paper scenario%s: %zu particles (%zu dynamic, %zu wall), %ld steps after %ld untimed, "
        "on 1 thread and on %d threads in turn, %ld steps at a time (%zu pairs, the order "
        "alternating)\n",
        copies > 1 ? (", " + std::to_string(copies) + " boxes side by side").c_str() : "",
        system.size(), system.dynamic, system.walls(), steps, warm_up, options.threads, chunk,
        ratios.size());
    std::printf("  1 thread:  %.3g particle-steps/s (%.2f s)\n", one_rate, one_s);
    std::printf("  %d threads: %.3g particle-steps/s (%.2f s)\n", options.threads, many_rate,
                many_s);
    std::printf(
        "  %d threads against 1, pair by pair: %s× [%s–%s] (median [smallest–largest] of %zu "
        "pairs); in all %s×\n",
        options.threads, ratioText(median).c_str(), ratioText(smallest).c_str(),
        ratioText(largest).c_str(), ratios.size(), ratioText(one_s / many_s).c_str());
    if (t.same_state) std::printf("  both engines ended in the same state, to the bit\n");
  }
  if (!t.same_state)
    throw std::runtime_error("bench --in-turn: the engines on 1 and " +
                             std::to_string(options.threads) +
                             " threads ended in different states (positions, velocities, angles "
                             "or spins): the engine's results depend on the thread count");
}

void execute(const BenchArgs& args) {
  if (args.in_turn && args.threads < 2)
    throw std::invalid_argument(
        "bench --in-turn compares one thread with --threads threads: "
        "give --threads 2 or more (got " +
        std::to_string(args.threads) + ")");
  if (args.in_turn && args.steps > 0 && args.chunk_steps > args.steps)
    throw std::invalid_argument("bench --chunk-steps " + std::to_string(args.chunk_steps) +
                                " exceeds --steps " + std::to_string(args.steps) +
                                ": a chunk is part of the timed steps");
  if (args.in_turn && !args.scaling && args.cpu >= 0)
    throw std::invalid_argument(
        "bench --in-turn --cpu " + std::to_string(args.cpu) +
        ": --cpu would put both engines, and every thread of the second, on one CPU (with "
        "--scaling, --cpu pins its one-thread runs only)");
  // --scaling pins only its one-thread children (its others must have all
  // CPUs, which they would inherit from a pinned parent); the CPU is checked
  // before the first child.
  if (args.cpu >= 0) {
    if (args.scaling)
      checkCpuAllowed(args.cpu);
    else
      pinTo(args.cpu);
  }
  if (args.scaling) return scaling(args);
  // Before anything is built: the timed engine reuses the heap the settling
  // engine (or HDF5, reading --from) gives back, which a later reading would
  // not count. So a small box's reading holds their buffers too (the paper
  // box 812-825 bytes per particle, read from a file 1161; 10^5 grains
  // 758-779, from a file 769).
  const double memory_before = residentBytes();
  Config c = benchConfig();
  System system = args.from_path.empty() ? buildSystem(c) : systemFromTrajectory(args.from_path, c);
  checkTimeStep(system, c);
  // Settle (untimed) with the box at rest, then shake: the timed steps see
  // the contact network of a real packing, not a falling lattice.
  if (args.from_path.empty()) {
    if (!args.json) std::fprintf(stderr, "shakebox bench: settling (untimed)...\n");
    Simulation settling(system, simulationOptions(c, args.threads));
    settling.restartClock(DriveSpec{});
    c.run.settle_s = args.settle_s;
    settle(settling, c.run, {});
    system = settling.currentSystem();
  }
  int copies = 1;
  if (args.grains > 0) {
    const std::size_t per_box = system.dynamic - (system.intruder() >= 0 ? 1 : 0);
    copies = static_cast<int>(std::max<long>(
        1, std::lround(static_cast<double>(args.grains) / static_cast<double>(per_box))));
    system = repeatSideBySide(system, copies, c.box.width_cm);
  }
  renumber(system, args.order);
  SimulationOptions options = simulationOptions(c, args.threads);
  if (args.skin_cm > 0.0) options.skin_cm = args.skin_cm;
  if (args.steps_in_flight > 0) options.steps_in_flight_per_thread = args.steps_in_flight;
  const double particles = static_cast<double>(system.size());
  const long steps =
      args.steps > 0 ? args.steps : std::max(100L, std::lround(kParticleStepBudget / particles));
  const long warm_up = args.warm_up >= 0 ? args.warm_up : std::min(1000L, std::max(20L, steps / 5));
  if (args.in_turn) return reportInTurn(args, system, options, c, copies, steps, warm_up);
  // The runs one after another, each from the same packing: they time the
  // same steps of the same motion.
  TimedRun total, last;
  for (long run = 0; run < args.runs; ++run) {
    last = timeRun(system, options, c, warm_up, steps, run == 0, args.block_times);
    total.block_times += last.block_times;
    if (run == 0) total.bytes_after_warm_up = last.bytes_after_warm_up;
    total.seconds += last.seconds;
    total.builds += last.builds;
    total.build_s += last.build_s;
    total.windows += last.windows;
  }
  const double timed_steps = static_cast<double>(steps) * static_cast<double>(args.runs);
  const double steps_per_s = timed_steps / total.seconds;
  const double particle_steps_per_s = steps_per_s * particles;
  // The first run's engine, after its warm-up (the later ones reuse the
  // memory it gave back).
  const double bytes_per_particle = (total.bytes_after_warm_up - memory_before) / particles;
  const auto windowed = static_cast<long long>(total.windows.steps),
             windows = static_cast<long long>(total.windows.windows),
             taken_again = static_cast<long long>(total.windows.taken_again),
             builds_ahead = static_cast<long long>(total.windows.builds_ahead);
  if (args.json) {
    std::printf(
        "{\"particle_steps_per_s\": %.6g, \"steps_per_s\": %.6g, \"particles\": %zu, "
        "\"dynamic\": %zu, \"copies\": %d, \"threads\": %d, \"steps\": %ld, \"warm_up\": %ld, "
        "\"runs\": %ld, \"seconds\": %.6g, "
        "\"neighbor_builds\": %zu, \"neighbor_build_s\": %.6g, \"pairs\": %zu, "
        "\"bytes_per_particle\": %.0f, "
        "\"hardware_threads\": %u, \"order\": \"%s\", \"median_partner_gap\": %ld, "
        "\"steps_in_flight\": %d, \"steps_in_flight_per_thread\": %d, \"windows\": %lld, "
        "\"steps_in_windows\": %lld, "
        "\"windows_taken_again\": %lld, \"builds_ahead_of_need\": %lld, \"cpus_allowed\": %zu%s}\n",
        particle_steps_per_s, steps_per_s, system.size(), system.dynamic, copies, args.threads,
        steps, warm_up, args.runs, total.seconds, total.builds, total.build_s, last.pairs,
        bytes_per_particle, std::thread::hardware_concurrency(), args.order.c_str(),
        last.median_gap, last.steps_in_flight, options.steps_in_flight_per_thread, windows,
        windowed, taken_again, builds_ahead, allowedCpus().size(),
        args.block_times ? (", \"block_times\": " + blockTimesJson(total.block_times)).c_str()
                         : "");
  } else {
    std::printf(
        "paper scenario%s: %zu particles (%zu dynamic, %zu wall), %ld steps on %d thread%s "
        "after %ld untimed%s\n",
        copies > 1 ? (", " + std::to_string(copies) + " boxes side by side").c_str() : "",
        system.size(), system.dynamic, system.walls(), steps, args.threads,
        args.threads == 1 ? "" : "s", warm_up,
        args.runs > 1 ? (", " + std::to_string(args.runs) + " runs from the same packing").c_str()
                      : "");
    std::printf(
        "  %.3g particle-steps/s   %.0f steps/s   (%.2f s; %zu pair-list builds, %.1f %% of it; "
        "%.0f bytes per particle; numbered %s, partners %ld places apart in memory at the "
        "median)\n",
        particle_steps_per_s, steps_per_s, total.seconds, total.builds,
        100.0 * total.build_s / total.seconds, bytes_per_particle, args.order.c_str(),
        last.median_gap);
    const double periods = static_cast<double>(steps) / stepsPerPeriod(c);
    if (periods < 1.0)
      std::printf(
          "  (the timed steps are %.2g of a drive period, and a step's cost follows the phase: "
          "compare sizes with --scaling, which times the same steps for all)\n",
          periods);
    if (windowed > 0)
      std::printf(
          "  %lld of the %.0f steps in %lld windows of up to %d steps in flight (%d per thread; "
          "%lld taken again step by step;\n"
          "  %lld of the pair-list builds ahead of need, at a window's start)\n",
          windowed, timed_steps, windows, last.steps_in_flight, options.steps_in_flight_per_thread,
          taken_again, builds_ahead);
    if (args.block_times) printBlockTimes(total.block_times);
  }
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand("bench", "Measure whole-step throughput on the paper scenario");
  cmd->add_option("--threads", args->threads, "Threads")->check(CLI::Range(1, 1024));
  cmd->add_flag("--json", args->json, "One JSON object on stdout");
  cmd->add_option("--steps", args->steps,
                  "Timed steps (default: about 2.4e8 particle-steps, at least 100; --scaling: one "
                  "drive period, 7143 steps, for every size)")
      ->check(CLI::Range(1L, 100000000L));
  cmd->add_option("--warm-up", args->warm_up,
                  "Untimed shaken steps before the timed ones (default: a fifth of --steps, 20 to "
                  "1000; --scaling: " +
                      std::to_string(kScalingWarmUp) + ")")
      ->check(CLI::Range(0L, 100000000L));
  auto* runs =
      cmd->add_option(
             "--runs", args->runs,
             "Timed runs, each a fresh engine from the same packing through the same steps "
             "(default 1; --scaling chooses them per size from --particle-steps)")
          ->check(CLI::Range(1L, 1000000L));
  cmd->add_option("--from", args->from_path, "Settled packing to start from (skips settling)");
  cmd->add_option("--settle-s", args->settle_s, "Untimed settling before the timed steps, s")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--grains", args->grains,
                  "Repeat the settled box side by side to about this many grains (scaling "
                  "study: same layer height, width grown)")
      ->check(CLI::Range(1L, 10000000L));
  cmd->add_option("--skin-cm", args->skin_cm,
                  "Pair-list skin for the timed steps, cm (default: the engine's, " +
                      formatSkin(SimulationOptions{}.skin_cm) + " cm; results do not depend on it)")
      ->check(CLI::Range(0.01, 10.0));
  cmd->add_option("--steps-in-flight", args->steps_in_flight,
                  "Steps one thread takes at a time in one sweep over memory, from " +
                      std::to_string(SimulationOptions{}.steps_in_flight_from_grains) +
                      " grains on (default: the engine's, " +
                      std::to_string(SimulationOptions{}.steps_in_flight_per_thread) +
                      "; 1: one at a time; results do not depend on it)")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--order", args->order,
                  "Numbering of the grains handed to the engine: settled (as placed, box by box), "
                  "rows (rows across the whole width), shuffled (random: where a long shaken run's "
                  "mixing drifts to). The engine sorts them in memory by position, so the "
                  "results should not depend on it")
      ->check(CLI::IsMember({"settled", "rows", "shuffled"}));
  cmd->add_option("--cpu", args->cpu,
                  "Run on this CPU only (numbered as the kernel numbers them; default: wherever "
                  "the kernel puts it). --scaling runs its one-thread runs on this CPU, by "
                  "default on the first one this process may use")
      ->check(CLI::Range(0, CPU_SETSIZE - 1));
  auto* block_times = cmd->add_flag(
      "--block-times", args->block_times,
      "Also time every block of the timed steps taken in flight (two clock reads per block of 512 "
      "particles) and print where they took their time, by the step's place in its sweep and by "
      "thread (results do not depend on it)");
  auto* scaling =
      cmd->add_flag("--scaling", args->scaling,
                    "Run the scaling study: each of --sizes on 1 thread and on --threads threads, "
                    "each in a process of its own; prints a Markdown table");
  block_times->excludes(scaling);
  auto* in_turn = cmd->add_flag(
      "--in-turn", args->in_turn,
      "Time one thread and --threads threads in turn: two engines from the same packing take "
      "the same steps, a chunk at a time each, the order alternating, and each pair of chunks "
      "gives a ratio (the host's minute-to-minute changes of speed fall on both alike); checks "
      "that both end in the same state. With --scaling: each size's --threads column and "
      "ratio come from such a run");
  in_turn->excludes(block_times)->excludes(runs);
  cmd->add_option("--chunk-steps", args->chunk_steps,
                  "--in-turn: steps per chunk (default: a sixth of the timed steps)")
      ->check(CLI::Range(1L, 100000000L))
      ->needs(in_turn);
  cmd->add_option("--repeats", args->repeats,
                  "Rounds of --scaling over all sizes, one after another; the table gives "
                  "medians and ranges, the ratios paired within a round (default 1)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--particle-steps", args->particle_steps,
                  "--scaling: each size takes as many runs of the same steps as add up to at "
                  "least this many particle-steps (default 2.4e8)")
      ->check(CLI::Range(1.0, 1e13));
  cmd->add_option("--sizes", args->sizes,
                  "Grain counts of --scaling (default 950,10000,100000,1000000)")
      ->delimiter(',')
      ->check(CLI::Range(1L, 10000000L));
  cmd->callback([args] { execute(*args); });
}

}  // namespace shakebox::app
