#include "core/checkpoint.h"

#include <algorithm>
#include <limits>

#include "traj/record.h"

namespace shakebox {

namespace {

// 3: the last step's contact forces; 4: the memory order; 5: checksums
// (traj::Record) and the trajectory's file name.
constexpr std::int64_t kFormat = 5;

std::vector<std::int64_t> widen(const std::vector<std::uint32_t>& v) {
  return {v.begin(), v.end()};
}
std::vector<std::int64_t> widen(const std::vector<std::int32_t>& v) {
  return {v.begin(), v.end()};
}

template <typename T>
std::vector<T> narrow(const std::vector<std::int64_t>& v, const std::string& source,
                      const char* name) {
  std::vector<T> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
        v[i] > static_cast<std::int64_t>(std::numeric_limits<T>::max()))
      throw traj::Error(source + ": entry " + name + " holds an out-of-range value");
    out[i] = static_cast<T>(v[i]);
  }
  return out;
}

void putGear(traj::Record& r, const char* name, const std::array<std::vector<double>, 6>& g) {
  for (int k = 0; k < 6; ++k) r.put(std::string(name) + std::to_string(k), g[k]);
}
void getGear(const traj::Record& r, const char* name, std::array<std::vector<double>, 6>& g) {
  for (int k = 0; k < 6; ++k) g[k] = r.doubles(std::string(name) + std::to_string(k));
}

}  // namespace

std::string checkpointPath(const std::string& trajectory_path) {
  return trajectory_path + ".checkpoint";
}

void saveCheckpoint(const std::string& path, const Checkpoint& c) {
  traj::Record r;
  r.putInt("format", kFormat);
  r.put("config", c.config_toml);
  r.put("trajectory", c.trajectory_name);
  r.putInt("engine_revision", c.engine_revision);

  const System& s = c.system;
  r.putInt("system_dynamic", static_cast<std::int64_t>(s.dynamic));
  r.put("system_radius", s.radius_cm);
  r.put("system_mass", s.mass_g);
  r.put("system_inv_mass", s.inv_mass_per_g);
  r.put("system_inv_inertia", s.inv_inertia_per_g_cm2);
  r.put("system_species", widen(s.species));
  r.put("system_x", s.x_cm);
  r.put("system_y", s.y_cm);
  r.put("system_vx", s.vx_cm_per_s);
  r.put("system_vy", s.vy_cm_per_s);
  r.put("system_angle", s.angle_rad);
  r.put("system_omega", s.omega_rad_per_s);
  r.putInt("container_present", s.container.present);
  r.put("container",
        std::vector<double>{s.container.width_cm, s.container.wall_height_cm, s.container.x_min_cm,
                            s.container.x_max_cm, s.container.y_min_cm});
  // Only where set: a checkpoint with side walls keeps the bytes it had.
  if (s.container.periodic) r.putInt("container_periodic", 1);

  const SimulationState& m = c.simulation;
  r.putInt("step", m.step);
  r.put("drive", std::vector<double>{m.drive.amplitude_cm, m.drive.frequency_hz, m.drive.ramp_to_hz,
                                     m.drive.ramp_s});
  r.putInt("drive_ramp_back", m.drive.ramp_back);
  r.put("drag_per_s", m.drag_per_s);
  putGear(r, "gear_x", m.gear_x);
  putGear(r, "gear_y", m.gear_y);
  putGear(r, "gear_angle", m.gear_angle);
  putGear(r, "corrected", m.corrected);
  r.put("force_x", m.force_x);
  r.put("force_y", m.force_y);
  r.put("pairs_x_at_build", m.neighbors.x_at_build);
  r.put("pairs_y_at_build", m.neighbors.y_at_build);
  r.put("pairs_first", widen(m.neighbors.first));
  r.put("pairs_second", widen(m.neighbors.second));
  r.putInt("pairs_builds", static_cast<std::int64_t>(m.neighbors.builds));
  r.put("id_of_place", widen(m.id_of_place));
  r.put("audit", std::vector<double>{m.audit.wall_work_erg, m.audit.dissipated_normal_erg,
                                     m.audit.dissipated_shear_erg, m.audit.dissipated_drag_erg});
  r.put("audit_last_power", std::vector<double>(m.last_power.begin(), m.last_power.end()));
  r.putInt("audit_have_last_power", m.have_last_power);

  const RunLoopState& l = c.loop;
  r.put("loop", std::vector<std::int64_t>{l.frames_next, l.track_next, l.frames_written,
                                          l.track_written, l.total_steps, l.settle_steps, l.settled,
                                          l.complete, l.last_frame_crc});
  r.put("loop_values", std::vector<double>{l.settle_s, l.settle_ke_per_grain_erg,
                                           l.max_overlap_ratio, l.energy_at_start_erg});
  if (c.have_contacts) {
    std::vector<std::int64_t> ids;
    std::vector<double> values;
    for (const PairContact& p : c.contacts) {
      ids.insert(ids.end(), {p.id_i, p.id_j});
      values.insert(values.end(),
                    {p.normal_dyn, p.shear_dyn, p.branch_x_cm, p.branch_y_cm, p.overlap_cm});
    }
    r.put("contacts_ids", std::move(ids));
    r.put("contacts_values", std::move(values));
  }
  traj::saveRecord(path, r);
}

Checkpoint loadCheckpoint(const std::string& path) {
  const traj::Record r = traj::loadRecord(path);
  if (!r.has("format") || r.integer("format") != kFormat)
    throw traj::Error(path + ": not a shakebox checkpoint (or one of another format version)");
  Checkpoint c;
  c.config_toml = r.text("config");
  c.trajectory_name = r.text("trajectory");
  if (c.trajectory_name.empty() || c.trajectory_name.find('/') != std::string::npos)
    throw traj::Error(path + ": entry trajectory is not a file name");
  c.engine_revision = r.integer("engine_revision");

  System& s = c.system;
  s.radius_cm = r.doubles("system_radius");
  const std::size_t n = s.radius_cm.size();
  const std::int64_t dynamic = r.integer("system_dynamic");
  if (dynamic < 0 || static_cast<std::size_t>(dynamic) > n)
    throw traj::Error(path + ": entry system_dynamic is out of range");
  s.dynamic = static_cast<std::size_t>(dynamic);
  s.mass_g = r.doubles("system_mass");
  s.inv_mass_per_g = r.doubles("system_inv_mass");
  s.inv_inertia_per_g_cm2 = r.doubles("system_inv_inertia");
  s.species = narrow<std::int32_t>(r.ints("system_species"), path, "system_species");
  s.x_cm = r.doubles("system_x");
  s.y_cm = r.doubles("system_y");
  s.vx_cm_per_s = r.doubles("system_vx");
  s.vy_cm_per_s = r.doubles("system_vy");
  s.angle_rad = r.doubles("system_angle");
  s.omega_rad_per_s = r.doubles("system_omega");
  for (const auto* v : {&s.mass_g, &s.inv_mass_per_g, &s.inv_inertia_per_g_cm2, &s.x_cm, &s.y_cm,
                        &s.vx_cm_per_s, &s.vy_cm_per_s, &s.angle_rad, &s.omega_rad_per_s})
    if (v->size() != n) throw traj::Error(path + ": particle arrays of different lengths");
  if (s.species.size() != n) throw traj::Error(path + ": particle arrays of different lengths");
  s.container.present = r.integer("container_present") != 0;
  const auto& box = r.doubles("container");
  if (box.size() != 5) throw traj::Error(path + ": entry container has the wrong length");
  s.container.width_cm = box[0];
  s.container.wall_height_cm = box[1];
  s.container.x_min_cm = box[2];
  s.container.x_max_cm = box[3];
  s.container.y_min_cm = box[4];
  s.container.periodic = r.has("container_periodic") && r.integer("container_periodic") != 0;

  SimulationState& m = c.simulation;
  m.step = r.integer("step");
  const auto& drive = r.doubles("drive");
  if (drive.size() != 4) throw traj::Error(path + ": entry drive has the wrong length");
  m.drive = DriveSpec{drive[0], drive[1], drive[2], drive[3], r.integer("drive_ramp_back") != 0};
  m.drag_per_s = r.scalar("drag_per_s");
  getGear(r, "gear_x", m.gear_x);
  getGear(r, "gear_y", m.gear_y);
  getGear(r, "gear_angle", m.gear_angle);
  getGear(r, "corrected", m.corrected);
  m.force_x = r.doubles("force_x");
  m.force_y = r.doubles("force_y");
  if (m.force_x.size() != n || m.force_y.size() != n)
    throw traj::Error(path + ": entries force_x/force_y have the wrong length");
  m.neighbors.x_at_build = r.doubles("pairs_x_at_build");
  m.neighbors.y_at_build = r.doubles("pairs_y_at_build");
  m.neighbors.first = narrow<std::uint32_t>(r.ints("pairs_first"), path, "pairs_first");
  m.neighbors.second = narrow<std::uint32_t>(r.ints("pairs_second"), path, "pairs_second");
  m.neighbors.builds = static_cast<std::size_t>(r.integer("pairs_builds"));
  m.id_of_place = narrow<std::uint32_t>(r.ints("id_of_place"), path, "id_of_place");
  if (m.id_of_place.size() != n)
    throw traj::Error(path + ": entry id_of_place has the wrong length");
  const auto& audit = r.doubles("audit");
  const auto& power = r.doubles("audit_last_power");
  if (audit.size() != 4 || power.size() != 4)
    throw traj::Error(path + ": entry audit has the wrong length");
  m.audit = EnergyAudit{audit[0], audit[1], audit[2], audit[3]};
  std::copy(power.begin(), power.end(), m.last_power.begin());
  m.have_last_power = r.integer("audit_have_last_power") != 0;

  const auto& loop = r.ints("loop");
  const auto& values = r.doubles("loop_values");
  if (loop.size() != 9 || values.size() != 4)
    throw traj::Error(path + ": entry loop has the wrong length");
  RunLoopState& l = c.loop;
  l.frames_next = loop[0];
  l.track_next = loop[1];
  l.frames_written = loop[2];
  l.track_written = loop[3];
  l.total_steps = loop[4];
  l.settle_steps = loop[5];
  l.settled = loop[6] != 0;
  l.complete = loop[7] != 0;
  l.last_frame_crc = loop[8];
  l.settle_s = values[0];
  l.settle_ke_per_grain_erg = values[1];
  l.max_overlap_ratio = values[2];
  l.energy_at_start_erg = values[3];
  c.have_contacts = r.has("contacts_ids");
  if (c.have_contacts) {
    const auto ids = narrow<std::uint32_t>(r.ints("contacts_ids"), path, "contacts_ids");
    const auto& v = r.doubles("contacts_values");
    const std::size_t pairs = ids.size() / 2;
    if (ids.size() != 2 * pairs || v.size() != 5 * pairs)
      throw traj::Error(path + ": entries contacts_ids/contacts_values have the wrong length");
    for (std::size_t k = 0; k < pairs; ++k) {
      if (ids[2 * k] >= n || ids[2 * k + 1] >= n)
        throw traj::Error(path + ": entry contacts_ids names a particle out of range");
      c.contacts.push_back({ids[2 * k], ids[2 * k + 1], v[5 * k], v[5 * k + 1], v[5 * k + 2],
                            v[5 * k + 3], v[5 * k + 4]});
    }
  }
  return c;
}

}  // namespace shakebox
