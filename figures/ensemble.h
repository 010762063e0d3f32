#pragma once
// A recipe's runs as an ensemble: one value per packing seed, aggregated by
// the study's statistics (study/stats.h). The claims are judged on these
// (SPEC §6): the error of an ensemble's mean is the standard error between
// its realisations; a lone run has only the error within the run, and says so.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "figures/study.h"
#include "study/stats.h"

namespace shakebox::figures {

// Below this many realisations per case a claim is not decided.
inline constexpr std::size_t kMinRealisations = 3;

struct Ensemble {
  std::vector<double> values;  // one per seed
  std::vector<double> errors;  // each run's own (within-run) error
  std::vector<std::uint64_t> seeds;

  std::size_t n() const { return values.size(); }
  bool empty() const { return values.empty(); }
  study::Summary summary() const { return study::summarize(values); }
  double mean() const;
  // The standard error between realisations with two or more, else the
  // one run's own error.
  double error() const;
  // "29.4 ± 0.9 (n = 5, sd 2.1, 95 % [27.9, 31])"; one run: "29.4 ± 1.1
  // (one run; ± within it)"; none: "not measured".
  std::string text() const;
};

// A measurement of one run: its value and its error within the run.
using Measure = std::function<std::optional<std::pair<double, double>>(const RunResult&)>;
Ensemble over(const Study& study, const std::string& recipe, const Measure& measure);

// (a - b) in units of their combined error; 0 when both errors are 0.
double separation(const Ensemble& a, const Ensemble& b);

// The waiting times of a recipe's rise runs, censored where the intruder did
// not rise, and their Kaplan-Meier summary.
struct RiseEnsemble {
  std::vector<study::Observation> observations;
  study::SurvivalSummary km;
  double longest_s = 0.0;  // the longest run
  std::size_t n() const { return observations.size(); }
  // "6/8 rose, Kaplan-Meier median 31 s (95 % 22–45 s)"; one run: "rose
  // after 9.2 s (one run)".
  std::string text() const;
};
RiseEnsemble risesOf(const Study& study, const std::string& recipe);

// "n = 1" style prefix for a verdict withheld: too few realisations.
std::string tooFew(std::size_t n, std::size_t needed);

std::string num(double v, int digits = 3);

}  // namespace shakebox::figures
