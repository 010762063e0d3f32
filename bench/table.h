#pragma once
// shakebox-bench's summary: Google Benchmark's own output (console or JSON)
// as it is, and the runs collected on the way for a Markdown table with one
// row per box size and one column per thread count.
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

namespace shakebox::bench {

// Passes everything but the coefficients of variation on to `inner`, and
// keeps the counters of every timed run
// by box size and thread count (the aggregates where only those are
// reported: --benchmark_report_aggregates_only).
class CollectingReporter : public benchmark::BenchmarkReporter {
 public:
  explicit CollectingReporter(std::unique_ptr<benchmark::BenchmarkReporter> inner);
  bool ReportContext(const Context& context) override;
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

  // Runs that failed (their benchmark said why).
  int failures() const { return failures_; }
  // The table: for each size (particles; dynamic) the median particle-steps/s
  // on each thread count with the smallest and largest run where there were
  // several, each later count's median over the first's, the cost per
  // particle-step and per grain-step (dynamic particles only) against the
  // first size on the first count, and the bytes per particle (median, first
  // count).
  void printTable(std::FILE* out) const;

 private:
  // One case's runs, or (where only aggregates were reported) its median,
  // min and max.
  struct Case {
    std::vector<benchmark::UserCounters> runs;
    std::map<std::string, benchmark::UserCounters> aggregates;
    // The median of a counter, with the smallest and largest run.
    double median(const char* name) const;
    double smallest(const char* name) const;
    double largest(const char* name) const;
    std::size_t count() const;
  };
  std::unique_ptr<benchmark::BenchmarkReporter> inner_;
  std::map<std::pair<long, int>, Case> cases_;  // by (grains asked for, threads)
  int failures_ = 0;
};

}  // namespace shakebox::bench
