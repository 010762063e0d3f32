#pragma once
// LAMMPS data files for `atom_style sphere` in two dimensions ("Atoms #
// sphere": id type diameter density x y z; "Velocities": id vx vy vz ωx ωy
// ωz). Atom ids are shakebox particle indices + 1; types are species + 1
// (1 grain, 2 intruder, 3 wall).
//
// LAMMPS 29 Sep 2021 (Debian 12) turns the density into a mass with the
// sphere's volume 4/3 π r³ even in 2d (AtomVecSphere::data_atom_post), so the
// density written is m / (4/3 π r³): the mass LAMMPS ends up with is
// shakebox's, whatever the mass rule; the deck prints the dynamic mass so
// that a LAMMPS which computes it otherwise shows at once.
#include <cstdint>
#include <string>
#include <vector>

namespace shakebox::lammps {

// Particles as both codes see them: box-frame positions, lab-frame velocities.
struct DataParticles {
  std::vector<std::int32_t> species;  // traj::Species values
  std::vector<double> radius_cm, mass_g, x_cm, y_cm, vx_cm_per_s, vy_cm_per_s, omega_rad_per_s;
  std::size_t size() const { return radius_cm.size(); }
};

inline constexpr int kAtomTypes = 3;
inline int atomType(std::int32_t species) {
  return species + 1;
}

// Writes `path`; `title` is the file's first line (one line). The box
// bounds enclose every particle with `margin_cm` to spare (the deck's
// boundaries shrink-wrap, the bounds only start it). Throws
// lammps::Error naming the path when it cannot be written.
void writeDataFile(const std::string& path, const DataParticles& particles,
                   const std::string& title, double margin_cm);

// The particles of a data file written as above (or by LAMMPS's
// write_data for atom_style sphere): species from the type, radius, mass
// from the density as LAMMPS computes it, position; velocities when the
// file has them (else 0). Ids must be 1..N. Throws lammps::Error naming the
// file and line.
DataParticles readDataFile(const std::string& path);

}  // namespace shakebox::lammps
