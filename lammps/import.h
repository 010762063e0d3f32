#pragma once
// A LAMMPS dump (lammps/dump.h) of the deck `shakebox export lammps` writes,
// or of any deck that runs the same box, as a shakebox trajectory
// (traj/layout.h), so that `shakebox analyze` and everything after it read
// LAMMPS's frames as they read shakebox's.
//
// A dump does not say how the box moved: the run's config does (box,
// drive, run.dt_s, the mass rule when the dump has no masses). Frame times
// are step × run.dt_s (the deck counts steps from the start of shaking);
// each frame's box offset, velocity, phase and frequency are the config's
// drive at that time, checked against the wall particles (type 3), which
// must have moved by as much. Frames count as phase-locked (frames per
// period k) when every frame lies within a step of a phase target 2π j/k,
// the first at a multiple of 2π.
#include <string>
#include <vector>

#include "core/config.h"
#include "lammps/dump.h"

namespace shakebox::lammps {

struct ImportRequest {
  std::string dump_path;
  Config config;            // the run's config
  std::string config_path;  // for messages
  std::string data_path;    // radii and masses for a dump without them (dump h5md); "" = none
  std::string group;        // dump h5md: the particles group ("" = the only one)
  std::string output_path;  // the shakebox trajectory written
};

struct ImportSummary {
  Format format = Format::NotLammps;
  std::size_t frames = 0, particles = 0;
  int frames_per_period = 0;  // 0: not phase-locked
  bool cut_short = false;
  // Largest difference between the wall particles' mean displacement and
  // the drive's, over the frames (rounding of the dump, when it is the run's).
  double wall_mismatch_cm = 0.0;
  std::vector<std::string> notes, warnings;
};

// Throws lammps::Error naming the file and what does not fit (before
// anything is written when the first snapshot shows it).
ImportSummary importLammps(const ImportRequest& request);

}  // namespace shakebox::lammps
