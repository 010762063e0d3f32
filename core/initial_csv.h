#pragma once
// Explicit initial particles ([initial] csv): one particle per row,
//   x_cm,y_cm,vx_cm_per_s,vy_cm_per_s,omega_rad_per_s,radius_cm,kind
// kind is grain, intruder or wall. A header line (starting with "x_cm") and
// lines starting with '#' are skipped. Positions are in the box frame (y from
// the floor line at rest).
#include <string>
#include <vector>

#include "core/config.h"
#include "files/input.h"
#include "traj/layout.h"

namespace shakebox {

struct InitialParticles {
  std::vector<double> x_cm, y_cm, vx_cm_per_s, vy_cm_per_s, omega_rad_per_s, radius_cm;
  std::vector<traj::Species> kind;
  std::vector<std::size_t> line;  // the row's line in the file, from 1
  std::size_t size() const { return x_cm.size(); }
};

// Throws ConfigError naming the file, the line, the column and the bad value
// (non-numeric, NaN/inf, radius <= 0, unknown kind, wrong column count), and
// for a file that is not a regular one (a FIFO or device only with
// options.allow_special), larger than 4 GiB, or with more rows than any run
// can hold. files::Interrupted when options.stop turns true while reading.
InitialParticles loadInitialCsv(const std::string& path, const files::InputOptions& options = {});

}  // namespace shakebox
