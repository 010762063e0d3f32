#pragma once
// The Cundall–Strack contact law of Pöschel & Herrmann (1995), eqs. 1–5, with
// the misprints resolved as ../shared/SPEC.md §2 says. Inline so that the
// pair loop and the tests call the same code.
#include <cmath>

namespace shakebox {

struct ContactLaw {
  double stiffness_g_per_s2 = 3.0e6;  // Y
  double gamma_n_per_s = 100.0;       // γ_N
  double gamma_s_per_s = 1.0;         // γ_S
  double mu = 0.5;                    // μ
  bool clamp_normal = false;          // F_N >= 0
};

// One side of a pair: centre, velocity, spin (counter-clockwise), radius.
struct ContactBody {
  double x_cm, y_cm, vx_cm_per_s, vy_cm_per_s, omega_rad_per_s, radius_cm;
};

struct ContactForce {
  double fx_dyn = 0.0, fy_dyn = 0.0;      // force on i; j gets the negative
  double torque_i_dyn_cm = 0.0;           // τ_i = −R_i F_S
  double torque_j_dyn_cm = 0.0;           // τ_j = −R_j F_S (same sign: SPEC §2)
  double normal_dyn = 0.0;                // F_N
  double shear_dyn = 0.0;                 // F_S
  double overlap_cm = 0.0;                // ξ (0 when not in contact)
  double slip_cm_per_s = 0.0;             // v_t
  double normal_velocity_cm_per_s = 0.0;  // v_n = (v_i − v_j)·n, > 0 separating
};

// Force between i and j (contactForce below) for a pair already known to
// touch, d2 < (R_i + R_j)² (the pair loop has tested it), given their
// separation: dx, dy = r_i − r_j and d2 = dx² + dy², in cm and cm²; the
// positions in i and j are not read.
inline ContactForce contactForceTouching(const ContactLaw& law, const ContactBody& i,
                                         const ContactBody& j, double m_eff_g, double dx, double dy,
                                         double d2) {
  ContactForce f;
  if (d2 == 0.0) return f;  // coincident centres: no normal
  const double reach = i.radius_cm + j.radius_cm;
  const double d = std::sqrt(d2);
  const double nx = dx / d, ny = dy / d;  // n = (r_i − r_j)/d
  const double tx = -ny, ty = nx;         // t = rotation of n by +90°
  const double xi = reach - d;
  const double vx = i.vx_cm_per_s - j.vx_cm_per_s;
  const double vy = i.vy_cm_per_s - j.vy_cm_per_s;
  // Eq. 2 with the signed normal velocity so that damping opposes approach
  // and separation alike.
  const double vn = vx * nx + vy * ny;
  double fn = law.stiffness_g_per_s2 * xi - law.gamma_n_per_s * m_eff_g * vn;
  if (law.clamp_normal && fn < 0.0) fn = 0.0;
  // Slip of the contact point; counter-rotating equal disks roll without slip.
  const double vt =
      vx * tx + vy * ty - (i.radius_cm * i.omega_rad_per_s + j.radius_cm * j.omega_rad_per_s);
  // Eq. 3: viscous shear capped by Coulomb, always opposing the slip.
  const double viscous = law.gamma_s_per_s * m_eff_g * std::fabs(vt);
  const double cap = law.mu * std::fabs(fn);
  const double magnitude = viscous < cap ? viscous : cap;
  // The slip's sign copied onto the magnitude, not a branch (the sign is a
  // coin toss from one pair to the next) and not a product with a sign
  // factor (a longer chain of dependent instructions). At v_t = ±0 the
  // magnitude is 0 and F_S a zero of either sign, which adds nothing to any
  // sum.
  const double fs = -std::copysign(magnitude, vt);
  f.fx_dyn = fn * nx + fs * tx;
  f.fy_dyn = fn * ny + fs * ty;
  f.torque_i_dyn_cm = -i.radius_cm * fs;
  f.torque_j_dyn_cm = -j.radius_cm * fs;
  f.normal_dyn = fn;
  f.shear_dyn = fs;
  f.overlap_cm = xi;
  f.slip_cm_per_s = vt;
  f.normal_velocity_cm_per_s = vn;
  return f;
}

// Force between i and j; m_eff_g = m_i m_j / (m_i + m_j) (a wall of infinite
// mass gives m_i). Returns zeros when the disks do not touch.
inline ContactForce contactForce(const ContactLaw& law, const ContactBody& i, const ContactBody& j,
                                 double m_eff_g) {
  const double dx = i.x_cm - j.x_cm;
  const double dy = i.y_cm - j.y_cm;
  const double d2 = dx * dx + dy * dy;
  const double reach = i.radius_cm + j.radius_cm;
  if (d2 >= reach * reach) return ContactForce{};
  return contactForceTouching(law, i, j, m_eff_g, dx, dy, d2);
}

// Power the contact takes out of the pair's mechanical energy (elastic energy
// ½Yξ² included), split as the energy audit reports it: the normal part
// (Yξ − F_N)·v_n is γ_N m_eff v_n² unclamped, Yξ·v_n where the clamp cut F_N;
// the shear part −F_S·v_t is never negative.
inline double normalDissipation_erg_per_s(const ContactLaw& law, const ContactForce& f) {
  return (law.stiffness_g_per_s2 * f.overlap_cm - f.normal_dyn) * f.normal_velocity_cm_per_s;
}
inline double shearDissipation_erg_per_s(const ContactForce& f) {
  return -f.shear_dyn * f.slip_cm_per_s;
}

// Binary-collision contact time of the unclamped law, t_c = π/√(Y/m_eff − γ_N²/4)
// (../shared/VALIDATION.md); +inf for an overdamped pair.
inline double contactTime_s(const ContactLaw& law, double m_eff_g) {
  const double w2 = law.stiffness_g_per_s2 / m_eff_g - 0.25 * law.gamma_n_per_s * law.gamma_n_per_s;
  return w2 > 0.0 ? M_PI / std::sqrt(w2) : INFINITY;
}

}  // namespace shakebox
