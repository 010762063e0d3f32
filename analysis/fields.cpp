#include "analysis/fields.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/error.h"
#include "analysis/load.h"
#include "analysis/strobe.h"
#include "analysis/summary.h"
#include "traj/layout.h"

namespace shakebox::analysis {

namespace {

constexpr std::size_t kNotMaterial = std::numeric_limits<std::size_t>::max();

bool isMaterial(std::int32_t species) {
  return species == static_cast<std::int32_t>(traj::Species::Grain) ||
         species == static_cast<std::int32_t>(traj::Species::Intruder);
}

void append(std::vector<double>& to, const Eigen::Vector2d& v) {
  to.insert(to.end(), {v(0), v(1)});
}
void append(std::vector<double>& to, const Eigen::Matrix2d& m) {
  to.insert(to.end(), {m(0, 0), m(0, 1), m(1, 0), m(1, 1)});
}
template <typename T>
std::vector<double> flatten(const std::vector<T>& cells) {
  std::vector<double> out;
  out.reserve(cells.size() * static_cast<std::size_t>(T::SizeAtCompileTime));
  for (const T& c : cells) append(out, c);
  return out;
}

}  // namespace

CgFrame loadCgFrame(const traj::Reader& reader, std::size_t frame, double box_offset_cm,
                    double box_velocity_cm_per_s) {
  const std::vector<double>& mass = reader.mass_g();
  if (mass.size() != reader.particleCount())
    throw MissingInput(reader.path() + ": no " + std::string(traj::path::kMass) +
                       " (the masses are needed for the density)");
  const std::vector<std::int32_t>& species = reader.species();
  const std::vector<double>& radius = reader.radius_cm();
  std::vector<double> position, velocity;
  reader.position_cm(frame, position);
  reader.velocity_cm_per_s(frame, velocity);
  CgFrame out;
  std::vector<std::size_t> material(species.size(), kNotMaterial);
  for (std::size_t id = 0; id < species.size(); ++id) {
    if (!isMaterial(species[id])) continue;
    material[id] = out.particles.size();
    out.particles.add(position[2 * id], position[2 * id + 1] - box_offset_cm, velocity[2 * id],
                      velocity[2 * id + 1] - box_velocity_cm_per_s, mass[id]);
  }
  if (!reader.hasContacts()) return out;
  out.has_contacts = true;
  traj::Contacts rows;
  reader.contacts(frame, rows);
  out.contacts.reserve(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto a = static_cast<std::size_t>(rows.pair[2 * k]);
    const auto b = static_cast<std::size_t>(rows.pair[2 * k + 1]);
    const Eigen::Vector2d branch(rows.branch_cm[2 * k], rows.branch_cm[2 * k + 1]);
    const double length = branch.norm();
    if (!(length > 0.0) || !std::isfinite(length))
      throw Error(reader.path() + ": frame " + std::to_string(frame) + ", contact " +
                  std::to_string(k) + " of particles " + std::to_string(a) + " and " +
                  std::to_string(b) + " has a zero or non-finite branch vector");
    const Eigen::Vector2d n = branch / length, t(-n(1), n(0));
    const Eigen::Vector2d f = rows.normal_dyn[k] * n + rows.shear_dyn[k] * t;  // on a
    const double overlap = rows.overlap_cm[k];
    auto add = [&](std::size_t i, std::uint32_t j, const Eigen::Vector2d& force,
                   const Eigen::Vector2d& b_cm) {
      out.contacts.push_back(
          {static_cast<std::uint32_t>(i), j, force(0), force(1), b_cm(0), b_cm(1)});
    };
    const bool a_material = material[a] != kNotMaterial, b_material = material[b] != kNotMaterial;
    if (a_material && b_material) {
      add(material[a], static_cast<std::uint32_t>(material[b]), f, branch);
    } else if (a_material) {
      // The wall is the boundary: the line ends at the contact point, the
      // middle of the overlap, R_a − ξ/2 from a's centre.
      add(material[a], kCgBoundary, f, n * (radius[a] - 0.5 * overlap));
      ++out.wall_contacts;
    } else if (b_material) {
      add(material[b], kCgBoundary, -f, -n * (radius[b] - 0.5 * overlap));
      ++out.wall_contacts;
    } else {
      throw Error(reader.path() + ": frame " + std::to_string(frame) + ", contact " +
                  std::to_string(k) + " joins two wall particles (" + std::to_string(a) + ", " +
                  std::to_string(b) + "), which never interact");
    }
  }
  return out;
}

ContinuumFields continuumFields(const traj::Reader& reader, const std::vector<std::size_t>& frames,
                                const FieldsOptions& o, std::vector<std::string>& warnings) {
  const CgKernel kernel(o.kernel, o.width_cm);
  if (!(std::isfinite(o.cell_cm) && o.cell_cm > 0.0))
    throw Error(format("--cell-cm %g: must be a finite number > 0", o.cell_cm));
  if (frames.empty()) throw MissingInput("no strobe frame in the window");
  const double width = reader.boxWidth_cm();
  if (!(std::isfinite(width) && width > 0.0))
    throw MissingInput(reader.path() + ": missing or invalid " + std::string(traj::path::kBox) +
                       "/edges (the box width is needed)");
  const DriveSamples drive = frameDrive(reader);
  std::vector<CgFrame> loaded;
  double top = 0.0;
  const std::vector<double>& radius = reader.radius_cm();
  const std::vector<std::int32_t>& species = reader.species();
  for (std::size_t f : frames) {
    loaded.push_back(
        loadCgFrame(reader, f, drive.box_offset_cm[f], drive.box_velocity_cm_per_s[f]));
    // The bed's top in this frame: the 99th percentile of the grains' tops
    // (the few flying far above it would stretch the grid for nothing).
    std::vector<double> tops;
    std::size_t k = 0;
    for (std::size_t id = 0; id < species.size(); ++id)
      if (isMaterial(species[id])) tops.push_back(loaded.back().particles.y_cm[k++] + radius[id]);
    if (tops.empty()) continue;
    std::sort(tops.begin(), tops.end());
    top =
        std::max(top, tops[static_cast<std::size_t>(0.99 * static_cast<double>(tops.size() - 1))]);
  }
  // The kernel's reach above it, so that the smoothed surface is whole.
  const double height = o.height_cm > 0.0
                            ? o.height_cm
                            : o.cell_cm * std::ceil((top + kernel.cutoff_cm()) / o.cell_cm - 1e-9);
  const CgGrid grid = makeGrid(0.0, width, 0.0, height, o.cell_cm);

  ContinuumFields out;
  out.kernel = kernelShapeName(o.kernel);
  out.width_cm = kernel.width_cm();
  out.cutoff_cm = kernel.cutoff_cm();
  out.cell_cm = o.cell_cm;
  out.min_density_fraction = o.min_density_fraction;
  for (std::size_t i = 0; i < grid.nx; ++i) out.x_cm.push_back(grid.x_cm(i));
  for (std::size_t j = 0; j < grid.ny; ++j) out.y_cm.push_back(grid.y_cm(j));
  out.has_contacts = loaded.front().has_contacts;
  if (!out.has_contacts)
    warnings.push_back("fields: no " + std::string(traj::path::kContacts) +
                       " in the file (run with output.contacts = true): the contact stress and "
                       "the fabric are not computed, the stress is its kinetic part alone");
  for (std::size_t k = 0; k < loaded.front().particles.size(); ++k)
    out.material_mass_g += loaded.front().particles.mass_g[k];

  CgSums total(grid);
  for (std::size_t k = 0; k < loaded.size(); ++k) {
    const CgFrame& f = loaded[k];
    const CgSums one = coarseGrain(f.particles, f.contacts, grid, kernel);
    total += one;
    out.frame.push_back(static_cast<std::int64_t>(frames[k]));
    out.frame_time_s.push_back(reader.frameTime_s()[frames[k]]);
    out.mean_contacts += static_cast<double>(f.contacts.size());
    out.mean_wall_contacts += static_cast<double>(f.wall_contacts);
    if (!o.per_frame) continue;
    const CgFields fields = deriveFields(one, o.min_density_fraction);
    out.frame_density_g_per_cm2.insert(out.frame_density_g_per_cm2.end(),
                                       fields.density_g_per_cm2.begin(),
                                       fields.density_g_per_cm2.end());
    for (const auto& v : fields.velocity_cm_per_s) append(out.frame_velocity_cm_per_s, v);
    for (const auto& m : fields.contact_stress_dyn_per_cm)
      append(out.frame_contact_stress_dyn_per_cm, m);
  }
  const double count = static_cast<double>(loaded.size());
  out.mean_contacts /= count;
  out.mean_wall_contacts /= count;

  const CgFields avg = deriveFields(total, o.min_density_fraction);
  out.density_g_per_cm2 = avg.density_g_per_cm2;
  for (double rho : avg.density_g_per_cm2) out.mass_in_grid_g += rho * grid.cell_cm * grid.cell_cm;
  out.velocity_cm_per_s = flatten(avg.velocity_cm_per_s);
  out.temperature_cm2_per_s2 = avg.temperature_cm2_per_s2;
  out.kinetic_stress_dyn_per_cm = flatten(avg.kinetic_stress_dyn_per_cm);
  out.contact_stress_dyn_per_cm = flatten(avg.contact_stress_dyn_per_cm);
  out.stress_dyn_per_cm = flatten(avg.stress_dyn_per_cm);
  out.pressure_dyn_per_cm = avg.pressure_dyn_per_cm;
  out.shear_stress_dyn_per_cm = avg.shear_stress_dyn_per_cm;
  out.principal_stress_dyn_per_cm = flatten(avg.principal_stress_dyn_per_cm);
  out.principal_angle_rad = avg.principal_angle_rad;
  out.fabric = flatten(avg.fabric);
  out.fabric_anisotropy = avg.fabric_anisotropy;
  out.contact_density_per_cm2 = avg.contact_density_per_cm2;
  out.mask = avg.mask;
  return out;
}

}  // namespace shakebox::analysis
