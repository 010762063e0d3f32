#include "analysis/stats.h"

#include <algorithm>
#include <cmath>

namespace shakebox::analysis {

double mean(std::span<const double> x) {
  if (x.empty()) return 0.0;
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

double sampleStd(std::span<const double> x) {
  if (x.size() < 2) return 0.0;
  const double m = mean(x);
  double sum = 0.0;
  for (double v : x) sum += (v - m) * (v - m);
  return std::sqrt(sum / static_cast<double>(x.size() - 1));
}

BlockEstimate blockEstimate(std::span<const double> series, std::size_t blocks) {
  BlockEstimate out;
  out.mean = mean(series);
  const std::size_t n = series.size();
  const std::size_t b_count = std::min(blocks, n);
  out.blocks = b_count;
  if (b_count < 2) return out;
  std::vector<double> block_means(b_count);
  for (std::size_t b = 0; b < b_count; ++b) {
    const std::size_t lo = b * n / b_count;
    const std::size_t hi = (b + 1) * n / b_count;
    block_means[b] = mean(series.subspan(lo, hi - lo));
  }
  const double m = mean(block_means);
  double sum = 0.0;
  for (double v : block_means) sum += (v - m) * (v - m);
  out.standard_error = std::sqrt(sum / static_cast<double>(b_count * (b_count - 1)));
  out.ok = true;
  return out;
}

double percentile(std::vector<double> x, double q) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(x.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return x[lo] + frac * (x[hi] - x[lo]);
}

std::vector<double> autocorrelation(std::span<const double> x, std::size_t max_lag) {
  const std::size_t n = x.size();
  if (n < 2) return {};
  const double m = mean(x);
  double var = 0.0;
  for (double v : x) var += (v - m) * (v - m);
  if (!(var > 0.0)) return {};
  const std::size_t lags = std::min(max_lag, n - 1);
  std::vector<double> r(lags + 1);
  for (std::size_t tau = 0; tau <= lags; ++tau) {
    double sum = 0.0;
    for (std::size_t t = 0; t + tau < n; ++t) sum += (x[t] - m) * (x[t + tau] - m);
    r[tau] = sum / var;
  }
  return r;
}

}  // namespace shakebox::analysis
