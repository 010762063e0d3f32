// `shakebox bench` through the real executable: its JSON and the scaling
// table (tiny sizes and few steps: the format and the arithmetic, not speed).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "../common/command.h"

namespace shakebox {
namespace {

using testing::cpusAllowed;
using testing::runCommand;
using testing::shakebox;

// A table row's cells, without the outer bars.
std::vector<std::string> cellsOf(const std::string& row) {
  std::vector<std::string> cells;
  std::istringstream in(row.substr(1));
  for (std::string c; std::getline(in, c, '|');)
    if (!c.empty()) cells.push_back(c);
  return cells;
}

// Where the value of a key of bench's JSON starts, or npos (with a failure)
// where the key is missing.
std::size_t jsonValueAt(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no " << key << " in " << json;
    return std::string::npos;
  }
  return at + key.size() + 4;
}

// An integer of bench's JSON, or -1 where the key is missing.
long jsonLong(const std::string& json, const std::string& key) {
  const auto at = jsonValueAt(json, key);
  return at == std::string::npos ? -1L : std::stol(json.substr(at));
}

// A number of bench's JSON, or NaN where the key is missing.
double jsonDouble(const std::string& json, const std::string& key) {
  const auto at = jsonValueAt(json, key);
  return at == std::string::npos ? std::nan("") : std::stod(json.substr(at));
}

std::vector<std::string> tableRows(const std::string& output) {
  std::vector<std::string> rows;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| ", 0) == 0) rows.push_back(line);
  return rows;
}

TEST(BenchCommand, JsonNamesTheRunAndItsSpeed) {
  const auto r = runCommand(shakebox() + " bench --json --steps 30 --settle-s 0.05 --grains 1900");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"\"particle_steps_per_s\": ", "\"particles\": ", "\"copies\": 2",
                          "\"threads\": 1", "\"steps\": 30", "\"bytes_per_particle\": "})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
  // The engine's own pages: positive however other processes share the
  // libraries (the whole proportional set size once read -2034 per particle).
  EXPECT_GT(jsonDouble(r.output, "bytes_per_particle"), 100.0) << r.output;
}

TEST(BenchCommand, ScalingPrintsOneRowPerSizeWithBothThreadCounts) {
  const auto r = runCommand(shakebox() +
                            " bench --scaling --sizes 950,1900 --threads 2 --steps 30 --settle-s "
                            "0.05 --particle-steps 1 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = tableRows(r.output);
  ASSERT_EQ(rows.size(), 3u) << r.output;  // header and two sizes
  EXPECT_NE(rows[0].find("| 2 threads | ratio |"), std::string::npos) << rows[0];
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
  long particles = 0, dynamic = 0, grains = 0;
  ASSERT_EQ(std::sscanf(cells[0].c_str(), " %ld (%ld; %ld)", &grains, &particles, &dynamic), 3)
      << cells[0];
  ASSERT_GT(dynamic, 0);
  const double per_particle = std::stod(cells[4]), per_grain = std::stod(cells[5]);
  const double expected = per_particle *
                          (static_cast<double>(particles) / static_cast<double>(dynamic)) /
                          (1171.0 / 951.0);
  EXPECT_NEAR(per_grain, expected, 0.01) << rows[2];
  for (std::size_t row = 1; row < rows.size(); ++row)
    EXPECT_GT(std::stod(cellsOf(rows[row]).back()), 100.0) << rows[row];  // bytes per particle
  EXPECT_NE(r.output.find("memory bandwidth (triad, best of 3): "), std::string::npos) << r.output;
  // Two threads on a machine that has two CPUs for them: the hand-over of a
  // cache line between them, timed (a round trip takes some tens of ns on
  // one chip, some hundreds between chips or on a busy VM, never ms).
  if (cpusAllowed() >= 2) {
    const std::string tag = "a cache line written in turn by CPU ";
    const std::size_t at = r.output.find(tag);
    ASSERT_NE(at, std::string::npos) << r.output;
    int cpu_a = -1, cpu_b = -1;
    double ns = 0.0;
    ASSERT_EQ(std::sscanf(r.output.c_str() + at + tag.size(),
                          "%d and CPU %d: %lf ns per round trip", &cpu_a, &cpu_b, &ns),
              3)
        << r.output.substr(at);
    EXPECT_NE(cpu_a, cpu_b);
    EXPECT_GT(ns, 1.0);
    EXPECT_LT(ns, 1e6);
    // And how fast the two CPUs are when both work: the same one-thread run
    // on each at once (the largest size, these steps), before and after.
    const std::string balance = "the same one-thread run (1900 grains, 30 steps) on CPU ";
    const std::size_t from = r.output.find(balance);
    ASSERT_NE(from, std::string::npos) << r.output;
    int first = -1, second = -1, against = -1, rated = -1;
    double before = 0.0, after = 0.0;
    ASSERT_EQ(std::sscanf(r.output.c_str() + from + balance.size(),
                          "%d and CPU %d at once: CPU %d at %lf× CPU %d's rate before the table, "
                          "%lf× after",
                          &first, &second, &rated, &before, &against, &after),
              6)
        << r.output.substr(from);
    EXPECT_EQ(first, cpu_a);
    EXPECT_EQ(second, cpu_b);
    EXPECT_EQ(rated, cpu_b);
    EXPECT_EQ(against, cpu_a);
    for (const double ratio : {before, after}) {
      EXPECT_GT(ratio, 0.05);
      EXPECT_LT(ratio, 20.0);
    }
  }
}

// Each later size's cost is against the first size timed again around its
// one-thread run: before it (unless the first size's one-thread run was the
// last thing timed, which then serves) and after it.
TEST(BenchCommand, ScalingTimesTheFirstSizeAroundEachLaterSize) {
  const std::string scaling = shakebox() +
                              " bench --scaling --steps 20 --settle-s 0.05 --particle-steps 1 "
                              "2>/dev/null --sizes ";
  // One thread: 950 serves before 1900, 950 after 1900 serves before 2850.
  const auto one = runCommand(scaling + "950,1900,2850 --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_EQ(one.output.find("at once"), std::string::npos) << one.output;  // no CPU balance
  EXPECT_NE(one.output.find("cost: against 950 grains timed on one thread just before and just "
                            "after each other size's one-thread run (the geometric mean of the "
                            "two); 950 grains timed so 2 times: "),
            std::string::npos)
      << one.output;
  // Two threads: the two-thread runs come between, so both are timed anew.
  const auto two = runCommand(scaling + "950,1900 --threads 2 --repeats 2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_NE(two.output.find("950 grains timed so 4 times: "), std::string::npos) << two.output;
  // One size: nothing to compare, no such line.
  const auto alone = runCommand(scaling + "950 --threads 1");
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  EXPECT_EQ(alone.output.find("timed so"), std::string::npos) << alone.output;
}

// Rounds: every cell a median with its range; the ratios within a round,
// so the first size's cost is exactly 1 in every round.
TEST(BenchCommand, ScalingRepeatsGivesMediansAndRanges) {
  const auto r = runCommand(shakebox() +
                            " bench --scaling --sizes 950,1900 --threads 2 --steps 20 --settle-s "
                            "0.05 --repeats 3 --particle-steps 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("medians of 3 rounds"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("round 3 of 3, 1900 grains"), std::string::npos) << r.output;
  const auto rows = tableRows(r.output);
  ASSERT_EQ(rows.size(), 3u) << r.output;
  EXPECT_NE(rows[1].find("| 1.00 [1.00–1.00] | 1.00 [1.00–1.00] |"), std::string::npos) << rows[1];
  // Rates, ratio and the two costs: five cells with a range in each row.
  for (std::size_t row = 1; row < rows.size(); ++row) {
    std::size_t ranges = 0;
    for (auto at = rows[row].find(" ["); at != std::string::npos; at = rows[row].find(" [", at + 1))
      ++ranges;
    EXPECT_EQ(ranges, 5u) << rows[row];
  }
}

// Runs start from the same packing, so they repeat the same steps: the
// pair-list builds of three runs are three times one run's (from a bed
// settled for 0.05 s only, whose grains still move enough to need them).
TEST(BenchCommand, RunsTimeTheSameStepsFromTheSamePacking) {
  const std::string bench = shakebox() + " bench --json --steps 600 --warm-up 10 --settle-s 0.05";
  const auto one = runCommand(bench + " --runs 1"), three = runCommand(bench + " --runs 3");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  ASSERT_EQ(three.exit_code, 0) << three.output;
  EXPECT_EQ(jsonLong(three.output, "runs"), 3) << three.output;
  EXPECT_EQ(jsonLong(three.output, "warm_up"), 10) << three.output;
  EXPECT_EQ(jsonLong(three.output, "steps"), 600) << three.output;
  const long builds = jsonLong(one.output, "neighbor_builds");
  EXPECT_GT(builds, 0) << one.output;
  EXPECT_EQ(jsonLong(three.output, "neighbor_builds"), 3 * builds) << three.output;
  // The builds' time is part of the timed time, and not nothing.
  for (const auto* r : {&one, &three}) {
    const double build_s = jsonDouble(r->output, "neighbor_build_s");
    EXPECT_GT(build_s, 0.0) << r->output;
    EXPECT_LT(build_s, jsonDouble(r->output, "seconds")) << r->output;
  }
}

// Every size the same steps (by default one drive period, 7143 steps at
// 2.8 Hz and 5e-5 s), in as many runs as make --particle-steps.
TEST(BenchCommand, ScalingTimesTheSameStepsForEverySize) {
  const auto r = runCommand(shakebox() +
                            " bench --scaling --sizes 950,1900 --threads 1 --steps 30 --settle-s "
                            "0.05 --particle-steps 2e5 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // ceil(2e5 / (30 × 950)) = 8, ceil(2e5 / (30 × 1900)) = 4.
  EXPECT_NE(r.output.find("shaken steps 201 to 230 (0.0042 × the drive period) after 200 untimed, "
                          "in runs from the same settled packing (950 grains: 8, 1900 grains: 4)"),
            std::string::npos)
      << r.output;
  const auto period = runCommand(shakebox() +
                                 " bench --scaling --sizes 950 --threads 1 --settle-s 0.05 "
                                 "--warm-up 0 --particle-steps 1 2>/dev/null");
  ASSERT_EQ(period.exit_code, 0) << period.output;
  EXPECT_NE(period.output.find("shaken steps 1 to 7143 (1 × the drive period) after 0 untimed"),
            std::string::npos)
      << period.output;
}

// --block-times: one row per place of the steps in flight (8 per thread, two
// threads), every block of the timed windows counted once, the places of
// each thread's run in order; JSON the same; refused with --scaling; and the
// box too small for steps in flight says so.
TEST(BenchCommand, BlockTimesGiveOneRowPerPlace) {
  const std::string wide =
      shakebox() + " bench --grains 20000 --steps 60 --settle-s 0.05 --threads 2";
  const auto r = runCommand(wide + " --block-times 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> rows;  // the table's, indented under bench's lines
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("  | ", 0) == 0 && line.find("place") == std::string::npos &&
        line.find("---") == std::string::npos)
      rows.push_back(line.substr(2));
  ASSERT_EQ(rows.size(), 16u) << r.output;
  for (std::size_t p = 0; p < rows.size(); ++p) {
    const auto cells = cellsOf(rows[p]);
    ASSERT_EQ(cells.size(), 6u) << rows[p];
    EXPECT_EQ(std::stol(cells[0]), static_cast<long>(p));
    EXPECT_EQ(std::stol(cells[1]), p < 8 ? 0L : 1L) << rows[p];
    EXPECT_GT(std::stol(cells[2]), 0L) << rows[p];
    EXPECT_GT(std::stod(cells[3]), 0.0) << rows[p];
  }
  EXPECT_NE(r.output.find("or choosing it): thread 0 "), std::string::npos) << r.output;

  const auto json = runCommand(wide + " --block-times --json 2>/dev/null");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const long blocks = jsonLong(json.output, "blocks_per_step");
  const long steps = jsonLong(json.output, "window_steps");
  EXPECT_GT(steps, 0L);
  long counted = 0;
  for (const std::string key : {"\"own_blocks\": ", "\"other_blocks\": "})
    for (auto at = json.output.find(key); at != std::string::npos;
         at = json.output.find(key, at + 1))
      counted += std::stol(json.output.substr(at + key.size()));
  EXPECT_EQ(counted, blocks * steps) << json.output;
  EXPECT_EQ(jsonLong(json.output, "place\": 15, \"thread"), 1L) << json.output;

  const auto scaling = runCommand(shakebox() + " bench --scaling --block-times 2>&1");
  EXPECT_NE(scaling.exit_code, 0);
  EXPECT_NE(scaling.output.find("--block-times excludes --scaling"), std::string::npos)
      << scaling.output;
  const auto small =
      runCommand(shakebox() + " bench --steps 30 --settle-s 0.05 --block-times 2>/dev/null");
  ASSERT_EQ(small.exit_code, 0) << small.output;
  EXPECT_NE(small.output.find("no step went in a window"), std::string::npos) << small.output;
}

// --in-turn: a wide box (steps in flight on both engines) timed in chunks,
// one ratio per pair of chunks, the chunks adding up to the timed steps;
// both engines end in the same state (the check can fail: it compares every
// grain's position, velocity, angle and spin bit for bit). The same in
// text; and the inputs it cannot take are refused, each naming the option.
TEST(BenchCommand, InTurnTimesBothThreadCountsChunkByChunk) {
  const std::string wide = shakebox() +
                           " bench --in-turn --grains 20000 --steps 50 --chunk-steps 20 "
                           "--settle-s 0.05 --threads 2";
  const auto json = runCommand(wide + " --json 2>/dev/null");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  EXPECT_EQ(jsonLong(json.output, "pairs"), 3L) << json.output;  // 20 + 20 + 10 steps
  EXPECT_EQ(jsonLong(json.output, "chunk_steps"), 20L);
  EXPECT_EQ(jsonLong(json.output, "threads"), 2L);
  EXPECT_NE(json.output.find("\"same_state\": true"), std::string::npos) << json.output;
  const double smallest = jsonDouble(json.output, "ratio_min"),
               median = jsonDouble(json.output, "ratio_median"),
               largest = jsonDouble(json.output, "ratio_max");
  EXPECT_GT(smallest, 0.0);
  EXPECT_LE(smallest, median);
  EXPECT_LE(median, largest);
  EXPECT_GT(jsonDouble(json.output, "one_thread_particle_steps_per_s"), 0.0);
  EXPECT_GT(jsonDouble(json.output, "particle_steps_per_s"), 0.0);
  const auto list_at = jsonValueAt(json.output, "ratios");
  ASSERT_NE(list_at, std::string::npos);
  const std::string list = json.output.substr(list_at, json.output.find(']', list_at) - list_at);
  EXPECT_EQ(std::count(list.begin(), list.end(), ','), 2) << list;

  const auto text = runCommand(wide + " 2>/dev/null");
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("on 1 thread and on 2 threads in turn, 20 steps at a time (3 pairs"),
            std::string::npos)
      << text.output;
  EXPECT_NE(text.output.find("2 threads against 1, pair by pair: "), std::string::npos);
  EXPECT_NE(text.output.find("both engines ended in the same state, to the bit"),
            std::string::npos);

  // --scaling --in-turn: the two-thread column and the ratio from such runs.
  const auto table = runCommand(shakebox() +
                                " bench --scaling --in-turn --sizes 950 --threads 2 --steps "
                                "30 --settle-s 0.05 --particle-steps 1 2>/dev/null");
  ASSERT_EQ(table.exit_code, 0) << table.output;
  const auto rows = tableRows(table.output);
  ASSERT_EQ(rows.size(), 2u) << table.output;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto cells = cellsOf(rows[r]);
    ASSERT_GE(cells.size(), 4u) << rows[r];
    EXPECT_GT(std::stod(cells[2]), 0.0) << rows[r];
    EXPECT_GT(std::stod(cells[3]), 0.0) << rows[r];
  }
  EXPECT_NE(table.output.find("2 threads and ratio: one thread and 2 threads timed in turn in "
                              "one process (bench --in-turn"),
            std::string::npos)
      << table.output;

  const auto one = runCommand(shakebox() + " bench --in-turn --steps 10 2>&1");
  EXPECT_NE(one.exit_code, 0);
  EXPECT_NE(one.output.find("give --threads 2 or more (got 1)"), std::string::npos) << one.output;
  const auto long_chunk =
      runCommand(shakebox() + " bench --in-turn --threads 2 --steps 10 --chunk-steps 11 2>&1");
  EXPECT_NE(long_chunk.exit_code, 0);
  EXPECT_NE(long_chunk.output.find("--chunk-steps 11 exceeds --steps 10"), std::string::npos)
      << long_chunk.output;
  const auto alone = runCommand(shakebox() + " bench --chunk-steps 5 2>&1");
  EXPECT_NE(alone.exit_code, 0);
  EXPECT_NE(alone.output.find("--chunk-steps requires --in-turn"), std::string::npos)
      << alone.output;
}

TEST(BenchCommand, BadRepeatsAreRefused) {
  const auto r = runCommand(shakebox() + " bench --scaling --repeats 0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--repeats"), std::string::npos) << r.output;
}

// The same packing renumbered: its grains' pair partners lie far apart in
// memory once shuffled, close when numbered as placed or by rows.
TEST(BenchCommand, TheEngineSortsTheGrainsWhateverTheirNumbering) {
  auto gapOf = [](const std::string& order) {
    const auto r =
        runCommand(shakebox() + " bench --json --steps 20 --settle-s 0.05 --order " + order);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("\"order\": \"" + order + "\""), std::string::npos) << r.output;
    return jsonLong(r.output, "median_partner_gap");
  };
  // 950 grains, ~40 strips of one diameter: ~24 per strip. Numbered at
  // random, partners would be ~300 ids apart; in memory they are not.
  const long settled = gapOf("settled");
  EXPECT_GT(settled, 0);
  EXPECT_LT(settled, 60);
  EXPECT_EQ(gapOf("rows"), settled);
  EXPECT_EQ(gapOf("shuffled"), settled);
}

TEST(BenchCommand, BadOrderIsRefused) {
  const auto r = runCommand(shakebox() + " bench --order sideways");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--order"), std::string::npos) << r.output;
}

TEST(BenchCommand, BadSizesAreRefused) {
  const auto r = runCommand(shakebox() + " bench --scaling --sizes 950,0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--sizes"), std::string::npos) << r.output;
}

// --cpu runs bench on that CPU only (the one-thread runs of --scaling on the
// first CPU allowed, unless it says otherwise); a CPU it may not use is an
// error that names it.
TEST(BenchCommand, CpuPinsTheRunAndScalingPinsItsOneThreadRuns) {
  // The first CPU this machine lets the tests use, as --scaling reports it.
  const auto scaling = runCommand(shakebox() +
                                  " bench --scaling --sizes 950 --threads 1 --steps 20 --settle-s "
                                  "0.05 --particle-steps 1 2>/dev/null");
  ASSERT_EQ(scaling.exit_code, 0) << scaling.output;
  const auto at = scaling.output.find("; one thread on CPU ");
  ASSERT_NE(at, std::string::npos) << scaling.output;
  const int cpu = std::stoi(scaling.output.substr(at + 20));

  const std::string bench = shakebox() + " bench --json --steps 30 --settle-s 0.05";
  const auto pinned = runCommand(bench + " --cpu " + std::to_string(cpu));
  ASSERT_EQ(pinned.exit_code, 0) << pinned.output;
  EXPECT_EQ(jsonLong(pinned.output, "cpus_allowed"), 1) << pinned.output;
  const auto free = runCommand(bench);
  ASSERT_EQ(free.exit_code, 0) << free.output;
  EXPECT_GE(jsonLong(free.output, "cpus_allowed"), 1) << free.output;
  const auto told = runCommand(shakebox() +
                               " bench --scaling --sizes 950 --threads 1 --steps 20 --settle-s "
                               "0.05 --particle-steps 1 2>/dev/null --cpu " +
                               std::to_string(cpu));
  ASSERT_EQ(told.exit_code, 0) << told.output;
  EXPECT_NE(told.output.find("; one thread on CPU " + std::to_string(cpu)), std::string::npos)
      << told.output;

  // With more threads, only the one-thread runs are pinned: the others, and
  // the probes of both CPUs, still have every CPU (a pinned parent would
  // hand its one CPU to every child).
  if (cpusAllowed() >= 2) {
    const auto two = runCommand(shakebox() +
                                " bench --scaling --sizes 950 --threads 2 --steps 20 --settle-s "
                                "0.05 --particle-steps 1 2>/dev/null --cpu " +
                                std::to_string(cpu));
    ASSERT_EQ(two.exit_code, 0) << two.output;
    EXPECT_NE(two.output.find(" at once: CPU "), std::string::npos) << two.output;
    EXPECT_NE(two.output.find("per round trip"), std::string::npos) << two.output;
  }
  const auto in_turn = runCommand(shakebox() + " bench --in-turn --threads 2 --cpu " +
                                  std::to_string(cpu) + " --steps 10 2>&1");
  EXPECT_NE(in_turn.exit_code, 0) << in_turn.output;
  EXPECT_NE(in_turn.output.find("--cpu would put both engines"), std::string::npos)
      << in_turn.output;

  const auto wrong = runCommand(shakebox() + " bench --cpu 1023 --steps 30 --settle-s 0.05");
  EXPECT_NE(wrong.exit_code, 0) << wrong.output;
  EXPECT_NE(wrong.output.find("bench --cpu 1023: not a CPU this process may run on (allowed: "),
            std::string::npos)
      << wrong.output;
  const auto out_of_range = runCommand(shakebox() + " bench --cpu 5000 --steps 30");
  EXPECT_NE(out_of_range.exit_code, 0) << out_of_range.output;
  EXPECT_NE(out_of_range.output.find("--cpu"), std::string::npos) << out_of_range.output;
}

}  // namespace
}  // namespace shakebox
