#include "pool/tasks.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace shakebox::pool {
namespace {

std::vector<int> drain(Dispatcher& d) {
  std::vector<int> order;
  while (const auto t = d.next()) {
    order.push_back(*t);
    d.done(*t);
  }
  return order;
}

TEST(PoolDispatcher, LongestReadyFirstTiesByIndex) {
  const std::vector<Task> tasks = {{"a", 1.0, {}}, {"b", 3.0, {}}, {"c", 2.0, {}}, {"d", 3.0, {}}};
  Dispatcher d(tasks);
  EXPECT_EQ(drain(d), (std::vector<int>{1, 3, 2, 0}));
  EXPECT_TRUE(d.finished());
}

TEST(PoolDispatcher, ATaskWaitsForItsNeeds) {
  // A packing (0) and the long run starting from it (1); a short run (2) alone.
  const std::vector<Task> tasks = {{"packing", 1.0, {}}, {"run", 10.0, {0}}, {"other", 2.0, {}}};
  Dispatcher d(tasks);
  EXPECT_EQ(d.next(), 0);  // the packing heads a chain of 11
  EXPECT_EQ(d.next(), 2);
  EXPECT_EQ(d.next(), std::nullopt);  // the run still waits for its packing
  EXPECT_FALSE(d.finished());
  d.done(2);
  EXPECT_EQ(d.next(), std::nullopt);
  d.done(0);
  EXPECT_EQ(d.next(), 1);
  d.done(1);
  EXPECT_TRUE(d.finished());
}

TEST(PoolDispatcher, ChainCosts) {
  const std::vector<Task> tasks = {
      {"p", 1.0, {}}, {"short", 2.0, {0}}, {"long", 5.0, {0}}, {"after", 1.0, {2}}};
  EXPECT_EQ(chainCosts(tasks), (std::vector<double>{7.0, 2.0, 6.0, 1.0}));
}

TEST(PoolDispatcher, AFailedTaskTakesItsDependantsAlong) {
  const std::vector<Task> tasks = {
      {"p", 1.0, {}}, {"r1", 1.0, {0}}, {"r2", 1.0, {1}}, {"q", 1.0, {}}};
  Dispatcher d(tasks);
  EXPECT_EQ(d.next(), 0);
  EXPECT_EQ(d.failed(0), (std::vector<int>{1, 2}));
  EXPECT_EQ(d.next(), 3);
  d.done(3);
  EXPECT_EQ(d.next(), std::nullopt);
  EXPECT_TRUE(d.finished());
}

TEST(PoolTasks, BadGraphsAreNamed) {
  EXPECT_THROW(checkTasks({{"a", -1.0, {}}}), std::invalid_argument);
  EXPECT_THROW(checkTasks({{"a", 1.0, {1}}}), std::invalid_argument);
  EXPECT_THROW(checkTasks({{"a", 1.0, {0}}}), std::invalid_argument);
  try {
    checkTasks({{"a", 1.0, {}}, {"b", 1.0, {2}}, {"c", 1.0, {1}}});
    FAIL() << "a cycle passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(b) is on a cycle"), std::string::npos) << e.what();
  }
}

TEST(PoolMakespan, ListSchedulingLongestFirst) {
  // Longest first on 2 workers: {3, 2, 2} and {3, 2}: 7 against the ideal 6.
  const std::vector<Task> tasks = {
      {"a", 3.0, {}}, {"b", 3.0, {}}, {"c", 2.0, {}}, {"d", 2.0, {}}, {"e", 2.0, {}}};
  const auto p = predictMakespan(tasks, 2);
  EXPECT_DOUBLE_EQ(p.makespan, 7.0);
  EXPECT_DOUBLE_EQ(p.total, 12.0);
  EXPECT_DOUBLE_EQ(p.ideal, 6.0);
  EXPECT_DOUBLE_EQ(p.critical_path, 3.0);
  EXPECT_DOUBLE_EQ(predictMakespan(tasks, 1).makespan, 12.0);
  EXPECT_DOUBLE_EQ(predictMakespan(tasks, 5).makespan, 3.0);
  EXPECT_DOUBLE_EQ(predictMakespan(tasks, 64).makespan, 3.0);
}

TEST(PoolMakespan, NeedsBoundItByTheLongestChain) {
  // Two packings of 1, each with four runs of 4: on many workers the chain
  // packing + run (5) is the makespan; on 2 the packings, then four rounds of runs.
  std::vector<Task> tasks = {{"p0", 1.0, {}}, {"p1", 1.0, {}}};
  for (int i = 0; i < 8; ++i) tasks.push_back({"r" + std::to_string(i), 4.0, {i % 2}});
  EXPECT_DOUBLE_EQ(predictMakespan(tasks, 64).makespan, 5.0);
  EXPECT_DOUBLE_EQ(predictMakespan(tasks, 64).critical_path, 5.0);
  EXPECT_DOUBLE_EQ(predictMakespan(tasks, 2).makespan, 17.0);
  EXPECT_DOUBLE_EQ(predictMakespan(tasks, 3).makespan, 13.0);
  EXPECT_THROW(predictMakespan(tasks, 0), std::invalid_argument);
}

TEST(PoolMakespan, ChainsFirstBeatLongestFirst) {
  // A packing of 1 with a run of 10, and two free runs of 10, on 2 workers:
  // the packing first gives 20; the two free runs first would give 21.
  const std::vector<Task> tasks = {
      {"packing", 1.0, {}}, {"run", 10.0, {0}}, {"free1", 10.0, {}}, {"free2", 10.0, {}}};
  const auto p = predictMakespan(tasks, 2);
  EXPECT_DOUBLE_EQ(p.makespan, 20.0);
  EXPECT_DOUBLE_EQ(p.ideal, 15.5);
  EXPECT_DOUBLE_EQ(p.critical_path, 11.0);
}

TEST(PoolMakespan, RanksAreOneMasterAndWorkers) {
  EXPECT_EQ(workersOfRanks(1), 1);
  EXPECT_EQ(workersOfRanks(3), 2);
  EXPECT_EQ(workersOfRanks(512), 511);
  EXPECT_THROW(workersOfRanks(0), std::invalid_argument);
}

}  // namespace
}  // namespace shakebox::pool
