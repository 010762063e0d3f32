#include "figures/pipeline.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "core/checkpoint.h"
#include "core/run.h"
#include "traj/reader.h"
#include "traj/writer.h"

namespace shakebox::figures {

namespace fs = std::filesystem;

namespace {

std::string clock(double seconds) {
  char text[32];
  const long s = static_cast<long>(seconds + 0.5);
  std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

}  // namespace

std::vector<JobOutcome> runPlan(const Plan& plan, int workers,
                                const std::function<void(const std::string&)>& log) {
  const std::size_t n = plan.jobs.size();
  std::vector<JobOutcome> outcome(n);
  enum class State { Waiting, Running, Done };
  std::vector<State> state(n, State::Waiting);
  std::mutex mutex;
  std::condition_variable changed;
  const auto start = std::chrono::steady_clock::now();
  double cost_total = 0.0, cost_done = 0.0;
  std::size_t finished = 0;
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  char prefix_format[16];
  std::snprintf(prefix_format, sizeof prefix_format, "[%%%zuzu/%zu]", std::to_string(n).size(), n);
  auto prefix = [&](std::size_t k) {
    char text[32];
    std::snprintf(text, sizeof text, prefix_format, k + 1);
    return std::string(text);
  };

  for (std::size_t k = 0; k < n; ++k) {
    if (fs::exists(plan.jobs[k].trajectory)) {
      state[k] = State::Done;
      outcome[k].cached = outcome[k].ok = true;
      ++finished;
      say(prefix(k) + " cached   " + plan.jobs[k].name);
    } else {
      cost_total += plan.jobs[k].cost_particle_steps;
    }
  }

  auto ready = [&](std::size_t k) {
    const int dep = plan.jobs[k].packing_job;
    return state[k] == State::Waiting && (dep < 0 || state[dep] == State::Done);
  };
  auto work = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      std::size_t pick = n;
      bool waiting = false;
      for (std::size_t k = 0; k < n; ++k) {
        if (state[k] == State::Waiting) waiting = true;
        if (ready(k)) {
          pick = k;
          break;
        }
      }
      if (pick == n) {
        if (!waiting) return;
        changed.wait(lock);
        continue;
      }
      state[pick] = State::Running;
      const Job& job = plan.jobs[pick];
      const int dep = job.packing_job;
      JobOutcome result;
      if (dep >= 0 && !outcome[dep].ok) {
        result.failure = "not run: its packing " + plan.jobs[dep].name + " failed";
      } else {
        say(prefix(pick) + " start    " + job.name + "  (" + job.recipe->comment.substr(0, 70) +
            (job.recipe->comment.size() > 70 ? "..." : "") + ")");
        lock.unlock();
        const auto t0 = std::chrono::steady_clock::now();
        try {
          RunRequest request;
          request.config = job.config;
          request.from_path = dep >= 0 ? plan.jobs[dep].trajectory : "";
          // Written aside and renamed when complete: a file under the
          // final name is always a finished run.
          const std::string partial = job.trajectory + ".partial";
          request.output_path = partial;
          // A run cut short by a killed `figures` goes on from its checkpoint.
          request.resume = true;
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
          char line[200];
          std::snprintf(line, sizeof line,
                        "%zu particles, %lld steps, %zu frames, %.3g particle-steps/s", s.particles,
                        static_cast<long long>(s.settle_steps + s.shake_steps), s.frames,
                        static_cast<double>(s.settle_steps + s.shake_steps) *
                            static_cast<double>(s.particles) / std::max(1e-9, s.wall_seconds));
          result.summary = line;
          result.max_overlap_ratio = s.max_overlap_ratio;
        } catch (const std::exception& e) {
          result.failure = e.what();
        }
        result.wall_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        lock.lock();
      }
      outcome[pick] = result;
      state[pick] = State::Done;
      ++finished;
      cost_done += job.cost_particle_steps;
      const double rate = cost_done / std::max(1e-9, elapsed());
      const double eta = rate > 0 ? (cost_total - cost_done) / rate : 0.0;
      std::string line = prefix(pick) + (result.ok ? " finished " : " FAILED   ") + job.name;
      if (result.ok) {
        char text[96];
        std::snprintf(text, sizeof text, " in %.1f s", result.wall_s);
        line += text;
      } else {
        line += ": " + result.failure;
      }
      line += "  (" + std::to_string(finished) + "/" + std::to_string(n) + " done, elapsed " +
              clock(elapsed()) + ", ETA " + clock(eta) + ")";
      say(line);
      changed.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int w = 0; w < std::max(1, workers); ++w) threads.emplace_back(work);
  for (auto& t : threads) t.join();
  return outcome;
}

}  // namespace shakebox::figures
