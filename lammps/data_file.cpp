#include "lammps/data_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "lammps/error.h"

namespace shakebox::lammps {

namespace {

constexpr double kSphereVolumeFactor = 4.0 / 3.0 * M_PI;

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace

void writeDataFile(const std::string& path, const DataParticles& p, const std::string& title,
                   double margin_cm) {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i) {
    xlo = std::min(xlo, p.x_cm[i] - p.radius_cm[i]);
    xhi = std::max(xhi, p.x_cm[i] + p.radius_cm[i]);
    ylo = std::min(ylo, p.y_cm[i] - p.radius_cm[i]);
    yhi = std::max(yhi, p.y_cm[i] + p.radius_cm[i]);
  }
  if (p.size() == 0) xlo = ylo = -1.0, xhi = yhi = 1.0;
  std::ofstream out(path);
  if (!out) throw Error(path + ": cannot write the LAMMPS data file (is the folder writable?)");
  out << title << "\n\n"
      << p.size() << " atoms\n"
      << kAtomTypes << " atom types\n\n"
      << number(xlo - margin_cm) << " " << number(xhi + margin_cm) << " xlo xhi\n"
      << number(ylo - margin_cm) << " " << number(yhi + margin_cm) << " ylo yhi\n"
      << "-0.5 0.5 zlo zhi\n\n"
      << "Atoms # sphere\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius_cm[i];
    out << i + 1 << " " << atomType(p.species[i]) << " " << number(2.0 * r) << " "
        << number(p.mass_g[i] / (kSphereVolumeFactor * r * r * r)) << " " << number(p.x_cm[i])
        << " " << number(p.y_cm[i]) << " 0\n";
  }
  out << "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    out << i + 1 << " " << number(p.vx_cm_per_s[i]) << " " << number(p.vy_cm_per_s[i]) << " 0 0 0 "
        << number(p.omega_rad_per_s[i]) << "\n";
  out.flush();
  if (!out) throw Error(path + ": cannot write the LAMMPS data file (disk full?)");
}

namespace {

// The section keyword of a line ("Atoms", "Velocities", ...), or "".
std::string sectionOf(const std::string& line) {
  std::istringstream in(line);
  std::string word;
  in >> word;
  if (word.empty() || !std::isupper(static_cast<unsigned char>(word[0]))) return {};
  return word;
}

std::string stripComment(const std::string& line) {
  return line.substr(0, line.find('#'));
}

}  // namespace

DataParticles readDataFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the LAMMPS data file");
  DataParticles p;
  std::string line;
  std::getline(in, line);  // the title
  long atoms = -1;
  std::string section;
  std::size_t line_no = 1;
  std::vector<bool> seen, seen_velocity;
  auto fail = [&](const std::string& what) {
    throw Error(path + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    const std::string text = stripComment(line);
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string keyword = sectionOf(text);
    if (!keyword.empty()) {
      section = keyword;
      if (section == "Atoms" && line.find("sphere") == std::string::npos &&
          line.find('#') != std::string::npos)
        fail("the Atoms section is not of atom_style sphere (\"" + line + "\")");
      if ((section == "Atoms" || section == "Velocities") && atoms < 0)
        fail("the " + section + " section comes before the atom count");
      continue;
    }
    std::istringstream row(text);
    if (section.empty()) {
      long n = 0;
      std::string word;
      if (row >> n >> word && word == "atoms") {
        if (n < 0 || n > (1L << 28)) fail("implausible atom count " + std::to_string(n));
        atoms = n;
        p.species.assign(n, 0);
        for (auto* v : {&p.radius_cm, &p.mass_g, &p.x_cm, &p.y_cm, &p.vx_cm_per_s, &p.vy_cm_per_s,
                        &p.omega_rad_per_s})
          v->assign(n, 0.0);
        seen.assign(n, false);
        seen_velocity.assign(n, false);
      }
      continue;
    }
    if (section != "Atoms" && section != "Velocities") continue;  // Masses, coefficients ...
    long id = 0;
    if (!(row >> id) || id < 1 || id > atoms)
      fail("atom id out of 1.." + std::to_string(atoms) + ": \"" + line + "\"");
    const auto i = static_cast<std::size_t>(id - 1);
    if (section == "Atoms") {
      int type = 0;
      double diameter = 0, density = 0, x = 0, y = 0;
      if (!(row >> type >> diameter >> density >> x >> y))
        fail("expected \"id type diameter density x y z\": \"" + line + "\"");
      if (type < 1 || type > kAtomTypes)
        fail("atom type " + std::to_string(type) + ": shakebox knows types 1 (grain), 2 " +
             "(intruder) and 3 (wall)");
      if (!(diameter > 0) || !(density > 0)) fail("diameter and density must be > 0");
      if (seen[i]) fail("atom " + std::to_string(id) + " appears twice");
      seen[i] = true;
      const double r = 0.5 * diameter;
      p.species[i] = type - 1;
      p.radius_cm[i] = r;
      p.mass_g[i] = density * kSphereVolumeFactor * r * r * r;
      p.x_cm[i] = x;
      p.y_cm[i] = y;
    } else if (section == "Velocities") {
      double vx = 0, vy = 0, vz = 0, wx = 0, wy = 0, wz = 0;
      if (!(row >> vx >> vy >> vz >> wx >> wy >> wz))
        fail("expected \"id vx vy vz wx wy wz\": \"" + line + "\"");
      seen_velocity[i] = true;
      p.vx_cm_per_s[i] = vx;
      p.vy_cm_per_s[i] = vy;
      p.omega_rad_per_s[i] = wz;
    }
  }
  if (atoms < 0) throw Error(path + ": no \"N atoms\" line: not a LAMMPS data file");
  const auto missing = std::find(seen.begin(), seen.end(), false);
  if (missing != seen.end())
    throw Error(path + ": atom " + std::to_string(missing - seen.begin() + 1) +
                " is missing from the Atoms section");
  return p;
}

}  // namespace shakebox::lammps
