#include "analysis/coarse_grain.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <string>

#include "analysis/error.h"
#include "analysis/summary.h"

namespace shakebox::analysis {

namespace {

// Cells whose centres may lie within `reach` of [lo, hi] along one axis.
struct Span {
  std::size_t begin = 0, end = 0;
};
Span cellsNear(double lo, double hi, double reach, double origin, double cell, std::size_t n) {
  const double first = std::ceil((lo - reach - origin) / cell - 0.5);
  const double last = std::floor((hi + reach - origin) / cell - 0.5);
  if (!(last >= 0.0) || !(first < static_cast<double>(n)) || last < first) return {};
  return {static_cast<std::size_t>(std::max(0.0, first)),
          static_cast<std::size_t>(std::min(static_cast<double>(n) - 1.0, last)) + 1};
}

bool finite(double v) {
  return std::isfinite(v);
}

void checkParticles(const CgParticles& p) {
  const std::size_t n = p.size();
  if (p.y_cm.size() != n || p.vx_cm_per_s.size() != n || p.vy_cm_per_s.size() != n ||
      p.mass_g.size() != n)
    throw Error("coarse graining: particle arrays of different lengths");
  for (std::size_t i = 0; i < n; ++i)
    if (!finite(p.x_cm[i]) || !finite(p.y_cm[i]) || !finite(p.vx_cm_per_s[i]) ||
        !finite(p.vy_cm_per_s[i]) || !finite(p.mass_g[i]) || p.mass_g[i] < 0.0)
      throw Error("coarse graining: particle " + std::to_string(i) +
                  " has a position, velocity or mass that is not finite (or a negative mass)");
}

void checkContact(const CgContact& c, std::size_t k, std::size_t particles) {
  auto refuse = [&](const std::string& why) {
    throw Error("coarse graining: contact " + std::to_string(k) + " " + why);
  };
  if (c.i >= particles)
    refuse("names particle " + std::to_string(c.i) + " of " + std::to_string(particles));
  if (c.j != kCgBoundary && (c.j >= particles || c.j == c.i))
    refuse("names particle " + std::to_string(c.j) + " as its other side");
  if (!finite(c.fx_dyn) || !finite(c.fy_dyn) || !finite(c.bx_cm) || !finite(c.by_cm))
    refuse("has a force or branch that is not finite");
  if (c.bx_cm == 0.0 && c.by_cm == 0.0) refuse("has a zero branch vector");
}

// Adds weight(i, j) · what to every cell within the kernel's reach of the
// box [x_lo, x_hi] × [y_lo, y_hi].
template <typename Weight, typename Add>
void spread(const CgGrid& g, double reach, double x_lo, double x_hi, double y_lo, double y_hi,
            Weight&& weight, Add&& add) {
  const Span xs = cellsNear(x_lo, x_hi, reach, g.x0_cm, g.cell_cm, g.nx);
  const Span ys = cellsNear(y_lo, y_hi, reach, g.y0_cm, g.cell_cm, g.ny);
  for (std::size_t j = ys.begin; j < ys.end; ++j)
    for (std::size_t i = xs.begin; i < xs.end; ++i) {
      const double w = weight(g.x_cm(i), g.y_cm(j));
      if (w != 0.0) add(g.index(i, j), w);
    }
}

}  // namespace

CgGrid makeGrid(double x_lo, double x_hi, double y_lo, double y_hi, double cell) {
  if (!(finite(cell) && cell > 0.0))
    throw Error(format("field cell %g cm: must be a finite number > 0", cell));
  if (!(finite(x_lo) && finite(x_hi) && x_hi > x_lo && finite(y_lo) && finite(y_hi) && y_hi > y_lo))
    throw Error(format("field grid [%g, %g] x [%g, %g] cm is empty", x_lo, x_hi, y_lo, y_hi));
  const double nx = std::ceil((x_hi - x_lo) / cell - 1e-9);
  const double ny = std::ceil((y_hi - y_lo) / cell - 1e-9);
  if (nx * ny > 1e8)
    throw Error(format("field grid of %.0f x %.0f cells: more than 1e8 (a larger cell?)", nx, ny));
  CgGrid g;
  g.x0_cm = x_lo;
  g.y0_cm = y_lo;
  g.cell_cm = cell;
  g.nx = static_cast<std::size_t>(std::max(1.0, nx));
  g.ny = static_cast<std::size_t>(std::max(1.0, ny));
  return g;
}

CgSums::CgSums(const CgGrid& g)
    : grid(g),
      density_g_per_cm2(g.cells(), 0.0),
      momentum_g_per_cm_s(g.cells(), Eigen::Vector2d::Zero()),
      kinetic_stress_dyn_per_cm(g.cells(), Eigen::Matrix2d::Zero()),
      contact_stress_dyn_per_cm(g.cells(), Eigen::Matrix2d::Zero()),
      fabric_per_cm2(g.cells(), Eigen::Matrix2d::Zero()) {}

CgSums& CgSums::operator+=(const CgSums& o) {
  if (o.grid.nx != grid.nx || o.grid.ny != grid.ny || o.grid.x0_cm != grid.x0_cm ||
      o.grid.y0_cm != grid.y0_cm || o.grid.cell_cm != grid.cell_cm)
    throw Error("coarse graining: adding fields of another grid");
  frames += o.frames;
  for (std::size_t k = 0; k < grid.cells(); ++k) {
    density_g_per_cm2[k] += o.density_g_per_cm2[k];
    momentum_g_per_cm_s[k] += o.momentum_g_per_cm_s[k];
    kinetic_stress_dyn_per_cm[k] += o.kinetic_stress_dyn_per_cm[k];
    contact_stress_dyn_per_cm[k] += o.contact_stress_dyn_per_cm[k];
    fabric_per_cm2[k] += o.fabric_per_cm2[k];
  }
  return *this;
}

CgSums coarseGrain(const CgParticles& p, std::span<const CgContact> contacts, const CgGrid& grid,
                   const CgKernel& kernel) {
  checkParticles(p);
  for (std::size_t k = 0; k < contacts.size(); ++k) checkContact(contacts[k], k, p.size());
  CgSums s(grid);
  s.frames = 1;
  const double reach = kernel.cutoff_cm();
  auto pointWeight = [&](double x, double y) {
    return [&kernel, x, y](double cx, double cy) {
      return kernel((cx - x) * (cx - x) + (cy - y) * (cy - y));
    };
  };
  // Density and momentum first: the kinetic stress needs V = p/ρ.
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x_cm[i], y = p.y_cm[i], m = p.mass_g[i];
    const Eigen::Vector2d mv(m * p.vx_cm_per_s[i], m * p.vy_cm_per_s[i]);
    spread(grid, reach, x, x, y, y, pointWeight(x, y), [&](std::size_t c, double w) {
      s.density_g_per_cm2[c] += m * w;
      s.momentum_g_per_cm_s[c] += mv * w;
    });
  }
  // Each particle's Σ n nᵀ over its contacts, for the fabric.
  std::vector<Eigen::Matrix2d> normals(p.size(), Eigen::Matrix2d::Zero());
  for (const CgContact& c : contacts) {
    const Eigen::Vector2d b(c.bx_cm, c.by_cm), f(c.fx_dyn, c.fy_dyn);
    const Eigen::Vector2d n = b.normalized();
    normals[c.i] += n * n.transpose();
    if (c.j != kCgBoundary) normals[c.j] += n * n.transpose();
    // The line from r_i to r_i − b.
    const double xi = p.x_cm[c.i], yi = p.y_cm[c.i];
    const double xe = xi - c.bx_cm, ye = yi - c.by_cm;
    const Eigen::Matrix2d fb = f * b.transpose();
    spread(
        grid, reach, std::min(xi, xe), std::max(xi, xe), std::min(yi, ye), std::max(yi, ye),
        [&](double cx, double cy) {
          return kernel.lineIntegral(cx - xi, cy - yi, -c.bx_cm, -c.by_cm);
        },
        [&](std::size_t cell, double w) { s.contact_stress_dyn_per_cm[cell] += fb * w; });
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x_cm[i], y = p.y_cm[i], m = p.mass_g[i];
    const Eigen::Vector2d v(p.vx_cm_per_s[i], p.vy_cm_per_s[i]);
    const Eigen::Matrix2d& nn = normals[i];
    const bool touching = !nn.isZero(0.0);
    spread(grid, reach, x, x, y, y, pointWeight(x, y), [&](std::size_t c, double w) {
      // ρ > 0 wherever this particle's weight is.
      const Eigen::Vector2d dv = v - s.momentum_g_per_cm_s[c] / s.density_g_per_cm2[c];
      s.kinetic_stress_dyn_per_cm[c] += (m * w) * dv * dv.transpose();
      if (touching) s.fabric_per_cm2[c] += nn * w;
    });
  }
  return s;
}

Principal principalOf(const Eigen::Matrix2d& symmetric) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver;
  solver.computeDirect(symmetric);
  Principal out;
  // Eigenvalues come in ascending order.
  out.values = Eigen::Vector2d(solver.eigenvalues()(1), solver.eigenvalues()(0));
  const Eigen::Vector2d axis = solver.eigenvectors().col(1);
  double angle = std::atan2(axis.y(), axis.x());
  if (angle > 0.5 * M_PI) angle -= M_PI;
  if (angle <= -0.5 * M_PI) angle += M_PI;
  out.angle_rad = angle;
  return out;
}

CgFields deriveFields(const CgSums& s, double min_density_fraction) {
  if (s.frames == 0) throw Error("coarse graining: no frame to derive fields from");
  if (!(finite(min_density_fraction) && min_density_fraction >= 0.0 && min_density_fraction < 1.0))
    throw Error(format("field mask fraction %g: must lie in [0, 1)", min_density_fraction));
  const std::size_t cells = s.grid.cells();
  const double per_frame = 1.0 / static_cast<double>(s.frames);
  CgFields f;
  f.grid = s.grid;
  f.frames = s.frames;
  f.min_density_fraction = min_density_fraction;
  f.density_g_per_cm2.resize(cells);
  f.velocity_cm_per_s.assign(cells, Eigen::Vector2d::Zero());
  f.temperature_cm2_per_s2.assign(cells, 0.0);
  f.kinetic_stress_dyn_per_cm.resize(cells);
  f.contact_stress_dyn_per_cm.resize(cells);
  f.stress_dyn_per_cm.resize(cells);
  f.pressure_dyn_per_cm.resize(cells);
  f.shear_stress_dyn_per_cm.resize(cells);
  f.principal_stress_dyn_per_cm.resize(cells);
  f.principal_angle_rad.resize(cells);
  f.fabric.assign(cells, Eigen::Matrix2d::Zero());
  f.fabric_anisotropy.assign(cells, 0.0);
  f.contact_density_per_cm2.resize(cells);
  f.mask.assign(cells, 0);
  double densest = 0.0;
  for (double rho : s.density_g_per_cm2) densest = std::max(densest, rho);
  const double threshold = min_density_fraction * densest;
  for (std::size_t c = 0; c < cells; ++c) {
    const double rho = s.density_g_per_cm2[c];
    f.density_g_per_cm2[c] = rho * per_frame;
    const bool masked = !(rho > threshold) || rho <= 0.0;
    f.mask[c] = masked ? 1 : 0;
    if (!masked) {
      f.velocity_cm_per_s[c] = s.momentum_g_per_cm_s[c] / rho;
      f.temperature_cm2_per_s2[c] = s.kinetic_stress_dyn_per_cm[c].trace() / rho;
    }
    f.kinetic_stress_dyn_per_cm[c] = s.kinetic_stress_dyn_per_cm[c] * per_frame;
    f.contact_stress_dyn_per_cm[c] = s.contact_stress_dyn_per_cm[c] * per_frame;
    const Eigen::Matrix2d sigma = f.kinetic_stress_dyn_per_cm[c] + f.contact_stress_dyn_per_cm[c];
    f.stress_dyn_per_cm[c] = sigma;
    const Principal pr = principalOf(0.5 * (sigma + sigma.transpose()));
    f.principal_stress_dyn_per_cm[c] = pr.values;
    f.principal_angle_rad[c] = pr.angle_rad;
    f.pressure_dyn_per_cm[c] = 0.5 * sigma.trace();
    f.shear_stress_dyn_per_cm[c] = 0.5 * (pr.values(0) - pr.values(1));
    const double ends = s.fabric_per_cm2[c].trace();
    f.contact_density_per_cm2[c] = ends * per_frame;
    if (ends > 0.0) {
      f.fabric[c] = s.fabric_per_cm2[c] / ends;
      const Principal fp = principalOf(f.fabric[c]);
      f.fabric_anisotropy[c] = fp.values(0) - fp.values(1);
    }
  }
  return f;
}

}  // namespace shakebox::analysis
