#pragma once
// report.md: every claim of SPEC §6 beside our number, with a verdict; the
// width scan; the decisions SPEC made; the machine, versions and run times.
#include <string>
#include <vector>

#include "figures/claims.h"
#include "figures/draw.h"
#include "figures/study.h"

namespace shakebox::figures {

struct ReportContext {
  std::string figures_dir;  // for decisions.md
  std::string command;      // how the report was made
  int workers = 1;
  double total_wall_s = 0.0;
  std::string gl_renderer;
};

void writeReport(const std::string& path, const Study& study,
                 const std::vector<DrawnFigure>& figures, const ReportContext& context);

}  // namespace shakebox::figures
