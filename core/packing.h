#pragma once
// Building the particles of a run from its config: a generated packing (walls
// made of particles, grains on a jittered lattice, the intruder), explicit
// particles from [initial] csv, or the last frame of a trajectory (--from).
#include <string>

#include "core/config.h"
#include "core/system.h"
#include "files/input.h"

namespace shakebox {

// A generated packing, or the particles of [initial] csv (read with
// `options`; core/initial_checks.h says what they are checked for). Throws
// ConfigError; files::Interrupted when options.stop turns true meanwhile.
System buildSystem(const Config& config, const files::InputOptions& options = {});
// The last complete frame of a trajectory as the initial state, in the box
// frame. Throws ConfigError when the file cannot be read, its last frame is
// not finite, or it does not match the config (core/initial_checks.h).
System systemFromTrajectory(const std::string& path, const Config& config,
                            const files::InputOptions& options = {});

// Refuses a Δt above 1/20 of the shortest binary contact time in the system
// (SPEC §3), with a message giving both.
void checkTimeStep(const System& system, const Config& config);

// The settled box `copies` times side by side (a wide box of the same layer
// height, bench --grains): its grains shifted by the box width plus the side
// walls' thickness (grains poke into the pockets between wall particles),
// the intruder of the first copy only, one floor under all and side walls at
// the two ends. Grains that leaned on an inner side wall settle a little
// further when the run starts; the bed keeps its height.
System repeatSideBySide(const System& box, int copies, double box_width_cm);

double grainMass_g(double radius_cm, const GrainsConfig& grains);
// Side-wall height used when [box] wall_height_cm is not given: 3x the
// height of the particles (area π Σ R², all dynamic particles) packed at
// density 0.82 in the box's width (SPEC §4).
double defaultWallHeight_cm(double particle_area_cm2, double width_cm);
// The height side walls of particles of this radius reach when built for
// box.wall_height_cm = wall_height_cm: rounded up to whole particles.
double builtWallHeight_cm(double wall_height_cm, double wall_radius_cm);

}  // namespace shakebox
