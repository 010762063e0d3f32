#pragma once
// Coarse-grained continuum fields of a trajectory (`shakebox analyze
// --fields`): the frames' material particles and contacts taken into the
// box frame, coarse-grained on a grid (analysis/coarse_grain.h) and averaged
// over the strobe frames (phase-locked). docs/fields.md says what each field
// is.
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/cg_kernel.h"
#include "analysis/coarse_grain.h"
#include "analysis/results.h"
#include "traj/reader.h"

namespace shakebox::analysis {

struct FieldsOptions {
  KernelShape kernel = KernelShape::Gaussian;
  double width_cm = 1.0;  // the kernel's standard deviation per axis
  double cell_cm = 1.0;
  // Grid: [0, W] × [0, height]; height 0 = the bed's top (over the frames,
  // the highest 99th percentile of the grains' tops) and the kernel's reach
  // above it, rounded up to a whole cell.
  double height_cm = 0.0;
  double min_density_fraction = 0.05;
  bool per_frame = true;  // keep each frame's density, velocity, contact stress
};

// One frame of the trajectory as the coarse graining takes it: the grains
// and the intruder in the box frame (y above the floor line, velocities less
// the box's), and its contacts (without /connectivity/contacts: none, and
// has_contacts false). A contact with a wall particle ends at its contact
// point, the wall being the boundary.
struct CgFrame {
  CgParticles particles;
  std::vector<CgContact> contacts;
  bool has_contacts = false;
  std::size_t wall_contacts = 0;
};
// Throws analysis::MissingInput naming what the file lacks (masses, box
// offset or velocity), analysis::Error for a contact that names no particle
// or two walls.
CgFrame loadCgFrame(const traj::Reader& reader, std::size_t frame, double box_offset_cm,
                    double box_velocity_cm_per_s);

// The fields of `frames` (indices into the trajectory) on the box grid,
// averaged. Throws analysis::Error for bad options, MissingInput for what
// the file lacks; a file without contacts gives the kinetic fields only,
// with a warning.
ContinuumFields continuumFields(const traj::Reader& reader, const std::vector<std::size_t>& frames,
                                const FieldsOptions& options, std::vector<std::string>& warnings);

}  // namespace shakebox::analysis
