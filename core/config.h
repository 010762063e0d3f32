#pragma once
// The resolved configuration of one run: every key of the TOML config, with
// the paper's values as defaults (../shared/SPEC.md). Units are cgs and are
// part of every name. Parsing and validation live in config.cpp.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "files/input.h"

namespace shakebox {

// Thrown for any bad input: the message names the file, the key, the value
// and what is allowed, ready to be printed as it is.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MassRule { Paper, Disk };         // m = 2πR²ρ (as printed) or πR²ρ
enum class WallMass { Particle, Infinite };  // m_eff with a wall particle
// Side walls of particles, or x periodic with period W (the floor still of
// particles, spanning exactly the period).
enum class Sides { Walls, Periodic };

struct BoxConfig {
  double width_cm = 60.0;  // inner width W between the side walls' faces
  // Height of the side walls above the floor line; absent = 3x the estimated
  // packing height (SPEC §4).
  std::optional<double> wall_height_cm;
  double amplitude_cm = 2.0;  // A in y_box = A sin φ(t)
  double frequency_hz = 2.8;  // f at t = 0
  double ramp_to_hz = 0.0;    // with ramp_s > 0: f rises (or falls) linearly to this
  double ramp_s = 0.0;        // duration of the linear ramp; 0 = constant f
  bool ramp_back = false;     // after the ramp, ramp back to frequency_hz over ramp_s
  bool walls = true;          // floor and side walls made of particles
  Sides sides = Sides::Walls;
  double wall_radius_cm = 1.0;
  WallMass wall_mass = WallMass::Particle;
};

struct GrainsConfig {
  int count = 950;
  double radius_min_cm = 0.85;
  double radius_max_cm = 1.15;
  double density_g_per_cm2 = 1.0;
  MassRule mass_rule = MassRule::Paper;
};

struct IntruderConfig {
  double radius_cm = 0.0;      // 0 = no intruder
  std::optional<double> x_cm;  // absent = W/2
  std::optional<double>
      y_cm;  // centre above the floor line; absent = R1 + 2.2 r_max (on one row of grains)
};

struct ContactConfig {
  double stiffness_g_per_s2 = 3.0e6;  // Y
  double gamma_n_per_s = 100.0;       // γ_N
  double gamma_s_per_s = 1.0;         // γ_S
  double mu = 0.5;                    // Coulomb μ
  bool clamp_normal = false;          // clamp F_N >= 0
};

struct GravityConfig {
  double g_cm_per_s2 = 981.0;
};

struct RunConfig {
  double dt_s = 5.0e-5;
  double settle_s = 10.0;                 // longest settling time; stops earlier when at rest
  double settle_ke_per_grain_erg = 1e-3;  // "at rest": mean kinetic energy per grain below this
  double duration_s = 20.0;               // shaken time after settling
  std::uint64_t seed = 1;
  double max_overlap_ratio = 0.5;  // stop when ξ exceeds this fraction of the smaller radius
};

struct OutputConfig {
  int frames_per_period = 1;       // phase-locked frames, the first at φ = 0
  double frame_interval_s = 0.1;   // used when amplitude_cm = 0
  bool forces = false;             // write the total contact force per particle
  bool contacts = false;           // write the touching pairs and their forces per frame
  double track_interval_s = 0.01;  // intruder track and energies
  // Wall-clock seconds between checkpoints (`<output>.checkpoint`) while
  // shaking; 0 = none. Does not change the trajectory.
  double checkpoint_interval_s = 60.0;
  // The trajectory's H5MD author (/h5md/author/name); "" = the login name
  // of the user who runs it.
  std::string author;
};

struct InitialConfig {
  std::string csv;  // explicit particles instead of a generated packing; "" = generate
};

struct Config {
  BoxConfig box;
  GrainsConfig grains;
  IntruderConfig intruder;
  ContactConfig contact;
  GravityConfig gravity;
  RunConfig run;
  OutputConfig output;
  InitialConfig initial;
  std::string source_path;  // the file it was read from ("" = defaults only)
};

// Reads a TOML file, applies `section.key=value` overrides in order, and
// validates every value. Throws ConfigError naming file, line, key, value and
// the allowed range; an unknown key also names the closest valid key. The
// file must be a regular file (a FIFO with options.allow_special) of at most
// 16 MiB; files::Interrupted when options.stop turns true while reading.
Config loadConfig(const std::string& path, const std::vector<std::string>& overrides = {},
                  const files::InputOptions& options = {});
// The same from TOML text (path is used only in messages).
Config parseConfig(const std::string& toml_text, const std::string& path,
                   const std::vector<std::string>& overrides = {});
// One `section.key=value` setting written somewhere other than the command
// line (a study file): `where` replaces "--set ..." in every message (e.g.
// "study.toml:7"), and a relative path resolves against `base_dir` ("" = the
// working directory). `spec` is checked exactly like a --set override.
struct ConfigSetting {
  std::string spec;
  std::string where;
  std::string base_dir;
};
// parseConfig with settings that say where they were written; applied in order.
Config parseConfigSettings(const std::string& toml_text, const std::string& path,
                           const std::vector<ConfigSetting>& settings);

// Edit distance (Levenshtein plus adjacent transpositions, ASCII case
// ignored), and the candidate closest to `name` by it ("" when none): the
// "did you mean" of the config's messages, for other files' keys.
std::size_t editDistance(std::string_view a, std::string_view b);
std::string closestName(std::string_view name, const std::vector<std::string>& candidates);

// The fully resolved config as TOML (every key, defaults included); parsing it
// back gives the same Config.
std::string toToml(const Config& config);

// One row of the key table, for tools and tests that must cover every key.
struct ConfigKeyInfo {
  enum class Type { Float, OptionalFloat, Integer, Boolean, Choice, Path, Text };
  std::string section;  // "box"
  std::string name;     // "width_cm"
  Type type = Type::Float;
  // Float, OptionalFloat and Integer: the allowed interval (hi = +inf when
  // unbounded); lo_open / hi_open say whether the end is excluded.
  double lo = 0.0, hi = 0.0;
  bool lo_open = false, hi_open = false;
  std::vector<std::string> choices;  // Choice: the allowed strings
  std::string allowed;               // as the error messages say it
  std::string qualified() const { return section + "." + name; }
};
// Every key of the config, in the order of docs/config.md.
std::vector<ConfigKeyInfo> configKeys();

}  // namespace shakebox
