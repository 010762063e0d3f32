#pragma once
// A job pool's tasks and the order they are handed out in: of the tasks whose
// needs are done, the one that heads the longest chain of estimated cost
// first (its own cost plus the longest chain of the tasks that need it: a
// packing whose runs are long goes before a longer run that nothing needs,
// so that the workers stay busy to the end). The MPI pool
// (pool/mpi_pool.h) and the makespan it is predicted to take on N ranks
// (predictMakespan) share this one policy.
#include <optional>
#include <string>
#include <vector>

namespace shakebox::pool {

struct Task {
  std::string name;
  double cost = 0.0;       // estimated cost in any unit (particle-steps for a run), >= 0
  std::vector<int> needs;  // indices of the tasks that must finish first (a run's packing)
};

// Throws std::invalid_argument naming the task: a negative or non-finite cost,
// a need out of range or on itself, or needs that form a cycle.
void checkTasks(const std::vector<Task>& tasks);

// Hands out tasks longest chain first among those whose needs are done (ties:
// the lower index, so the order is deterministic). A failed task's
// dependants, transitively, are never handed out.
class Dispatcher {
 public:
  explicit Dispatcher(const std::vector<Task>& tasks);  // checks them (checkTasks)

  // The next task to run, or nothing when none is ready now (because every
  // ready task is handed out, or the rest wait for tasks in flight).
  std::optional<int> next();
  void done(int task);
  // Returns the tasks that will now never run (its dependants, transitively).
  std::vector<int> failed(int task);

  // Nothing left to hand out and nothing in flight.
  bool finished() const { return ready_.empty() && in_flight_ == 0; }
  int inFlight() const { return in_flight_; }

 private:
  void release(int task);
  const std::vector<Task>& tasks_;
  std::vector<double> chain_;  // chainCosts(tasks_)
  std::vector<std::vector<int>> dependants_;
  std::vector<int> waiting_for_;  // needs not yet done, per task
  std::vector<int> ready_;        // a max-heap by (cost, -index)
  int in_flight_ = 0;
};

// Per task: its cost plus the largest chain cost of the tasks that need it.
std::vector<double> chainCosts(const std::vector<Task>& tasks);

// List scheduling of `tasks` on `workers` identical workers with the
// Dispatcher's policy, each task taking its cost.
struct MakespanPrediction {
  int workers = 0;
  double makespan = 0.0;       // when the last task ends
  double total = 0.0;          // sum of the costs
  double ideal = 0.0;          // total / workers
  double critical_path = 0.0;  // the longest chain of needs: no schedule is shorter
};
MakespanPrediction predictMakespan(const std::vector<Task>& tasks, int workers);

// Workers of an MPI job of `ranks` ranks: rank 0 hands out and the others run
// tasks; a single rank runs them all itself.
int workersOfRanks(int ranks);

}  // namespace shakebox::pool
