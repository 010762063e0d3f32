// `shakebox run` end to end: determinism, a killed run, bad input and runs
// that go bad, through the real executable.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "../common/command.h"
#include "traj/reader.h"

extern char** environ;

namespace shakebox {
namespace {

using testing::cpusAllowed;
using testing::outputDir;
using testing::runCommand;
using testing::shakebox;

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = outputDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// A small box that settles and shakes in well under a second.
const char* kSmall =
    "[box]\nwidth_cm = 16.0\nfrequency_hz = 3.0\n"
    "[grains]\ncount = 60\n"
    "[intruder]\nradius_cm = 2.0\n"
    "[run]\nsettle_s = 0.5\nduration_s = 0.7\nseed = 7\n"
    "[output]\nframes_per_period = 4\nforces = true\n";

bool sameBytes(const std::string& a, const std::string& b) {
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::string sa((std::istreambuf_iterator<char>(fa)), {});
  const std::string sb((std::istreambuf_iterator<char>(fb)), {});
  return !sa.empty() && sa == sb;
}

TEST(RunCommand, SameConfigAndSeedGiveIdenticalBytes) {
  const std::string config = writeFile("small.toml", kSmall);
  const std::string a = outputDir() + "/det_a.h5", b = outputDir() + "/det_b.h5";
  ASSERT_EQ(runCommand(shakebox() + " run " + config + " -o " + a + " -q").exit_code, 0);
  ASSERT_EQ(runCommand(shakebox() + " run " + config + " -o " + b + " -q").exit_code, 0);
  EXPECT_TRUE(sameBytes(a, b));
  traj::Reader r(a);
  EXPECT_GE(r.frameCount(), 8u);  // 0.7 s at 3 Hz, 4 frames a period
}

// The small box (its config in `config`.toml: the trajectory records the
// config's path) run on `threads` threads into `name`.h5.
testing::CommandResult runOnThreads(const std::string& config, const std::string& name,
                                    int threads) {
  return runCommand(shakebox() + " run " + writeFile(config + ".toml", kSmall) + " -o " +
                    outputDir() + "/" + name + ".h5 -q --threads " + std::to_string(threads));
}

TEST(RunCommand, OneAndTwoThreadsGiveIdenticalBytes) {
  const auto one = runOnThreads("small_threads", "thr_1", 1);
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const auto two = runOnThreads("small_threads", "thr_2", 2);
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_TRUE(sameBytes(outputDir() + "/thr_1.h5", outputDir() + "/thr_2.h5"));
  // So small a box runs slower on two threads than on one: the run says so
  // (and only where threads were asked for).
  EXPECT_NE(two.output.find("shakebox run: note: 60 grains on 2 threads; below about 5000 grains"),
            std::string::npos)
      << two.output;
  EXPECT_EQ(one.output.find("note:"), std::string::npos) << one.output;
}

// Threads beyond the CPUs this process may use only wait for each other: the
// run takes one per CPU, says so before it starts, and writes the same bytes.
TEST(RunCommand, MoreThreadsThanCpusRunOnOnePerCpu) {
  const int cpus = cpusAllowed();
  ASSERT_GT(cpus, 0);
  ASSERT_LT(cpus, 1024);
  // One more than the CPUs: run as asked, it would still finish (slowly).
  const int asked = cpus + 1;
  const auto one = runOnThreads("small_cpus", "cpus_1", 1);
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const auto many = runOnThreads("small_cpus", "cpus_many", asked);
  ASSERT_EQ(many.exit_code, 0) << many.output;
  EXPECT_TRUE(sameBytes(outputDir() + "/cpus_1.h5", outputDir() + "/cpus_many.h5"));
  const std::string plural = cpus == 1 ? "" : "s";
  const std::string said = "shakebox run: note: --threads " + std::to_string(asked) +
                           ", but this process may use " + std::to_string(cpus) + " CPU" + plural +
                           ": running on " + std::to_string(cpus) + " thread" + plural;
  EXPECT_NE(many.output.find(said), std::string::npos) << many.output;
  EXPECT_NE(many.output.find("particle-steps/s on " + std::to_string(cpus) + " thread"),
            std::string::npos)
      << many.output;
  // Said before the run, not after it.
  EXPECT_LT(many.output.find(said), many.output.find("particle-steps/s on")) << many.output;
  EXPECT_EQ(one.output.find("note:"), std::string::npos) << one.output;
}

TEST(RunCommand, SeedChangesThePacking) {
  const std::string config = writeFile("small_seed.toml", kSmall);
  const std::string a = outputDir() + "/seed_a.h5", b = outputDir() + "/seed_b.h5";
  ASSERT_EQ(runCommand(shakebox() + " run " + config + " -o " + a + " -q --set run.duration_s=0")
                .exit_code,
            0);
  ASSERT_EQ(runCommand(shakebox() + " run " + config + " -o " + b +
                       " -q --set run.duration_s=0 --set run.seed=8")
                .exit_code,
            0);
  EXPECT_NE(traj::Reader(a).radius_cm(), traj::Reader(b).radius_cm());
}

TEST(RunCommand, StartsFromASavedPacking) {
  const std::string config = writeFile("small_from.toml", kSmall);
  const std::string settled = outputDir() + "/from_settled.h5",
                    shaken = outputDir() + "/from_run.h5";
  ASSERT_EQ(
      runCommand(shakebox() + " run " + config + " -o " + settled + " -q --set run.duration_s=0")
          .exit_code,
      0);
  const auto r =
      runCommand(shakebox() + " run " + config + " -o " + shaken + " -q --from " + settled);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("started from"), std::string::npos) << r.output;
  traj::Reader a(settled), b(shaken);
  std::vector<double> pa, pb;
  a.position_cm(a.frameCount() - 1, pa);
  b.position_cm(0, pb);
  EXPECT_EQ(pa, pb);  // frame 0 of the new run is the saved state
  EXPECT_EQ(a.radius_cm(), b.radius_cm());
}

// The frames of a trajectory that another process is still writing, asked
// of a process of its own (0 while it cannot be read). Reading a file in the
// middle of a write can meet a half-written object header; HDF5 1.10.8 then
// leaks that header and cannot shut down cleanly, and under LeakSanitizer the
// process that read it fails: the inspector, whose answer is then 0, not the
// test.
std::size_t framesWhileWritten(const std::string& path) {
  const auto r = runCommand(shakebox() + " inspect --json " + path);
  const std::string key = "\"frames\":";
  const auto at = r.output.find(key);
  if (r.exit_code != 0 || at == std::string::npos) return 0;
  return std::stoul(r.output.substr(at + key.size()));
}

TEST(RunCommand, KilledRunReadsBackUpToItsLastFrame) {
  const std::string config = writeFile(
      "killed.toml",
      "[box]\nwidth_cm = 20.0\n[grains]\ncount = 120\n[run]\nsettle_s = 0.2\nduration_s = 100.0\n"
      "[output]\nframes_per_period = 40\n");
  const std::string path = outputDir() + "/killed.h5";
  std::filesystem::remove(path);
  std::string exe = shakebox();
  std::vector<std::string> args{exe, "run", config, "-o", path, "-q"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  std::size_t frames_seen = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (frames_seen < 5 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    frames_seen = framesWhileWritten(path);
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_GE(frames_seen, 5u) << "the run wrote no frames in 30 s";
  traj::Reader r(path);
  EXPECT_GE(r.frameCount(), frames_seen);
  std::vector<double> xy;
  r.position_cm(r.frameCount() - 1, xy);
  for (double v : xy) ASSERT_TRUE(std::isfinite(v));
  const auto& t = r.frameTime_s();
  for (std::size_t k = 1; k < t.size(); ++k) EXPECT_GT(t[k], t[k - 1]);
}

TEST(RunCommand, FromAPackingThatTheConfigDoesNotDescribeIsRefused) {
  const std::string config = writeFile("small_mismatch.toml", kSmall);
  const std::string settled = outputDir() + "/mismatch_settled.h5";
  ASSERT_EQ(
      runCommand(shakebox() + " run " + config + " -o " + settled + " -q --set run.duration_s=0")
          .exit_code,
      0);
  auto r = runCommand(shakebox() + " run " + config + " -o " + outputDir() + "/mm.h5 -q --from " +
                      settled + " --set intruder.radius_cm=0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("intruder.radius_cm=2"), std::string::npos) << r.output;
  r = runCommand(shakebox() + " run " + config + " -o " + outputDir() + "/mm.h5 -q --from " +
                 settled + " --set grains.count=61");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("grains.count=60"), std::string::npos) << r.output;
}

struct BadInput {
  const char* name;
  std::string config;
  std::string extra;
  int exit_code;
  const char* message;
};

class RunCommandRefuses : public ::testing::TestWithParam<BadInput> {};

TEST_P(RunCommandRefuses, WithAClearMessage) {
  const BadInput& bad = GetParam();
  // Only the case that reads it writes it: ctest runs the cases as parallel
  // processes, and a rewrite under a reader's feet made that case flaky.
  if (bad.config.find("outside.csv") != std::string::npos)
    writeFile("outside.csv", "5,5,0,0,0,1.0,grain\n-30,5,0,0,0,1.0,grain\n");
  const std::string config = writeFile(std::string(bad.name) + ".toml", bad.config);
  const std::string out = outputDir() + "/" + bad.name + ".h5";
  const auto r = runCommand(shakebox() + " run " + config + " -o " + out + " -q " + bad.extra);
  EXPECT_EQ(r.exit_code, bad.exit_code) << r.output;
  EXPECT_NE(r.output.find(bad.message), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    BadInputs, RunCommandRefuses,
    ::testing::Values(
        BadInput{"unknown_key", "[box]\nfrequecy_hz = 2.8\n", "", 2, "did you mean 'frequency_hz'"},
        BadInput{"out_of_range", "[grains]\ncount = 1000000000\n", "", 2, "grains.count"},
        BadInput{"bad_override", "", "--set box.width_cm=-3", 2, "box.width_cm"},
        BadInput{"dt_too_large", "[run]\ndt_s = 0.001\n", "", 2, "contact time"},
        BadInput{"does_not_fit", "[box]\nwall_height_cm = 10.0\n", "", 2, "do not fit"},
        BadInput{"unreadable_from", "", "--from /nonexistent/settled.h5", 2,
                 "/nonexistent/settled.h5"},
        BadInput{"not_hdf5_from", "", "--from /etc/hostname", 2, "not an HDF5 file"},
        BadInput{"outside_box", "[box]\nwidth_cm = 10.0\n[initial]\ncsv = \"outside.csv\"\n", "", 2,
                 "lies outside the box"},
        // ~3e7 frames of ~75 KB (2 TB): more than the disk holds, refused before it starts.
        BadInput{"fills_the_disk",
                 "[run]\nduration_s = 1.0e5\n[output]\nframes_per_period = 100\nforces = true\n",
                 "", 2, "GiB free"}));

TEST(RunCommand, MissingConfigFileIsNamed) {
  const auto r =
      runCommand(shakebox() + " run /nonexistent/config.toml -o " + outputDir() + "/x.h5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/nonexistent/config.toml"), std::string::npos) << r.output;
}

TEST(RunCommand, ATinyTrackIntervalSamplesEveryStepWithoutStalling) {
  const std::string config =
      writeFile("tiny_track.toml",
                std::string(kSmall) + "checkpoint_interval_s = 0\ntrack_interval_s = 1e-12\n");
  const std::string out = outputDir() + "/tiny_track.h5";
  const auto r = runCommand(shakebox() + " run " + config + " -o " + out +
                            " -q --set run.settle_s=0 --set run.duration_s=0.01");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // 200 steps: one sample at each step and one at t = 0.
  EXPECT_EQ(traj::Reader(out).observable(traj::path::kKineticEnergy).size(), 201u);
}

TEST(RunCommand, UnwritableOutputIsNamed) {
  const std::string config = writeFile("unwritable.toml", kSmall);
  const auto r = runCommand(shakebox() + " run " + config + " -o /nonexistent/out.h5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/nonexistent/out.h5"), std::string::npos) << r.output;
}

// Runs that go bad stop at once, say what happened, and keep their frames.
struct BadRun {
  const char* name;
  const char* csv;
  const char* config;
  const char* message;
};

class RunThatGoesBad : public ::testing::TestWithParam<BadRun> {};

TEST_P(RunThatGoesBad, StopsWithAMessageAndAReadableTrajectory) {
  const BadRun& bad = GetParam();
  const std::string csv = writeFile(std::string(bad.name) + ".csv", bad.csv);
  const std::string config =
      writeFile(std::string(bad.name) + ".toml",
                std::string(bad.config) + "\n[initial]\ncsv = \"" + csv + "\"\n");
  const std::string out = outputDir() + "/" + bad.name + ".h5";
  const auto r = runCommand(shakebox() + " run " + config + " -o " + out + " -q");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(bad.message), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" t = "), std::string::npos) << "says when: " << r.output;
  traj::Reader reader(out);  // readable
  EXPECT_GE(reader.frameCount(), 1u);
}

INSTANTIATE_TEST_SUITE_P(
    BadRuns, RunThatGoesBad,
    ::testing::Values(
        BadRun{"runaway_overlap", "-1.5,0,3000,0,0,1.0,grain\n1.5,0,-3000,0,0,1.0,grain\n",
               "[grains]\ncount = 2\n[box]\namplitude_cm = 0.0\nwalls = false\n[gravity]\n"
               "g_cm_per_s2 = 0.0\n[run]\nsettle_s = 0.0\nduration_s = 0.01\n[output]\n"
               "frame_interval_s = 1e-4\n",
               "runaway overlap"},
        // 2e5 cm/s covers 10 cm a step: the grain jumps over the wall.
        BadRun{"escaped_grain", "5,5,0,0,0,1.0,grain\n7,5,200000,0,0,1.0,grain\n",
               "[grains]\ncount = 2\n[box]\nwidth_cm = 10.0\n[run]\nsettle_s = 0.0\nduration_s = "
               "0.1\n",
               "left the box"},
        BadRun{"infinite_state", "0,0,1e308,0,0,1.0,grain\n",
               "[grains]\ncount = 1\n[box]\namplitude_cm = 0.0\nwalls = false\n[gravity]\n"
               "g_cm_per_s2 = 0.0\n[run]\nsettle_s = 0.0\nduration_s = 2.0\n",
               "NaN or infinite"}));

}  // namespace
}  // namespace shakebox
