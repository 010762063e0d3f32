#pragma once
// A study's cases (every combination of its axes' values) and runs (every
// case with every seed, and the paired runs without the intruder that the
// force ring needs), resolved and checked, and planned by the shared
// planner (study/plan.h).
#include <cstdint>
#include <string>
#include <vector>

#include "study/plan.h"
#include "study/spec.h"

namespace shakebox::study {

struct Case {
  std::string name;                     // "frequency_hz=2.6,width_cm=40"; "base" without axes
  std::vector<std::size_t> value;       // index into each axis's values
  std::vector<std::size_t> point;       // index into each dimension (below)
  std::vector<ConfigSetting> settings;  // the axes' settings of this case
};

// One dimension of the grid of cases: an axis of [axes], or every linked
// key of [[cases]] together (each table one value). Figures draw
// dimensions; a linked one is shown by its first key.
struct Dimension {
  std::vector<std::size_t> axes;  // indices into spec.axes
  std::size_t size = 0;           // its values
};
std::vector<Dimension> dimensions(const StudySpec& spec);
// The axis that stands for a dimension in figures: the first key's values,
// named with the other linked keys ("box.width_cm (with grains.count)").
// Where the first key repeats a value across linked tables (cases that
// share a frequency but differ in radius), its values would fall on one
// another: the axis is then categorical, one place per table, labelled with
// the values of the keys that vary ("2.6 / 4.0 / 60"), named by those keys.
Axis plotAxis(const StudySpec& spec, const Dimension& d);

// One wanted run of the study, in plan.wanted's order.
struct StudyRun {
  std::size_t case_index = 0;
  std::uint64_t seed = 0;
  bool pair = false;  // the run without the intruder, for ring_excess
  int pair_run = -1;  // the run's pair among the study's runs
};

struct StudyPlan {
  StudySpec spec;
  std::vector<Case> cases;
  std::vector<StudyRun> runs;  // runs[k] is plan.wanted[k]
  Plan plan;
  std::string out_dir;
  // The runs of one case (not the pairs), by seed order.
  std::vector<std::size_t> runsOf(std::size_t case_index) const;
  // "box.frequency_hz=2.6 box.width_cm=40": the case's differences from the base.
  std::string differences(std::size_t case_index) const;
};

// Every combination of the dimensions, the first varying slowest (the
// linked cases, when there are any, then [axes] in file order).
std::vector<Case> makeCases(const StudySpec& spec);

// Resolves every case's config for every seed (each checked by
// core/config), checks that each run can give each measurement, and plans
// the jobs with their cache in out_dir/cache. Throws ConfigError naming the
// file, line, key and value.
StudyPlan makeStudyPlan(const StudySpec& spec, const std::string& out_dir);

// The bytes the jobs not cached yet will write, and a ConfigError when the
// disk holding out_dir has less free space.
double bytesToWrite(const Plan& plan);
void checkDiskSpace(const Plan& plan, const std::string& out_dir);

}  // namespace shakebox::study
