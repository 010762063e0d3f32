#pragma once
// Continuum fields coarse-grained from particles and their contacts
// (Goldhirsch, Granular Matter 12, 239 (2010); Weinhart et al., Granular
// Matter 14, 289 (2012)): on a grid of cell centres r, with a kernel φ
// (analysis/cg_kernel.h),
//
//   density          ρ(r)  = Σ_i m_i φ(r − r_i)                         g cm⁻²
//   momentum         p(r)  = Σ_i m_i v_i φ(r − r_i),  V = p/ρ           g cm⁻¹ s⁻¹
//   kinetic stress   σᵏ(r) = Σ_i m_i (v_i − V)(v_i − V)ᵀ φ(r − r_i)     dyn cm⁻¹
//   contact stress   σᶜ(r) = Σ_c f_c b_cᵀ ∫₀¹ φ(r − r_i + s b_c) ds      dyn cm⁻¹
//   fabric density   Φ(r)  = Σ_i Σ_{c ∋ i} n_c n_cᵀ φ(r − r_i)          cm⁻²
//
// over the material particles i (grains and the intruder; the wall
// particles are the boundary) and the contacts c, each counted once: f_c is
// the force on its particle i, b_c the branch vector from the far end of its
// line to r_i. For two material particles the line joins their centres
// (b = r_i − r_j); for a contact with a wall particle it ends at the contact
// point (b = r_i − contact point), so that the stress lives in the material
// and the wall's reaction enters at the boundary (Weinhart et al. 2012).
// Stresses are positive in compression (a repulsive force points along its
// branch); in 2D a stress is a force per length.
//
// The contact stress satisfies ∂_β σᶜ_αβ = −Σ_i F_iα φ(r − r_i) +
// Σ_{wall contacts} f_α φ(r − contact point) exactly, whatever the kernel:
// in a static bed ∂_y σ_yy = −ρg + ∂_x-terms, and σ_yy integrated over the
// width is the weight above less what the side walls carry.
//
// Everything is additive over frames (CgSums); the derived fields
// (deriveFields) are taken from sums over any number of frames: velocity
// Σp/Σρ, temperature tr Σσᵏ/Σρ, stresses Σσ/frames.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/cg_kernel.h"

namespace shakebox::analysis {

// The material particles of one frame, box frame.
struct CgParticles {
  std::vector<double> x_cm, y_cm, vx_cm_per_s, vy_cm_per_s, mass_g;
  std::size_t size() const { return x_cm.size(); }
  void add(double x, double y, double vx, double vy, double m) {
    x_cm.push_back(x);
    y_cm.push_back(y);
    vx_cm_per_s.push_back(vx);
    vy_cm_per_s.push_back(vy);
    mass_g.push_back(m);
  }
};

// The far end of a contact with a wall particle (the boundary).
inline constexpr std::uint32_t kCgBoundary = 0xFFFFFFFFu;

struct CgContact {
  std::uint32_t i = 0;                // material particle (index into CgParticles)
  std::uint32_t j = kCgBoundary;      // the other material particle, or kCgBoundary
  double fx_dyn = 0.0, fy_dyn = 0.0;  // force on i
  double bx_cm = 0.0, by_cm = 0.0;    // r_i − r_j, or r_i − contact point
};

// Square cells; cell (i, j) is centred at (x0 + (i + ½) cell, y0 + (j + ½) cell).
// Fields are row-major [ny][nx]: index j·nx + i, j counting up.
struct CgGrid {
  double x0_cm = 0.0, y0_cm = 0.0, cell_cm = 1.0;
  std::size_t nx = 0, ny = 0;
  double x_cm(std::size_t i) const { return x0_cm + (static_cast<double>(i) + 0.5) * cell_cm; }
  double y_cm(std::size_t j) const { return y0_cm + (static_cast<double>(j) + 0.5) * cell_cm; }
  std::size_t cells() const { return nx * ny; }
  std::size_t index(std::size_t i, std::size_t j) const { return j * nx + i; }
};

// Cells of `cell_cm` covering [x_lo, x_hi] × [y_lo, y_hi] from the lower-left
// corner (the last row and column may reach past the upper edges). Throws
// analysis::Error for a cell that is not finite and > 0, an empty or
// non-finite range, or more than 10⁸ cells.
CgGrid makeGrid(double x_lo_cm, double x_hi_cm, double y_lo_cm, double y_hi_cm, double cell_cm);

// Additive sums of one or more frames.
struct CgSums {
  CgGrid grid;
  std::size_t frames = 0;
  std::vector<double> density_g_per_cm2;
  std::vector<Eigen::Vector2d> momentum_g_per_cm_s;
  std::vector<Eigen::Matrix2d> kinetic_stress_dyn_per_cm;
  std::vector<Eigen::Matrix2d> contact_stress_dyn_per_cm;
  std::vector<Eigen::Matrix2d> fabric_per_cm2;

  explicit CgSums(const CgGrid& g = {});
  // Adds another's sums (same grid; analysis::Error otherwise).
  CgSums& operator+=(const CgSums& other);
};

// One frame's fields. Throws analysis::Error when a contact names a particle
// out of range or its branch is zero or not finite, or a particle's data are
// not finite.
CgSums coarseGrain(const CgParticles& particles, std::span<const CgContact> contacts,
                   const CgGrid& grid, const CgKernel& kernel);

// Per cell, from sums over `frames` frames. Masked cells (density below
// min_density_fraction × the largest cell's) have velocity, temperature
// zero; stresses and fabric are kept everywhere. Tensors are [2][2] with
// row = force component, column = branch component.
struct CgFields {
  CgGrid grid;
  std::size_t frames = 0;
  double min_density_fraction = 0.0;
  std::vector<double> density_g_per_cm2;
  std::vector<Eigen::Vector2d> velocity_cm_per_s;
  // tr σᵏ / ρ: the mass-weighted ⟨|v − V|²⟩ (SPEC §5.4's definition; per
  // degree of freedom it is half of this).
  std::vector<double> temperature_cm2_per_s2;
  std::vector<Eigen::Matrix2d> kinetic_stress_dyn_per_cm, contact_stress_dyn_per_cm,
      stress_dyn_per_cm;                        // stress = kinetic + contact
  std::vector<double> pressure_dyn_per_cm;      // tr σ / 2
  std::vector<double> shear_stress_dyn_per_cm;  // (σ₁ − σ₂) / 2
  // Of the symmetric part of σ (SelfAdjointEigenSolver): σ₁ ≥ σ₂, and the
  // angle of σ₁'s axis from +x, in (−π/2, π/2].
  std::vector<Eigen::Vector2d> principal_stress_dyn_per_cm;
  std::vector<double> principal_angle_rad;
  // Fabric Φ / tr Φ (trace 1; isotropic = diag(½, ½); zero where no
  // contact), its anisotropy λ₁ − λ₂ ∈ [0, 1], and tr Φ (contact ends per cm²).
  std::vector<Eigen::Matrix2d> fabric;
  std::vector<double> fabric_anisotropy;
  std::vector<double> contact_density_per_cm2;
  std::vector<std::uint8_t> mask;  // 1: density below the threshold
};

CgFields deriveFields(const CgSums& sums, double min_density_fraction);

// σ₁ ≥ σ₂ and the angle of σ₁'s axis of a symmetric 2×2 tensor.
struct Principal {
  Eigen::Vector2d values;  // (σ₁, σ₂)
  double angle_rad = 0.0;
};
Principal principalOf(const Eigen::Matrix2d& symmetric);

}  // namespace shakebox::analysis
