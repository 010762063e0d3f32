// Issue 43, cases 5 and 7, and the minor items about loading: coincident
// or deeply overlapping initial particles, a grain larger than the box, a
// config that contradicts the particles it is given (a CSV or --from), two
// intruders, a NaN in a --from file: exit 2 naming the rows or keys before
// anything is written.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>

#include "tests/reliability/support.h"

namespace shakebox::reliability {
namespace {

const char* kCsvConfig =
    "[box]\nwidth_cm = 20\n[grains]\ncount = 3\n[run]\nsettle_s = 0.1\n"
    "duration_s = 0.2\n";

// Runs `csv` (rows) under kCsvConfig plus `extra`; nothing may be written.
CommandResult runCsv(const std::string& dir, const std::string& rows,
                     const std::string& extra = "") {
  const std::string csv = write(dir + "/p.csv",
                                "x_cm,y_cm,vx_cm_per_s,vy_cm_per_s,"
                                "omega_rad_per_s,radius_cm,kind\n" +
                                    rows);
  const std::string config = write(dir + "/c.toml", kCsvConfig);
  const Unchanged inputs{csv, config};
  for (const char* left : {"/out.h5", "/out.xmf", "/out.h5.checkpoint"}) fs::remove(dir + left);
  const auto r = shakebox("run " + config + " -o " + dir + "/out.h5 -q --set initial.csv=" + csv +
                          " " + extra);
  inputs.expect("csv run");
  if (r.exit_code == 2) {
    EXPECT_FALSE(fs::exists(dir + "/out.h5")) << r.output;
    EXPECT_FALSE(fs::exists(dir + "/out.xmf")) << r.output;
  }
  return r;
}

TEST(InitialParticles, CoincidentRowsAreRefusedNamingTheirLines) {
  const std::string dir = testDir();
  const auto r = runCsv(dir, "5,5,0,0,0,1.0,grain\n9,5,0,0,0,1.0,grain\n5,5,0,0,0,1.0,grain\n");
  expectRefused(
      r,
      {"p.csv", "line 2 and line 4 are at the same point (5, 5) cm", "run.max_overlap_ratio = 0.5"},
      "coincident");
}

TEST(InitialParticles, DeepOverlapsAreRefusedAndShallowOnesKept) {
  const std::string dir = testDir();
  // Centres 0.8 cm apart, radii 1: an overlap of 1.2 cm, 1.2 R.
  expectRefused(runCsv(dir, "5,5,0,0,0,1.0,grain\n5.8,5,0,0,0,1.0,grain\n9,5,0,0,0,1.0,grain\n"),
                {"line 2 and line 3 overlap by 1.2 cm = 1.2 of the smaller radius"}, "deep");
  // 1.8 cm apart: 0.2 R, as a settled packing may have. Accepted.
  const auto shallow =
      runCsv(dir, "5,5,0,0,0,1.0,grain\n6.8,5,0,0,0,1.0,grain\n12,5,0,0,0,1.0,grain\n");
  EXPECT_EQ(shallow.exit_code, 0) << shallow.output;
  // 0.8 R: refused at the default run.max_overlap_ratio, run at 0.9.
  const std::string rows = "5,5,0,0,0,1.0,grain\n6.2,5,0,0,0,1.0,grain\n9,5,0,0,0,1.0,grain\n";
  expectRefused(runCsv(dir, rows), {"overlap by 0.8 cm = 0.8 of the smaller radius"}, "0.8 R");
  const auto raised = runCsv(
      dir, rows, "--set run.max_overlap_ratio=0.9 --set run.duration_s=0 --set run.settle_s=0");
  EXPECT_EQ(raised.exit_code, 0) << raised.output;
  // A grain against the floor's wall particles counts too.
  expectRefused(runCsv(dir, "5,-0.5,0,0,0,1.0,grain\n9,5,0,0,0,1.0,grain\n12,5,0,0,0,1.0,grain\n"),
                {"line 2 and generated wall particle"}, "into the floor");
}

TEST(InitialParticles, AGrainLargerThanTheBoxIsBadInputNotARunaway) {
  const std::string dir = testDir();
  const auto r = runCsv(dir, "10,12,0,0,0,11,grain\n2,30,0,0,0,1,grain\n5,30,0,0,0,1,grain\n",
                        "--set grains.radius_max_cm=11");
  expectRefused(r, {"line 2 has radius 11 cm: it cannot fit in the box, 20 cm wide"}, "too big");
}

TEST(InitialParticles, SpeciesCountsAndRadiiMustMatchTheConfig) {
  const std::string dir = testDir();
  const std::string rows = "5,5,0,0,0,1.0,grain\n9,5,0,0,0,1.0,grain\n";
  expectRefused(
      runCsv(dir, rows),
      {"grains.count = 3 in the config, but the particles have 2 grains", "--set grains.count=2"},
      "count");
  expectRefused(runCsv(dir, rows + "14,5,0,0,0,0.5,grain\n"),
                {"grains.radius_min_cm = 0.85 in the config", "the smallest grain of radius 0.5"},
                "radius range");
  expectRefused(runCsv(dir, rows + "14,6,0,0,0,3,intruder\n", "--set grains.count=2"),
                {"intruder.radius_cm = 0 in the config, but the particles have an intruder of "
                 "radius 3"},
                "intruder");
}

TEST(InitialParticles, TwoIntrudersAreRefusedNamingTheirLines) {
  const std::string dir = testDir();
  const auto r = runCsv(dir, "5,5,0,0,0,2,intruder\n9,5,0,0,0,1,grain\n15,5,0,0,0,2,intruder\n",
                        "--set grains.count=1 --set intruder.radius_cm=2");
  expectRefused(r, {"holds 2 intruders (line 2, line 4)", "at most one"}, "two intruders");
}

// A settled packing of 60 grains in a 16 cm box with walls of R = 1 cm.
std::string settledPacking(const std::string& dir) {
  const std::string config = write(dir + "/settle.toml", kSmallBox);
  const std::string out = dir + "/settled.h5";
  const auto r = shakebox("run " + config + " -o " + out + " -q --set run.duration_s=0");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

TEST(FromAPacking, EveryKeyThatContradictsTheFileIsNamedWithBothValues) {
  const std::string dir = testDir();
  const std::string settled = settledPacking(dir);
  const std::string config = write(dir + "/settle.toml", kSmallBox);
  const Unchanged inputs{settled, config};
  const auto r = shakebox("run " + config + " --from " + settled + " -o " + dir +
                          "/new.h5 -q --set box.walls=false --set box.wall_height_cm=50"
                          " --set box.wall_radius_cm=0.5 --set grains.radius_min_cm=1.0");
  expectRefused(
      r,
      {"--from " + settled, "the config contradicts the particles in",
       "box.walls = false in the config, but the particles have", "wall particles",
       "box.wall_radius_cm = 0.5 in the config, but the particles have wall particles "
       "of radius 1",
       "grains.radius_min_cm = 1 in the config, but the particles have the smallest "
       "grain of radius 0.8",
       "(the run that made them had grains.radius_min_cm = 0.85)", "--set box.walls=true"},
      "contradicting --from");
  // With walls kept, a wrong wall height is named too.
  expectRefused(shakebox("run " + config + " --from " + settled + " -o " + dir +
                         "/new.h5 -q --set box.wall_height_cm=50"),
                {"box.wall_height_cm = 50 in the config, but the particles have walls"},
                "wall height");
  EXPECT_FALSE(fs::exists(dir + "/new.h5"));
  inputs.expect("--from contradictions");
  // What it suggests works.
  EXPECT_EQ(
      shakebox("run " + config + " --from " + settled + " -o " + dir + "/new.h5 -q").exit_code, 0);
}

TEST(FromAPacking, ANaNInTheLastFrameNamesTheFileAndLeavesNoFileBehind) {
  const std::string dir = testDir();
  const std::string settled = settledPacking(dir);
  {
    hid_t file = H5Fopen(settled.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t set = H5Dopen2(file, "/particles/all/velocity/value", H5P_DEFAULT);
    hid_t space = H5Dget_space(set);
    hsize_t dims[3];
    H5Sget_simple_extent_dims(space, dims, nullptr);
    hsize_t start[3] = {dims[0] - 1, 12, 1}, count[3] = {1, 1, 1};
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
    hid_t one = H5Screate_simple(3, count, nullptr);
    const double nan = std::nan("");
    H5Dwrite(set, H5T_NATIVE_DOUBLE, one, space, H5P_DEFAULT, &nan);
    H5Sclose(one);
    H5Sclose(space);
    H5Dclose(set);
    H5Fclose(file);
  }
  const std::string config = write(dir + "/settle.toml", kSmallBox);
  const auto r = shakebox("run " + config + " --from " + settled + " -o " + dir + "/next.h5 -q");
  expectRefused(r, {"--from " + settled, "particle 12 has a velocity that is NaN"}, "NaN");
  for (const char* left : {"/next.h5", "/next.xmf", "/next.h5.lock", "/next.h5.checkpoint"})
    EXPECT_FALSE(fs::exists(dir + left)) << left;
}

}  // namespace
}  // namespace shakebox::reliability
