#pragma once
// A study's results: every run's measured quantities (from its analysis,
// cached beside the trajectories) and, per case, their aggregation across
// seeds: n, mean, standard deviation between realisations, standard error,
// bootstrap interval; waiting times by survival analysis.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "study/cases.h"
#include "study/measure.h"
#include "study/pool.h"
#include "study/stats.h"

namespace shakebox::study {

struct RunRecord {
  std::size_t run = 0;  // index into StudyPlan::runs
  std::size_t case_index = 0;
  std::uint64_t seed = 0;
  std::string name;
  std::string trajectory;
  bool ok = false;  // simulated and analysed
  bool cached = false;
  double wall_s =
      0.0;  // wall time of its simulation: this call's, or an earlier call's when cached
  bool wall_recorded = false;           // cached: wall_s is the earlier call's (cache/speed.tsv)
  std::string failure;                  // why not ok
  std::vector<std::string> warnings;    // the analysis's
  std::map<std::string, Value> values;  // quantity name -> value
};

struct QuantitySummary {
  Quantity quantity;
  bool survival = false;  // waiting_s
  // Over the runs that have a value. For a survival quantity the moments are
  // NaN as soon as one run is censored: a mean that counted a censored run
  // as its run's length would be wrong, and one without it biased.
  Summary summary;
  SurvivalSummary km;          // survival quantities
  Interval risen_ci{};         // Wilson interval of km.event_fraction
  std::vector<double> values;  // per run with a value, in seed order
  std::vector<bool> censored;
  std::vector<std::uint64_t> seeds;
};

struct CaseSummary {
  std::size_t case_index = 0;
  std::size_t runs = 0, failed = 0;
  std::vector<QuantitySummary> quantities;  // in StudyResults::quantities' order
};

struct StudyResults {
  std::vector<Quantity> quantities;  // the columns, in the study's order of measures
  std::vector<RunRecord> runs;       // the study's runs, pairs left out
  std::vector<CaseSummary> cases;
  double analysis_s = 0.0;
};

// The quantities a study reports (the falling branch of the ramp only when a
// case ramps back).
std::vector<Quantity> studyQuantities(const StudyPlan& plan);

// Analyses every finished run (analysis files in analysis_dir, reused when
// their run and options are unchanged) and aggregates per case.
StudyResults collectResults(const StudyPlan& plan, const std::vector<JobOutcome>& outcomes,
                            const std::string& analysis_dir,
                            const std::function<void(const std::string&)>& log);

// The aggregation alone, from run records (for tests and other executors).
std::vector<CaseSummary> aggregate(const StudyPlan& plan, const std::vector<Quantity>& quantities,
                                   const std::vector<RunRecord>& runs);
QuantitySummary summarizeQuantity(const Quantity& quantity, bool survival,
                                  const std::vector<const RunRecord*>& runs);

}  // namespace shakebox::study
