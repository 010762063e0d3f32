#include "analysis/descriptions.h"

#include <map>
#include <vector>

#include "analysis/h5.h"

namespace shakebox::analysis {

namespace {

// The definitions behind each: analysis/README.md and docs/fields.md.
const std::map<std::string, std::string>& table() {
  static const std::map<std::string, std::string> t{
      {"/source_config_toml", "config of the analysed run, TOML"},
      {"/velocity_field/x_edges_cm", "cell edges in x, box frame"},
      {"/velocity_field/y_edges_cm", "cell edges in y, box frame (0 = floor line)"},
      {"/velocity_field/vx_cm_per_s", "period-averaged grain velocity, x (0 where masked)"},
      {"/velocity_field/vy_cm_per_s", "period-averaged grain velocity, y (0 where masked)"},
      {"/velocity_field/speed_cm_per_s", "speed of the cell's mean velocity (0 where masked)"},
      {"/velocity_field/mean_abs_speed_cm_per_s",
       "mean of the samples' speeds in the cell (0 where masked)"},
      {"/velocity_field/vorticity_per_s",
       "vorticity of the mean velocity, central differences (0 where masked)"},
      {"/velocity_field/count", "samples (one per grain and period) in the cell"},
      {"/velocity_field/mask", "1: fewer samples than min_count, values there are 0"},
      {"/velocity_field/vorticity_mask", "1: the cell or a neighbour is masked"},
      {"/flux/height_cm", "heights D of the counting lines, box frame"},
      {"/flux/j_centre_count", "net upward crossings of the line in the central band"},
      {"/flux/j_walls_count", "net upward crossings of the line in the wall bands"},
      {"/flux/j_centre_particles_per_period", "j_centre_count per period"},
      {"/flux/j_walls_particles_per_period", "j_walls_count per period"},
      {"/flux/phi_particles_per_period", "convective flux Phi(D) = (j_centre - j_walls) / periods"},
      {"/flux/phi_stderr_particles_per_period", "standard error of Phi over equal blocks"},
      {"/intruder/time_s", "time of each intruder sample"},
      {"/intruder/height_cm", "intruder height, box frame"},
      {"/intruder/x_cm", "intruder x, box frame"},
      {"/intruder/top_autocorrelation_lag_s", "lags of the top phase's height autocorrelation"},
      {"/intruder/top_autocorrelation", "autocorrelation of the height in the top phase"},
      {"/force_ring/time_s", "time of each frame of the window"},
      {"/force_ring/mean_force_dyn", "mean |F| of the grains in the ring around the intruder"},
      {"/ramp/time_s", "start of each period of the run"},
      {"/ramp/frequency_hz", "drive frequency of the period (mean of its two strobe frames)"},
      {"/ramp/flux_particles", "convective flux through the plane in the period"},
      {"/ramp/branch", "sign of the frequency's change: +1 rising, -1 falling"},
      {"/fields/x_cm", "cell centres in x, box frame"},
      {"/fields/y_cm", "cell centres in y, box frame"},
      {"/fields/frame", "trajectory frames averaged over"},
      {"/fields/frame_time_s", "time of each frame averaged over"},
      {"/fields/density", "coarse-grained mass density"},
      {"/fields/velocity", "coarse-grained velocity (momentum / density)"},
      {"/fields/temperature",
       "granular temperature, mass-weighted <|v - V|^2> (tr kinetic stress / density)"},
      {"/fields/kinetic_stress", "kinetic (streaming) stress tensor"},
      {"/fields/stress", "total stress tensor, kinetic + contact"},
      {"/fields/pressure", "pressure, tr(stress) / 2"},
      {"/fields/shear_stress", "shear stress, (sigma_1 - sigma_2) / 2 of the symmetric part"},
      {"/fields/principal_stress", "principal stresses sigma_1 >= sigma_2"},
      {"/fields/principal_angle", "angle of sigma_1's axis from +x"},
      {"/fields/mask",
       "1: density below min_density_fraction of the densest cell's; velocity and temperature 0 "
       "there"},
      {"/fields/contact_stress", "contact stress tensor"},
      {"/fields/fabric", "fabric tensor of the contact normals, trace 1"},
      {"/fields/fabric_anisotropy", "fabric anisotropy, lambda_1 - lambda_2 of the fabric"},
      {"/fields/contact_density", "contacts per unit area"},
      {"/fields/frames/density", "mass density of each frame"},
      {"/fields/frames/velocity", "velocity of each frame"},
      {"/fields/frames/contact_stress", "contact stress tensor of each frame"},
  };
  return t;
}

herr_t collect(hid_t, const char* name, const H5O_info_t* info, void* data) {
  if (info->type == H5O_TYPE_DATASET)
    static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
  return 0;
}

}  // namespace

std::string datasetDescription(const std::string& path) {
  const auto it = table().find(path);
  return it == table().end() ? std::string() : it->second;
}

void describeDatasets(hid_t file, const std::string& path) {
  std::vector<std::string> datasets;
  if (H5Ovisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, collect, &datasets) < 0)
    throw Error(path + ": cannot list its datasets");
  const h5::Location root{file, path, "/"};
  for (const std::string& d : datasets) {
    const std::string text = datasetDescription(d);
    if (!text.empty()) h5::setAttribute(root, d.substr(1), "description", text);
  }
}

}  // namespace shakebox::analysis
