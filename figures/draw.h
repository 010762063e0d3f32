#pragma once
// Draws the paper's figures (SPEC §6) and the extras from a study: fig1.png
// (velocity fields, 3x2), fig2.png (schematic), fig3.png (flux profiles,
// 3x1), fig4.png (intruder height, R1 = 2.0 and 3.0), and extra figures a
// reader wants (force ring, waiting time against R1, the ramp's flux
// against f, packings, intruder paths, width scan).
#include <string>
#include <vector>

#include "figures/study.h"

namespace shakebox::figures {

struct DrawnFigure {
  std::string file;   // file name inside the output folder, e.g. "fig1.png"
  std::string title;  // one line: what it shows
  bool drawn = false;
  std::string why_not;  // when not drawn: which runs are missing
};

// Draws every figure the study has data for into `out_dir`; a figure whose
// runs are missing is listed with why_not instead of being drawn.
std::vector<DrawnFigure> drawFigures(const Study& study, const std::string& out_dir);

}  // namespace shakebox::figures
