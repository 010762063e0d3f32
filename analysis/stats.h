#pragma once
// Small statistics used by several measurements: block standard errors,
// percentiles, autocorrelation. Pure functions on plain arrays.
#include <cstddef>
#include <span>
#include <vector>

namespace shakebox::analysis {

double mean(std::span<const double> x);  // 0 for an empty span
// Sample standard deviation (n - 1 in the denominator); 0 for fewer than 2 values.
double sampleStd(std::span<const double> x);

// Mean of a time-ordered series and its standard error from `blocks`
// contiguous blocks: block b holds samples [b n / B, (b + 1) n / B), and
// stderr = sqrt(sum_b (m_b - m)^2 / (B (B - 1))) with m the mean of the block
// means. B = min(blocks, n); with B < 2 the error is unavailable (ok = false).
struct BlockEstimate {
  double mean = 0.0;
  double standard_error = 0.0;
  std::size_t blocks = 0;
  bool ok = false;
};
BlockEstimate blockEstimate(std::span<const double> series, std::size_t blocks);

// Linear-interpolation percentile, q in [0, 1], of unsorted data; 0 when empty.
double percentile(std::vector<double> x, double q);

// Normalised autocorrelation r(τ) = Σ_t (x_t - x̄)(x_{t+τ} - x̄) / Σ_t (x_t - x̄)²
// for τ = 0 .. max_lag (the biased estimator). Empty when x has zero variance.
std::vector<double> autocorrelation(std::span<const double> x, std::size_t max_lag);

}  // namespace shakebox::analysis
