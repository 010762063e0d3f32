#pragma once
// The text of the LAMMPS input deck (lammps/export.h). Internal to the
// export; a function of its inputs only, so that the same config gives the
// same bytes.
#include <string>

#include "core/config.h"

namespace shakebox::lammps {

struct DeckFacts {
  std::string title;            // first comment line: what it was exported from
  bool settles = false;         // a settling stage before the shaking
  bool walls = false;           // wall particles (type 3) exist
  std::size_t dynamic = 0;      // grains and intruder
  double dynamic_mass_g = 0.0;  // what LAMMPS must find in the data file
  std::int64_t shake_steps = 0;
  std::string data_file, strobe_steps_file, dump_file;  // names relative to the deck's folder
};

std::string inputDeck(const Config& config, const DeckFacts& facts);

}  // namespace shakebox::lammps
