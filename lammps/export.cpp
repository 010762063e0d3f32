#include "lammps/export.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/packing.h"
#include "lammps/data_file.h"
#include "lammps/deck.h"
#include "lammps/error.h"
#include "lammps/frame_steps.h"
#include "shakebox/version.h"
#include "traj/layout.h"

namespace shakebox::lammps {

const std::vector<KeyTreatment>& keyTreatments() {
  using T = Treatment;
  static const std::vector<KeyTreatment> table = {
      {"box.width_cm", T::Expressed, "the walls' particles in data.lammps"},
      {"box.wall_height_cm", T::Expressed, "the side walls' particles in data.lammps"},
      {"box.amplitude_cm", T::Expressed, "fix move variable: y = A sin(2 pi cycles(t))"},
      {"box.frequency_hz", T::Expressed, "the drive's cycles(t) and the strobe steps"},
      {"box.ramp_to_hz", T::Expressed, "the drive's cycles(t), piecewise as core/drive.cpp"},
      {"box.ramp_s", T::Expressed, "the drive's cycles(t), piecewise as core/drive.cpp"},
      {"box.ramp_back", T::Expressed, "the drive's cycles(t), piecewise as core/drive.cpp"},
      {"box.walls", T::Expressed, "wall particles (type 3) or none"},
      {"box.sides", T::Expressed, "\"walls\": the side walls' particles; \"periodic\" is refused"},
      {"box.wall_radius_cm", T::Expressed, "the wall particles' diameter"},
      {"box.wall_mass", T::Expressed,
       "\"particle\": the wall's own mass in m_eff; \"infinite\": fix freeze on the walls"},
      {"grains.count", T::Expressed, "the particles of data.lammps (shakebox's packing)"},
      {"grains.radius_min_cm", T::Expressed, "the particles of data.lammps"},
      {"grains.radius_max_cm", T::Expressed, "the particles of data.lammps"},
      {"grains.density_g_per_cm2", T::Expressed, "each particle's mass in data.lammps"},
      {"grains.mass_rule", T::Expressed, "each particle's mass in data.lammps"},
      {"intruder.radius_cm", T::Expressed, "the intruder (type 2) in data.lammps"},
      {"intruder.x_cm", T::Expressed, "the intruder's place in data.lammps"},
      {"intruder.y_cm", T::Expressed, "the intruder's place in data.lammps"},
      {"contact.stiffness_g_per_s2", T::Expressed, "gran/hooke Kn"},
      {"contact.gamma_n_per_s", T::Expressed, "gran/hooke gamma_n"},
      {"contact.gamma_s_per_s", T::Expressed, "gran/hooke gamma_t (dampflag 1)"},
      {"contact.mu", T::Expressed, "gran/hooke xmu"},
      {"contact.clamp_normal", T::Expressed, "gran/hooke limit_damping"},
      {"gravity.g_cm_per_s2", T::Expressed, "fix gravity on grains and intruder"},
      {"run.dt_s", T::Expressed, "timestep"},
      {"run.settle_s", T::Expressed, "the settling stage's step limit"},
      {"run.settle_ke_per_grain_erg", T::Expressed, "fix halt's rest threshold"},
      {"run.duration_s", T::Expressed, "the shaking run's steps"},
      {"run.seed", T::Expressed, "shakebox's packing in data.lammps"},
      {"run.max_overlap_ratio", T::NotChecked, "LAMMPS does not stop on a deep overlap"},
      {"output.frames_per_period", T::NotDumped, "the dump holds the strobe frames (phase 0) only"},
      {"output.frame_interval_s", T::Expressed, "the dump's steps when the box is at rest"},
      {"output.forces", T::NotDumped, "no forces in the dump"},
      {"output.contacts", T::NotDumped, "no contacts in the dump"},
      {"output.track_interval_s", T::NotDumped, "no intruder track or energies"},
      {"output.checkpoint_interval_s", T::NotDumped, "no restart files"},
      {"output.author", T::NotDumped, "the dump names no author"},
      {"initial.csv", T::Expressed, "the particles of data.lammps"},
  };
  return table;
}

std::vector<std::string> refusals(const Config& config) {
  std::vector<std::string> out;
  // Every key the deck knows is expressed or noted (keyTreatments); a key
  // added to the config without a decision here is refused by name rather
  // than silently dropped.
  std::vector<std::string> known;
  for (const KeyTreatment& t : keyTreatments()) known.emplace_back(t.key);
  for (const ConfigKeyInfo& key : configKeys())
    if (std::find(known.begin(), known.end(), key.qualified()) == known.end())
      out.push_back(key.qualified() + ": the LAMMPS export does not know this key yet, so it " +
                    "cannot say that the deck expresses it (lammps/export.cpp keyTreatments)");
  if (config.box.sides == Sides::Periodic)
    out.push_back(
        "box.sides = \"periodic\": the deck builds a box with side walls; periodic x "
        "(boundary p) with a floor spanning the period is not written yet");
  return out;
}

std::vector<std::string> exportNotes(const Config& c, bool settles) {
  std::vector<std::string> notes;
  if (settles)
    notes.push_back(
        "the deck settles by shakebox's protocol, in LAMMPS's integrator: the packing is the "
        "same protocol's, not the same packing (use --from packing.h5 for shakebox's own)");
  if (c.box.amplitude_cm > 0.0 && c.output.frames_per_period > 1)
    notes.push_back("output.frames_per_period = " + std::to_string(c.output.frames_per_period) +
                    ": the dump holds the strobe frames (phase 0) only, one a period");
  if (c.output.forces) notes.push_back("output.forces = true: the dump holds no forces");
  if (c.output.contacts) notes.push_back("output.contacts = true: the dump holds no contacts");
  return notes;
}

namespace {

DataParticles dataParticles(const System& s) {
  DataParticles p;
  p.species = s.species;
  p.radius_cm = s.radius_cm;
  p.mass_g = s.mass_g;
  p.x_cm = s.x_cm;
  p.y_cm = s.y_cm;
  p.vx_cm_per_s = s.vx_cm_per_s;
  p.vy_cm_per_s = s.vy_cm_per_s;
  p.omega_rad_per_s = s.omega_rad_per_s;
  // The walls start at rest; the drive gives them the box's velocity.
  for (std::size_t i = s.dynamic; i < s.size(); ++i)
    p.vx_cm_per_s[i] = p.vy_cm_per_s[i] = p.omega_rad_per_s[i] = 0.0;
  return p;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.flush();
  if (!out) throw Error(path.string() + ": cannot write (disk full?)");
}

// The folder, created when absent; refused when it cannot be written.
void prepareFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::exists(dir, error) && !fs::is_directory(dir, error))
    throw Error(dir + ": exists and is not a folder (-o names the folder of the deck)");
  fs::create_directories(dir, error);
  if (error) throw Error(dir + ": cannot create the folder: " + error.message());
  if (::access(dir.c_str(), W_OK) != 0) throw Error(dir + ": the folder is not writable");
}

}  // namespace

ExportSummary exportLammps(const ExportRequest& request) {
  const Config& c = request.config;
  const std::vector<std::string> refused = refusals(c);
  if (!refused.empty()) {
    std::string text = "LAMMPS cannot express this config:";
    for (const auto& r : refused) text += "\n  " + r;
    throw Error(text);
  }
  const System system =
      request.from_path.empty() ? buildSystem(c) : systemFromTrajectory(request.from_path, c);
  checkTimeStep(system, c);
  ExportSummary summary;
  summary.particles = system.size();
  summary.walls = system.walls();
  summary.intruder = system.intruder() >= 0;
  summary.grains = system.dynamic - (summary.intruder ? 1 : 0);
  summary.settles = request.from_path.empty() && c.run.settle_s > 0.0 && system.dynamic > 0;
  summary.shake_steps = shakeSteps(c);
  const std::vector<std::int64_t> strobes = strobeSteps(c);
  summary.strobes = strobes.size();
  summary.notes = exportNotes(c, summary.settles);

  DeckFacts facts;
  const std::string source =
      request.from_path.empty()
          ? (request.config_path.empty() ? std::string("the default config") : request.config_path)
          : request.config_path + " from the last frame of " + request.from_path;
  facts.title = "shakebox export lammps (shakebox " + std::string(kVersion) + ", " + kGitVersion +
                ") of " + source;
  facts.settles = summary.settles;
  facts.walls = system.walls() > 0;
  facts.dynamic = system.dynamic;
  for (std::size_t i = 0; i < system.dynamic; ++i) facts.dynamic_mass_g += system.mass_g[i];
  facts.shake_steps = summary.shake_steps;
  facts.data_file = "data.lammps";
  facts.strobe_steps_file = "strobe_steps.txt";
  facts.dump_file = "strobe.dump";

  prepareFolder(request.out_dir);
  namespace fs = std::filesystem;
  const fs::path dir(request.out_dir);
  writeDataFile((dir / facts.data_file).string(), dataParticles(system),
                "shakebox particles (box frame, at rest), " + source, 5.0);
  std::string steps_text;
  // Step 0 is dumped by "first yes"; the last line lies beyond the run so
  // that the file never runs out while LAMMPS asks for the next strobe.
  for (std::size_t k = 1; k < strobes.size(); ++k) steps_text += std::to_string(strobes[k]) + "\n";
  steps_text += std::to_string(summary.shake_steps + 1) + "\n";
  writeText(dir / facts.strobe_steps_file, steps_text);
  writeText(dir / "config.toml", "# The resolved config of " + source +
                                     " (shakebox export lammps); shakebox analyze reads it\n"
                                     "# beside strobe.dump.\n" +
                                     toToml(c));
  writeText(dir / "in.lammps", inputDeck(c, facts));
  summary.files = {"in.lammps", facts.data_file, facts.strobe_steps_file, "config.toml"};
  return summary;
}

}  // namespace shakebox::lammps
