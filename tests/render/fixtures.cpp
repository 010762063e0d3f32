#include "tests/render/fixtures.h"

#include <cmath>

namespace shakebox::render::testing {

PackingFixture makePacking() {
  PackingFixture p;
  const double W = p.box_width_cm;
  auto add = [&](double x, double y, double r, std::int32_t s, double speed) {
    p.x_cm.push_back(x);
    p.y_cm.push_back(y);
    p.radius_cm.push_back(r);
    p.species.push_back(s);
    p.speed_cm_per_s.push_back(speed);
  };
  for (double x = -1.0; x <= W + 1.0 + 1e-9; x += 2.0) add(x, -1.0, 1.0, kSpeciesWall, 0.0);
  for (double y = 1.0; y <= 40.0; y += 2.0) {
    add(-1.0, y, 1.0, kSpeciesWall, 0.0);
    add(W + 1.0, y, 1.0, kSpeciesWall, 0.0);
  }
  const double ix = 0.5 * W, iy = 5.0, ir = 4.0;
  add(ix, iy, ir, kSpeciesIntruder, 1.5);
  Lcg rng(20240601);
  const double dx = 2.3, dy = 2.3 * std::sqrt(3.0) / 2.0;
  for (int row = 0; row * dy + 1.15 < 20.0; ++row) {
    const double y = 1.15 + row * dy;
    for (double x = 1.15 + (row % 2) * 0.5 * dx; x < W - 1.1; x += dx) {
      const double r = 0.85 + 0.3 * rng.uniform();
      const double jx = 0.12 * (rng.uniform() - 0.5), jy = 0.12 * (rng.uniform() - 0.5);
      if (std::hypot(x - ix, y - iy) < ir + r + 0.1) continue;
      const double speed = 4.0 * std::sin(M_PI * x / W) * y / 20.0 + 0.5 * rng.uniform();
      add(x + jx, y + jy, r, kSpeciesGrain, speed);
    }
  }
  return p;
}

FieldFixture makeField() {
  FieldFixture f;
  const double W = 30.0, H = 24.0, fill = 20.0, cell = 2.0;
  for (double x = 0.0; x <= W + 1e-9; x += cell) f.x_edges_cm.push_back(x);
  for (double y = 0.0; y <= H + 1e-9; y += cell) f.y_edges_cm.push_back(y);
  const std::size_t nx = f.x_edges_cm.size() - 1, ny = f.y_edges_cm.size() - 1;
  for (std::size_t iy = 0; iy < ny; ++iy) {
    for (std::size_t ixc = 0; ixc < nx; ++ixc) {
      const double x = f.x_edges_cm[ixc] + 0.5 * cell, y = f.y_edges_cm[iy] + 0.5 * cell;
      // Stream function ψ = sin(2πx/W) sin(πy/fill): v = (∂ψ/∂y, −∂ψ/∂x), up in the middle.
      const double kx = 2.0 * M_PI / W, ky = M_PI / fill;
      const double vx = 3.0 * ky * std::sin(kx * x) * std::cos(ky * y) * 10.0;
      const double vy = -3.0 * kx * std::cos(kx * x) * std::sin(ky * y) * 10.0;
      const bool masked = y > fill || (ixc + 3 * iy) % 17 == 5;
      f.vx_cm_per_s.push_back(masked ? NAN : vx);
      f.vy_cm_per_s.push_back(masked ? NAN : vy);
      f.masked.push_back(masked ? 1 : 0);
    }
  }
  return f;
}

}  // namespace shakebox::render::testing
