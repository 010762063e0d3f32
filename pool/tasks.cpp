#include "pool/tasks.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>

namespace shakebox::pool {

namespace {

std::string named(const std::vector<Task>& tasks, int i) {
  return "task " + std::to_string(i) + " (" + tasks[i].name + ")";
}

// Kahn's algorithm: a task left over when no task is free any more lies on a cycle.
void checkAcyclic(const std::vector<Task>& tasks) {
  const int n = static_cast<int>(tasks.size());
  std::vector<int> waiting(n);
  std::vector<std::vector<int>> dependants(n);
  for (int i = 0; i < n; ++i) {
    waiting[i] = static_cast<int>(tasks[i].needs.size());
    for (int need : tasks[i].needs) dependants[need].push_back(i);
  }
  std::vector<int> free;
  for (int i = 0; i < n; ++i)
    if (waiting[i] == 0) free.push_back(i);
  int seen = 0;
  while (!free.empty()) {
    const int i = free.back();
    free.pop_back();
    ++seen;
    for (int d : dependants[i])
      if (--waiting[d] == 0) free.push_back(d);
  }
  if (seen == n) return;
  for (int i = 0; i < n; ++i)
    if (waiting[i] > 0)
      throw std::invalid_argument("pool: " + named(tasks, i) + " is on a cycle of needs");
}

}  // namespace

void checkTasks(const std::vector<Task>& tasks) {
  const int n = static_cast<int>(tasks.size());
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(tasks[i].cost) || tasks[i].cost < 0.0)
      throw std::invalid_argument("pool: " + named(tasks, i) + " has cost " +
                                  std::to_string(tasks[i].cost) + "; allowed: finite, >= 0");
    for (int need : tasks[i].needs) {
      if (need < 0 || need >= n)
        throw std::invalid_argument("pool: " + named(tasks, i) + " needs task " +
                                    std::to_string(need) + "; allowed: 0 to " +
                                    std::to_string(n - 1));
      if (need == i) throw std::invalid_argument("pool: " + named(tasks, i) + " needs itself");
    }
  }
  checkAcyclic(tasks);
}

std::vector<double> chainCosts(const std::vector<Task>& tasks) {
  checkTasks(tasks);
  const int n = static_cast<int>(tasks.size());
  std::vector<std::vector<int>> dependants(n);
  for (int i = 0; i < n; ++i)
    for (int need : tasks[i].needs) dependants[need].push_back(i);
  std::vector<double> chain(n, -1.0);
  std::function<double(int)> of = [&](int i) {
    if (chain[i] >= 0.0) return chain[i];
    double after = 0.0;
    for (int d : dependants[i]) after = std::max(after, of(d));
    return chain[i] = tasks[i].cost + after;
  };
  for (int i = 0; i < n; ++i) of(i);
  return chain;
}

Dispatcher::Dispatcher(const std::vector<Task>& tasks)
    : tasks_(tasks),
      chain_(chainCosts(tasks)),
      dependants_(tasks.size()),
      waiting_for_(tasks.size()) {
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    waiting_for_[i] = static_cast<int>(tasks[i].needs.size());
    for (int need : tasks[i].needs) dependants_[need].push_back(static_cast<int>(i));
  }
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (waiting_for_[i] == 0) release(static_cast<int>(i));
}

namespace {
// Heap order: the longer chain first, then the lower index.
struct Shorter {
  const std::vector<double>* chain;
  bool operator()(int a, int b) const {
    const double ca = (*chain)[a], cb = (*chain)[b];
    return ca != cb ? ca < cb : a > b;
  }
};
}  // namespace

void Dispatcher::release(int task) {
  ready_.push_back(task);
  std::push_heap(ready_.begin(), ready_.end(), Shorter{&chain_});
}

std::optional<int> Dispatcher::next() {
  if (ready_.empty()) return std::nullopt;
  std::pop_heap(ready_.begin(), ready_.end(), Shorter{&chain_});
  const int task = ready_.back();
  ready_.pop_back();
  ++in_flight_;
  return task;
}

void Dispatcher::done(int task) {
  --in_flight_;
  for (int d : dependants_[task])
    if (--waiting_for_[d] == 0) release(d);
}

std::vector<int> Dispatcher::failed(int task) {
  --in_flight_;
  // A dependant's count never reaches zero now: it stays out of ready_.
  std::vector<int> lost, todo = dependants_[task];
  std::vector<bool> seen(tasks_.size(), false);
  while (!todo.empty()) {
    const int d = todo.back();
    todo.pop_back();
    if (seen[d]) continue;
    seen[d] = true;
    lost.push_back(d);
    todo.insert(todo.end(), dependants_[d].begin(), dependants_[d].end());
  }
  std::sort(lost.begin(), lost.end());
  return lost;
}

namespace {

double criticalPath(const std::vector<Task>& tasks) {
  // Longest chain ending at each task, in an order where needs come first.
  const int n = static_cast<int>(tasks.size());
  std::vector<double> finish(n, -1.0);
  std::function<double(int)> chain = [&](int i) {
    if (finish[i] >= 0.0) return finish[i];
    double start = 0.0;
    for (int need : tasks[i].needs) start = std::max(start, chain(need));
    return finish[i] = start + tasks[i].cost;
  };
  double longest = 0.0;
  for (int i = 0; i < n; ++i) longest = std::max(longest, chain(i));
  return longest;
}

}  // namespace

MakespanPrediction predictMakespan(const std::vector<Task>& tasks, int workers) {
  if (workers < 1)
    throw std::invalid_argument("pool: " + std::to_string(workers) +
                                " workers; allowed: at least 1");
  Dispatcher dispatcher(tasks);
  MakespanPrediction p;
  p.workers = workers;
  for (const Task& t : tasks) p.total += t.cost;
  p.ideal = p.total / workers;
  p.critical_path = criticalPath(tasks);
  // (end time, task) of the running tasks, the earliest on top.
  using Running = std::pair<double, int>;
  std::priority_queue<Running, std::vector<Running>, std::greater<>> running;
  double now = 0.0;
  while (!dispatcher.finished()) {
    while (static_cast<int>(running.size()) < workers) {
      const auto task = dispatcher.next();
      if (!task) break;
      running.emplace(now + tasks[*task].cost, *task);
    }
    const auto [end, task] = running.top();
    running.pop();
    now = end;
    dispatcher.done(task);
  }
  p.makespan = now;
  return p;
}

int workersOfRanks(int ranks) {
  if (ranks < 1)
    throw std::invalid_argument("pool: " + std::to_string(ranks) + " ranks; allowed: at least 1");
  return ranks == 1 ? 1 : ranks - 1;
}

}  // namespace shakebox::pool
