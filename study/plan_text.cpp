#include "study/plan_text.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "study/cases.h"
#include "study/pool.h"

namespace shakebox::study {

namespace fs = std::filesystem;

namespace {

std::string line(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string line(const char* format, ...) {
  char text[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  return text;
}

double speedEstimate(const Plan& plan, int workers, std::string& how) {
  if (const double measured = measuredSpeed(plan.cache_dir); measured > 0) {
    how = "the median of this cache's earlier jobs";
    return measured;
  }
  for (const Job& j : plan.jobs)
    if (!fs::exists(j.trajectory)) {
      double load = 0.0;
      if (getloadavg(&load, 1) != 1) load = 0.0;
      const int cores = std::max(1u, std::thread::hardware_concurrency());
      const double share = loadShareRatio(load, cores, workers);
      how = "measured now: 1 s of " + j.name + "'s box on one thread" +
            line(", load %.1f on %d core(s)", load, cores) +
            (share < 1.0 ? line(", x %.2f for %d job(s) beside that load", share, workers)
                         : std::string()) +
            "; a load that grows later lengthens it";
      return calibrateSpeed(j.config, 1.0) * share;
    }
  how = "nothing to run";
  return 0.0;
}

}  // namespace

double loadShareRatio(double load, int cores, int jobs) {
  const double c = std::max(1, cores);
  const double l = std::max(0.0, load);
  const double sampled = std::min(1.0, c / (l + 1.0));
  const double running = std::min(1.0, c / (l + std::max(1, jobs)));
  return running / sampled;
}

std::string planText(const Plan& plan, int workers) {
  std::string how;
  const double speed = speedEstimate(plan, workers, how);
  std::size_t cached = 0, runs = 0, width = 20;
  double cost = 0.0;
  for (const Job& j : plan.jobs) width = std::max(width, j.name.size());
  std::string out = line("%-*s %-8s %-9s %-7s %s\n", static_cast<int>(width), "job", "cost",
                         "estimate", "status", "what");
  for (const Job& j : plan.jobs) {
    const bool done = fs::exists(j.trajectory);
    cached += done;
    runs += j.kind == Job::Kind::Run;
    if (!done) cost += j.cost_particle_steps;
    char c[32];
    std::snprintf(c, sizeof c, "%.2g", j.cost_particle_steps);
    out += line("%-*s %-8s %-9s %-7s %s\n", static_cast<int>(width), j.name.c_str(), c,
                speed > 0 ? clockText(j.cost_particle_steps / speed).c_str() : "-",
                done ? "cached" : "to run", j.description.c_str());
  }
  out += line(
      "\n%zu job(s): %zu run(s), %zu packing(s); %zu cached, %zu to run (%.3g "
      "particle-steps, %.3g GiB of trajectories)\n",
      plan.jobs.size(), runs, plan.jobs.size() - runs, cached, plan.jobs.size() - cached, cost,
      bytesToWrite(plan) / 1073741824.0);
  if (speed > 0)
    out += line(
        "estimated time on this machine: %s with %d job(s) at a time (%.3g "
        "particle-steps/s per job, %s; analysis not included)\n",
        clockText(estimatedWallTime(plan, workers, speed)).c_str(), workers, speed, how.c_str());
  else
    out += "estimated time on this machine: nothing to simulate\n";
  return out;
}

}  // namespace shakebox::study
