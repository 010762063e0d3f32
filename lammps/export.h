#pragma once
// `shakebox export lammps`: the same model as a LAMMPS input deck (docs/interop.md,
// "LAMMPS"). DIR/in.lammps (gran/hooke with the paper's law; walls of
// particles moved by the drive, ramp included; the settling protocol; a
// phase-0 strobe dump DIR/strobe.dump), DIR/data.lammps (the particles),
// DIR/strobe_steps.txt (the steps of the strobe frames, as shakebox would
// write them) and DIR/config.toml (the resolved config, which `shakebox
// analyze` reads beside the dump).
#include <string>
#include <vector>

#include "core/config.h"

namespace shakebox::lammps {

// How the deck treats one config key.
enum class Treatment {
  Expressed,   // the deck reproduces it
  NotDumped,   // an output choice of shakebox's own files: the deck writes the strobe dump only
  NotChecked,  // a safety stop of shakebox's that LAMMPS has no equivalent for
};
struct KeyTreatment {
  const char* key;  // "box.width_cm"
  Treatment treatment;
  const char* how;  // what the deck does with it, one line
};
// Every key of the config (core/config.h configKeys), in its order.
const std::vector<KeyTreatment>& keyTreatments();

// The config choices LAMMPS 29 Sep 2021 cannot express, each naming its key,
// value and why; empty when the config can be exported.
std::vector<std::string> refusals(const Config& config);

// Notes on what the deck does not do as shakebox does (one line each): the
// output keys it does not dump, checks it does not make, the settling's spin
// drag.
std::vector<std::string> exportNotes(const Config& config, bool settles);

struct ExportRequest {
  Config config;
  std::string config_path;  // for the deck's header
  std::string from_path;    // start from this trajectory's last frame (no settling)
  std::string out_dir;
};

struct ExportSummary {
  std::vector<std::string> files;  // written, in DIR
  std::size_t particles = 0, grains = 0, walls = 0;
  bool intruder = false, settles = false;
  std::size_t strobes = 0;
  std::int64_t shake_steps = 0;
  std::vector<std::string> notes;
};

// Throws lammps::Error (refusals, unwritable folder) or ConfigError (a bad
// config, a --from file that does not fit) before anything is written.
ExportSummary exportLammps(const ExportRequest& request);

}  // namespace shakebox::lammps
