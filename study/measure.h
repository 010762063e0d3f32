#pragma once
// The measurements a study asks of each run: scalar quantities taken from
// the analysis of the run (analysis/analyze.h, SPEC §5), each with its unit
// and a one-line definition. What a run cannot give is NaN, never a number
// made up; a waiting time that was not reached is censored at the run's end.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "analysis/analyze.h"
#include "analysis/results.h"
#include "analysis/rolls.h"
#include "core/config.h"

namespace shakebox::study {

enum class Measure {
  PeakFlux,
  FluxDepth,
  Surface,
  Waiting,
  RiseSpeed,
  Onset,
  RingExcess,
  WhalePeriod,
  Rolls
};

// One column of results.csv: a quantity a measurement gives.
struct Quantity {
  std::string name;         // "peak_flux", "onset_falling_hz", ...
  std::string unit;         // "particles/period", "cm", "s", "Hz", "%", "1"
  std::string description;  // one line, with the definition
};

struct MeasureInfo {
  Measure measure;
  std::string name;                  // as written in a study file: "peak_flux"
  std::vector<Quantity> quantities;  // the first is named like the measurement
  bool censored = false;             // waiting_s: survival analysis
};

const std::vector<MeasureInfo>& measures();
// nullptr when `name` is not a measurement.
const MeasureInfo* findMeasure(const std::string& name);
const MeasureInfo& info(Measure m);
std::vector<std::string> measureNames();

// Where a run's strobe window lies: periods [skip, skip + average) after the
// start of shaking; average 0 = every period after the skipped ones.
struct WindowSpec {
  int skip_periods = 20;
  int average_periods = 0;
};

// What stops `config`'s run from giving `m` ("" when nothing does): no
// intruder, no ramp, no forces written, a window longer than the run. The
// message names the key and its value and says what to set.
std::string whyNot(Measure m, const Config& config, const WindowSpec& window);
// Strobe periods in the shaken part of the run (the drive's phase at the end / 2π).
double periodsInRun(const Config& config);
// The complete strobe periods the trajectory holds (a frame exactly at the
// run's end is not counted on).
std::size_t strobePeriods(const Config& config);

// The analysis options that give every measurement of `wanted` for a run of
// `config`; the force ring needs `pair_path`.
analysis::AnalysisOptions analysisOptions(const std::set<Measure>& wanted, const Config& config,
                                          const WindowSpec& window, const std::string& pair_path);

// The value of one quantity of one run of `config`. `censored` is set for a
// waiting time not reached within the run (the value is then the run's
// length).
struct Value {
  double value;  // NaN: not measured
  bool censored = false;
};
Value quantityValue(const std::string& quantity, const analysis::AnalysisResults& results,
                    const Config& config);

// The rolls of a run (analysis/rolls.h) on the line at half the surface
// height, averaged over the middle fifth of the packing; throws
// analysis::Error when the run has no velocity field or flux.
analysis::Rolls runRolls(const analysis::AnalysisResults& results, const Config& config);

}  // namespace shakebox::study
