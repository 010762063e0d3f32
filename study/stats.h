#pragma once
// Statistics across realisations (one value per packing seed): the spread
// between them, the error of their mean, a bootstrap interval, and survival
// analysis for times that were not always reached within the run.
// Pure functions on plain arrays; deterministic (the same values give the
// same interval on every machine).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace shakebox::study {

// n, mean, sample standard deviation (n - 1), standard error sd / sqrt(n),
// and the 95 % percentile-bootstrap interval of the mean. Undefined entries
// are NaN: everything but n for n = 0; sd, sem and the interval for n = 1.
struct Summary {
  std::size_t n = 0;
  double mean, sd, sem, ci_low, ci_high;
};
Summary summarize(std::span<const double> values);

// The percentile bootstrap of the mean at confidence `level`: the
// (1 - level)/2 and (1 + level)/2 quantiles of the means of resamples with
// replacement. For n <= kExactBootstrapMax every distinct resample is
// enumerated with its multinomial weight (the exact bootstrap distribution);
// above, kBootstrapResamples resamples drawn by a fixed-seed generator
// (std::mt19937_64, seed kBootstrapSeed) with an unbiased integer draw. A
// quantile q is the smallest resample mean whose cumulative weight reaches q.
struct Interval {
  double low, high;
};
inline constexpr std::size_t kExactBootstrapMax = 9;
inline constexpr std::size_t kBootstrapResamples = 20000;
inline constexpr std::uint64_t kBootstrapSeed = 20260101;
Interval bootstrapMeanInterval(std::span<const double> values, double level = 0.95);

// One time to an event (the intruder leaving the bottom), or, censored, the
// time the run ended without it.
struct Observation {
  double time = 0.0;
  bool event = true;  // false: censored at `time`
};

// The Kaplan-Meier estimate S(t) of the fraction that has not yet risen.
// Steps at the distinct event times t_i: S(t_i) = Π (1 - d_j / n_j) over
// t_j <= t_i, n_j = observations with time >= t_j (a run censored at t_j
// counts as at risk there), d_j = events at t_j. Greenwood's variance
// Var S = S² Σ d_j / (n_j (n_j - d_j)), and a pointwise interval on the
// log(-log S) scale (Kalbfleisch & Prentice), which stays inside [0, 1].
struct SurvivalStep {
  double time;
  std::size_t at_risk, events;
  double survival, ci_low, ci_high;  // ci NaN where S = 0 or 1 or Greenwood is undefined
};
std::vector<SurvivalStep> kaplanMeier(std::span<const Observation> observations,
                                      double level = 0.95);

// The median of the Kaplan-Meier curve (the first time S <= 1/2), its
// interval (Brookmeyer & Crowley with the pointwise log-log band: from the
// first time the band's lower edge is <= 1/2 to the first time its upper
// edge is), the fraction with an event
// and the count of censored ones. A median the curve never reaches (half
// or more censored before it) is NaN with `reached` false; an interval end
// that is not reached is +infinity: it lies beyond every run.
struct SurvivalSummary {
  std::size_t n = 0, events = 0, censored = 0;
  double event_fraction;  // NaN for n = 0
  bool reached = false;
  double median, ci_low, ci_high;
};
SurvivalSummary summarizeSurvival(std::span<const Observation> observations, double level = 0.95);

// Wilson's score interval of a binomial fraction k / n.
Interval wilsonInterval(std::size_t k, std::size_t n, double level = 0.95);

// One-sided Fisher exact test: the probability, with the margins fixed, of
// a table at least as extreme as a_events of a_n against b_events of b_n in
// the direction "a has fewer events".
double fisherFewerEvents(std::size_t a_events, std::size_t a_n, std::size_t b_events,
                         std::size_t b_n);

// The standard normal quantile for a two-sided level (1.959963... for 0.95).
double normalQuantileTwoSided(double level);

}  // namespace shakebox::study
