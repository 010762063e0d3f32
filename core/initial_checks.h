#pragma once
// Checks of the particles a run starts from (an initial-particles CSV, the
// last frame of --from), made before anything is written: each refusal is a
// ConfigError (exit 2) that names the particles (CSV lines, particle ids),
// or the config keys with both values.
#include <atomic>
#include <functional>
#include <string>

#include "core/config.h"
#include "core/system.h"

namespace shakebox {

// How a message names particle p of the system: "line 7", "particle 17".
using ParticleName = std::function<std::string(std::size_t)>;

// Refuses pairs of particles (at least one of them dynamic) that are
// coincident or overlap by more than run.max_overlap_ratio of the smaller
// radius: the contact law has no direction at d = 0, and a deep overlap is
// a runaway the first step. Throws files::Interrupted when `stop` turns true.
void checkOverlaps(const System& system, double max_overlap_ratio, const std::string& source,
                   const ParticleName& name, const std::atomic<bool>* stop);

// Refuses a dynamic particle wider than the box.
void checkFitsTheBox(const System& system, const std::string& source, const ParticleName& name);

// What the particles are, against what the config says of them: the
// intruder (at most one), grains.count, grains.radius_min_cm/max_cm,
// intruder.radius_cm, box.walls, box.wall_radius_cm and box.wall_height_cm
// (when set). `file_config` is the config stored with the particles (a
// trajectory's /parameters/config; empty when there is none): its values
// are quoted where they differ. Refuses, naming every key that contradicts
// the particles with the config's value and theirs.
void checkConfigDescribes(const System& system, const Config& config, const std::string& source,
                          const std::string& file_config, const ParticleName& name);

}  // namespace shakebox
