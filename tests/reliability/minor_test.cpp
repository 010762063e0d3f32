// Issue 43, the minor list: a failure while settling reported as such; a
// full disk said in one line (a trajectory and a PNG), exit 2; figures -o
// onto a file; analyze --periods -1 named as what it is.
#include <gtest/gtest.h>
#include <unistd.h>

#include "tests/reliability/support.h"
#include "traj/reader.h"

namespace shakebox::reliability {
namespace {

TEST(Minor, AFailureWhileSettlingIsReportedAsSuch) {
  const std::string dir = testDir();
  const std::string csv =
      write(dir + "/p.csv", "-1.5,0,3000,0,0,1.0,grain\n1.5,0,-3000,0,0,1.0,grain\n");
  const std::string config =
      write(dir + "/c.toml",
            "[box]\namplitude_cm = 0.0\nwalls = false\n[grains]\ncount = 2\n[gravity]\n"
            "g_cm_per_s2 = 0.0\n[run]\nsettle_s = 1.0\nduration_s = 1.0\n[initial]\ncsv = \"" +
                csv + "\"\n");
  const auto r = shakebox("run " + config + " -o " + dir + "/t.h5 -q");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("FAILED while settling, after"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stopped while settling: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("runaway overlap"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("shook 0 s in 0 steps"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("energy audit while shaking"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("no settling"), std::string::npos) << r.output;
}

TEST(Minor, AnalyzePeriodsMinusOneIsNamed) {
  const std::string dir = testDir();
  for (const char* option : {"--periods -1", "--periods 0", "--from-period -1", "--blocks -2"}) {
    const auto r = shakebox(std::string("analyze /nonexistent.h5 -o ") + dir + "/a.h5 " + option);
    expectRefused(
        r,
        {std::string(option).substr(0, std::string(option).find(' ')), "is not a whole number >="},
        option);
    EXPECT_EQ(r.output.find("surface height"), std::string::npos) << r.output;
  }
}

TEST(Minor, FiguresOntoAFileIsBadInput) {
  const std::string dir = testDir();
  const std::string file = write(dir + "/report.txt", "mine\n");
  const Unchanged inputs{file};
  expectRefused(shakebox("figures -o " + file + " --only fig1"),
                {"-o " + file + " is a file", "give a folder"}, "figures -o FILE");
  inputs.expect("figures -o FILE");
}

// A small file system that fills while a run writes to it: made with a
// tmpfs mount (as root, or in a user namespace where that is allowed).
class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    // One left mounted by an earlier run of this test that was killed.
    testing::runCommand("umount " + quote(testing::perTestOutputPath("reliability", "disk")) +
                        " 2>/dev/null");
    dir_ = testDir();
    mount_ = dir_ + "/disk";
    fs::create_directories(mount_);
    const std::string probe =
        "mount -t tmpfs -o size=16m shakebox-full " + mount_ + " && umount " + mount_;
    if (testing::runCommand(probe).exit_code == 0)
      wrap_ = "sh -c ";
    else if (testing::runCommand("unshare -rm sh -c " + quote(probe)).exit_code == 0)
      wrap_ = "unshare -rm sh -c ";
    else
      GTEST_SKIP() << "no way to mount a small file system here (not root, no user namespaces)";
  }
  // Runs `script` with the small disk mounted at $D; $OUT is the test's folder.
  testing::CommandResult withSmallDisk(const std::string& script) {
    const std::string full = "set -u; D=" + quote(mount_) + "; OUT=" + quote(dir_) +
                             "; BIN=" + quote(testing::shakebox()) +
                             "; mount -t tmpfs -o size=16m shakebox-full \"$D\" || exit 99; " +
                             script + "; umount \"$D\"";
    return testing::runCommand(wrap_ + quote(full));
  }
  std::string dir_, mount_, wrap_;
};

TEST_F(FullDisk, IsSaidInOneLineAndTheTrajectoryStaysReadable) {
  const std::string config = write(dir_ + "/c.toml", std::string(kSmallBox) + "");
  const auto r = withSmallDisk(
      "\"$BIN\" run " + quote(config) +
      " -o \"$D/t.h5\" -q --set run.duration_s=100 "
      "> \"$OUT/run.log\" 2>&1 & pid=$!; "
      "n=0; while [ ! -e \"$D/t.h5.checkpoint\" ] && kill -0 $pid 2>/dev/null && [ $n -lt 6000 ]; "
      "do sleep 0.01; n=$((n+1)); done; sleep 0.2; "
      "dd if=/dev/zero of=\"$D/filler\" bs=64k 2>/dev/null; "
      "wait $pid; echo $? > \"$OUT/rc\"; cp \"$D/t.h5\" \"$OUT/t.h5\"; "
      "\"$BIN\" render snapshot \"$OUT/t.h5\" -o \"$D/s.png\" > \"$OUT/png.log\" 2>&1; "
      "echo $? > \"$OUT/png_rc\"; "
      "\"$BIN\" analyze \"$OUT/t.h5\" -o \"$D/a.h5\" --from-period 0 -q > \"$OUT/a.log\" 2>&1; "
      "echo $? > \"$OUT/a_rc\"");
  ASSERT_NE(r.exit_code, 99) << r.output;
  const std::string log = readAll(dir_ + "/run.log");
  EXPECT_EQ(readAll(dir_ + "/rc"), "2\n") << log;
  EXPECT_NE(log.find("the disk is full"), std::string::npos) << log;
  EXPECT_EQ(log.find("HDF5-DIAG"), std::string::npos) << log;
  std::size_t lines = 0;
  for (const char c : log) lines += c == '\n';
  EXPECT_LE(lines, 2u) << log;
  const traj::Reader reader(dir_ + "/t.h5");
  EXPECT_GE(reader.frameCount(), 1u);
  const std::string png = readAll(dir_ + "/png.log");
  EXPECT_EQ(readAll(dir_ + "/png_rc"), "2\n") << png;
  EXPECT_NE(png.find("the disk is full"), std::string::npos) << png;
  const std::string analysis = readAll(dir_ + "/a.log");
  EXPECT_EQ(readAll(dir_ + "/a_rc"), "2\n") << analysis;
  EXPECT_NE(analysis.find("the disk is full"), std::string::npos) << analysis;
  EXPECT_EQ(analysis.find("HDF5"), std::string::npos) << analysis;
}

}  // namespace
}  // namespace shakebox::reliability
