// Issue 43, case 3: while a run writes a trajectory, a second run onto it
// (or onto its checkpoint's or partial file's name), an analysis or a
// render into it is refused with exit 2 naming the first run's pid; the
// first run goes on, its frames those of a run alone. Repairing it
// meanwhile is refused too (it is growing, not cut short).
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>

#include "tests/reliability/support.h"
#include "traj/reader.h"

namespace shakebox::reliability {
namespace {

TEST(SecondWriter, IsRefusedNamingTheHoldersPid) {
  const std::string dir = testDir();
  const std::string config =
      write(dir + "/a.toml", std::string(kSmallBox) + "");  // checkpoints every 0.02 s
  const std::string out = dir + "/shared.h5";
  const std::string reference = dir + "/alone.h5";
  ASSERT_EQ(shakebox("run " + config + " -o " + reference + " -q").exit_code, 0);

  Child first({"run", config, "-o", out, "-q", "--set", "run.duration_s=30"}, dir + "/first.log");
  ASSERT_TRUE(waitUntil([&] { return fs::exists(out + ".checkpoint"); }, 60))
      << "the first run never reached shaking\n"
      << first.output();
  const std::string pid = "pid " + std::to_string(first.pid());
  const std::string checkpoint_before = readAll(out + ".checkpoint");
  expectRefused(shakebox("run " + config + " -o " + out + " -q"), {"-o " + out, pid}, "second run");
  expectRefused(shakebox("run " + config + " -o " + out + " -q --resume"), {pid},
                "second run --resume");
  // Through another spelling of the same file.
  expectRefused(testing::runCommand("cd " + dir + " && " + testing::shakebox() + " run " + config +
                                    " -o ./shared.h5 -q"),
                {pid}, "second run, ./ spelling");
  // Onto the first run's checkpoint: a trajectory named like it.
  expectRefused(shakebox("run " + config + " -o " + out + ".checkpoint -q"), {pid},
                "run onto the checkpoint");
  expectRefused(shakebox("analyze " + reference + " -o " + out + " -q"), {"-o " + out, pid},
                "analyze onto a running output");
  expectRefused(shakebox("render snapshot " + reference + " -o " + out), {pid},
                "render onto a running output");
  // A file still being written is not cut short: repair leaves it alone.
  expectRefused(shakebox("repair " + out + " --in-place"), {"being written", pid},
                "repair --in-place a running output");
  expectRefused(shakebox("repair " + out + " -o " + dir + "/repaired.h5"), {"being written", pid},
                "repair a running output");
  EXPECT_FALSE(fs::exists(dir + "/repaired.h5"));
  // Reading it meanwhile is fine, and says who writes it.
  const auto inspect = shakebox("inspect " + out);
  EXPECT_EQ(inspect.exit_code, 0) << inspect.output;
  EXPECT_NE(inspect.output.find("being written by shakebox, " + pid), std::string::npos)
      << inspect.output;
  // The holder has outlived every refusal; rather than wait out its 30 s
  // (long under the sanitizers), stop it as a user would. It leaves its lock
  // released and its file readable up to its last frame.
  ::kill(first.pid(), SIGINT);
  first.wait();
  ASSERT_TRUE(first.exited(130) || first.exited(0)) << first.output();
  EXPECT_FALSE(fs::exists(out + ".lock"));
  // The first run's own file: its frames those of a run alone.
  const traj::Reader a(out), b(reference);
  const std::size_t frames = std::min(a.frameCount(), b.frameCount());
  ASSERT_GT(frames, 1u);
  std::vector<double> pa, pb;
  for (std::size_t f = 0; f < frames; ++f) {
    a.position_cm(f, pa);
    b.position_cm(f, pb);
    ASSERT_EQ(pa, pb) << "frame " << f;
  }
  // Once it has ended, a second run may write there again.
  EXPECT_EQ(shakebox("run " + config + " -o " + out + " -q").exit_code, 0);
}

// A lock left by a killed run holds nothing: the next run takes it over.
TEST(SecondWriter, ALockLeftByAKilledRunIsTakenOver) {
  const std::string dir = testDir();
  const std::string config = write(dir + "/a.toml", kSmallBox);
  const std::string out = dir + "/killed.h5";
  {
    Child run({"run", config, "-o", out, "-q", "--set", "run.duration_s=3"}, dir + "/run.log");
    ASSERT_TRUE(waitUntil([&] { return fs::exists(out + ".checkpoint"); }, 60)) << run.output();
    ::kill(run.pid(), SIGKILL);
    run.wait();
  }
  ASSERT_TRUE(fs::exists(out + ".lock"));
  const auto resumed =
      shakebox("run " + config + " -o " + out + " -q --resume --set run.duration_s=3");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_FALSE(fs::exists(out + ".lock"));
}

}  // namespace
}  // namespace shakebox::reliability
