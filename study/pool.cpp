#include "study/pool.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/checkpoint.h"
#include "core/packing.h"
#include "core/run.h"
#include "core/simulation.h"
#include "traj/writer.h"

namespace shakebox::study {

namespace fs = std::filesystem;

std::string clockText(double seconds) {
  char text[32];
  const long s = static_cast<long>(std::max(0.0, seconds) + 0.5);
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

std::vector<double> chainCost(const Plan& plan) {
  const std::size_t n = plan.jobs.size();
  std::vector<double> chain(n, 0.0);
  // Runs come after their packings: one backward pass suffices.
  for (std::size_t k = n; k-- > 0;) {
    chain[k] += plan.jobs[k].cost_particle_steps;
    const int dep = plan.jobs[k].packing_job;
    if (dep >= 0) chain[dep] = std::max(chain[dep], chain[k]);
  }
  return chain;
}

double measuredSpeed(const std::string& cache_dir) {
  std::ifstream in(cache_dir + "/speed.tsv");
  std::vector<double> rates;
  double particle_steps = 0.0, wall_s = 0.0;
  for (std::string line; std::getline(in, line);)
    if (std::sscanf(line.c_str(), "%lf %lf", &particle_steps, &wall_s) == 2 && wall_s > 0.5)
      rates.push_back(particle_steps / wall_s);
  if (rates.empty()) return 0.0;
  // The median of the last 20 jobs: the machine's load changes.
  if (rates.size() > 20) rates.erase(rates.begin(), rates.end() - 20);
  std::nth_element(rates.begin(), rates.begin() + static_cast<long>(rates.size() / 2), rates.end());
  return rates[rates.size() / 2];
}

void recordSpeed(const std::string& cache_dir, const std::string& trajectory, const JobOutcome& r,
                 int workers) {
  if (r.particle_steps <= 0) return;  // (measuredSpeed leaves out the jobs too short to tell)
  std::ofstream out(cache_dir + "/speed.tsv", std::ios::app);
  char line[96];
  std::snprintf(line, sizeof line, "%.6g %.4g %d\t", r.particle_steps, r.wall_s, workers);
  out << line << std::filesystem::path(trajectory).filename().string() << '\n';
}

RecordedWallTimes::RecordedWallTimes(const std::string& cache_dir) {
  std::ifstream in(cache_dir + "/speed.tsv");
  double particle_steps = 0.0, wall_s = 0.0;
  for (std::string line; std::getline(in, line);) {
    const std::size_t tab = line.find('\t');
    if (tab == std::string::npos || tab + 1 >= line.size()) continue;  // older lines: no name
    if (std::sscanf(line.c_str(), "%lf %lf", &particle_steps, &wall_s) == 2)
      by_file_[line.substr(tab + 1)] = wall_s;
  }
}

bool RecordedWallTimes::find(const std::string& trajectory, double& wall_s) const {
  const auto it = by_file_.find(std::filesystem::path(trajectory).filename().string());
  if (it == by_file_.end()) return false;
  wall_s = it->second;
  return true;
}

double calibrateSpeed(const Config& config, double seconds) {
  const System system = buildSystem(config);
  Simulation sim(system, simulationOptions(config, 1));
  sim.restartClock(DriveSpec{});
  const auto t0 = std::chrono::steady_clock::now();
  double wall = 0.0;
  std::int64_t steps = 0;
  while (wall < seconds) {
    sim.advance(200);
    steps += 200;
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return static_cast<double>(steps) * static_cast<double>(system.size()) / wall;
}

double estimatedWallTime(const Plan& plan, int workers, double speed) {
  const std::size_t n = plan.jobs.size();
  const std::vector<double> chain = chainCost(plan);
  std::vector<double> done_at(n, -1.0);  // finish time; 0 for cached jobs
  std::vector<double> free_at(static_cast<std::size_t>(std::max(1, workers)), 0.0);
  std::vector<bool> started(n, false);
  for (std::size_t k = 0; k < n; ++k)
    if (fs::exists(plan.jobs[k].trajectory)) done_at[k] = 0.0, started[k] = true;
  double end = 0.0;
  for (;;) {
    // The next free worker takes the ready job with the longest chain.
    auto worker = std::min_element(free_at.begin(), free_at.end());
    std::size_t pick = n;
    double ready_at = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (started[k]) continue;
      const int dep = plan.jobs[k].packing_job;
      if (dep >= 0 && done_at[dep] < 0) continue;  // its packing is not scheduled yet
      const double at = dep >= 0 ? done_at[dep] : 0.0;
      if (pick == n || chain[k] > chain[pick]) pick = k, ready_at = at;
    }
    if (pick == n) break;
    const double start = std::max(*worker, ready_at);
    done_at[pick] = start + plan.jobs[pick].cost_particle_steps / std::max(1.0, speed);
    started[pick] = true;
    *worker = done_at[pick];
    end = std::max(end, done_at[pick]);
  }
  return end;
}

JobOutcome runJob(const Plan& plan, std::size_t k, const std::function<void(double)>& progress) {
  const Job& job = plan.jobs[k];
  JobOutcome result;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    RunRequest request;
    request.config = job.config;
    request.from_path = job.packing_job >= 0 ? plan.jobs[job.packing_job].trajectory : "";
    // Written aside and renamed when complete: a file under the final name
    // is always a finished run.
    const std::string partial = job.trajectory + ".partial";
    request.output_path = partial;
    // A run cut short by a killed call goes on from its checkpoint.
    request.resume = true;
    if (progress)
      request.progress = [&progress](const RunProgress& p) {
        if (p.total_s > 0) progress(std::min(1.0, p.time_s / p.total_s));
      };
    const RunSummary s = runSimulation(request);
    fs::remove(fs::path(partial).replace_extension(".xmf"));
    if (s.failure.empty()) {
      fs::remove(checkpointPath(partial));
      fs::rename(partial, job.trajectory);
      traj::writeXdmfSidecarOf(job.trajectory);
      result.ok = true;
    } else {
      result.failure = s.failure;
    }
    const double steps = static_cast<double>(s.settle_steps + s.shake_steps);
    result.particle_steps = steps * static_cast<double>(s.particles);
    char line[200];
    std::snprintf(line, sizeof line, "%zu particles, %.0f steps, %zu frames, %.3g particle-steps/s",
                  s.particles, steps, s.frames,
                  result.particle_steps / std::max(1e-9, s.wall_seconds));
    result.summary = line;
    result.max_overlap_ratio = s.max_overlap_ratio;
    result.resumed_at_step = s.resumed_at_step;
  } catch (const std::exception& e) {
    result.failure = e.what();
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

namespace {

class Pool {
 public:
  Pool(const Plan& plan, const PoolOptions& options)
      : plan_(plan),
        options_(options),
        n_(plan.jobs.size()),
        outcome_(n_),
        state_(n_, State::Waiting),
        fraction_(n_),
        chain_(chainCost(plan)) {
    char format[16];
    std::snprintf(format, sizeof format, "[%%%zuzu/%zu]", std::to_string(n_).size(), n_);
    prefix_format_ = format;
  }

  std::vector<JobOutcome> run() {
    for (std::size_t k = 0; k < n_; ++k) {
      if (fs::exists(plan_.jobs[k].trajectory)) {
        state_[k] = State::Done;
        outcome_[k].cached = outcome_[k].ok = true;
        ++finished_;
        say(prefix(k) + " cached   " + plan_.jobs[k].name);
      } else {
        cost_total_ += plan_.jobs[k].cost_particle_steps;
      }
    }
    std::vector<std::thread> threads;
    for (int w = 0; w < std::max(1, options_.workers); ++w)
      threads.emplace_back([this] { work(); });
    std::thread heartbeat;
    if (options_.heartbeat_s > 0) heartbeat = std::thread([this] { beat(); });
    for (auto& t : threads) t.join();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      all_done_ = true;
    }
    changed_.notify_all();
    if (heartbeat.joinable()) heartbeat.join();
    return outcome_;
  }

 private:
  enum class State { Waiting, Running, Done };

  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void say(const std::string& line) {
    last_line_ = std::chrono::steady_clock::now();
    if (options_.log) options_.log(line);
  }
  std::string prefix(std::size_t k) const {
    char text[32];
    std::snprintf(text, sizeof text, prefix_format_.c_str(), k + 1);
    return text;
  }
  bool ready(std::size_t k) const {
    const int dep = plan_.jobs[k].packing_job;
    return state_[k] == State::Waiting && (dep < 0 || state_[dep] == State::Done);
  }
  // Cost simulated so far, running jobs by their progress. Under the mutex.
  double costProgressed() const {
    double c = cost_done_;
    for (std::size_t k = 0; k < n_; ++k)
      if (state_[k] == State::Running) c += fraction_[k].load() * plan_.jobs[k].cost_particle_steps;
    return c;
  }
  std::string status() const {
    const double progressed = costProgressed();
    const double rate = progressed / std::max(1e-9, elapsed());
    const double eta = rate > 0 ? (cost_total_ - progressed) / rate : 0.0;
    return std::to_string(finished_) + "/" + std::to_string(n_) + " done, elapsed " +
           clockText(elapsed()) + ", ETA " + (progressed > 0 ? clockText(eta) : "?");
  }

  void beat() {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto period = std::chrono::duration<double>(options_.heartbeat_s);
    while (!all_done_) {
      changed_.wait_for(lock, period);
      if (all_done_) break;
      if (std::chrono::steady_clock::now() - last_line_ < period) continue;
      std::string running;
      for (std::size_t k = 0; k < n_; ++k)
        if (state_[k] == State::Running) {
          char pct[16];
          std::snprintf(pct, sizeof pct, " %.0f%%", 100.0 * fraction_[k].load());
          running += (running.empty() ? "" : ", ") + plan_.jobs[k].name + pct;
        }
      if (running.empty()) continue;
      say("  ... running " + running + "  (" + status() + ")");
    }
  }

  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      std::size_t pick = n_;
      bool waiting = false;
      for (std::size_t k = 0; k < n_; ++k) {
        if (state_[k] == State::Waiting) waiting = true;
        if (ready(k) && (pick == n_ || chain_[k] > chain_[pick])) pick = k;
      }
      if (pick == n_) {
        if (!waiting) return;
        changed_.wait(lock);
        continue;
      }
      state_[pick] = State::Running;
      const Job& job = plan_.jobs[pick];
      const int dep = job.packing_job;
      JobOutcome result;
      if (dep >= 0 && !outcome_[dep].ok) {
        result.failure = "not run: its packing " + plan_.jobs[dep].name + " failed";
      } else {
        say(prefix(pick) + " start    " + job.name + "  (" + job.description.substr(0, 70) +
            (job.description.size() > 70 ? "..." : "") + ")");
        lock.unlock();
        std::atomic<double>& fraction = fraction_[pick];
        result = runJob(plan_, pick, [&fraction](double f) { fraction.store(f); });
        lock.lock();
        recordSpeed(pick, result);
      }
      outcome_[pick] = result;
      state_[pick] = State::Done;
      ++finished_;
      cost_done_ += job.cost_particle_steps;
      std::string line = prefix(pick) + (result.ok ? " finished " : " FAILED   ") + job.name;
      if (result.ok) {
        char text[64];
        std::snprintf(text, sizeof text, " in %.1f s", result.wall_s);
        line += text;
      } else {
        line += ": " + result.failure;
      }
      say(line + "  (" + status() + ")");
      changed_.notify_all();
    }
  }

  // Under the mutex: one line per simulated job, for --plan's estimates.
  void recordSpeed(std::size_t k, const JobOutcome& r) {
    study::recordSpeed(plan_.cache_dir, plan_.jobs[k].trajectory, r, options_.workers);
  }

  const Plan& plan_;
  const PoolOptions& options_;
  const std::size_t n_;
  std::vector<JobOutcome> outcome_;
  std::vector<State> state_;
  std::vector<std::atomic<double>> fraction_;
  const std::vector<double> chain_;
  std::string prefix_format_;
  std::mutex mutex_;
  std::condition_variable changed_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_line_ = start_;
  double cost_total_ = 0.0, cost_done_ = 0.0;
  std::size_t finished_ = 0;
  bool all_done_ = false;
};

}  // namespace

std::vector<JobOutcome> runPlan(const Plan& plan, const PoolOptions& options) {
  return Pool(plan, options).run();
}

}  // namespace shakebox::study
