#pragma once
// The particles of one run, structure of arrays. Dynamic particles (grains
// and the intruder) come first, [0, dynamic); wall particles after them. The
// index is the stable id written to trajectories.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "traj/layout.h"

namespace shakebox {

struct Container {
  bool present = false;   // false: free particles, nothing to leave
  double width_cm = 0.0;  // inner width (0 when absent); the period when periodic
  double wall_height_cm = 0.0;
  // A dynamic particle whose centre leaves this rectangle (box frame) has
  // escaped and stops the run; with periodic sides only y_min counts.
  double x_min_cm = 0.0, x_max_cm = 0.0, y_min_cm = 0.0;
  // No side walls: x wraps round with period width_cm (box.sides =
  // "periodic"); particles are given, and reported, with x in [0, width_cm).
  bool periodic = false;
};

struct System {
  std::size_t dynamic = 0;
  std::vector<double> radius_cm, mass_g, inv_mass_per_g, inv_inertia_per_g_cm2;
  std::vector<std::int32_t> species;
  // Initial state of every particle in the box frame (box at rest, y = 0 is
  // the floor line); wall particles keep these coordinates relative to the box.
  std::vector<double> x_cm, y_cm, vx_cm_per_s, vy_cm_per_s, angle_rad, omega_rad_per_s;
  Container container;
  std::size_t size() const { return radius_cm.size(); }
  std::size_t walls() const { return size() - dynamic; }
  // Index of the intruder, or -1.
  long intruder() const;
};

// The same particles with the dynamic ones renumbered: new particle k is old
// particle from[k] (a permutation of [0, dynamic)); walls keep their ids.
System renumberedGrains(const System& system, const std::vector<std::size_t>& from);

}  // namespace shakebox
