#pragma once
// The paper's claims (SPEC §6) set beside our measurements, each with a
// verdict and one line of why.
#include <string>
#include <vector>

#include "analysis/flux.h"
#include "figures/study.h"

namespace shakebox::figures {

enum class Verdict { Reproduced, NotReproduced, Inconclusive };
const char* verdictName(Verdict v);

struct Claim {
  int number = 0;
  std::string paper;  // what the paper says
  std::string ours;   // what we measured, with uncertainties (markdown)
  Verdict verdict = Verdict::Inconclusive;
  std::string why;  // one line
};

std::vector<Claim> evaluateClaims(const Study& study);

// The box-width scan (SPEC §4): what each width gives at the rise frequency,
// over the seeds the profile runs, and which reproduces the paper best.
struct WidthScan {
  struct Row {
    double width_cm = 0.0;
    std::size_t runs = 0, risen = 0;  // runs measured, and in how many the intruder rose
    bool reached = false;             // the Kaplan-Meier median is reached
    double median_s = 0.0;            // the waiting time's Kaplan-Meier median
    double longest_s = 0.0;           // the longest run (the censoring time)
    double peak_phi = 0.0;            // mean over the runs, particles per period
    double surface_cm = 0.0;          // mean over the runs
    std::string text;                 // "3/3 rose, Kaplan-Meier median ..."
  };
  std::vector<Row> rows;
  double best_width_cm = 0.0;  // 0 when nothing was decided
  std::string why;
};
WidthScan evaluateWidthScan(const Study& study);

// SPEC §1: which mass rule puts the onset (the rising transition of the
// frequency ramp, the mean over its seeds) nearer the paper's, which lies
// between 2.6 Hz (no rolls) and 2.8 Hz (rolls).
struct MassRuleComparison {
  bool paper_found = false, disk_found = false;
  double paper_onset_hz = 0.0, disk_onset_hz = 0.0, resolution_hz = 0.0;
  std::size_t paper_runs = 0, disk_runs = 0;
  std::string verdict;  // one line
};
MassRuleComparison compareMassRules(const Study& study);

using analysis::FluxPeak;
using analysis::fluxPeak;

}  // namespace shakebox::figures
