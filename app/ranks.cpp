#include "app/ranks.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/commands.h"
#include "pool/mpi_pool.h"

namespace shakebox::app {

namespace fs = std::filesystem;

namespace ranks_detail {

// sayError's lines held back on ranks other than 0 until Ranks::agree.
int g_message_rank = 0;
std::vector<std::string> g_held;

std::string hostName() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}

// The launcher's rank of this process before MPI is started (or 0).
int launcherRank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK", "SLURM_PROCID"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return 0;
}

std::string outcomeText(const study::JobOutcome& o, int rank) {
  const nlohmann::json j = {{"ok", o.ok},
                            {"wall_s", o.wall_s},
                            {"failure", o.failure},
                            {"summary", o.summary},
                            {"max_overlap_ratio", o.max_overlap_ratio},
                            {"particle_steps", o.particle_steps},
                            {"resumed_at_step", o.resumed_at_step},
                            {"rank", rank},
                            {"host", hostName()}};
  return j.dump();
}

struct RankOutcome {
  study::JobOutcome outcome;
  std::string host = "?";
};

// A worker's outcome text; a text that is not one (an exception other than
// the job's own) is the failure.
RankOutcome outcomeOf(const std::string& text) {
  RankOutcome r;
  try {
    const auto j = nlohmann::json::parse(text);
    r.outcome.ok = j.at("ok").get<bool>();
    r.outcome.wall_s = j.at("wall_s").get<double>();
    r.outcome.failure = j.at("failure").get<std::string>();
    r.outcome.summary = j.at("summary").get<std::string>();
    r.outcome.max_overlap_ratio = j.at("max_overlap_ratio").get<double>();
    r.outcome.particle_steps = j.at("particle_steps").get<double>();
    r.outcome.resumed_at_step = j.at("resumed_at_step").get<std::int64_t>();
    r.host = j.at("host").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    r.outcome = {};
    r.outcome.failure = text;
  }
  return r;
}

// A job's failure, carried to rank 0 as the task's exception.
class JobFailed : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Rank 0's log of the jobs as the workers take and finish them, and the
// record of who ran what.
class RankLog {
 public:
  RankLog(const study::Plan& plan, const PlanTasks& pt, int workers,
          const std::function<void(const std::string&)>& log)
      : plan_(plan), pt_(pt), workers_(workers), log_(log), running_since_(pt.tasks.size()) {
    const std::size_t n = plan.jobs.size();
    done_ = n - pt.tasks.size();
    char format[16];
    std::snprintf(format, sizeof format, "[%%%zuzu/%zu]", std::to_string(n).size(), n);
    prefix_format_ = format;
    for (const auto& t : pt.tasks) cost_total_ += t.cost;
    const std::string path = plan.cache_dir + "/ranks.tsv";
    const bool fresh = !fs::exists(path);
    who_.open(path, std::ios::app);
    if (fresh) who_ << "job\tstatus\trank\thost\twall_s\n";
  }

  void started(int t, int rank) {
    running_since_[t] = now();
    rank_of_[t] = rank;
    say(prefix(t) + " start    " + name(t) + " on rank " + std::to_string(rank));
  }
  void finished(int t, int rank, const std::string& text, bool failed) {
    const RankOutcome r = outcomeOf(text);
    study::JobOutcome& o = outcomes_[t] = r.outcome;
    o.ok = !failed && o.ok;
    if (!o.ok && o.failure.empty()) o.failure = "failed on rank " + std::to_string(rank);
    rank_of_.erase(t);
    ++done_;
    cost_done_ += pt_.tasks[t].cost;
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.3f", o.wall_s);
    who_ << name(t) << '\t' << (o.ok ? "ok" : "failed") << '\t' << rank << '\t' << r.host << '\t'
         << wall << '\n';
    who_.flush();
    if (o.ok) study::recordSpeed(plan_.cache_dir, plan_.jobs[pt_.job[t]].trajectory, o, workers_);
    char text_in[160];
    std::snprintf(text_in, sizeof text_in, " in %.1f s on rank %d (%s)", o.wall_s, rank,
                  r.host.c_str());
    if (o.resumed_at_step >= 0)
      std::snprintf(text_in + std::strlen(text_in), sizeof text_in - std::strlen(text_in),
                    ", resumed from its checkpoint at shaking step %lld",
                    static_cast<long long>(o.resumed_at_step));
    say(prefix(t) +
        (o.ok ? " finished " + name(t) + text_in
              : " FAILED   " + name(t) + text_in + ": " + o.failure) +
        "  (" + status() + ")");
  }
  // Every few seconds of silence while jobs run: what runs where, for how long.
  void waiting() {
    if (rank_of_.empty() || now() - last_line_ < 10.0) return;
    std::string running;
    for (const auto& [t, rank] : rank_of_)
      running += (running.empty() ? "" : ", ") + name(t) + " on rank " + std::to_string(rank) +
                 " for " + study::clockText(now() - running_since_[t]);
    say("  ... running " + running + "  (" + status() + ")");
  }
  void notRun(int t, const std::string& why) {
    outcomes_[t].failure = why;
    say(prefix(t) + " FAILED   " + name(t) + ": " + why);
  }
  std::map<int, study::JobOutcome>& outcomes() { return outcomes_; }

 private:
  double now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  const std::string& name(int t) const { return pt_.tasks[t].name; }
  std::string prefix(int t) const {
    char text[32];
    std::snprintf(text, sizeof text, prefix_format_.c_str(), pt_.job[t] + 1);
    return text;
  }
  std::string status() const {
    const double elapsed = now();
    const double eta = cost_done_ > 0 ? elapsed * (cost_total_ - cost_done_) / cost_done_ : 0.0;
    return std::to_string(done_) + "/" + std::to_string(plan_.jobs.size()) + " done, elapsed " +
           study::clockText(elapsed) + ", ETA " + (cost_done_ > 0 ? study::clockText(eta) : "?");
  }
  void say(const std::string& line) {
    last_line_ = now();
    if (log_) log_(line);
  }

  const study::Plan& plan_;
  const PlanTasks& pt_;
  const int workers_;
  const std::function<void(const std::string&)>& log_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::vector<double> running_since_;
  std::map<int, int> rank_of_;  // running task -> rank
  std::map<int, study::JobOutcome> outcomes_;
  std::ofstream who_;
  std::string prefix_format_;
  std::size_t done_ = 0;
  double cost_total_ = 0.0, cost_done_ = 0.0, last_line_ = 0.0;
};

}  // namespace ranks_detail

using ranks_detail::g_held;
using ranks_detail::g_message_rank;
using ranks_detail::hostName;

void sayError(const std::string& command, const std::string& message) {
  const std::string line = command + ": error: " + message;
  if (g_message_rank == 0)
    std::fprintf(stderr, "%s\n", line.c_str());
  else
    g_held.push_back(line);
}

Ranks::Ranks(int jobs_refused, const std::string& command) : session_(nullptr, nullptr) {
  g_message_rank = session_.rank();
  if (jobs_refused > 0) {
    sayError(command, "--jobs " + std::to_string(jobs_refused) +
                          " is for one machine; under mpirun or srun every rank but rank 0 runs "
                          "one job at a time on one thread: choose how many with -np");
  }
}

std::unique_ptr<Ranks> Ranks::join(const std::string& command, int jobs) {
  if (!pool::launchedByMpi()) return nullptr;
  if (!pool::mpiBuiltIn()) {
    if (ranks_detail::launcherRank() == 0)
      std::fprintf(stderr,
                   "%s: error: started by an MPI launcher, but this shakebox was built without "
                   "MPI (%s): every rank would run everything. Rebuild with MPI, or run it "
                   "without mpirun/srun (--jobs N)\n",
                   command.c_str(), pool::mpiDescription().c_str());
    throw CommandExit{2};
  }
  std::unique_ptr<Ranks> ranks(new Ranks(jobs, command));
  if (jobs > 0) throw CommandExit{2};  // every rank alike; ~Ranks ends MPI
  return ranks;
}

Ranks::~Ranks() {
  if (abandoned_) {
    session_.abandon();
    return;
  }
  pool::sleepingBarrier();
}

std::string Ranks::description() const {
  if (size() == 1) return " on 1 MPI rank (it runs every job itself, one at a time, one thread)";
  const std::string n = std::to_string(size());
  return " on " + n + " MPI ranks (rank 0 hands the jobs out, rank" +
         (size() == 2 ? " 1 runs" : "s 1-" + std::to_string(size() - 1) + " run") +
         " them, one thread each)";
}

void Ranks::agree(int code) {
  std::vector<int> codes = {code, master() ? code : 0};
  pool::largestOnEveryRank(codes);
  if (codes[0] == 0) {
    g_held.clear();
    return;
  }
  // Rank 0 said it already when it failed too (ranks usually fail alike).
  if (!master() && code != 0 && codes[1] == 0)
    for (const std::string& line : g_held)
      std::fprintf(stderr, "rank %d (%s): %s\n", rank(), hostName().c_str(), line.c_str());
  g_held.clear();
  throw CommandExit{codes[0]};
}

void Ranks::each(const std::function<void()>& step) {
  int code = 0;
  try {
    step();
  } catch (const CommandExit& e) {
    code = e.code;
  } catch (const std::exception& e) {
    // What main would say; every rank must reach agree() or the others wait.
    sayError("shakebox", e.what());
    code = 1;
  }
  agree(code);
}

void eachRank(Ranks* ranks, const std::function<void()>& step) {
  if (ranks)
    ranks->each(step);
  else
    step();
}

void Ranks::checkCacheWritable(const std::string& command, const std::string& cache_dir) {
  each([&] {
    if (!master()) return;
    std::error_code ec;
    fs::create_directories(cache_dir, ec);
    if (ec) {
      sayError(command, "cannot create the cache folder " + cache_dir + ": " + ec.message());
      throw CommandExit{2};
    }
  });
  const std::string probe = cache_dir + "/.rank" + std::to_string(rank()) + ".probe";
  bool ok = false;
  {
    std::ofstream out(probe);
    ok = out.good() && (out << "probe\n") && out.flush();
  }
  std::error_code ec;
  ok = fs::remove(probe, ec) && ok && !ec;
  if (!ok)
    std::fprintf(stderr,
                 "%s: error: rank %d (host %s) cannot write the cache folder %s (%s); nothing "
                 "was run\n",
                 command.c_str(), rank(), hostName().c_str(), cache_dir.c_str(),
                 ec ? ec.message().c_str() : "cannot create a file there");
  std::vector<int> bad = {ok ? 0 : 1};
  pool::largestOnEveryRank(bad);
  if (bad[0] == 0) return;
  if (master())
    std::fprintf(stderr,
                 "%s: error: every rank must be able to write the cache folder %s (on a cluster: "
                 "a folder on a filesystem shared by the nodes); nothing was run\n",
                 command.c_str(), cache_dir.c_str());
  throw CommandExit{2};
}

std::vector<int> jobsToRun(const study::Plan& plan) {
  std::vector<int> out;
  for (std::size_t k = 0; k < plan.jobs.size(); ++k)
    if (!fs::exists(plan.jobs[k].trajectory)) out.push_back(static_cast<int>(k));
  return out;
}

PlanTasks tasksOf(const study::Plan& plan, const std::vector<int>& to_run) {
  PlanTasks pt;
  std::vector<int> task_of(plan.jobs.size(), -1);
  for (int k : to_run) {
    const study::Job& job = plan.jobs[static_cast<std::size_t>(k)];
    pool::Task task{job.name, job.cost_particle_steps, {}};
    // Packings come before their runs in a plan: task_of is set already.
    if (job.packing_job >= 0 && task_of[static_cast<std::size_t>(job.packing_job)] >= 0)
      task.needs.push_back(task_of[static_cast<std::size_t>(job.packing_job)]);
    task_of[static_cast<std::size_t>(k)] = static_cast<int>(pt.tasks.size());
    pt.tasks.push_back(std::move(task));
    pt.job.push_back(static_cast<std::size_t>(k));
  }
  return pt;
}

std::vector<study::JobOutcome> Ranks::run(const std::string& command, const study::Plan& plan,
                                          const std::function<void(const std::string&)>& log) {
  // Rank 0's view of the shared folder decides what is cached: a file
  // another node sees a moment later must not make two ranks plan apart.
  std::vector<int> to_run;
  if (master()) to_run = jobsToRun(plan);
  pool::broadcast(to_run);
  const PlanTasks pt = tasksOf(plan, to_run);
  std::unique_ptr<ranks_detail::RankLog> record;
  pool::PoolEvents events;
  if (master()) {
    record = std::make_unique<ranks_detail::RankLog>(plan, pt, workers(), log);
    events.started = [&](int t, int r) { record->started(t, r); };
    events.finished = [&](int t, int r, const std::string& text) {
      record->finished(t, r, text, false);
    };
    events.failed = [&](int t, int r, const std::string& why) {
      record->finished(t, r, why, true);
    };
    events.waiting = [&] { record->waiting(); };
  }
  events.stop_prefix = command + ": ";
  events.stop_note = "the same command again goes on from the cache";
  const int me = rank();
  pool::PoolReport report;
  try {
    report = pool::runPool(
        pt.tasks,
        [&](int t) {
          const study::JobOutcome o = study::runJob(plan, pt.job[static_cast<std::size_t>(t)]);
          const std::string text = ranks_detail::outcomeText(o, me);
          if (!o.ok) throw ranks_detail::JobFailed(text);
          return text;
        },
        events);
  } catch (const pool::PoolStopped&) {
    abandoned_ = true;  // rank 0 said what ran from the signal handler
    throw CommandExit{1};
  } catch (const std::exception& e) {
    // This rank alone: the others wait for it in the pool.
    std::fprintf(stderr, "%s: error: rank %d (%s): %s; stopping every rank\n", command.c_str(),
                 rank(), hostName().c_str(), e.what());
    pool::abortEveryRank(1);
  }
  if (!master()) return {};
  std::vector<study::JobOutcome> outcomes(plan.jobs.size());
  for (auto& o : outcomes) o.cached = o.ok = true;
  for (int t : report.not_run) {
    const study::Job& job = plan.jobs[pt.job[static_cast<std::size_t>(t)]];
    record->notRun(t, "not run: its packing " +
                          plan.jobs[static_cast<std::size_t>(job.packing_job)].name + " failed");
  }
  for (std::size_t t = 0; t < pt.tasks.size(); ++t) outcomes[pt.job[t]] = {};
  for (auto& [t, o] : record->outcomes()) outcomes[pt.job[static_cast<std::size_t>(t)]] = o;
  return outcomes;
}

std::string ranksPlanText(const study::Plan& plan, int ranks) {
  const PlanTasks pt = tasksOf(plan, jobsToRun(plan));
  const int workers = pool::workersOfRanks(ranks);
  const pool::MakespanPrediction p = pool::predictMakespan(pt.tasks, workers);
  double speed = study::measuredSpeed(plan.cache_dir);
  std::string how = "the median of this cache's earlier jobs";
  if (speed <= 0.0 && !pt.tasks.empty()) {
    speed = study::calibrateSpeed(plan.jobs[pt.job.front()].config);
    how = "measured now: 1 s of " + pt.tasks.front().name + "'s box on one thread";
  }
  const auto when = [&](double cost) {
    return speed > 0.0 ? study::clockText(cost / speed) : std::string("-");
  };
  char text[1024];
  std::snprintf(text, sizeof text,
                "\non %d MPI rank(s), %d running jobs%s:\n"
                "  predicted makespan %s (%.4g particle-steps), %.3f x the ideal total/%d = %s\n"
                "  (parallel efficiency on %d ranks, total / (ranks x makespan): %.3f); the "
                "longest chain of a packing and its run: %s\n"
                "  at %.3g particle-steps/s per rank (%s); analysis not included\n",
                ranks, workers, ranks > 1 ? " (rank 0 hands them out and runs none)" : "",
                when(p.makespan).c_str(), p.makespan, p.ideal > 0 ? p.makespan / p.ideal : 1.0,
                workers, when(p.ideal).c_str(), ranks,
                p.makespan > 0 ? p.total / (ranks * p.makespan) : 1.0,
                when(p.critical_path).c_str(), speed, how.c_str());
  return text;
}

}  // namespace shakebox::app
