// A catalogue of bad inputs, through the real executable: every config key
// with a wrong type, zero or negative values where a key must be positive,
// values past the allowed range, absurd sizes, unknown sections and keys,
// missing files, unwritable outputs and files that belong to another program,
// for every subcommand that reads them. Each must be refused with exit code 2
// (README: "2 bad input") and a message that names the key, file or value.
//
// The key cases are generated from the config's own key table
// (shakebox::configKeys()), so that a new key is covered without editing
// this file.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "../common/command.h"
#include "core/config.h"

namespace shakebox {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::runCommand;

std::string dir() {
  static const std::string d = [] {
    // One folder per process: ctest runs the tests in parallel processes.
    const std::string p = testing::outputDir() + "/bad_input-" + std::to_string(::getpid());
    fs::create_directories(p);
    return p;
  }();
  return d;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// One argument for sh -c.
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

CommandResult shakebox(const std::string& args) {
  return runCommand(testing::shakebox() + " " + args);
}

// Refused as bad input: exit code 2, every `mentions` in the message, and no
// sign of a crash or an uncaught exception.
void expectRefused(const CommandResult& r, std::initializer_list<std::string> mentions,
                   const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << what << "\n" << r.output;
  for (const std::string& m : mentions) {
    EXPECT_NE(r.output.find(m), std::string::npos)
        << what << ": the message does not name '" << m << "':\n"
        << r.output;
  }
  for (const char* crash : {"terminate called", "Segmentation", "AddressSanitizer", "std::bad_"}) {
    EXPECT_EQ(r.output.find(crash), std::string::npos) << what << "\n" << r.output;
  }
}

// Overrides that keep a run short should a bad value be accepted by mistake.
const char* kTinyRun =
    " -q --set grains.count=3 --set run.settle_s=0 --set run.duration_s=0"
    " --set intruder.radius_cm=0 --set box.width_cm=10";

// `shakebox run` on a config file holding `[section]\nname = value\n`.
CommandResult runWithKey(const ConfigKeyInfo& key, const std::string& value,
                         const std::string& file) {
  const std::string config =
      writeFile(file + ".toml", "[" + key.section + "]\n" + key.name + " = " + value + "\n");
  return shakebox("run " + config + " -o " + dir() + "/never.h5" + kTinyRun);
}

std::string fileName(const ConfigKeyInfo& key, const std::string& tag) {
  return key.section + "_" + key.name + "_" + tag;
}

bool numeric(const ConfigKeyInfo& key) {
  return key.type == ConfigKeyInfo::Type::Float || key.type == ConfigKeyInfo::Type::OptionalFloat ||
         key.type == ConfigKeyInfo::Type::Integer;
}

// A value of each TOML type that the key does not take, as TOML text.
std::vector<std::string> wrongTypes(const ConfigKeyInfo& key) {
  std::vector<std::string> v{"[1, 2]", "{ a = 1 }", "1979-05-27"};
  switch (key.type) {
    case ConfigKeyInfo::Type::Float:
    case ConfigKeyInfo::Type::OptionalFloat:
      v.insert(v.end(), {"\"12\"", "true"});
      break;
    case ConfigKeyInfo::Type::Integer:
      v.insert(v.end(), {"\"12\"", "true", "12.0", "1.5"});
      break;
    case ConfigKeyInfo::Type::Boolean:
      v.insert(v.end(), {"\"true\"", "1", "0.0"});
      break;
    case ConfigKeyInfo::Type::Choice:
    case ConfigKeyInfo::Type::Path:
    case ConfigKeyInfo::Type::Text:
      v.insert(v.end(), {"1", "2.5", "false"});
      break;
  }
  return v;
}

TEST(BadInputCatalogue, TheKeyTableListsEveryKey) {
  const std::vector<ConfigKeyInfo> keys = configKeys();
  EXPECT_GE(keys.size(), 36u);
  // docs/config.md and the parser agree on these; a key missing from
  // the table would escape every case below.
  for (const char* k : {"box.width_cm", "grains.count", "run.dt_s", "run.seed",
                        "output.track_interval_s", "initial.csv", "box.wall_mass"}) {
    bool found = false;
    for (const ConfigKeyInfo& key : keys) found = found || key.qualified() == k;
    EXPECT_TRUE(found) << k;
  }
  // Every key is accepted at its own default, written back by toToml.
  EXPECT_NO_THROW(parseConfig(toToml(Config{}), "defaults.toml"));
}

// The same refusal in-process (parseConfig), for the cases that need not
// each start the executable: a ConfigError whose message names everything.
void expectParseRefused(const std::string& file, const ConfigKeyInfo& key, const std::string& value,
                        std::initializer_list<std::string> mentions) {
  const std::string text = "[" + key.section + "]\n" + key.name + " = " + value + "\n";
  try {
    parseConfig(text, file);
    ADD_FAILURE() << key.qualified() << " = " << value << " was accepted";
  } catch (const ConfigError& e) {
    for (const std::string& m : mentions) {
      EXPECT_NE(std::string(e.what()).find(m), std::string::npos)
          << key.qualified() << " = " << value << ": the message does not name '" << m
          << "': " << e.what();
    }
  }
}

// Every wrong type of every key in-process; the first of each key also
// through the executable (exit code 2).
TEST(BadInputCatalogue, EveryKeyWithAWrongTypeIsRefused) {
  for (const ConfigKeyInfo& key : configKeys()) {
    int n = 0;
    for (const std::string& value : wrongTypes(key)) {
      const std::string file = fileName(key, "type" + std::to_string(n++));
      expectParseRefused(file + ".toml", key, value,
                         {file + ".toml:2", key.qualified(), "wrong type", "expected"});
      if (n > 1) continue;
      const CommandResult r = runWithKey(key, value, file);
      expectRefused(r, {file + ".toml:2", key.qualified(), "wrong type"},
                    key.qualified() + " = " + value);
    }
  }
}

TEST(BadInputCatalogue, EveryKeyWithAWrongTypeIsRefusedInAnOverride) {
  const std::string config = writeFile("empty.toml", "");
  for (const ConfigKeyInfo& key : configKeys()) {
    // A string key takes any text after '=' as a string (README); give it a
    // number's type and a choice something that is not a choice.
    if (key.type == ConfigKeyInfo::Type::Path || key.type == ConfigKeyInfo::Type::Text) continue;
    const std::string value = key.type == ConfigKeyInfo::Type::Choice ? "1" : "[1, 2]";
    const std::string spec = key.qualified() + "=" + value;
    const CommandResult r = shakebox("run " + config + " -o " + dir() + "/never.h5" + kTinyRun +
                                     " --set " + quote(spec));
    expectRefused(r, {"--set " + spec, key.qualified()}, spec);
  }
}

TEST(BadInputCatalogue, EveryChoiceKeyRefusesAnUnknownChoice) {
  for (const ConfigKeyInfo& key : configKeys()) {
    if (key.type != ConfigKeyInfo::Type::Choice) continue;
    const CommandResult r = runWithKey(key, "\"nosuch\"", fileName(key, "choice"));
    expectRefused(r, {key.qualified(), "\"nosuch\"", "not allowed", key.choices[0], key.choices[1]},
                  key.qualified());
  }
}

// Text of a number as TOML and as the message writes it back.
struct BadNumber {
  std::string toml;
  std::string why;
};

std::string integral(double v) {
  return std::to_string(static_cast<long long>(v));
}

// Values just outside each end of the key's range: zero where it must be
// positive, a negative where it must be >= 0, past the upper bound, and
// not finite.
std::vector<BadNumber> outOfRange(const ConfigKeyInfo& key) {
  std::vector<BadNumber> v;
  const bool integer = key.type == ConfigKeyInfo::Type::Integer;
  if (key.lo_open) {
    v.push_back({integer ? integral(key.lo) : integral(key.lo) + ".0", "zero or the open end"});
  }
  if (key.lo == 0.0 || key.lo_open) v.push_back({"-1", "negative"});
  if (integer && !key.lo_open && key.lo > 0) v.push_back({integral(key.lo - 1), "below"});
  if (std::isfinite(key.hi) && key.hi < 1e15) {
    v.push_back({integer ? integral(key.hi + 1) : integral(10 * key.hi), "above"});
  }
  if (!integer) {
    v.push_back({"nan", "not finite"});
    v.push_back({"inf", "not finite"});
    v.push_back({"-inf", "not finite"});
  }
  return v;
}

TEST(BadInputCatalogue, EveryNumberOutsideItsRangeIsRefused) {
  std::size_t cases = 0;
  for (const ConfigKeyInfo& key : configKeys()) {
    if (!numeric(key)) continue;
    int n = 0;
    for (const BadNumber& bad : outOfRange(key)) {
      const std::string file = fileName(key, "range" + std::to_string(n++));
      expectParseRefused(
          file + ".toml", key, bad.toml,
          {file + ".toml:2", key.qualified() + " = " + bad.toml, "allowed", key.allowed});
      ++cases;
      if (n > 1) continue;  // the first of each key also through the executable
      const CommandResult r = runWithKey(key, bad.toml, file);
      expectRefused(r,
                    {file + ".toml:2", key.qualified() + " = " + bad.toml, "allowed", key.allowed},
                    key.qualified() + " = " + bad.toml + " (" + bad.why + ")");
    }
  }
  EXPECT_GE(cases, 80u);
}

TEST(BadInputCatalogue, RelatedKeysThatContradictEachOtherAreRefused) {
  struct Case {
    const char* config;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases{
      {"[grains]\nradius_min_cm = 1.2\nradius_max_cm = 1.0\n",
       {"grains.radius_max_cm", "grains.radius_min_cm"}},
      {"[box]\nwidth_cm = 20\n[intruder]\nx_cm = 25\n", {"intruder.x_cm = 25", "box.width_cm"}},
      {"[box]\nfrequency_hz = 0\n", {"box.frequency_hz = 0", "box.amplitude_cm"}},
      {"[box]\nramp_s = 10\n", {"box.ramp_to_hz", "box.ramp_s"}},
  };
  int n = 0;
  for (const Case& c : cases) {
    const std::string config = writeFile("cross" + std::to_string(n++) + ".toml", c.config);
    const CommandResult r = shakebox("run " + config + " -o " + dir() + "/never.h5" + kTinyRun);
    EXPECT_EQ(r.exit_code, 2) << c.config << r.output;
    for (const std::string& m : c.mentions)
      EXPECT_NE(r.output.find(m), std::string::npos) << c.config << r.output;
  }
}

TEST(BadInputCatalogue, UnknownSectionsKeysAndBrokenSyntaxAreRefused) {
  struct Case {
    const char* name;
    const char* config;
    std::string extra;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases{
      {"unknown_section", "[boxx]\nwidth_cm = 3\n", "", {"unknown section [boxx]", "[box]"}},
      {"unknown_key", "[box]\nfrequecy_hz = 2.8\n", "", {"frequecy_hz", "'frequency_hz'"}},
      {"outside_section", "count = 3\n", "", {"'count'", "grains.count"}},
      {"value_as_section", "box = 3\n", "", {"'box' must be a section"}},
      {"nested_table", "[box.inner]\nx = 1\n", "", {"'inner'", "[box]"}},
      {"duplicate_key", "[box]\nwidth_cm = 3\nwidth_cm = 4\n", "", {":3", "syntax"}},
      {"syntax", "[box\nwidth_cm = 3\n", "", {"syntax_error"}},
      {"binary", "\x01\x02\xff\xfe[", "", {"binary.toml:1"}},
      {"override_unknown_key", "", "--set box.nosuch=1", {"box.nosuch", "unknown key"}},
      {"override_unknown_section", "", "--set nosuch.key=1", {"unknown section [nosuch]"}},
      {"override_no_section", "", "--set count=3", {"count=3", "grains.count"}},
      {"override_no_equals", "", "--set box.width_cm", {"no '='"}},
      {"override_no_value", "", "--set box.width_cm=", {"no value"}},
      {"override_two_values", "", "--set 'box.width_cm=3\nx=4'", {"more than one TOML value"}},
  };
  for (const Case& c : cases) {
    const std::string config = writeFile(std::string(c.name) + ".toml", c.config);
    const CommandResult r = shakebox("run " + config + " -o " + dir() + "/never.h5 -q " + c.extra);
    EXPECT_EQ(r.exit_code, 2) << c.name << "\n" << r.output;
    for (std::string m : c.mentions) {
      if (m == "syntax_error") m = std::string(c.name) + ".toml:";
      EXPECT_NE(r.output.find(m), std::string::npos) << c.name << ": " << m << "\n" << r.output;
    }
  }
}

// Refused before any real work: no allocation failure, no run of hours.
TEST(BadInputCatalogue, AbsurdSizesAreRefusedUpFront) {
  struct Case {
    const char* name;
    const char* config;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases{
      {"grains_1e9",
       "[grains]\ncount = 1000000000\n",
       {"grains.count = 1000000000", "0..10000000"}},
      {"steps_1e15",
       "[run]\ndt_s = 1e-9\nduration_s = 1000000\n",
       {"steps_1e15.toml:3", "run.duration_s = 1e+06", "1e-09", "1e+15 steps"}},
      {"settle_steps", "[run]\ndt_s = 1e-14\n", {"run.dt_s = 1e-14", "run.settle_s", "steps"}},
      {"huge_floor",
       "[box]\nwidth_cm = 100000\nwall_radius_cm = 0.001\n",
       {"box.wall_radius_cm", "wall particles"}},
      {"tall_walls",
       "[box]\nwall_height_cm = 1000000\nwall_radius_cm = 0.0001\n",
       {"box.wall_height_cm", "wall particles"}},
      {"grains_do_not_fit",
       "[box]\nwidth_cm = 10\nwall_height_cm = 30\n[grains]\ncount = 10000000\n",
       {"10000000 grains do not fit"}},
  };
  for (const Case& c : cases) {
    const std::string config = writeFile(std::string(c.name) + ".toml", c.config);
    const auto start = std::chrono::steady_clock::now();
    const CommandResult r = shakebox("run " + config + " -o " + dir() + "/never.h5 -q");
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    expectRefused(r, {}, c.name);
    for (const std::string& m : c.mentions)
      EXPECT_NE(r.output.find(m), std::string::npos) << c.name << ": " << m << "\n" << r.output;
    EXPECT_LT(seconds, 10.0) << c.name << " was not refused up front";
  }
}

TEST(BadInputCatalogue, MissingInputFilesAreNamed) {
  const std::string config = writeFile("missing.toml", "");
  const std::string csv_config =
      writeFile("missing_csv.toml", "[initial]\ncsv = \"/nonexistent/p.csv\"\n");
  const std::string csv_dir_config =
      writeFile("csv_is_dir.toml", "[initial]\ncsv = \"" + dir() + "\"\n");
  const std::string out = " -o " + dir() + "/never.h5 -q";
  expectRefused(shakebox("run /nonexistent/config.toml" + out), {"/nonexistent/config.toml"},
                "missing config");
  expectRefused(shakebox("run " + dir() + out), {dir(), "directory"}, "config is a directory");
  expectRefused(shakebox("run " + config + out + " --from /nonexistent/settled.h5"),
                {"/nonexistent/settled.h5"}, "missing --from");
  expectRefused(shakebox("run " + csv_config + out), {"/nonexistent/p.csv"}, "missing csv");
  expectRefused(shakebox("run " + csv_dir_config + out), {dir(), "directory"}, "csv is a dir");
  expectRefused(shakebox("run " + config + out + " --set initial.csv=/nonexistent/q.csv"),
                {"/nonexistent/q.csv"}, "missing csv override");
  const std::string png = " -o " + dir() + "/never.png";
  for (const std::string& args :
       {"analyze /nonexistent/t.h5 -o " + dir() + "/never_a.h5",
        std::string("inspect /nonexistent/t.h5"), "render snapshot /nonexistent/t.h5" + png,
        "render field /nonexistent/t.h5" + png, "render plot /nonexistent/t.h5 --what flux" + png,
        "compare /nonexistent/t.h5 /nonexistent/t.h5 -o " + dir() + "/never_diff"}) {
    expectRefused(shakebox(args), {"/nonexistent/t.h5"}, args);
  }
  expectRefused(shakebox("study /nonexistent/s.toml -o " + dir() + "/never_study"),
                {"/nonexistent/s.toml"}, "missing study file");
  expectRefused(shakebox("study " + dir() + " -o " + dir() + "/never_study"), {dir(), "directory"},
                "study file is a directory");
  const std::string study =
      writeFile("catalogue_study.toml",
                "seeds = 1\nmeasure = [\"surface_cm\"]\n[window]\nskip_periods = 0\n"
                "[base]\n\"initial.csv\" = \"/nonexistent/p.csv\"\n");
  expectRefused(shakebox("study " + study + " -o " + dir() + "/never_study"),
                {"/nonexistent/p.csv"}, "study naming a missing csv");
  EXPECT_FALSE(std::filesystem::exists(dir() + "/never_study"));
}

// A small trajectory and its analysis file, made once.
struct Made {
  std::string trajectory, analysis;
};
const Made& made() {
  static const Made m = [] {
    Made r;
    const std::string config =
        writeFile("made.toml",
                  "[box]\nwidth_cm = 16.0\n[grains]\ncount = 20\n[intruder]\nradius_cm = 2.0\n"
                  "[run]\nsettle_s = 0.05\nduration_s = 0.4\n[output]\nframes_per_period = 2\n"
                  "forces = true\n");
    r.trajectory = dir() + "/made.h5";
    r.analysis = dir() + "/made_analysis.h5";
    const CommandResult a = shakebox("run " + config + " -o " + r.trajectory + " -q");
    EXPECT_EQ(a.exit_code, 0) << a.output;
    const CommandResult b =
        shakebox("analyze " + r.trajectory + " -o " + r.analysis + " --from-period 0 -q");
    EXPECT_EQ(b.exit_code, 0) << b.output;
    return r;
  }();
  return m;
}

TEST(BadInputCatalogue, UnwritableOutputsAreNamed) {
  const std::string config = writeFile("catalogue_unwritable.toml", "");
  const std::string plain_file = writeFile("plain_file", "x\n");
  // Tests run as root, whom file modes do not stop: a path under a regular
  // file, under /proc, in a folder that does not exist, or a folder itself.
  const std::vector<std::string> outputs{plain_file + "/out", "/proc/shakebox_out",
                                         "/nonexistent-dir/out", dir()};
  for (const std::string& o : outputs) {
    const std::string h5 = o == dir() ? o : o + ".h5", png = o == dir() ? o : o + ".png";
    expectRefused(shakebox("run " + config + " -o " + h5 + kTinyRun), {h5}, "run -o " + h5);
    expectRefused(shakebox("analyze " + made().trajectory + " -o " + h5 + " -q"), {h5},
                  "analyze -o " + h5);
    expectRefused(shakebox("render snapshot " + made().trajectory + " -o " + png), {png},
                  "render -o " + png);
  }
  expectRefused(shakebox("analyze " + made().trajectory + " -o " + dir() + "/csv_ok.h5 -q --csv " +
                         plain_file + "/csv"),
                {plain_file}, "analyze --csv under a file");
  const std::string study =
      writeFile("catalogue_unwritable_study.toml",
                "seeds = 1\nmeasure = [\"surface_cm\"]\n[window]\nskip_periods = 0\n[base]\n"
                "\"grains.count\" = 3\n\"box.width_cm\" = 10.0\n\"run.settle_s\" = 0.0\n"
                "\"run.duration_s\" = 0.5\n");
  for (const std::string& o : {plain_file + "/out", std::string("/proc/shakebox_out"), plain_file})
    expectRefused(shakebox("study " + study + " -o " + o), {o}, "study -o " + o);
}

// HDF5 files of other programs.
void writeForeignHdf5(const std::string& path, bool h5md_of_another_program) {
  hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0) << path;
  const auto dataset = [&](const char* name, std::vector<hsize_t> dims) {
    hsize_t total = 1;
    for (hsize_t d : dims) total *= d;
    std::vector<double> values(total, 1.5);
    hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t set = H5Dcreate2(file, name, H5T_NATIVE_DOUBLE, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    H5Dclose(set);
    H5Pclose(lcpl);
    H5Sclose(space);
  };
  if (h5md_of_another_program) {
    // Three dimensions, and neither radius nor species (e.g. an atomistic code).
    dataset("/h5md/creator/dummy", {1});
    dataset("/particles/all/position/value", {3, 4, 3});
    dataset("/particles/all/position/step", {3});
    dataset("/particles/all/box/edges", {3});
  } else {
    dataset("/experiment/run1/data", {10});
  }
  H5Fclose(file);
}

TEST(BadInputCatalogue, FilesOfAnotherProgramAreRefusedByEverySubcommand) {
  struct Foreign {
    std::string path, why;
  };
  const std::string other_hdf5 = dir() + "/other_program.h5";
  writeForeignHdf5(other_hdf5, false);
  const std::string other_h5md = dir() + "/other_h5md.h5";
  writeForeignHdf5(other_h5md, true);
  const std::vector<Foreign> files{
      {other_hdf5, "/particles/all"},
      {other_h5md, "/particles/all/radius"},
      {writeFile("text.h5", "time,x,y\n0,1,2\n"), "not an HDF5 file"},
      {writeFile("empty.h5", ""), "not an HDF5 file"},
      {writeFile("png.h5", "\x89PNG\r\n\x1a\n0000"), "not an HDF5 file"},
  };
  const std::string config = writeFile("foreign.toml", "");
  const std::string png = " -o " + dir() + "/never.png";
  for (const Foreign& f : files) {
    expectRefused(
        shakebox("run " + config + " -o " + dir() + "/never.h5" + kTinyRun + " --from " + f.path),
        {f.path, f.why}, "run --from " + f.path);
    expectRefused(shakebox("analyze " + f.path + " -o " + dir() + "/never_a.h5 -q"),
                  {f.path, f.why}, "analyze " + f.path);
    expectRefused(shakebox("analyze " + made().trajectory + " --pair " + f.path + " -o " + dir() +
                           "/never_p.h5 -q"),
                  {f.path}, "analyze --pair " + f.path);
    expectRefused(shakebox("inspect " + f.path), {f.path, f.why}, "inspect " + f.path);
    expectRefused(shakebox("render snapshot " + f.path + png), {f.path, f.why},
                  "render snapshot " + f.path);
    expectRefused(shakebox("render field " + f.path + png), {f.path}, "render field " + f.path);
    expectRefused(shakebox("render plot " + f.path + " --what flux" + png), {f.path},
                  "render plot " + f.path);
    expectRefused(shakebox("render field " + made().analysis + " --over " + f.path + png), {f.path},
                  "render field --over " + f.path);
    expectRefused(
        shakebox("compare " + made().analysis + " " + f.path + " -o " + dir() + "/never_diff"),
        {f.path}, "compare with " + f.path);
    expectRefused(shakebox("study " + f.path + " -o " + dir() + "/never_study"), {f.path},
                  "study " + f.path);
  }
  // Each of shakebox's own files where the other kind belongs.
  expectRefused(shakebox("run " + config + " -o " + dir() + "/never.h5" + kTinyRun + " --from " +
                         made().analysis),
                {made().analysis, "/particles/all"}, "run --from an analysis file");
  expectRefused(shakebox("render snapshot " + made().analysis + png),
                {made().analysis, "/particles/all"}, "snapshot of an analysis file");
  expectRefused(shakebox("render field " + made().trajectory + png),
                {made().trajectory, "not a shakebox analysis file"}, "field of a trajectory");
  expectRefused(shakebox("analyze " + made().analysis + " -o " + dir() + "/never_a.h5 -q"),
                {made().analysis, "/particles/all"}, "analyze an analysis file");
}

}  // namespace
}  // namespace shakebox
