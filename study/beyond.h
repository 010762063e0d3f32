#pragma once
// The "Beyond the paper" section of a study's report ([beyond] in the study
// file): the paper's open question, the headline quantity per case with n
// and its 95 % interval, and caveats made from the data alone (n too small,
// runs censored or left out, intervals that overlap), so that the section
// never says more than the ensemble does.
#include <string>
#include <utility>
#include <vector>

#include "study/cases.h"
#include "study/results.h"

namespace shakebox::study {

struct BeyondRow {
  std::size_t case_index = 0;
  std::size_t runs = 0;          // the case's runs that finished and were analysed
  std::size_t n = 0;             // with a value (survival: every analysed run)
  std::size_t censored = 0;      // survival: did not rise within the run
  std::size_t left_out = 0;      // not survival: analysed but without a value
  bool estimated = false;        // value holds an estimate
  double value = 0.0;            // mean, or the Kaplan-Meier median
  double low = 0.0, high = 0.0;  // its 95 % interval; NaN: none (n = 1, ...)
};

struct BeyondFindings {
  const QuantitySummary* headline_of_first = nullptr;  // unit and description
  std::vector<BeyondRow> rows;                         // one per case
  // Pairs of cases (indices into rows) whose intervals do not overlap.
  std::vector<std::pair<std::size_t, std::size_t>> separated;
  std::size_t compared_pairs = 0;  // pairs that both have an interval
  std::vector<std::string> caveats;
};

// The findings for spec.beyond.headline; empty rows when the study has no
// [beyond] table.
BeyondFindings beyondFindings(const StudyPlan& plan, const StudyResults& results);

// The section's Markdown ("## Beyond the paper" ...); "" without [beyond].
std::string beyondSection(const StudyPlan& plan, const StudyResults& results);

}  // namespace shakebox::study
