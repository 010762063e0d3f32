// `shakebox export lammps`: every config key has a decision, the data file
// holds shakebox's particles, the deck carries the config's law, masses,
// walls and drive, and bad requests write nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/config.h"
#include "core/packing.h"
#include "lammps/data_file.h"
#include "lammps/error.h"
#include "lammps/export.h"
#include "tests/common/command.h"
#include "tests/common/temp_dir.h"

namespace shakebox::lammps {
namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ExportSummary exportTo(const fs::path& dir, const std::vector<std::string>& overrides) {
  ExportRequest r;
  r.config = parseConfig("", "test.toml", overrides);
  r.config_path = "test.toml";
  r.out_dir = dir.string();
  return exportLammps(r);
}

const std::vector<std::string> kSmall = {"grains.count=30", "box.width_cm=14",
                                         "intruder.radius_cm=2", "run.duration_s=1"};

TEST(ExportKeys, EveryConfigKeyHasADecisionAndNoOther) {
  std::set<std::string> config_keys, decided;
  for (const ConfigKeyInfo& k : configKeys()) config_keys.insert(k.qualified());
  for (const KeyTreatment& t : keyTreatments()) {
    EXPECT_TRUE(decided.insert(t.key).second) << t.key << " twice";
    EXPECT_TRUE(config_keys.count(t.key)) << t.key << " is not a config key";
  }
  EXPECT_EQ(decided, config_keys);
  EXPECT_TRUE(refusals(parseConfig("", "test.toml")).empty());
  const auto periodic = refusals(parseConfig("[box]\nsides = \"periodic\"\n", "test.toml"));
  ASSERT_EQ(periodic.size(), 1u);
  EXPECT_NE(periodic[0].find("box.sides"), std::string::npos) << periodic[0];
}

TEST(Export, DataFileHoldsShakeboxsParticles) {
  const testing::TempDir dir("shakebox_lammps_");
  const ExportSummary s = exportTo(dir.path() / "deck", kSmall);
  const System system = buildSystem(parseConfig("", "test.toml", kSmall));
  EXPECT_EQ(s.particles, system.size());
  EXPECT_EQ(s.grains, 30u);
  EXPECT_TRUE(s.intruder);
  EXPECT_EQ(s.walls, system.walls());
  for (const char* f : {"in.lammps", "data.lammps", "strobe_steps.txt", "config.toml"})
    EXPECT_TRUE(fs::exists(dir.path() / "deck" / f)) << f;
  const DataParticles p = readDataFile((dir.path() / "deck" / "data.lammps").string());
  ASSERT_EQ(p.size(), system.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.species[i], system.species[i]) << i;
    EXPECT_EQ(p.radius_cm[i], system.radius_cm[i]) << i;
    EXPECT_EQ(p.x_cm[i], system.x_cm[i]) << i;
    EXPECT_EQ(p.y_cm[i], system.y_cm[i]) << i;
    // LAMMPS's mass from the density written: shakebox's to rounding.
    EXPECT_NEAR(p.mass_g[i], system.mass_g[i], 4e-16 * system.mass_g[i]) << i;
  }
  // The config beside the deck reads back as the same config.
  Config again = loadConfig((dir.path() / "deck" / "config.toml").string());
  again.source_path = "test.toml";
  EXPECT_EQ(toToml(again), toToml(parseConfig("", "test.toml", kSmall)));
}

TEST(Export, DeckCarriesTheLawMassesAndWalls) {
  const testing::TempDir dir("shakebox_lammps_");
  exportTo(dir.path() / "a", kSmall);
  const std::string a = readText(dir.path() / "a" / "in.lammps");
  EXPECT_NE(a.find("pair_style      gran/hooke 3000000 NULL 100 1 0.5 1\n"), std::string::npos)
      << a;
  EXPECT_EQ(a.find("limit_damping"), std::string::npos);
  EXPECT_EQ(a.find("freeze"), std::string::npos);
  EXPECT_NE(a.find("fix             gravity mobile gravity 981 vector 0 -1 0"), std::string::npos);
  EXPECT_NE(a.find("variable        dy equal 2*sin(2.0*PI*v_cycles)"), std::string::npos);
  EXPECT_NE(a.find("fix             box walls move variable v_zero v_dy NULL v_zero v_vy NULL"),
            std::string::npos);
  EXPECT_NE(a.find("drag_spin mobile langevin"), std::string::npos);
  EXPECT_NE(a.find("run             20000\n"), std::string::npos);

  std::vector<std::string> other = kSmall;
  other.insert(other.end(),
               {"contact.clamp_normal=true", "box.wall_mass=infinite",
                "contact.stiffness_g_per_s2=6e6", "contact.mu=0.3", "gravity.g_cm_per_s2=0",
                "run.settle_s=0", "grains.mass_rule=disk", "box.ramp_to_hz=3.2", "box.ramp_s=0.5"});
  exportTo(dir.path() / "b", other);
  const std::string b = readText(dir.path() / "b" / "in.lammps");
  EXPECT_NE(b.find("pair_style      gran/hooke 6000000 NULL 100 1 0.29999999999999999 1 "
                   "limit_damping\n"),
            std::string::npos)
      << b;
  EXPECT_NE(b.find("fix             frozen walls freeze"), std::string::npos);
  EXPECT_EQ(b.find("fix             gravity"), std::string::npos);
  EXPECT_EQ(b.find("langevin"), std::string::npos);  // no settling
  EXPECT_NE(b.find("variable        t1 equal v_t*(v_t<0.5)+0.5*(v_t>=0.5)"), std::string::npos);
  // The disk rule halves every mass; the deck checks LAMMPS's total.
  const auto pa = readDataFile((dir.path() / "a" / "data.lammps").string());
  const auto pb = readDataFile((dir.path() / "b" / "data.lammps").string());
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i)
    EXPECT_NEAR(pb.mass_g[i], 0.5 * pa.mass_g[i], 1e-15 * pa.mass_g[i]);
  const System system = buildSystem(parseConfig("", "test.toml", other));
  double dynamic_b = 0;
  for (std::size_t i = 0; i < system.dynamic; ++i) dynamic_b += system.mass_g[i];
  char expected[64];
  std::snprintf(expected, sizeof expected, "(shakebox %.17g g)", dynamic_b);
  EXPECT_NE(b.find("quit 3"), std::string::npos);
  EXPECT_NE(b.find(expected), std::string::npos) << expected;
}

TEST(Export, SameConfigSameBytes) {
  const testing::TempDir dir("shakebox_lammps_");
  exportTo(dir.path() / "a", kSmall);
  exportTo(dir.path() / "b", kSmall);
  for (const char* f : {"in.lammps", "data.lammps", "strobe_steps.txt", "config.toml"})
    EXPECT_EQ(readText(dir.path() / "a" / f), readText(dir.path() / "b" / f)) << f;
}

TEST(ExportCli, WritesTheDeckAndSaysHowToRunIt) {
  const testing::TempDir dir("shakebox_lammps_");
  const auto config = dir.write("small.toml", "[grains]\ncount = 20\n[box]\nwidth_cm = 12\n");
  const auto r = testing::runCommand(testing::shakebox() + " export lammps " + config.string() +
                                     " -o " + (dir.path() / "deck").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("lmp -in in.lammps"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir.path() / "deck" / "in.lammps"));
}

TEST(ExportCli, BadRequestsExit2AndWriteNothing) {
  const testing::TempDir dir("shakebox_lammps_");
  const auto config = dir.write("small.toml", "[grains]\ncount = 20\n");
  const std::string sb = testing::shakebox() + " export lammps ";
  // A bad key.
  auto r = testing::runCommand(sb + config.string() + " -o " + (dir.path() / "a").string() +
                               " --set box.widht_cm=3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("box.widht_cm"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "a"));
  // -o names a file, not a folder.
  const auto file = dir.write("not_a_folder", "x");
  r = testing::runCommand(sb + config.string() + " -o " + file.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a folder"), std::string::npos) << r.output;
  EXPECT_EQ(readText(file), "x");
  // Re-exporting from an exported folder's own config.toml would overwrite it.
  ASSERT_EQ(
      testing::runCommand(sb + config.string() + " -o " + (dir.path() / "b").string()).exit_code,
      0);
  const auto own = dir.path() / "b" / "config.toml";
  const std::string before = readText(own);
  r = testing::runCommand(sb + own.string() + " -o " + (dir.path() / "b").string() +
                          " --set grains.count=10");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("would overwrite the input"), std::string::npos) << r.output;
  EXPECT_EQ(readText(own), before);
}

}  // namespace
}  // namespace shakebox::lammps
