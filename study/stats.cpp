#include "study/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>

namespace shakebox::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A weighted sample of resample means, sorted; quantile q = the smallest
// mean whose cumulative weight reaches q (to rounding).
double weightedQuantile(std::vector<std::pair<double, double>>& mean_weight, double q) {
  std::sort(mean_weight.begin(), mean_weight.end());
  double total = 0.0;
  for (const auto& mw : mean_weight) total += mw.second;
  double cumulative = 0.0;
  for (const auto& [mean, weight] : mean_weight) {
    cumulative += weight;
    if (cumulative >= q * total * (1.0 - 1e-12)) return mean;
  }
  return mean_weight.back().first;
}

// Every multiset of n indices out of n, as counts c_0..c_{n-1}, with its
// probability n! / (Π c_i!) / n^n under resampling with replacement.
void enumerateResamples(std::span<const double> x, std::vector<int>& counts, std::size_t index,
                        int left, std::vector<std::pair<double, double>>& out) {
  const std::size_t n = x.size();
  if (index + 1 == n) {
    counts[index] = left;
    double sum = 0.0, log_weight = std::lgamma(double(n) + 1.0) - double(n) * std::log(double(n));
    for (std::size_t i = 0; i < n; ++i) {
      sum += counts[i] * x[i];
      log_weight -= std::lgamma(counts[i] + 1.0);
    }
    out.emplace_back(sum / double(n), std::exp(log_weight));
    return;
  }
  for (int c = left; c >= 0; --c) {
    counts[index] = c;
    enumerateResamples(x, counts, index + 1, left - c, out);
  }
}

// Uniform in [0, n) without the modulo bias.
std::size_t drawIndex(std::mt19937_64& g, std::size_t n) {
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t r;
  do r = g();
  while (r >= limit);
  return static_cast<std::size_t>(r % range);
}

double logChoose(std::size_t n, std::size_t k) {
  return std::lgamma(double(n) + 1.0) - std::lgamma(double(k) + 1.0) -
         std::lgamma(double(n - k) + 1.0);
}

}  // namespace

double normalQuantileTwoSided(double level) {
  if (!(level > 0.0 && level < 1.0))
    throw std::invalid_argument("confidence level must lie in (0, 1)");
  // z with erf(z / sqrt 2) = level, by bisection: exact to the last bits.
  double lo = 0.0, hi = 40.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Interval bootstrapMeanInterval(std::span<const double> x, double level) {
  const std::size_t n = x.size();
  if (n < 2) return {kNaN, kNaN};
  std::vector<std::pair<double, double>> means;
  if (n <= kExactBootstrapMax) {
    std::vector<int> counts(n, 0);
    enumerateResamples(x, counts, 0, static_cast<int>(n), means);
  } else {
    std::mt19937_64 generator(kBootstrapSeed);
    means.reserve(kBootstrapResamples);
    for (std::size_t b = 0; b < kBootstrapResamples; ++b) {
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i) sum += x[drawIndex(generator, n)];
      means.emplace_back(sum / double(n), 1.0);
    }
  }
  const double tail = 0.5 * (1.0 - level);
  Interval out;
  out.low = weightedQuantile(means, tail);
  out.high = weightedQuantile(means, 1.0 - tail);
  return out;
}

Summary summarize(std::span<const double> x) {
  Summary s;
  s.n = x.size();
  s.mean = s.sd = s.sem = s.ci_low = s.ci_high = kNaN;
  if (s.n == 0) return s;
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / double(s.n);
  if (s.n == 1) return s;
  double squares = 0.0;
  for (double v : x) squares += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(squares / double(s.n - 1));
  s.sem = s.sd / std::sqrt(double(s.n));
  const Interval ci = bootstrapMeanInterval(x);
  s.ci_low = ci.low;
  s.ci_high = ci.high;
  return s;
}

std::vector<SurvivalStep> kaplanMeier(std::span<const Observation> obs, double level) {
  std::vector<Observation> sorted(obs.begin(), obs.end());
  std::sort(sorted.begin(), sorted.end(),
            [](const Observation& a, const Observation& b) { return a.time < b.time; });
  const double z = normalQuantileTwoSided(level);
  std::vector<SurvivalStep> steps;
  double survival = 1.0, greenwood = 0.0;
  std::size_t at_risk = sorted.size();
  for (std::size_t i = 0; i < sorted.size();) {
    const double t = sorted[i].time;
    std::size_t events = 0, leaving = 0;
    for (; i < sorted.size() && sorted[i].time == t; ++i, ++leaving) events += sorted[i].event;
    if (events > 0) {
      survival *= 1.0 - double(events) / double(at_risk);
      const bool all = events == at_risk;
      greenwood += all ? 0.0 : double(events) / (double(at_risk) * double(at_risk - events));
      SurvivalStep s{t, at_risk, events, survival, kNaN, kNaN};
      if (all || survival <= 0.0) {
        s.ci_low = s.ci_high = 0.0;  // every run has risen: the band closes at 0
      } else if (greenwood > 0.0) {
        const double se = std::sqrt(greenwood) / std::fabs(std::log(survival));
        s.ci_low = std::pow(survival, std::exp(z * se));
        s.ci_high = std::pow(survival, std::exp(-z * se));
      }
      steps.push_back(s);
    }
    at_risk -= leaving;
  }
  return steps;
}

SurvivalSummary summarizeSurvival(std::span<const Observation> obs, double level) {
  SurvivalSummary s;
  s.n = obs.size();
  for (const Observation& o : obs) s.events += o.event;
  s.censored = s.n - s.events;
  s.event_fraction = s.n ? double(s.events) / double(s.n) : kNaN;
  s.median = s.ci_low = s.ci_high = kNaN;
  const auto steps = kaplanMeier(obs, level);
  for (const SurvivalStep& step : steps) {
    if (!s.reached && step.survival <= 0.5) {
      s.reached = true;
      s.median = step.time;
    }
    // The earliest the median can be: the band's lower edge reaches 1/2;
    // the latest: its upper edge does.
    if (std::isnan(s.ci_low) && step.ci_low <= 0.5) s.ci_low = step.time;
    if (std::isnan(s.ci_high) && step.ci_high <= 0.5) s.ci_high = step.time;
  }
  // An end never reached lies beyond every run.
  if (s.n > 0) {
    if (std::isnan(s.ci_low)) s.ci_low = std::numeric_limits<double>::infinity();
    if (std::isnan(s.ci_high)) s.ci_high = std::numeric_limits<double>::infinity();
  }
  return s;
}

Interval wilsonInterval(std::size_t k, std::size_t n, double level) {
  if (n == 0) return {kNaN, kNaN};
  const double z = normalQuantileTwoSided(level);
  const double p = double(k) / double(n), nn = double(n);
  const double denominator = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / denominator;
  // At k = 0 and k = n the bound is 0 or 1 exactly; the sum above leaves
  // rounding (2.8e-17 for 0 of 5) that a report would print.
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

double fisherFewerEvents(std::size_t a_events, std::size_t a_n, std::size_t b_events,
                         std::size_t b_n) {
  const std::size_t total = a_n + b_n, events = a_events + b_events;
  // P(X <= a_events), X ~ hypergeometric: a_n draws from `total` holding `events`.
  const std::size_t lo = events > b_n ? events - b_n : 0;
  double p = 0.0;
  for (std::size_t x = lo; x <= a_events; ++x)
    p +=
        std::exp(logChoose(events, x) + logChoose(total - events, a_n - x) - logChoose(total, a_n));
  return std::min(1.0, p);
}

}  // namespace shakebox::study
