#pragma once
// The paper's claims (SPEC §6) set beside our measurements, each with a
// verdict and one line of why.
#include <string>
#include <vector>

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
// and which reproduces the paper best.
struct WidthScan {
  struct Row {
    double width_cm = 0.0;
    bool measured = false;
    bool rose = false;
    double waiting_s = 0.0;  // or the run length when it did not rise
    double peak_phi = 0.0;   // particles per period
    double surface_cm = 0.0;
  };
  std::vector<Row> rows;
  double best_width_cm = 0.0;  // 0 when nothing was measured
  std::string why;
};
WidthScan evaluateWidthScan(const Study& study);

// SPEC §1: which mass rule puts the onset (the rising transition of the
// frequency ramp) nearer the paper's, which lies between 2.6 Hz (no rolls)
// and 2.8 Hz (rolls).
struct MassRuleComparison {
  bool paper_found = false, disk_found = false;
  double paper_onset_hz = 0.0, disk_onset_hz = 0.0, resolution_hz = 0.0;
  std::string verdict;  // one line
};
MassRuleComparison compareMassRules(const Study& study);

// Peak of Φ(D) and the lowest height down to which Φ stays above half of it.
struct FluxPeak {
  double phi = 0.0, stderr_phi = 0.0, height_cm = 0.0;
  double half_depth_cm = 0.0;  // D where Φ first falls below phi/2 below the peak
  double surface_cm = 0.0;
};
FluxPeak fluxPeak(const analysis::FluxProfile& flux);

}  // namespace shakebox::figures
