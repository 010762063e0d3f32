// build/bench/shakebox-bench through the real executable: its JSON (Google
// Benchmark's, one entry per run and per aggregate), its table and its
// refusals. Tiny boxes and few steps: the format and the arithmetic, not
// the speed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "../common/command.h"

namespace shakebox {
namespace {

using nlohmann::json;
using testing::runCommand;

std::string bench() {
  return SHAKEBOX_BENCH_BINARY;
}

// Its stdout alone (stderr, with the settling note, left out).
testing::CommandResult stdoutOf(const std::string& args) {
  return runCommand("{ " + bench() + " " + args + " 2>/dev/null; }");
}

// The benchmarks of a --json run. (Google Benchmark writes its own "threads",
// always 1, before the counters; the engine's thread count comes last and
// is what a JSON reader keeps.)
json benchmarksOf(const std::string& args) {
  const auto r = stdoutOf("--json " + args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const json j = json::parse(r.output, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << r.output;
  if (j.is_discarded() || !j.contains("benchmarks")) return json::array();
  return j["benchmarks"];
}

std::vector<json> ofType(const json& benchmarks, const std::string& type) {
  std::vector<json> out;
  for (const json& b : benchmarks)
    if (b.value("run_type", "") == type) out.push_back(b);
  return out;
}

std::vector<std::string> tableRows(const std::string& output) {
  std::vector<std::string> rows;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| ", 0) == 0) rows.push_back(line);
  return rows;
}

// A table row's cells, without the outer bars.
std::vector<std::string> cellsOf(const std::string& row) {
  std::vector<std::string> cells;
  std::istringstream in(row.substr(1));
  for (std::string c; std::getline(in, c, '|');)
    if (!c.empty()) cells.push_back(c);
  return cells;
}

TEST(BenchTool, JsonGivesEachRunsSpeedAndMemory) {
  const json runs =
      ofType(benchmarksOf("--steps 200 --warm-up 20 --settle-s 0.05 --runs 1"), "iteration");
  ASSERT_EQ(runs.size(), 1u);
  const json& r = runs[0];
  EXPECT_EQ(r["name"], "paper_box/grains:950/threads:1/iterations:1/repeats:1/manual_time");
  // The paper box: 950 grains, the intruder and 220 wall particles.
  EXPECT_EQ(r["particles"], 1171.0);
  EXPECT_EQ(r["dynamic"], 951.0);
  EXPECT_EQ(r["threads"], 1.0);
  EXPECT_EQ(r["steps"], 200.0);
  EXPECT_EQ(r["warm_up"], 20.0);
  const double rate = r["particle_steps_per_s"], steps_per_s = r["steps_per_s"];
  EXPECT_GT(rate, 0.0);
  EXPECT_NEAR(rate, steps_per_s * 1171.0, 1e-9 * rate);
  // The timed time is the run's real time (seconds: the unit asked for).
  EXPECT_EQ(r["time_unit"], "s");
  EXPECT_NEAR(200.0 / steps_per_s, r["real_time"].get<double>(), 1e-9 * (200.0 / steps_per_s));
  // The engine's arrays alone take some hundreds of bytes per particle.
  EXPECT_GT(r["bytes_per_particle"].get<double>(), 100.0);
  EXPECT_LT(r["bytes_per_particle"].get<double>(), 1e5);
}

// Runs start from the same packing, so they repeat the same steps: the
// pair-list builds of every run are the same number (from a bed settled for
// 0.05 s only, whose grains still move enough to need them), and their time
// is part of the timed time.
TEST(BenchTool, RunsTimeTheSameStepsFromTheSamePacking) {
  const json all = benchmarksOf("--steps 600 --warm-up 10 --settle-s 0.05 --runs 3");
  const std::vector<json> runs = ofType(all, "iteration");
  ASSERT_EQ(runs.size(), 3u);
  const double builds = runs[0]["pair_list_builds"];
  EXPECT_GT(builds, 0.0);
  for (const json& r : runs) {
    EXPECT_EQ(r["pair_list_builds"], builds);
    EXPECT_GT(r["pair_list_build_s"].get<double>(), 0.0);
    EXPECT_LT(r["pair_list_build_s"].get<double>(), r["real_time"].get<double>());
  }
  // Google Benchmark's aggregates over the runs, smallest and largest too.
  std::vector<std::string> names;
  for (const json& a : ofType(all, "aggregate")) names.push_back(a["aggregate_name"]);
  for (const char* name : {"mean", "median", "stddev", "min", "max"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  for (const json& a : ofType(all, "aggregate")) {
    if (a["aggregate_name"] != "min") continue;
    for (const json& r : runs)
      EXPECT_LE(a["particle_steps_per_s"].get<double>(), r["particle_steps_per_s"].get<double>());
  }
}

// By default each run times one drive period (7143 steps at 2.8 Hz and
// 5e-5 s) after 200 untimed steps, in as many runs as make 2.4e8
// grain-steps: ceil(2.4e8 / (7143 × 950)) = 36 for the paper box, one for
// 10^5 grains.
TEST(BenchTool, ByDefaultEverySizeTimesOneDrivePeriod) {
  const json runs = ofType(benchmarksOf("--settle-s 0.05 --runs 1"), "iteration");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["steps"], 7143.0);
  EXPECT_EQ(runs[0]["warm_up"], 200.0);
  const auto listed = stdoutOf("--grains 950,100000 --settle-s 0.05 --benchmark_list_tests=true");
  ASSERT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_NE(listed.output.find("paper_box/grains:950/threads:1/iterations:1/repeats:36/"),
            std::string::npos)
      << listed.output;
  EXPECT_NE(listed.output.find("paper_box/grains:100000/threads:1/iterations:1/repeats:1/"),
            std::string::npos)
      << listed.output;
}

TEST(BenchTool, TablePrintsOneRowPerSizeWithEachThreadCount) {
  const auto r = stdoutOf("--grains 950,1900 --threads 1,2 --steps 30 --settle-s 0.05 --runs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = tableRows(r.output);
  ASSERT_EQ(rows.size(), 3u) << r.output;  // header and two sizes
  EXPECT_NE(rows[0].find("| 1 thread | 2 threads | ratio |"), std::string::npos) << rows[0];
  EXPECT_NE(rows[0].find("| cost per grain-step |"), std::string::npos) << rows[0];
  EXPECT_EQ(rows[1].rfind("| 950 (1171; 951) |", 0), 0u) << rows[1];
  // Cost relative to the first size, per particle and per grain: exactly 1
  // there.
  EXPECT_NE(rows[1].find("| 1.00 | 1.00 |"), std::string::npos) << rows[1];
  EXPECT_EQ(rows[2].rfind("| 1900 (", 0), 0u) << rows[2];
  // Per grain-step = per particle-step × (particles per grain here) /
  // (particles per grain in the first size): the walls are not counted.
  const auto cells = cellsOf(rows[2]);
  ASSERT_EQ(cells.size(), 7u) << rows[2];
  long grains = 0, particles = 0, dynamic = 0;
  ASSERT_EQ(std::sscanf(cells[0].c_str(), " %ld (%ld; %ld)", &grains, &particles, &dynamic), 3)
      << cells[0];
  ASSERT_GT(dynamic, 0);
  const double per_particle = std::stod(cells[4]), per_grain = std::stod(cells[5]);
  EXPECT_NEAR(per_grain,
              per_particle * (static_cast<double>(particles) / static_cast<double>(dynamic)) /
                  (1171.0 / 951.0),
              0.01)
      << rows[2];
  // Two runs each: a median with its range.
  EXPECT_NE(cells[1].find(" ["), std::string::npos) << rows[2];
  for (std::size_t row = 1; row < rows.size(); ++row)
    EXPECT_GT(std::stod(cellsOf(rows[row]).back()), 100.0) << rows[row];  // bytes per particle
}

TEST(BenchTool, BadInputIsRefusedNamingIt) {
  for (const auto& [args, named] : std::vector<std::pair<std::string, std::string>>{
           {"--threads 0", "--threads"},
           {"--grains 950,0", "--grains"},
           {"--runs 0", "--runs"},
           {"--steps-in-flight 99", "--steps-in-flight"},
           {"--bogus", "--bogus"},
           {"--from /nonexistent/packing.h5", "/nonexistent/packing.h5"}}) {
    const auto r = runCommand(bench() + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << args << ": " << r.output;
  }
}

}  // namespace
}  // namespace shakebox
