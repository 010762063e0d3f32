// shakebox bench [--threads N] [--json] [--steps S] [--from settled.h5]
// Whole-step throughput on the paper scenario: 950 grains, walls, intruder
// R1 = 4 cm, f = 2.8 Hz, Δt = 5e-5 s, from a settled packing.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "app/commands.h"
#include "core/config.h"
#include "core/packing.h"
#include "core/run.h"
#include "core/simulation.h"

namespace shakebox::app {

namespace {

struct BenchArgs {
  int threads = 1;
  bool json = false;
  long steps = 20000;
  std::string from_path;
  double settle_s = 5.0;
};

void execute(const BenchArgs& args) {
  Config c;  // the paper's defaults
  c.intruder.radius_cm = 4.0;
  c.box.frequency_hz = 2.8;
  System system = args.from_path.empty() ? buildSystem(c) : systemFromTrajectory(args.from_path, c);
  checkTimeStep(system, c);
  Simulation sim(system, simulationOptions(c, args.threads));
  // Settle (untimed) with the box at rest, then shake: the timed steps see
  // the contact network of a real packing, not a falling lattice.
  sim.restartClock(DriveSpec{});
  if (args.from_path.empty()) {
    if (!args.json) std::fprintf(stderr, "shakebox bench: settling (untimed)...\n");
    c.run.settle_s = args.settle_s;
    settle(sim, c.run, {});
  }
  sim.restartClock(driveSpec(c));
  for (long k = 0; k < 1000; ++k) sim.step();  // warm-up: caches, pair list capacity
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < args.steps; ++k) sim.step();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double steps_per_s = static_cast<double>(args.steps) / seconds;
  const double particle_steps_per_s = steps_per_s * static_cast<double>(sim.size());
  if (args.json) {
    std::printf(
        "{\"particle_steps_per_s\": %.6g, \"steps_per_s\": %.6g, \"particles\": %zu, "
        "\"threads\": %d, \"steps\": %ld, \"seconds\": %.6g, \"neighbor_builds\": %zu, "
        "\"hardware_threads\": %u}\n",
        particle_steps_per_s, steps_per_s, sim.size(), args.threads, args.steps, seconds,
        sim.neighbors().builds(), std::thread::hardware_concurrency());
  } else {
    std::printf("paper scenario: %zu particles (%zu dynamic, %zu wall), %ld steps on %d thread%s\n",
                sim.size(), system.dynamic, system.walls(), args.steps, args.threads,
                args.threads == 1 ? "" : "s");
    std::printf("  %.3g particle-steps/s   %.0f steps/s   (%.2f s)\n", particle_steps_per_s,
                steps_per_s, seconds);
  }
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand("bench", "Measure whole-step throughput on the paper scenario");
  cmd->add_option("--threads", args->threads, "Threads")->check(CLI::Range(1, 1024));
  cmd->add_flag("--json", args->json, "One JSON object on stdout");
  cmd->add_option("--steps", args->steps, "Timed steps")->check(CLI::Range(1L, 100000000L));
  cmd->add_option("--from", args->from_path, "Settled packing to start from (skips settling)");
  cmd->add_option("--settle-s", args->settle_s, "Untimed settling before the timed steps, s")
      ->check(CLI::Range(0.0, 100.0));
  cmd->callback([args] { execute(*args); });
}

}  // namespace shakebox::app
