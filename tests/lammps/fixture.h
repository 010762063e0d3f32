#pragma once
// The LAMMPS fixture: a dump that Debian 12's LAMMPS wrote running the deck
// `shakebox export lammps fixtures/ramp.toml` writes (fixtures/make-fixtures).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lammps/dump.h"

namespace shakebox::lammps::fixture {

inline std::string fixtureDir() {
  return std::string(SHAKEBOX_SOURCE_DIR) + "/tests/lammps/fixtures/ramp";
}
inline std::string fixtureDump() {
  return fixtureDir() + "/strobe.dump.gz";
}

inline std::vector<Snapshot> readAll(DumpReader& dump) {
  std::vector<Snapshot> out;
  Snapshot s;
  while (dump.next(s)) out.push_back(s);
  return out;
}

// The strobe steps the deck asked for: 0, then the file's lines but the last.
inline std::vector<std::int64_t> fixtureStrobeSteps() {
  std::ifstream in(fixtureDir() + "/strobe_steps.txt");
  std::vector<std::int64_t> steps{0};
  for (std::int64_t s; in >> s;) steps.push_back(s);
  steps.pop_back();
  return steps;
}

}  // namespace shakebox::lammps::fixture
