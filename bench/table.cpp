#include "bench/table.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "analysis/stats.h"
#include "analysis/summary.h"

namespace shakebox::bench {

namespace {

double counter(const benchmark::UserCounters& c, const char* name) {
  const auto at = c.find(name);
  return at == c.end() ? std::nan("") : static_cast<double>(at->second);
}

std::string threeFigures(double v) {
  return analysis::format("%.3g", v);
}

// Two decimals, or two figures below 0.1: on a loaded host two threads can
// run a thousand times slower than one, and 0.00 would read as nothing.
std::string ratioText(double v) {
  return analysis::format(v != 0.0 && std::fabs(v) < 0.1 ? "%.2g" : "%.2f", v);
}

}  // namespace

CollectingReporter::CollectingReporter(std::unique_ptr<benchmark::BenchmarkReporter> inner)
    : inner_(std::move(inner)) {}

bool CollectingReporter::ReportContext(const Context& context) {
  return inner_->ReportContext(context);
}

void CollectingReporter::ReportRuns(const std::vector<Run>& all) {
  // Not the coefficients of variation: a counter that is 0 in every run
  // (windows in a box too small for them) has cv 0/0, which Google
  // Benchmark 1.7 writes as NaN, and that is not JSON. The mean and the
  // standard deviation stay.
  std::vector<Run> runs;
  for (const Run& run : all)
    if (run.run_type != Run::RT_Aggregate || run.aggregate_name != "cv") runs.push_back(run);
  inner_->ReportRuns(runs);
  for (const Run& run : runs) {
    if (run.error_occurred) {
      ++failures_;
      continue;
    }
    // The spread aggregates (stddev, cv) carry no size or thread count.
    const bool kept = run.run_type == Run::RT_Iteration || run.aggregate_name == "median" ||
                      run.aggregate_name == "min" || run.aggregate_name == "max";
    if (!kept) continue;
    const long grains = std::lround(counter(run.counters, "grains"));
    const int threads = static_cast<int>(std::lround(counter(run.counters, "threads")));
    Case& c = cases_[{grains, threads}];
    if (run.run_type == Run::RT_Iteration)
      c.runs.push_back(run.counters);
    else
      c.aggregates[run.aggregate_name] = run.counters;
  }
}

double CollectingReporter::Case::median(const char* name) const {
  if (runs.empty()) {
    const auto at = aggregates.find("median");
    return at == aggregates.end() ? std::nan("") : counter(at->second, name);
  }
  std::vector<double> v;
  for (const auto& r : runs) v.push_back(counter(r, name));
  return analysis::percentile(v, 0.5);
}

double CollectingReporter::Case::smallest(const char* name) const {
  if (runs.empty()) {
    const auto at = aggregates.find("min");
    return at == aggregates.end() ? std::nan("") : counter(at->second, name);
  }
  double v = INFINITY;
  for (const auto& r : runs) v = std::min(v, counter(r, name));
  return v;
}

double CollectingReporter::Case::largest(const char* name) const {
  if (runs.empty()) {
    const auto at = aggregates.find("max");
    return at == aggregates.end() ? std::nan("") : counter(at->second, name);
  }
  double v = -INFINITY;
  for (const auto& r : runs) v = std::max(v, counter(r, name));
  return v;
}

std::size_t CollectingReporter::Case::count() const {
  return runs.empty() ? aggregates.size() > 0 ? 2 : 0 : runs.size();
}

void CollectingReporter::Finalize() {
  inner_->Finalize();
}

void CollectingReporter::printTable(std::FILE* out) const {
  if (cases_.empty()) return;
  std::vector<long> sizes;
  std::set<int> counts;
  for (const auto& [key, c] : cases_) {
    if (sizes.empty() || sizes.back() != key.first) sizes.push_back(key.first);
    counts.insert(key.second);
  }
  const std::vector<int> threads(counts.begin(), counts.end());
  auto caseOf = [&](long grains, int t) -> const Case* {
    const auto at = cases_.find({grains, t});
    return at == cases_.end() ? nullptr : &at->second;
  };
  // The median, and with several runs the smallest and largest.
  auto rateCell = [](const Case& c) {
    std::string cell = threeFigures(c.median("particle_steps_per_s"));
    if (c.count() > 1)
      cell += " [" + threeFigures(c.smallest("particle_steps_per_s")) + "–" +
              threeFigures(c.largest("particle_steps_per_s")) + "]";
    return cell;
  };
  std::fprintf(out, "\n| grains (particles; dynamic) |");
  for (std::size_t k = 0; k < threads.size(); ++k)
    std::fprintf(out, " %d thread%s |%s", threads[k], threads[k] == 1 ? "" : "s",
                 k > 0 ? " ratio |" : "");
  std::fprintf(out,
               " cost per particle-step vs %ld grains | cost per grain-step | bytes per "
               "particle |\n|---|",
               sizes.front());
  for (std::size_t k = 0; k < threads.size(); ++k) std::fprintf(out, k > 0 ? "---|---|" : "---|");
  std::fprintf(out, "---|---|---|\n");
  // The reference: the first size on the first thread count.
  const Case* first = caseOf(sizes.front(), threads.front());
  const double reference = first ? first->median("particle_steps_per_s") : std::nan("");
  const double reference_share =
      first ? first->median("dynamic") / first->median("particles") : std::nan("");
  for (const long grains : sizes) {
    const Case* base = caseOf(grains, threads.front());
    const Case* any = base ? base : caseOf(grains, threads.back());
    if (any == nullptr) continue;
    std::fprintf(out, "| %ld (%.0f; %.0f) |", grains, any->median("particles"),
                 any->median("dynamic"));
    const double base_rate = base ? base->median("particle_steps_per_s") : std::nan("");
    for (std::size_t k = 0; k < threads.size(); ++k) {
      const Case* c = caseOf(grains, threads[k]);
      std::fprintf(out, " %s |", c ? rateCell(*c).c_str() : "—");
      if (k > 0)
        std::fprintf(
            out, " %s |",
            c && base ? ratioText(c->median("particle_steps_per_s") / base_rate).c_str() : "—");
    }
    const double cost = reference / base_rate;
    const double share = any->median("dynamic") / any->median("particles");
    std::fprintf(out, " %s | %s | %.0f |\n", ratioText(cost).c_str(),
                 ratioText(cost * reference_share / share).c_str(),
                 base ? base->median("bytes_per_particle") : std::nan(""));
  }
}

}  // namespace shakebox::bench
