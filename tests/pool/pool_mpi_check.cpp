// Run under mpirun by ctest (tests/pool/CMakeLists.txt): the MPI pool on a
// graph of packings and the runs that start from them.
//   pool_mpi_check all DIR     every task once, needs first, longest first
//   pool_mpi_check die DIR     the worker given "victim" kills itself (SIGKILL)
// Each task "runs" by creating DIR/<task> exclusively (a second run of the
// same task fails) holding the rank, and sleeping its cost in milliseconds.
#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pool/mpi.h"
#include "pool/mpi_pool.h"

namespace {

using shakebox::pool::Task;

std::vector<Task> graph(bool with_victim) {
  // Three packings of unequal cost; four runs from each, of unequal cost.
  std::vector<Task> tasks = {{"packing0", 40, {}}, {"packing1", 60, {}}, {"packing2", 20, {}}};
  for (int p = 0; p < 3; ++p)
    for (int r = 0; r < 4; ++r)
      tasks.push_back(
          {"run" + std::to_string(p) + "_" + std::to_string(r), 10.0 + 15.0 * ((p + r) % 4), {p}});
  tasks.push_back({"free_long", 90, {}});
  if (with_victim) tasks.push_back({"victim", 500, {0}});
  return tasks;
}

std::string runTask(const std::string& dir, const Task& task, int rank) {
  if (task.name == "victim") {
    std::fprintf(stderr, "pool_mpi_check: rank %d kills itself in task victim\n", rank);
    std::raise(SIGKILL);
  }
  const std::string path = dir + "/" + task.name;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) throw std::runtime_error(task.name + " ran twice (" + path + " exists)");
  const std::string text = std::to_string(rank) + "\n";
  if (::write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size()))
    throw std::runtime_error("cannot write " + path);
  ::close(fd);
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(task.cost)));
  return task.name + " by " + text;
}

struct Event {
  bool start;
  int task;
};

// Replays rank 0's events: a task starts only after its needs finished, and
// never while a task heading a longer chain was ready and not yet handed out.
int checkOrder(const std::vector<Task>& tasks, const std::vector<Event>& events) {
  const std::vector<double> chain = shakebox::pool::chainCosts(tasks);
  std::vector<bool> started(tasks.size(), false), finished(tasks.size(), false);
  int errors = 0;
  for (const Event& e : events) {
    if (!e.start) {
      finished[e.task] = true;
      continue;
    }
    for (int need : tasks[e.task].needs)
      if (!finished[need]) {
        std::fprintf(stderr, "FAIL: %s started before its need %s finished\n",
                     tasks[e.task].name.c_str(), tasks[need].name.c_str());
        ++errors;
      }
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      bool ready = !started[t];
      for (int need : tasks[t].needs) ready = ready && finished[need];
      if (ready && chain[t] > chain[e.task]) {
        std::fprintf(stderr, "FAIL: %s started while the longer %s was ready\n",
                     tasks[e.task].name.c_str(), tasks[t].name.c_str());
        ++errors;
      }
    }
    started[e.task] = true;
  }
  return errors;
}

int checkOnce(const std::vector<Task>& tasks, const shakebox::pool::PoolReport& report,
              const std::string& dir, int size) {
  int errors = 0;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const int rank = report.ran_on[t];
    const bool right_rank = size == 1 ? rank == 0 : rank >= 1;
    std::FILE* f = std::fopen((dir + "/" + tasks[t].name).c_str(), "r");
    int written = -1;
    if (f != nullptr) {
      if (std::fscanf(f, "%d", &written) != 1) written = -1;
      std::fclose(f);
    }
    const std::string expected = tasks[t].name + " by " + std::to_string(rank) + "\n";
    if (report.result[t] != expected) {
      std::fprintf(stderr, "FAIL: %s: rank 0 got the result '%s'\n", tasks[t].name.c_str(),
                   report.result[t].c_str());
      ++errors;
    }
    if (!right_rank || written != rank) {
      std::fprintf(stderr, "FAIL: %s: rank 0 says rank %d ran it, its file says %d\n",
                   tasks[t].name.c_str(), rank, written);
      ++errors;
    }
  }
  return errors;
}

}  // namespace

int main(int argc, char** argv) {
  shakebox::pool::MpiSession mpi(&argc, &argv);
  if (argc != 3) {
    std::fprintf(stderr, "usage: pool_mpi_check all|die DIR\n");
    return 2;
  }
  const std::string mode = argv[1], dir = argv[2];
  if (mpi.rank() == 0) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  const auto tasks = graph(mode == "die");
  std::vector<Event> events;
  shakebox::pool::PoolEvents on;
  on.started = [&](int task, int) { events.push_back({true, task}); };
  on.finished = [&](int task, int, const std::string&) { events.push_back({false, task}); };
  on.failed = [&](int task, int rank, const std::string& why) {
    std::fprintf(stderr, "FAIL: %s failed on rank %d: %s\n", tasks[task].name.c_str(), rank,
                 why.c_str());
  };
  on.stop_prefix = "pool_mpi_check: ";
  shakebox::pool::PoolReport report;
  try {
    report = shakebox::pool::runPool(
        tasks, [&](int task) { return runTask(dir, tasks[task], mpi.rank()); }, on);
  } catch (const shakebox::pool::PoolStopped&) {
    mpi.abandon();  // rank 0 said what ran from the signal handler
    return 1;
  }
  if (mpi.rank() != 0) return 0;
  int errors = report.ok() ? 0 : 1;
  errors += checkOnce(tasks, report, dir, mpi.size());
  errors += checkOrder(tasks, events);
  int ranks_used = 0;
  for (int r = 0; r < mpi.size(); ++r)
    for (int ran : report.ran_on)
      if (ran == r) {
        ++ranks_used;
        break;
      }
  std::printf("pool_mpi_check: %zu tasks on %d ranks (%d ran tasks), %d errors\n", tasks.size(),
              mpi.size(), ranks_used, errors);
  return errors == 0 ? 0 : 1;
}
