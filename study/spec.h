#pragma once
// The study file (docs/studies.md): a base configuration, a grid of axes
// (every combination of their values is a case) and linked cases ([[cases]]:
// keys varied together, each table one point of the grid's first dimension),
// the packing seeds of every
// case, and the measurements each run gets. Every config key is checked by
// the run config's own machinery (core/config.h), named with the study
// file's line.
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "study/measure.h"

namespace shakebox::study {

struct AxisValue {
  std::string toml;   // the value as TOML text, e.g. 2.6, "disk", true
  std::string label;  // as it appears in names and tables: 2.6, disk, true
  bool numeric = false;
  double number = 0.0;  // when numeric
  std::string where;    // "study.toml:12"
};

struct Axis {
  std::string key;  // "box.frequency_hz"
  std::vector<AxisValue> values;
  std::string where;
  // A key of [[cases]]: values[k] is the k-th table's, and the linked keys
  // vary together (one dimension of the grid), not as a product.
  bool linked = false;
  bool numeric() const;  // every value is a number
};

// [beyond]: the open question of the paper a study addresses, and the
// quantity whose values per case answer it; the report's "Beyond the paper"
// section (study/beyond.h) states them with n, intervals and caveats.
struct BeyondSpec {
  std::string question;
  std::string headline;  // a quantity of the study's measurements
  std::string where;     // the table's line, for messages
  bool present() const { return !headline.empty(); }
};

struct StudySpec {
  std::string path;  // the study file as given
  std::string text;  // its contents, kept in the outputs
  std::string name;  // `name`, or the file's stem
  std::string description;
  std::string config_path;  // `config`: a run config the base starts from ("" = defaults)
  std::string config_text;
  std::vector<ConfigSetting> base;  // [base], in file order
  // The keys of [[cases]] (linked, in the first table's order), then
  // [axes] in file order.
  std::vector<Axis> axes;
  std::size_t linked_cases = 0;  // tables in [[cases]] (0: none)
  std::string cases_where;       // the line of the first [[cases]]
  std::vector<std::uint64_t> seeds;
  std::vector<Measure> measures;  // in the order written
  WindowSpec window;
  std::string measure_where;  // the line of `measure`, for messages
  BeyondSpec beyond;          // absent: no such section
};

// Reads and checks a study file; throws ConfigError naming the file, line,
// key and value. Config keys are checked here only for their names and
// their values' types and ranges one by one; the cases' combinations are
// checked when planned (study/cases.h).
StudySpec loadStudySpec(const std::string& path);
StudySpec parseStudySpec(const std::string& text, const std::string& path);

}  // namespace shakebox::study
