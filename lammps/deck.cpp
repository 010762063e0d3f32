#include "lammps/deck.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace shakebox::lammps {

namespace {

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// Drag of the settling stage, as core/run.cpp's: −20 m v.
constexpr double kSettleDrag_per_s = 20.0;

void header(std::ostringstream& o, const Config& c, const DeckFacts& f) {
  o << "# " << f.title << "\n"
    << "# The model of shakebox (SPEC §1-4) in LAMMPS, as docs/interop.md (\"LAMMPS\") explains:\n"
    << "#   lmp -in in.lammps            (in this folder; mpirun -np N lmp -in in.lammps on N "
       "ranks)\n"
    << "# Units cgs (cm, g, s, dyn). Atom types: 1 grain, 2 intruder, 3 wall. Writes "
    << f.dump_file << ":\n"
    << "# every strobe frame (drive phase 0 mod 2 pi, the steps of " << f.strobe_steps_file
    << "),\n"
    << "# id type radius mass x y vx vy omegaz, lab frame; shakebox analyze reads it with the\n"
    << "# config.toml beside it.\n\n";
  o << "units           cgs\n"
    << "dimension       2\n"
    << "# Shrink-wrapped: no grain thrown up is ever lost.\n"
    << "boundary        s s p\n"
    << "atom_style      sphere\n"
    << "atom_modify     map array\n"
    << "comm_modify     vel yes\n"
    << "read_data       " << f.data_file << "\n\n"
    << "group           grains   type 1\n"
    << "group           intruder type 2\n"
    << "group           mobile   type 1 2\n"
    << "group           walls    type 3\n\n";
  (void)c;
}

void law(std::ostringstream& o, const Config& c) {
  const ContactConfig& k = c.contact;
  o << "# F_N = Y xi - gamma_N m_eff (v.n)"
    << (k.clamp_normal ? ", clamped at 0 (limit_damping: contact.clamp_normal = true)"
                       : " (no clamp: contact.clamp_normal = false)")
    << ";\n"
    << "# F_S = -min(gamma_S m_eff |v_t|, mu |F_N|) along the slip, no tangential spring\n"
    << "# (gran/hooke keeps no shear history; Kt NULL); dampflag 1 keeps gamma_S.\n"
    << "#                          Y (g/s2)  Kt   gamma_N (1/s)  gamma_S (1/s)  mu  dampflag\n"
    << "pair_style      gran/hooke " << num(k.stiffness_g_per_s2) << " NULL "
    << num(k.gamma_n_per_s) << " " << num(k.gamma_s_per_s) << " " << num(k.mu) << " 1"
    << (k.clamp_normal ? " limit_damping" : "") << "\n"
    << "pair_coeff      * *\n";
  if (c.box.wall_mass == WallMass::Infinite)
    o << "# box.wall_mass = \"infinite\": m_eff of a grain-wall pair is the grain's mass\n"
      << "# (gran/hooke takes a frozen particle's partner mass; fix move still moves them).\n"
      << "fix             frozen walls freeze\n";
  else
    o << "# box.wall_mass = \"particle\": m_eff uses the wall particle's own mass.\n";
  o << "neighbor        0.4 bin\n"
    << "neigh_modify    delay 0 every 1 check yes exclude type 3 3\n"
    << "timestep        " << num(c.run.dt_s) << "\n\n"
    << "# Disks: I = m R^2/2 (the disc option).\n"
    << "fix             integrate mobile nve/sphere disc\n";
  if (c.gravity.g_cm_per_s2 > 0.0)
    o << "fix             gravity mobile gravity " << num(c.gravity.g_cm_per_s2)
      << " vector 0 -1 0\n";
  o << "fix             plane all enforce2d\n\n";
}

void checks(std::ostringstream& o, const DeckFacts& f) {
  o << "# The masses are shakebox's (data.lammps gives m / (4/3 pi r^3) as the density, which\n"
    << "# LAMMPS 29 Sep 2021 turns back into m): stop when this LAMMPS computes them otherwise.\n"
    << "variable        m_dyn equal mass(mobile)\n"
    << "print           \"shakebox-export: $(count(grains)) grains, $(count(intruder)) intruder, "
       "$(count(walls)) wall particles, dynamic mass $(v_m_dyn:%.17g) g (shakebox "
    << num(f.dynamic_mass_g) << " g)\"\n";
  if (f.dynamic > 0)
    o << "if              \"$(abs(v_m_dyn-" << num(f.dynamic_mass_g) << ")) > "
      << num(1e-9 * f.dynamic_mass_g)
      << "\" then \"print 'shakebox-export: ERROR: LAMMPS computed other masses from "
         "data.lammps than shakebox'\" \"quit 3\"\n";
  o << "\n";
}

void energies(std::ostringstream& o) {
  o << "# Mean kinetic energy per dynamic particle (translational + rotational, disks).\n"
    << "variable        ke_t atom 0.5*mass*(vx*vx+vy*vy)\n"
    << "compute         rw   all property/atom radius omegaz\n"
    << "variable        ke_r atom 0.25*mass*c_rw[1]*c_rw[1]*c_rw[2]*c_rw[2]\n"
    << "compute         ke_t mobile reduce sum v_ke_t\n"
    << "compute         ke_r mobile reduce sum v_ke_r\n"
    << "variable        ke_p equal (c_ke_t+c_ke_r)/count(mobile)\n"
    << "thermo_style    custom step time v_ke_p\n"
    << "thermo_modify   norm no\n\n";
}

// fix langevin at T = 0 is a pure drag: -m v / damp on the velocity and,
// with omega yes, -(10/3) (2/5) m R^2 omega / damp on the spin (29 Sep 2021;
// the 10/3 rescales its sphere to a correct rotational diffusion). A disk
// (I = m R^2 / 2) then slows its spin at (8/3) / damp: damp 2/15 s gives
// shakebox's 20/s, and a second drag of damp 2/25 s on the velocity alone
// makes the translational rate 7.5 + 12.5 = 20/s.
constexpr double kSpinDragDamp_s = 8.0 / 3.0 / kSettleDrag_per_s;
constexpr double kRestDragDamp_s = 1.0 / (kSettleDrag_per_s - 1.0 / kSpinDragDamp_s);

void settle(std::ostringstream& o, const Config& c) {
  const auto steps = static_cast<long long>(std::llround(c.run.settle_s / c.run.dt_s));
  const auto check = std::max<long long>(1, std::llround(0.05 / c.run.dt_s));
  o << "# --- settling (run.settle_s = " << num(c.run.settle_s)
    << " s), box at rest, as shakebox:\n"
    << "# under a drag -" << num(kSettleDrag_per_s) << " m v and -" << num(kSettleDrag_per_s)
    << " I omega until the mean kinetic energy per dynamic\n"
    << "# particle is below run.settle_ke_per_grain_erg (checked every 0.05 s), then under the\n"
    << "# law alone until it is below again; " << steps << " steps at most in all.\n"
    << "# The drags are two fix langevin at T = 0: the first, with omega, drags the spins of\n"
    << "# disks at (8/3)/damp (its sphere inertia 2/5 m R^2 times 10/3, on I = m R^2/2) and the\n"
    << "# velocities at 1/damp; the second drags the velocities by the rest of the rate.\n"
    << "velocity        walls set 0.0 0.0 0.0 units box\n"
    << "thermo          " << check << "\n"
    << "fix             drag_spin mobile langevin 0.0 0.0 " << num(kSpinDragDamp_s)
    << " 4928459 omega yes\n"
    << "fix             drag_rest mobile langevin 0.0 0.0 " << num(kRestDragDamp_s) << " 4928460\n"
    << "fix             rest all halt " << check << " v_ke_p < "
    << num(c.run.settle_ke_per_grain_erg) << " error continue\n"
    << "run             " << steps << " upto\n"
    << "variable        drag_off_step equal $(step)\n"
    << "unfix           drag_spin\n"
    << "unfix           drag_rest\n"
    << "run             " << steps << " upto\n"
    << "unfix           rest\n"
    << "print           \"shakebox-export: settling: drag off at step ${drag_off_step}, stopped at "
       "step $(step) of "
    << steps << ", KE per dynamic particle $(v_ke_p) erg (rest below "
    << num(c.run.settle_ke_per_grain_erg) << ")\"\n\n";
}

// Cycles of the drive since shaking began, v_cycles, and its frequency
// v_freq (Hz), at t = step dt: the phase shakebox integrates analytically
// (core/drive.cpp), ramp and ramp back included.
void drive(std::ostringstream& o, const Config& c) {
  const BoxConfig& b = c.box;
  o << "variable        t equal step*" << num(c.run.dt_s) << "\n";
  if (b.ramp_s <= 0.0) {
    o << "variable        cycles equal " << num(b.frequency_hz) << "*v_t\n"
      << "variable        freq equal " << num(b.frequency_hz) << "\n";
    return;
  }
  const double rate = (b.ramp_to_hz - b.frequency_hz) / b.ramp_s;
  const std::string T = num(b.ramp_s), f0 = num(b.frequency_hz), f1 = num(b.ramp_to_hz),
                    r = num(rate);
  o << "# Ramp: f = " << f0 << " Hz + (" << r << " Hz/s) t over " << T << " s"
    << (b.ramp_back ? ", then back over as long, then constant" : ", then constant") << ".\n"
    << "variable        t1 equal v_t*(v_t<" << T << ")+" << T << "*(v_t>=" << T << ")\n";
  if (!b.ramp_back) {
    o << "variable        cycles equal " << f0 << "*v_t1+0.5*" << r << "*v_t1*v_t1+" << f1
      << "*(v_t-v_t1)\n"
      << "variable        freq equal " << f0 << "+" << r << "*v_t1\n";
    return;
  }
  const std::string T2 = num(2.0 * b.ramp_s);
  o << "variable        u equal v_t-" << T << "\n"
    << "variable        t2 equal (v_u>0)*(v_u*(v_u<" << T << ")+" << T << "*(v_u>=" << T << "))\n"
    << "variable        t3 equal (v_t>" << T2 << ")*(v_t-" << T2 << ")\n"
    << "variable        cycles equal " << f0 << "*v_t1+0.5*" << r << "*v_t1*v_t1+" << f1
    << "*v_t2-0.5*" << r << "*v_t2*v_t2+" << f0 << "*v_t3\n"
    << "variable        freq equal " << f0 << "+" << r << "*v_t1-" << r << "*v_t2\n";
}

void shake(std::ostringstream& o, const Config& c, const DeckFacts& f) {
  o << "# --- shaking: t from 0 at step 0, y_box = A sin(2 pi cycles(t)), the walls with the\n"
    << "# box's velocity (fix move sets both every step).\n"
    << "reset_timestep  0\n";
  drive(o, c);
  const bool moves = f.walls && c.box.amplitude_cm > 0.0;
  if (moves) {
    const std::string A = num(c.box.amplitude_cm);
    o << "variable        zero equal 0.0\n"
      << "variable        dy equal " << A << "*sin(2.0*PI*v_cycles)\n"
      << "variable        vy equal " << A << "*cos(2.0*PI*v_cycles)*2.0*PI*v_freq\n"
      << "velocity        walls set 0.0 0.0 0.0 units box\n"
      << "fix             box walls move variable v_zero v_dy NULL v_zero v_vy NULL\n";
  } else {
    o << "velocity        walls set 0.0 0.0 0.0 units box\n";
  }
  o << "# The strobe frames: step 0, then the steps listed (as shakebox writes its frames: the\n"
    << "# first step at or after each phase 2 pi k; the last line lies beyond the run).\n"
    << "variable        strobe_file file " << f.strobe_steps_file << "\n"
    << "variable        next_strobe equal next(strobe_file)\n"
    << "dump            strobe all custom 1 " << f.dump_file
    << " id type radius mass x y vx vy omegaz\n"
    << "dump_modify     strobe every v_next_strobe first yes sort id format float %.17g\n"
    << "thermo          " << std::max<long long>(1, std::llround(1.0 / c.run.dt_s)) << "\n"
    << "run             " << f.shake_steps << "\n"
    << "print           \"shakebox-export: shook " << num(c.run.duration_s) << " s in "
    << f.shake_steps << " steps\"\n";
}

}  // namespace

std::string inputDeck(const Config& c, const DeckFacts& f) {
  std::ostringstream o;
  header(o, c, f);
  law(o, c);
  checks(o, f);
  energies(o);
  if (f.settles) settle(o, c);
  shake(o, c, f);
  return o.str();
}

}  // namespace shakebox::lammps
