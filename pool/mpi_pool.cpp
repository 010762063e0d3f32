#include "pool/mpi_pool.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <thread>

#include <unistd.h>

#ifdef SHAKEBOX_HAVE_MPI
#include <mpi.h>
#endif

namespace shakebox::pool {

#ifdef SHAKEBOX_HAVE_MPI

namespace {

constexpr int kTagDone = 1;  // worker -> rank 0: {task or -1 when it asks first, 0 ok / 1 failed}
constexpr int kTagText = 2;  // worker -> rank 0: a task's result, or why it failed
constexpr int kTagTask = 3;  // rank 0 -> worker: the task to run, -1 = no more

volatile std::sig_atomic_t g_stop_signal = 0;

// The line rank 0 writes from the signal handler itself: after a peer died
// rank 0 may be stuck in an MPI call, or not get the core before mpirun's
// SIGKILL follows its SIGTERM a second later, and would then never say what
// ran. Kept up to date at every hand-out and finish, in two buffers so that
// the handler always reads a whole line.
char g_stop_line[2][4096];
volatile std::sig_atomic_t g_stop_length[2] = {0, 0};
volatile std::sig_atomic_t g_stop_current = 0;
volatile std::sig_atomic_t g_stop_written = 0;

void setStopLine(const std::string& line) {
  const int next = 1 - g_stop_current;
  const std::size_t n = std::min(line.size(), sizeof g_stop_line[0]);
  std::memcpy(g_stop_line[next], line.data(), n);
  g_stop_length[next] = static_cast<std::sig_atomic_t>(n);
  g_stop_current = next;
}

extern "C" void onStopSignal(int signal) {
  g_stop_signal = signal;
  if (g_stop_written) return;
  g_stop_written = 1;
  const int c = g_stop_current;
  if (g_stop_length[c] > 0) {
    const ssize_t written =
        ::write(STDERR_FILENO, g_stop_line[c], static_cast<std::size_t>(g_stop_length[c]));
    static_cast<void>(written);
  }
}

// Rank 0 catches the signals that stop a job (mpirun sends SIGTERM to every
// rank when one dies) for as long as it hands out, to say what was running.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    g_stop_written = 0;
    old_term_ = std::signal(SIGTERM, onStopSignal);
    old_int_ = std::signal(SIGINT, onStopSignal);
  }
  ~StopSignals() {
    std::signal(SIGTERM, old_term_);
    std::signal(SIGINT, old_int_);
    g_stop_length[0] = 0;
    g_stop_length[1] = 0;
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  void (*old_term_)(int);
  void (*old_int_)(int);
};

// Waits for a message by probing with growing pauses (up to 5 ms): Open MPI's
// blocking calls poll at full speed, and a rank that waits would take a core
// from the ranks that run. Calls on_signal (which throws) when a stop signal came.
MPI_Status waitFor(MPI_Comm comm, int source, int tag, const std::function<void()>& on_signal,
                   const std::function<void()>& waiting = {}) {
  auto pause = std::chrono::microseconds(20);
  for (;;) {
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(source, tag, comm, &arrived, &status);
    if (arrived) return status;
    if (g_stop_signal != 0 && on_signal) on_signal();
    if (waiting) waiting();
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(5000));
  }
}

PoolReport runAlone(const std::vector<Task>& tasks, const std::function<std::string(int)>& run,
                    const PoolEvents& events) {
  Dispatcher dispatcher(tasks);
  PoolReport report;
  report.ran_on.assign(tasks.size(), -1);
  report.result.assign(tasks.size(), {});
  while (const auto task = dispatcher.next()) {
    if (events.started) events.started(*task, 0);
    try {
      report.result[*task] = run(*task);
    } catch (const std::exception& e) {
      report.failed.push_back(*task);
      report.why.emplace_back(e.what());
      const auto lost = dispatcher.failed(*task);
      report.not_run.insert(report.not_run.end(), lost.begin(), lost.end());
      if (events.failed) events.failed(*task, 0, e.what());
      continue;
    }
    dispatcher.done(*task);
    report.ran_on[*task] = 0;
    if (events.finished) events.finished(*task, 0, report.result[*task]);
  }
  std::sort(report.not_run.begin(), report.not_run.end());
  return report;
}

class Master {
 public:
  Master(MPI_Comm comm, const std::vector<Task>& tasks, const PoolEvents& events)
      : comm_(comm), tasks_(tasks), events_(events), dispatcher_(tasks) {
    int size = 0;
    MPI_Comm_size(comm, &size);
    holding_.assign(size, -1);
    active_ = size - 1;
    report_.ran_on.assign(tasks.size(), -1);
    report_.result.assign(tasks.size(), {});
  }

  PoolReport serve() {
    StopSignals signals;
    updateStopLine();
    while (active_ > 0) {
      const MPI_Status status = waitFor(
          comm_, MPI_ANY_SOURCE, kTagDone, [this] { stopped(); }, events_.waiting);
      int message[2];
      MPI_Recv(message, 2, MPI_INT, status.MPI_SOURCE, kTagDone, comm_, MPI_STATUS_IGNORE);
      if (message[0] >= 0) settle(status.MPI_SOURCE, message[0], message[1] != 0);
      idle_.push_back(status.MPI_SOURCE);
      handOut();
    }
    std::sort(report_.not_run.begin(), report_.not_run.end());
    return report_;
  }

 private:
  void settle(int rank, int task, bool failed) {
    holding_[rank] = -1;
    updateStopLine();
    MPI_Status status;
    MPI_Probe(rank, kTagText, comm_, &status);
    int length = 0;
    MPI_Get_count(&status, MPI_CHAR, &length);
    std::string text(static_cast<std::size_t>(length), '\0');
    MPI_Recv(text.data(), length, MPI_CHAR, rank, kTagText, comm_, MPI_STATUS_IGNORE);
    if (!failed) {
      dispatcher_.done(task);
      report_.ran_on[task] = rank;
      report_.result[task] = std::move(text);
      if (events_.finished) events_.finished(task, rank, report_.result[task]);
      return;
    }
    report_.failed.push_back(task);
    report_.why.push_back(text);
    const auto lost = dispatcher_.failed(task);
    report_.not_run.insert(report_.not_run.end(), lost.begin(), lost.end());
    if (events_.failed) events_.failed(task, rank, text);
  }

  // Idle ranks, the longest waiting first, get the next ready task; when
  // nothing is left to hand out or running, they are told to stop.
  void handOut() {
    while (!idle_.empty()) {
      const int rank = idle_.front();
      int task = -1;
      if (const auto next = dispatcher_.next()) {
        task = *next;
      } else if (!dispatcher_.finished()) {
        return;  // the rest wait for tasks in flight
      }
      idle_.pop_front();
      MPI_Send(&task, 1, MPI_INT, rank, kTagTask, comm_);
      if (task < 0) {
        --active_;
        continue;
      }
      holding_[rank] = task;
      updateStopLine();
      if (events_.started) events_.started(task, rank);
    }
  }

  // What the signal handler writes (and PoolStopped says) if the job stops now.
  std::string stopText() const {
    std::string running;
    for (std::size_t rank = 0; rank < holding_.size(); ++rank) {
      if (holding_[rank] < 0) continue;
      running += (running.empty() ? "" : ", ") + tasks_[holding_[rank]].name + " on rank " +
                 std::to_string(rank);
    }
    return std::string("stopped by a signal") +
           (running.empty()
                ? " with no task running"
                : " (a rank died or the job was cancelled) while these tasks ran: " + running) +
           (events_.stop_note.empty() ? "" : "; " + events_.stop_note);
  }
  void updateStopLine() { setStopLine(events_.stop_prefix + stopText() + "\n"); }

  [[noreturn]] void stopped() { throw PoolStopped(stopText()); }

  MPI_Comm comm_;
  const std::vector<Task>& tasks_;
  const PoolEvents& events_;
  Dispatcher dispatcher_;
  PoolReport report_;
  std::vector<int> holding_;  // per rank: the task it runs, -1 none
  std::deque<int> idle_;      // ranks waiting for a task
  int active_ = 0;            // workers not yet told to stop
};

void work(MPI_Comm comm, const std::function<std::string(int)>& run) {
  int message[2] = {-1, 0};
  std::string text;  // the last task's result, or why it failed
  for (;;) {
    MPI_Send(message, 2, MPI_INT, 0, kTagDone, comm);
    if (message[0] >= 0)
      MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTagText, comm);
    waitFor(comm, 0, kTagTask, {});
    int task = -1;
    MPI_Recv(&task, 1, MPI_INT, 0, kTagTask, comm, MPI_STATUS_IGNORE);
    if (task < 0) return;
    message[0] = task;
    message[1] = 0;
    try {
      text = run(task);
    } catch (const std::exception& e) {
      message[1] = 1;
      text = e.what();
    }
  }
}

}  // namespace

PoolReport runPool(const std::vector<Task>& tasks, const std::function<std::string(int task)>& run,
                   const PoolEvents& events) {
  const MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  if (size == 1) return runAlone(tasks, run, events);
  if (rank == 0) return Master(comm, tasks, events).serve();
  work(comm, run);
  return {};
}

#else

PoolReport runPool(const std::vector<Task>&, const std::function<std::string(int)>&,
                   const PoolEvents&) {
  throw std::runtime_error("this shakebox was built without MPI: no MPI job pool");
}

#endif

}  // namespace shakebox::pool
