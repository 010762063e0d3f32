#pragma once
// Small hand-made systems for the engine tests.
#include <cmath>
#include <vector>

#include "core/system.h"

namespace shakebox::testing {

struct Body {
  double x, y, vx, vy, omega, radius;
  bool wall = false;
  double mass = 0.0;  // 0: paper rule 2πR²ρ with ρ = 1
};

inline System makeSystem(const std::vector<Body>& bodies) {
  System s;
  for (const Body& b : bodies) {
    if (b.wall) continue;
    s.x_cm.push_back(b.x);
    s.y_cm.push_back(b.y);
    s.vx_cm_per_s.push_back(b.vx);
    s.vy_cm_per_s.push_back(b.vy);
    s.angle_rad.push_back(0);
    s.omega_rad_per_s.push_back(b.omega);
    s.radius_cm.push_back(b.radius);
    s.species.push_back(0);
    const double m = b.mass > 0 ? b.mass : 2.0 * M_PI * b.radius * b.radius;
    s.mass_g.push_back(m);
    s.inv_mass_per_g.push_back(1.0 / m);
    s.inv_inertia_per_g_cm2.push_back(2.0 / (m * b.radius * b.radius));
  }
  s.dynamic = s.size();
  for (const Body& b : bodies) {
    if (!b.wall) continue;
    s.x_cm.push_back(b.x);
    s.y_cm.push_back(b.y);
    s.vx_cm_per_s.push_back(0);
    s.vy_cm_per_s.push_back(0);
    s.angle_rad.push_back(0);
    s.omega_rad_per_s.push_back(0);
    s.radius_cm.push_back(b.radius);
    s.species.push_back(2);
    const double m = b.mass > 0 ? b.mass : 2.0 * M_PI * b.radius * b.radius;
    s.mass_g.push_back(m);
    // mass < 0 marks a wall of infinite mass.
    s.inv_mass_per_g.push_back(b.mass < 0 ? 0.0 : 1.0 / m);
    s.inv_inertia_per_g_cm2.push_back(0.0);
  }
  return s;
}

}  // namespace shakebox::testing
