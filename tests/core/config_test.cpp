#include "core/config.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/common/temp_dir.h"

namespace shakebox {
namespace {

namespace fs = std::filesystem;

// From the configured source tree: __FILE__ is relative where ccache rewrites
// paths (base_dir), and ctest runs from the build directory.
const fs::path kSourceDir = fs::path(SHAKEBOX_SOURCE_DIR) / "tests" / "core";

// The message of the ConfigError that `f` throws; fails the test if it throws
// nothing.
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

std::string parseError(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return errorOf([&] { parseConfig(text, "cfg.toml", overrides); });
}

bool sameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool sameBits(const std::optional<double>& a, const std::optional<double>& b) {
  return a.has_value() == b.has_value() && (!a || sameBits(*a, *b));
}

// Every field of two configs, doubles bit for bit; source_path too.
void expectSame(const Config& a, const Config& b) {
#define SHAKEBOX_EXPECT_SAME_DOUBLE(f) EXPECT_TRUE(sameBits(a.f, b.f)) << #f
  SHAKEBOX_EXPECT_SAME_DOUBLE(box.width_cm);
  SHAKEBOX_EXPECT_SAME_DOUBLE(box.wall_height_cm);
  SHAKEBOX_EXPECT_SAME_DOUBLE(box.amplitude_cm);
  SHAKEBOX_EXPECT_SAME_DOUBLE(box.frequency_hz);
  SHAKEBOX_EXPECT_SAME_DOUBLE(box.ramp_to_hz);
  SHAKEBOX_EXPECT_SAME_DOUBLE(box.ramp_s);
  EXPECT_EQ(a.box.ramp_back, b.box.ramp_back);
  EXPECT_EQ(a.box.walls, b.box.walls);
  SHAKEBOX_EXPECT_SAME_DOUBLE(box.wall_radius_cm);
  EXPECT_EQ(a.box.wall_mass, b.box.wall_mass);
  EXPECT_EQ(a.grains.count, b.grains.count);
  SHAKEBOX_EXPECT_SAME_DOUBLE(grains.radius_min_cm);
  SHAKEBOX_EXPECT_SAME_DOUBLE(grains.radius_max_cm);
  SHAKEBOX_EXPECT_SAME_DOUBLE(grains.density_g_per_cm2);
  EXPECT_EQ(a.grains.mass_rule, b.grains.mass_rule);
  SHAKEBOX_EXPECT_SAME_DOUBLE(intruder.radius_cm);
  SHAKEBOX_EXPECT_SAME_DOUBLE(intruder.x_cm);
  SHAKEBOX_EXPECT_SAME_DOUBLE(intruder.y_cm);
  SHAKEBOX_EXPECT_SAME_DOUBLE(contact.stiffness_g_per_s2);
  SHAKEBOX_EXPECT_SAME_DOUBLE(contact.gamma_n_per_s);
  SHAKEBOX_EXPECT_SAME_DOUBLE(contact.gamma_s_per_s);
  SHAKEBOX_EXPECT_SAME_DOUBLE(contact.mu);
  EXPECT_EQ(a.contact.clamp_normal, b.contact.clamp_normal);
  SHAKEBOX_EXPECT_SAME_DOUBLE(gravity.g_cm_per_s2);
  SHAKEBOX_EXPECT_SAME_DOUBLE(run.dt_s);
  SHAKEBOX_EXPECT_SAME_DOUBLE(run.settle_s);
  SHAKEBOX_EXPECT_SAME_DOUBLE(run.settle_ke_per_grain_erg);
  SHAKEBOX_EXPECT_SAME_DOUBLE(run.duration_s);
  EXPECT_EQ(a.run.seed, b.run.seed);
  SHAKEBOX_EXPECT_SAME_DOUBLE(run.max_overlap_ratio);
  EXPECT_EQ(a.output.frames_per_period, b.output.frames_per_period);
  SHAKEBOX_EXPECT_SAME_DOUBLE(output.frame_interval_s);
  EXPECT_EQ(a.output.forces, b.output.forces);
  EXPECT_EQ(a.output.contacts, b.output.contacts);
  SHAKEBOX_EXPECT_SAME_DOUBLE(output.track_interval_s);
  SHAKEBOX_EXPECT_SAME_DOUBLE(output.checkpoint_interval_s);
  EXPECT_EQ(a.initial.csv, b.initial.csv);
  EXPECT_EQ(a.source_path, b.source_path);
#undef SHAKEBOX_EXPECT_SAME_DOUBLE
}

// A fresh directory for each test, removed at the end.
class TempDir : public shakebox::testing::TempDir {
 public:
  TempDir() : shakebox::testing::TempDir("shakebox_config_") {}
};

// ---------------------------------------------------------------------------
// Defaults and reading

TEST(Config, DefaultsAreThePapersValues) {
  const Config c;
  EXPECT_EQ(c.box.width_cm, 60.0);
  EXPECT_FALSE(c.box.wall_height_cm.has_value());
  EXPECT_EQ(c.box.amplitude_cm, 2.0);
  EXPECT_EQ(c.box.frequency_hz, 2.8);
  EXPECT_EQ(c.box.ramp_s, 0.0);
  EXPECT_TRUE(c.box.walls);
  EXPECT_EQ(c.box.wall_radius_cm, 1.0);
  EXPECT_EQ(c.box.wall_mass, WallMass::Particle);
  EXPECT_EQ(c.grains.count, 950);
  EXPECT_EQ(c.grains.radius_min_cm, 0.85);
  EXPECT_EQ(c.grains.radius_max_cm, 1.15);
  EXPECT_EQ(c.grains.density_g_per_cm2, 1.0);
  EXPECT_EQ(c.grains.mass_rule, MassRule::Paper);
  EXPECT_EQ(c.contact.stiffness_g_per_s2, 3.0e6);
  EXPECT_EQ(c.contact.gamma_n_per_s, 100.0);
  EXPECT_EQ(c.contact.gamma_s_per_s, 1.0);
  EXPECT_EQ(c.contact.mu, 0.5);
  EXPECT_FALSE(c.contact.clamp_normal);
  EXPECT_EQ(c.gravity.g_cm_per_s2, 981.0);
  EXPECT_EQ(c.run.dt_s, 5.0e-5);
}

TEST(Config, EmptyFileGivesDefaultConfig) {
  Config expected;
  expected.source_path = "empty.toml";
  expectSame(parseConfig("", "empty.toml"), expected);
  expectSame(parseConfig("# only a comment\n\n", "empty.toml"), expected);
}

TEST(Config, PaperFixtureWithEveryKeyGivesDefaultConfig) {
  const std::string path = (kSourceDir / "fixtures" / "paper.toml").string();
  Config expected;
  expected.source_path = path;
  expectSame(loadConfig(path), expected);
}

TEST(Config, ReadsEveryKey) {
  const Config c = parseConfig(R"(
[box]
width_cm = 40.5
wall_height_cm = 150.0
amplitude_cm = 1.5
frequency_hz = 3.2
ramp_to_hz = 3.6
ramp_s = 100.0
ramp_back = true
walls = false
wall_radius_cm = 0.5
wall_mass = "infinite"
[grains]
count = 12
radius_min_cm = 0.5
radius_max_cm = 0.75
density_g_per_cm2 = 2.5
mass_rule = "disk"
[intruder]
radius_cm = 3.5
x_cm = 20.0
y_cm = 5.5
[contact]
stiffness_g_per_s2 = 6.0e6
gamma_n_per_s = 50.0
gamma_s_per_s = 2.0
mu = 0.25
clamp_normal = true
[gravity]
g_cm_per_s2 = 0.0
[run]
dt_s = 2.5e-5
settle_s = 3.0
settle_ke_per_grain_erg = 1e-4
duration_s = 60.0
seed = 9223372036854775807
max_overlap_ratio = 0.125
[output]
frames_per_period = 8
frame_interval_s = 0.05
forces = true
contacts = true
track_interval_s = 0.02
[initial]
csv = "/data/packing.csv"
)",
                               "all.toml");
  EXPECT_EQ(c.box.width_cm, 40.5);
  EXPECT_EQ(c.box.wall_height_cm, 150.0);
  EXPECT_EQ(c.box.amplitude_cm, 1.5);
  EXPECT_EQ(c.box.frequency_hz, 3.2);
  EXPECT_EQ(c.box.ramp_to_hz, 3.6);
  EXPECT_EQ(c.box.ramp_s, 100.0);
  EXPECT_TRUE(c.box.ramp_back);
  EXPECT_FALSE(c.box.walls);
  EXPECT_EQ(c.box.wall_radius_cm, 0.5);
  EXPECT_EQ(c.box.wall_mass, WallMass::Infinite);
  EXPECT_EQ(c.grains.count, 12);
  EXPECT_EQ(c.grains.radius_min_cm, 0.5);
  EXPECT_EQ(c.grains.radius_max_cm, 0.75);
  EXPECT_EQ(c.grains.density_g_per_cm2, 2.5);
  EXPECT_EQ(c.grains.mass_rule, MassRule::Disk);
  EXPECT_EQ(c.intruder.radius_cm, 3.5);
  EXPECT_EQ(c.intruder.x_cm, 20.0);
  EXPECT_EQ(c.intruder.y_cm, 5.5);
  EXPECT_EQ(c.contact.stiffness_g_per_s2, 6.0e6);
  EXPECT_EQ(c.contact.gamma_n_per_s, 50.0);
  EXPECT_EQ(c.contact.gamma_s_per_s, 2.0);
  EXPECT_EQ(c.contact.mu, 0.25);
  EXPECT_TRUE(c.contact.clamp_normal);
  EXPECT_EQ(c.gravity.g_cm_per_s2, 0.0);
  EXPECT_EQ(c.run.dt_s, 2.5e-5);
  EXPECT_EQ(c.run.settle_s, 3.0);
  EXPECT_EQ(c.run.settle_ke_per_grain_erg, 1e-4);
  EXPECT_EQ(c.run.duration_s, 60.0);
  EXPECT_EQ(c.run.seed, 9223372036854775807ULL);
  EXPECT_EQ(c.run.max_overlap_ratio, 0.125);
  EXPECT_EQ(c.output.frames_per_period, 8);
  EXPECT_EQ(c.output.frame_interval_s, 0.05);
  EXPECT_TRUE(c.output.forces);
  EXPECT_TRUE(c.output.contacts);
  EXPECT_EQ(c.output.track_interval_s, 0.02);
  EXPECT_EQ(c.initial.csv, "/data/packing.csv");
  EXPECT_EQ(c.source_path, "all.toml");
}

TEST(Config, IntegerIsAcceptedWhereAFloatIsExpected) {
  const Config c = parseConfig("[box]\nwidth_cm = 60\nfrequency_hz = 3\n", "cfg.toml");
  EXPECT_EQ(c.box.width_cm, 60.0);
  EXPECT_EQ(c.box.frequency_hz, 3.0);
}

TEST(Config, DottedKeysAndInlineTablesAreTheSameAsSections) {
  const Config c = parseConfig("box.width_cm = 50.0\ngrains = { count = 10 }\n", "cfg.toml");
  EXPECT_EQ(c.box.width_cm, 50.0);
  EXPECT_EQ(c.grains.count, 10);
}

// ---------------------------------------------------------------------------
// Unknown keys and sections

TEST(Config, UnknownKeySuggestsClosestInSameSection) {
  EXPECT_EQ(parseError("[box]\nwidth_cm = 60.0\nfrequecy_hz = 3.0\n"),
            "cfg.toml:3: unknown key 'frequecy_hz' in [box]; did you mean 'frequency_hz'?");
  EXPECT_EQ(parseError("[run]\nsede = 3\n"),
            "cfg.toml:2: unknown key 'sede' in [run]; did you mean 'seed'?");
  // A key without its unit, or a part of a key, finds the key.
  EXPECT_EQ(parseError("[box]\nwidth = 60.0\n"),
            "cfg.toml:2: unknown key 'width' in [box]; did you mean 'width_cm'?");
  EXPECT_EQ(parseError("[box]\nheight_cm = 100.0\n"),
            "cfg.toml:2: unknown key 'height_cm' in [box]; did you mean 'wall_height_cm'?");
  // A key of the same section wins unless another is clearly closer.
  EXPECT_EQ(parseError("[grains]\nradius = 1.0\n"),
            "cfg.toml:2: unknown key 'radius' in [grains]; did you mean 'radius_min_cm'?");
}

TEST(Config, UnknownKeySuggestsKeyOfAnotherSection) {
  EXPECT_EQ(parseError("[grains]\nfrequency_hz = 3.0\n"),
            "cfg.toml:2: unknown key 'frequency_hz' in [grains]; did you mean "
            "'box.frequency_hz'?");
  EXPECT_EQ(parseError("[box]\ndt = 1e-5\n"),
            "cfg.toml:2: unknown key 'dt' in [box]; did you mean 'run.dt_s'?");
}

TEST(Config, UnknownSectionSuggestsClosest) {
  EXPECT_EQ(parseError("[grain]\ncount = 10\n"),
            "cfg.toml:1: unknown section [grain]; did you mean [grains]?");
}

TEST(Config, SubTableInsideASectionIsAnUnknownKey) {
  EXPECT_EQ(parseError("[box.walls_cm]\nx = 1\n"),
            "cfg.toml:1: unknown key 'walls_cm' in [box]; did you mean 'walls'?");
}

TEST(Config, KeyOutsideAnySectionSuggestsItsSection) {
  EXPECT_EQ(parseError("seed = 3\n"),
            "cfg.toml:1: key 'seed' is outside any section; did you mean 'run.seed' (under "
            "[run])?");
}

TEST(Config, SectionThatIsNotATableIsRefused) {
  EXPECT_EQ(parseError("box = 3\n"), "cfg.toml:1: 'box' must be a section ([box]), got an integer");
}

TEST(Config, FirstErrorInFileOrderIsReported) {
  // [run] sorts after [box] but comes first in the file.
  EXPECT_EQ(parseError("[run]\nsed = 1\n[box]\nwidht_cm = 1.0\n"),
            "cfg.toml:2: unknown key 'sed' in [run]; did you mean 'seed'?");
}

// ---------------------------------------------------------------------------
// Types

TEST(Config, StringForNumberIsWrongType) {
  EXPECT_EQ(parseError("\n[box]\nwidth_cm = \"sixty\"\n"),
            "cfg.toml:3: box.width_cm = \"sixty\" has the wrong type: expected a number (float "
            "or integer), got a string");
}

TEST(Config, FloatForIntegerCountIsWrongType) {
  EXPECT_EQ(parseError("[grains]\ncount = 950.0\n"),
            "cfg.toml:2: grains.count = 950.0 has the wrong type: expected an integer, got a "
            "float");
  EXPECT_EQ(parseError("[output]\nframes_per_period = 2.5\n"),
            "cfg.toml:2: output.frames_per_period = 2.5 has the wrong type: expected an "
            "integer, got a float");
  EXPECT_EQ(parseError("[run]\nseed = 1.0\n"),
            "cfg.toml:2: run.seed = 1.0 has the wrong type: expected an integer, got a float");
}

TEST(Config, WrongTypesForBoolEnumPathAndTables) {
  EXPECT_EQ(parseError("[box]\nwalls = 1\n"),
            "cfg.toml:2: box.walls = 1 has the wrong type: expected a boolean (true or false), "
            "got an integer");
  EXPECT_EQ(parseError("[contact]\nclamp_normal = \"yes\"\n"),
            "cfg.toml:2: contact.clamp_normal = \"yes\" has the wrong type: expected a boolean "
            "(true or false), got a string");
  EXPECT_EQ(parseError("[grains]\nmass_rule = 2\n"),
            "cfg.toml:2: grains.mass_rule = 2 has the wrong type: expected a string, \"paper\" "
            "or \"disk\", got an integer");
  EXPECT_EQ(parseError("[initial]\ncsv = false\n"),
            "cfg.toml:2: initial.csv = false has the wrong type: expected a string (a file "
            "path), got a boolean");
  EXPECT_EQ(parseError("[box]\nwidth_cm = [60.0]\n"),
            "cfg.toml:2: box.width_cm = [...] has the wrong type: expected a number (float or "
            "integer), got an array");
}

TEST(Config, EnumValuesParseAndUnknownOnesNameTheAllowed) {
  EXPECT_EQ(parseConfig("[grains]\nmass_rule = \"disk\"\n", "c").grains.mass_rule, MassRule::Disk);
  EXPECT_EQ(parseConfig("[box]\nwall_mass = \"infinite\"\n", "c").box.wall_mass,
            WallMass::Infinite);
  EXPECT_EQ(parseError("[grains]\nmass_rule = \"disc\"\n"),
            "cfg.toml:2: grains.mass_rule = \"disc\" is not allowed: expected \"paper\" or "
            "\"disk\"");
  EXPECT_EQ(parseError("[box]\nwall_mass = \"Infinite\"\n"),
            "cfg.toml:2: box.wall_mass = \"Infinite\" is not allowed: expected \"particle\" or "
            "\"infinite\"");
}

// ---------------------------------------------------------------------------
// Ranges

TEST(Config, GrainCountOfABillionIsRefused) {
  EXPECT_EQ(parseError("[grains]\n\n\n\ncount = 1000000000\n"),
            "cfg.toml:5: grains.count = 1000000000 is out of range: allowed 0..10000000");
  EXPECT_EQ(parseConfig("[grains]\ncount = 10000000\n", "c").grains.count, 10000000);
  EXPECT_EQ(parseConfig("[grains]\ncount = 0\n", "c").grains.count, 0);
  // Beyond int32: must be refused before it is narrowed.
  EXPECT_EQ(parseError("[grains]\ncount = 4294967296\n"),
            "cfg.toml:2: grains.count = 4294967296 is out of range: allowed 0..10000000");
}

TEST(Config, OutOfRangeValuesNameKeyValueAndRange) {
  const std::map<std::string, std::string> cases = {
      {"[box]\nwidth_cm = 0", "box.width_cm = 0 is out of range: allowed > 0 and <= 100000"},
      {"[box]\nwidth_cm = 1e6", "box.width_cm = 1e+06 is out of range: allowed > 0 and <= 100000"},
      {"[box]\nwall_height_cm = -1.0",
       "box.wall_height_cm = -1.0 is out of range: allowed > 0 and <= 1000000"},
      {"[box]\namplitude_cm = -0.5",
       "box.amplitude_cm = -0.5 is out of range: allowed >= 0 and <= 10000"},
      {"[box]\nfrequency_hz = -1",
       "box.frequency_hz = -1 is out of range: allowed >= 0 and <= 10000"},
      {"[box]\nramp_to_hz = -2.0",
       "box.ramp_to_hz = -2.0 is out of range: allowed >= 0 and <= 10000"},
      {"[box]\nramp_s = -1", "box.ramp_s = -1 is out of range: allowed >= 0 and <= 10000000"},
      {"[box]\nwall_radius_cm = 0",
       "box.wall_radius_cm = 0 is out of range: allowed > 0 and <= 100"},
      {"[grains]\ncount = -1", "grains.count = -1 is out of range: allowed 0..10000000"},
      {"[grains]\nradius_min_cm = 0.0",
       "grains.radius_min_cm = 0.0 is out of range: allowed > 0 and <= 100"},
      {"[grains]\nradius_max_cm = 101",
       "grains.radius_max_cm = 101 is out of range: allowed > 0 and <= 100"},
      {"[grains]\ndensity_g_per_cm2 = 0",
       "grains.density_g_per_cm2 = 0 is out of range: allowed > 0 and <= 1000000"},
      {"[intruder]\nradius_cm = 101.0",
       "intruder.radius_cm = 101.0 is out of range: allowed >= 0 and <= 100"},
      {"[intruder]\nradius_cm = -1",
       "intruder.radius_cm = -1 is out of range: allowed >= 0 and <= 100"},
      {"[intruder]\nx_cm = 0", "intruder.x_cm = 0 is out of range: allowed > 0"},
      {"[intruder]\ny_cm = -3.0",
       "intruder.y_cm = -3.0 is out of range: allowed > 0 and <= 1000000"},
      {"[contact]\nstiffness_g_per_s2 = 0",
       "contact.stiffness_g_per_s2 = 0 is out of range: allowed > 0"},
      {"[contact]\ngamma_n_per_s = -1", "contact.gamma_n_per_s = -1 is out of range: allowed >= 0"},
      {"[contact]\ngamma_s_per_s = -0.5",
       "contact.gamma_s_per_s = -0.5 is out of range: allowed >= 0"},
      {"[contact]\nmu = -0.1", "contact.mu = -0.1 is out of range: allowed >= 0"},
      {"[gravity]\ng_cm_per_s2 = -981", "gravity.g_cm_per_s2 = -981 is out of range: allowed >= 0"},
      {"[run]\ndt_s = 0.0", "run.dt_s = 0.0 is out of range: allowed > 0 and <= 1"},
      {"[run]\nsettle_s = -1.0",
       "run.settle_s = -1.0 is out of range: allowed >= 0 and <= 10000000"},
      {"[run]\nsettle_ke_per_grain_erg = -1e-3",
       "run.settle_ke_per_grain_erg = -0.001 is out of range: allowed >= 0"},
      {"[run]\nduration_s = -5",
       "run.duration_s = -5 is out of range: allowed >= 0 and <= 10000000"},
      {"[run]\nseed = -1", "run.seed = -1 is out of range: allowed 0..9223372036854775807"},
      {"[run]\nmax_overlap_ratio = 0",
       "run.max_overlap_ratio = 0 is out of range: allowed > 0 and <= 1"},
      {"[run]\nmax_overlap_ratio = 1.5",
       "run.max_overlap_ratio = 1.5 is out of range: allowed > 0 and <= 1"},
      {"[output]\nframes_per_period = 0",
       "output.frames_per_period = 0 is out of range: allowed 1..10000"},
      {"[output]\nframes_per_period = 10001",
       "output.frames_per_period = 10001 is out of range: allowed 1..10000"},
      {"[output]\nframe_interval_s = 0",
       "output.frame_interval_s = 0 is out of range: allowed > 0 and <= 10000000"},
      {"[output]\ntrack_interval_s = -0.01",
       "output.track_interval_s = -0.01 is out of range: allowed > 0 and <= 10000000"},
  };
  for (const auto& [text, message] : cases) {
    EXPECT_EQ(parseError(text + "\n"), "cfg.toml:2: " + message) << text;
  }
}

TEST(Config, BoundsThemselvesAreAccepted) {
  const Config c = parseConfig(R"([box]
width_cm = 100000
amplitude_cm = 0
frequency_hz = 0
[grains]
radius_min_cm = 100
radius_max_cm = 100
[intruder]
radius_cm = 100
[run]
dt_s = 1
max_overlap_ratio = 1
seed = 0
[output]
frames_per_period = 10000
)",
                               "c");
  EXPECT_EQ(c.box.width_cm, 1e5);
  EXPECT_EQ(c.grains.radius_max_cm, 100.0);
  EXPECT_EQ(c.intruder.radius_cm, 100.0);
  EXPECT_EQ(c.run.max_overlap_ratio, 1.0);
  EXPECT_EQ(c.run.seed, 0u);
  EXPECT_EQ(c.output.frames_per_period, 10000);
}

TEST(Config, NonFiniteFloatsAreRefused) {
  EXPECT_EQ(parseError("[gravity]\ng_cm_per_s2 = inf\n"),
            "cfg.toml:2: gravity.g_cm_per_s2 = inf is out of range: allowed >= 0 (finite)");
  EXPECT_EQ(parseError("[contact]\nmu = nan\n"),
            "cfg.toml:2: contact.mu = nan is out of range: allowed >= 0 (finite)");
}

TEST(Config, RadiusMaxBelowRadiusMinIsRefused) {
  EXPECT_EQ(parseError("[grains]\nradius_max_cm = 0.5\n"),
            "cfg.toml:2: grains.radius_max_cm = 0.5 is out of range: allowed >= "
            "grains.radius_min_cm (here 0.85) and <= 100");
  EXPECT_EQ(parseError("[grains]\nradius_min_cm = 2.0\n"),
            "cfg.toml:2: grains.radius_min_cm = 2.0 is out of range: allowed > 0 and <= "
            "grains.radius_max_cm (here 1.15)");
  // The later of the two assignments is the one blamed.
  EXPECT_EQ(parseError("[grains]\nradius_max_cm = 1.0\n", {"grains.radius_min_cm=1.5"}),
            "--set grains.radius_min_cm=1.5: grains.radius_min_cm = 1.5 is out of range: "
            "allowed > 0 and <= grains.radius_max_cm (here 1)");
  EXPECT_EQ(
      parseConfig("[grains]\nradius_min_cm = 1.0\nradius_max_cm = 1.0\n", "c").grains.radius_max_cm,
      1.0);
}

TEST(Config, IntruderXOutsideTheBoxIsRefused) {
  EXPECT_EQ(parseError("[intruder]\nradius_cm = 4.0\nx_cm = 60.0\n"),
            "cfg.toml:3: intruder.x_cm = 60.0 is out of range: allowed > 0 and < box.width_cm "
            "(here 60)");
  // A narrower box given later makes a good x bad.
  EXPECT_EQ(parseError("[intruder]\nx_cm = 50.0\n", {"box.width_cm=40"}),
            "cfg.toml:2: intruder.x_cm = 50.0 is out of range: allowed > 0 and < box.width_cm "
            "(here 40)");
  EXPECT_EQ(parseConfig("[intruder]\nx_cm = 59.5\n", "c").intruder.x_cm, 59.5);
}

TEST(Config, AnIntruderMustFitBetweenTheWalls) {
  EXPECT_EQ(parseError("[intruder]\nradius_cm = 4.0\nx_cm = 3.0\n"),
            "cfg.toml:3: intruder.x_cm = 3.0 is out of range: allowed "
            "intruder.radius_cm..box.width_cm - intruder.radius_cm with side walls, so that the "
            "intruder fits between them (here 4..56)");
  // Blamed on the key set last: here a larger radius.
  EXPECT_EQ(parseError("[intruder]\nx_cm = 57.0\n", {"intruder.radius_cm=4"}),
            "--set intruder.radius_cm=4: intruder.x_cm = 57.0 is out of range: allowed "
            "intruder.radius_cm..box.width_cm - intruder.radius_cm with side walls, so that the "
            "intruder fits between them (here 4..56)");
  const Config touching = parseConfig("[intruder]\nradius_cm = 4.0\nx_cm = 4.0\n", "c");
  EXPECT_EQ(touching.intruder.x_cm, 4.0);
  EXPECT_EQ(parseConfig("[intruder]\nradius_cm = 4.0\nx_cm = 56\n", "c").intruder.x_cm, 56.0);
  // Without side walls any x inside the width.
  EXPECT_EQ(
      parseConfig("[box]\nsides = \"periodic\"\n[intruder]\nradius_cm = 4.0\nx_cm = 1.0\n", "c")
          .intruder.x_cm,
      1.0);
  EXPECT_EQ(parseConfig("[box]\nwalls = false\n[intruder]\nradius_cm = 4.0\nx_cm = 1.0\n", "c")
                .intruder.x_cm,
            1.0);
}

TEST(Config, FrequencyMustBePositiveWhenTheBoxShakes) {
  EXPECT_EQ(parseError("[box]\nfrequency_hz = 0.0\n"),
            "cfg.toml:2: box.frequency_hz = 0.0 is out of range: allowed > 0 when "
            "box.amplitude_cm > 0 (here 2)");
  const Config still = parseConfig("[box]\namplitude_cm = 0\nfrequency_hz = 0\n", "c");
  EXPECT_EQ(still.box.frequency_hz, 0.0);
}

TEST(Config, RampNeedsAPositiveTargetFrequency) {
  EXPECT_EQ(parseError("[box]\n\nramp_s = 100.0\n"),
            "cfg.toml:3: box.ramp_to_hz = 0.0 (default) is out of range: allowed > 0 when "
            "box.ramp_s > 0 (here 100)");
  EXPECT_EQ(parseError("[box]\nramp_to_hz = 0.0\nramp_s = 100.0\n"),
            "cfg.toml:2: box.ramp_to_hz = 0.0 is out of range: allowed > 0 when box.ramp_s > 0 "
            "(here 100)");
  EXPECT_EQ(parseConfig("[box]\nramp_to_hz = 3.5\nramp_s = 100.0\n", "c").box.ramp_to_hz, 3.5);
}

TEST(Config, SeedAcceptsTheWholeNonNegativeInt64Range) {
  EXPECT_EQ(parseConfig("[run]\nseed = 0\n", "c").run.seed, 0u);
  EXPECT_EQ(parseConfig("[run]\nseed = 9223372036854775807\n", "c").run.seed,
            9223372036854775807ULL);
  // Beyond int64 TOML itself refuses it.
  EXPECT_NE(parseError("[run]\nseed = 9223372036854775808\n").find("cfg.toml:2:"),
            std::string::npos);
}

// ---------------------------------------------------------------------------
// Overrides

TEST(Config, OverridesApplyInOrderAfterTheFile) {
  const Config c = parseConfig("[box]\nfrequency_hz = 2.6\n", "cfg.toml",
                               {"box.frequency_hz=3.0", "grains.count = 20", "box.frequency_hz=3.2",
                                "contact.clamp_normal=true", "intruder.x_cm=12"});
  EXPECT_EQ(c.box.frequency_hz, 3.2);
  EXPECT_EQ(c.grains.count, 20);
  EXPECT_TRUE(c.contact.clamp_normal);
  EXPECT_EQ(c.intruder.x_cm, 12.0);
}

TEST(Config, OverrideAcceptsQuotedOrBareStrings) {
  EXPECT_EQ(parseConfig("", "c", {"grains.mass_rule=\"disk\""}).grains.mass_rule, MassRule::Disk);
  EXPECT_EQ(parseConfig("", "c", {"grains.mass_rule=disk"}).grains.mass_rule, MassRule::Disk);
  EXPECT_EQ(parseConfig("", "c", {"box.wall_mass='infinite'"}).box.wall_mass, WallMass::Infinite);
  EXPECT_EQ(parseConfig("", "c", {"initial.csv=/abs/dir/p.csv"}).initial.csv, "/abs/dir/p.csv");
  // A bare word is not a number.
  EXPECT_EQ(parseError("", {"box.width_cm=wide"}),
            "--set box.width_cm=wide: box.width_cm = \"wide\" has the wrong type: expected a "
            "number (float or integer), got a string");
}

TEST(Config, OverrideUnknownKeyNamesTheOverride) {
  EXPECT_EQ(parseError("[box]\nwidth_cm = 60.0\n", {"box.frequecy_hz=3.0"}),
            "--set box.frequecy_hz=3.0: unknown key 'frequecy_hz' in [box]; did you mean "
            "'frequency_hz'?");
  EXPECT_EQ(parseError("", {"grains.frequency_hz=3.0"}),
            "--set grains.frequency_hz=3.0: unknown key 'frequency_hz' in [grains]; did you "
            "mean 'box.frequency_hz'?");
  EXPECT_EQ(parseError("", {"bxo.width_cm=30"}),
            "--set bxo.width_cm=30: unknown section [bxo]; did you mean 'box.width_cm'?");
}

TEST(Config, MalformedOverrideIsRefused) {
  EXPECT_EQ(parseError("", {"box.frequency_hz"}),
            "--set box.frequency_hz: malformed override: no '='; expected section.key=value, "
            "e.g. box.frequency_hz=3.0");
  EXPECT_EQ(parseError("", {"frequency_hz=3"}),
            "--set frequency_hz=3: malformed override: 'frequency_hz' has no section; expected "
            "section.key=value (did you mean 'box.frequency_hz'?)");
  EXPECT_EQ(parseError("", {"box.frequency_hz="}),
            "--set box.frequency_hz=: malformed override: no value after '='; expected "
            "section.key=value, e.g. box.frequency_hz=3.0");
  EXPECT_EQ(parseError("", {"=3"}),
            "--set =3: malformed override: no key before '='; expected section.key=value, e.g. "
            "box.frequency_hz=3.0");
  EXPECT_EQ(parseError("", {"box.width_cm=3\ngrains.count=5"}),
            "--set box.width_cm=3\ngrains.count=5: malformed override: the value "
            "'3\ngrains.count=5' is more than one TOML value; expected section.key=value, e.g. "
            "box.frequency_hz=3.0");
}

TEST(Config, OverrideTypeAndRangeErrorsNameTheOverride) {
  EXPECT_EQ(parseError("", {"grains.count=1e9"}),
            "--set grains.count=1e9: grains.count = 1e+09 has the wrong type: expected an "
            "integer, got a float");
  EXPECT_EQ(parseError("", {"grains.count=1000000000"}),
            "--set grains.count=1000000000: grains.count = 1000000000 is out of range: allowed "
            "0..10000000");
}

// ---------------------------------------------------------------------------
// Files

TEST(Config, MissingFileIsNamed) {
  const std::string path = "/nonexistent-shakebox-dir/config.toml";
  EXPECT_EQ(errorOf([&] { loadConfig(path); }),
            path + ": cannot open the config file: No such file or directory");
}

TEST(Config, DirectoryIsNotReadAsAConfig) {
  const TempDir dir;
  EXPECT_EQ(errorOf([&] { loadConfig(dir.path().string()); }),
            dir.path().string() + ": is a directory, not a config file");
}

TEST(Config, SyntaxErrorNamesFileLineColumnAndDescription) {
  const std::string message = parseError("[box]\nwidth_cm = 60.0\nfrequency_hz = = 3\n");
  EXPECT_EQ(message.rfind("cfg.toml:3:16: TOML syntax error: ", 0), 0u) << message;
  EXPECT_GT(message.size(), std::string("cfg.toml:3:16: TOML syntax error: ").size());
  const std::string duplicate = parseError("[box]\nwidth_cm = 1.0\nwidth_cm = 2.0\n");
  EXPECT_EQ(duplicate.rfind("cfg.toml:3:", 0), 0u) << duplicate;
}

TEST(Config, LoadConfigReadsTheFileAndRecordsItsPath) {
  const TempDir dir;
  const fs::path path = dir.write("run.toml", "[box]\nfrequency_hz = 3.2\n");
  const Config c = loadConfig(path.string(), {"grains.count=5"});
  EXPECT_EQ(c.box.frequency_hz, 3.2);
  EXPECT_EQ(c.grains.count, 5);
  EXPECT_EQ(c.source_path, path.string());
  EXPECT_EQ(errorOf([&] { loadConfig(dir.write("bad.toml", "[box]\nwidth = 1.0\n").string()); }),
            (dir.path() / "bad.toml").string() +
                ":2: unknown key 'width' in [box]; did you mean 'width_cm'?");
}

TEST(Config, InitialCsvResolvesAgainstTheConfigFolder) {
  const TempDir dir;
  const fs::path sub = dir.path() / "runs";
  fs::create_directories(sub);
  const fs::path path = dir.write("runs/a.toml", "[initial]\ncsv = \"../packings/p.csv\"\n");
  EXPECT_EQ(loadConfig(path.string()).initial.csv, (dir.path() / "packings" / "p.csv").string());
  // Absolute paths stay, "" means generate.
  EXPECT_EQ(parseConfig("[initial]\ncsv = \"/x/y.csv\"\n", path.string()).initial.csv, "/x/y.csv");
  EXPECT_EQ(parseConfig("[initial]\ncsv = \"\"\n", path.string()).initial.csv, "");
  // An override's relative path is relative to the working directory.
  EXPECT_EQ(parseConfig("", path.string(), {"initial.csv=p.csv"}).initial.csv,
            (fs::current_path() / "p.csv").string());
}

// ---------------------------------------------------------------------------
// toToml

TEST(Config, ToTomlRoundTripsTheDefaults) {
  const Config defaults;
  expectSame(parseConfig(toToml(defaults), ""), defaults);
}

TEST(Config, ToTomlRoundTripsChangedValuesBitForBit) {
  Config c;
  c.box.width_cm = 1.0 / 3.0;
  c.box.wall_height_cm = 123456.78901234567;
  c.box.amplitude_cm = 0.1;
  c.box.frequency_hz = 2.9999999999999996;
  c.box.ramp_to_hz = 3.6;
  c.box.ramp_s = 5e-5;
  c.box.ramp_back = true;
  c.box.walls = false;
  c.box.wall_radius_cm = 0.7;
  c.box.wall_mass = WallMass::Infinite;
  c.grains.count = 123;
  c.grains.radius_min_cm = 0.3;
  c.grains.radius_max_cm = 0.30000000000000004;
  c.grains.density_g_per_cm2 = 7.0;
  c.grains.mass_rule = MassRule::Disk;
  c.intruder.radius_cm = 2.5;
  c.intruder.x_cm = 1e-7;
  c.intruder.y_cm = 6.02214076e5;
  c.contact.stiffness_g_per_s2 = 1.2345e300;
  c.contact.gamma_n_per_s = 0.0;
  c.contact.gamma_s_per_s = 2.2250738585072014e-308;  // the smallest normal double
  c.contact.mu = 1e22;
  c.contact.clamp_normal = true;
  c.gravity.g_cm_per_s2 = 980.665;
  c.run.dt_s = 1e-6;
  c.run.settle_s = 0.0;
  c.run.settle_ke_per_grain_erg = 1.7976931348623157e308;  // the largest double
  // Long, yet within the most frames a run may write (5e7).
  c.run.duration_s = 9999.999999999998;
  c.run.seed = 9223372036854775807ULL;
  c.run.max_overlap_ratio = 0.1 + 0.2;
  c.output.frames_per_period = 7;
  c.output.frame_interval_s = 1.0 / 7.0;
  c.output.forces = true;
  c.output.contacts = true;
  c.output.track_interval_s = 0.001;
  c.output.checkpoint_interval_s = 0.1 + 0.7;
  c.initial.csv = "/data/a \"quoted\" \\ path\t.csv";
  c.source_path = "changed.toml";
  const std::string text = toToml(c);
  expectSame(parseConfig(text, "changed.toml"), c);
  // And through a file.
  const TempDir dir;
  const fs::path path = dir.write("changed.toml", text);
  Config from_file = loadConfig(path.string());
  from_file.source_path = c.source_path;
  expectSame(from_file, c);
}

TEST(Config, ToTomlRoundTripsRandomDoublesBitForBit) {
  // splitmix64 over raw bit patterns: every exponent, subnormals included.
  std::uint64_t state = 12345;
  int tested = 0;
  for (int i = 0; i < 3000; ++i) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    const double v = std::fabs(std::bit_cast<double>(z));
    if (!std::isfinite(v)) continue;
    Config c;
    c.contact.mu = v;
    c.contact.stiffness_g_per_s2 = v;
    EXPECT_TRUE(sameBits(parseConfig(toToml(c), "").contact.mu, v)) << toToml(c);
    ++tested;
  }
  EXPECT_GT(tested, 2900);
}

TEST(Config, ToTomlWritesSectionsAndKeysInOrder) {
  const std::string text = toToml(Config{});
  const std::vector<std::string> expected = {
      "[box]",
      "width_cm = 60.0",
      "amplitude_cm = 2.0",
      "frequency_hz = 2.8",
      "ramp_to_hz = 0.0",
      "ramp_s = 0.0",
      "ramp_back = false",
      "walls = true",
      "sides = \"walls\"",
      "wall_radius_cm = 1.0",
      "wall_mass = \"particle\"",
      "[grains]",
      "count = 950",
      "radius_min_cm = 0.85",
      "radius_max_cm = 1.15",
      "density_g_per_cm2 = 1.0",
      "mass_rule = \"paper\"",
      "[intruder]",
      "radius_cm = 0.0",
      "[contact]",
      "stiffness_g_per_s2 = 3e+06",
      "gamma_n_per_s = 100.0",
      "gamma_s_per_s = 1.0",
      "mu = 0.5",
      "clamp_normal = false",
      "[gravity]",
      "g_cm_per_s2 = 981.0",
      "[run]",
      "dt_s = 5e-05",
      "settle_s = 10.0",
      "settle_ke_per_grain_erg = 0.001",
      "duration_s = 20.0",
      "seed = 1",
      "max_overlap_ratio = 0.5",
      "[output]",
      "frames_per_period = 1",
      "frame_interval_s = 0.1",
      "forces = false",
      "contacts = false",
      "track_interval_s = 0.01",
      "checkpoint_interval_s = 60.0",
      "author = \"\"",
      "[initial]",
      "csv = \"\"",
  };
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  EXPECT_EQ(lines, expected);
}

TEST(Config, ToTomlWritesAbsentOptionalsAsComments) {
  const std::string absent = toToml(Config{});
  EXPECT_NE(absent.find("# wall_height_cm = "), std::string::npos);
  EXPECT_NE(absent.find("# x_cm = "), std::string::npos);
  EXPECT_NE(absent.find("# y_cm = "), std::string::npos);
  const Config back = parseConfig(absent, "");
  EXPECT_FALSE(back.box.wall_height_cm.has_value());
  EXPECT_FALSE(back.intruder.x_cm.has_value());
  EXPECT_FALSE(back.intruder.y_cm.has_value());

  Config c;
  c.box.wall_height_cm = 180.0;
  c.intruder.x_cm = 30.0;
  c.intruder.y_cm = 6.0;
  const std::string present = toToml(c);
  EXPECT_NE(present.find("\nwall_height_cm = 180.0\n"), std::string::npos);
  EXPECT_NE(present.find("\nx_cm = 30.0\n"), std::string::npos);
  EXPECT_NE(present.find("\ny_cm = 6.0\n"), std::string::npos);
}

// ---------------------------------------------------------------------------
// docs/config.md, the configuration reference

// Every key written by toToml has a row `| `key` | ... | default | ...` in the
// docs table under "## [section]", and that default, read as TOML, gives the
// Config default.
TEST(ConfigDocs, EveryKeyIsDocumentedWithItsDefault) {
  const fs::path docs = fs::path(SHAKEBOX_SOURCE_DIR) / "docs" / "config.md";
  std::ifstream in(docs);
  ASSERT_TRUE(in) << docs;
  // section -> key -> default column
  std::map<std::string, std::map<std::string, std::string>> rows;
  std::string section;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## [", 0) == 0) {
      section = line.substr(4, line.find(']') - 4);
    } else if (line.rfind("| `", 0) == 0 && !section.empty()) {
      std::vector<std::string> cells;
      std::istringstream cell_in(line.substr(1));
      for (std::string cell; std::getline(cell_in, cell, '|');) {
        const auto b = cell.find_first_not_of(' ');
        const auto e = cell.find_last_not_of(' ');
        cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      }
      ASSERT_GE(cells.size(), 6u) << line;
      const std::string key = cells[0].substr(1, cells[0].size() - 2);
      rows[section][key] = cells[3];
    }
  }
  const Config defaults;
  std::istringstream toml(toToml(defaults));
  section.clear();
  int keys = 0;
  for (std::string line; std::getline(toml, line);) {
    if (line.rfind("[", 0) == 0) {
      section = line.substr(1, line.size() - 2);
      continue;
    }
    std::string key;
    if (line.rfind("# ", 0) == 0 && line.find(" = (") != std::string::npos) {
      key = line.substr(2, line.find(" = ") - 2);  // an absent optional
    } else if (!line.empty() && line[0] != '#') {
      key = line.substr(0, line.find(" = "));
    } else {
      continue;
    }
    ++keys;
    ASSERT_TRUE(rows[section].count(key)) << "[" << section << "] " << key << " not in " << docs;
    const std::string cell = rows[section][key];
    if (cell == "absent") {
      EXPECT_EQ(line.rfind("# ", 0), 0u) << key << " is documented as absent by default";
      continue;
    }
    ASSERT_TRUE(cell.size() > 2 && cell.front() == '`' && cell.back() == '`')
        << key << ": " << cell;
    const std::string value = cell.substr(1, cell.size() - 2);
    Config parsed;
    ASSERT_NO_THROW(parsed = parseConfig("[" + section + "]\n" + key + " = " + value + "\n", ""))
        << key << " = " << value;
    EXPECT_EQ(toToml(parsed), toToml(defaults)) << "default of " << section << "." << key;
  }
  EXPECT_EQ(keys, 39);
  std::size_t documented = 0;
  for (const auto& [s, keys_in_section] : rows) documented += keys_in_section.size();
  EXPECT_EQ(documented, 39u) << "docs list keys that do not exist";
}

}  // namespace
}  // namespace shakebox
