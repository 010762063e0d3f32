#pragma once
// A study's pictures, one PNG per quantity, drawn by render: with one axis
// the quantity against it (the mean with its 95 % bootstrap interval, each
// realisation a faint dot); with two a heat map (phase diagram) with the
// values written in the cells and the cells with censored runs hatched;
// with more, small multiples (one panel per value of the third and later
// axes). Waiting times show the Kaplan-Meier median, and runs that did not
// rise as open marks at their length.
#include <string>
#include <vector>

#include "study/cases.h"
#include "study/results.h"

namespace shakebox::study {

struct StudyFigure {
  std::string file;   // inside the output folder, e.g. "peak_flux.png"
  std::string title;  // one line
  bool drawn = false;
  std::string why_not;
};

std::vector<StudyFigure> drawStudy(const StudyPlan& plan, const StudyResults& results,
                                   const std::string& out_dir);

}  // namespace shakebox::study
