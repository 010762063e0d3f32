// Issue 43, cases 1 and 8: no wait that ignores SIGINT or SIGTERM. A tiny
// output interval no longer hangs (and one whose count no trajectory could
// hold is refused at config time, the bound named); a FIFO or device as an
// input is refused unless --read-pipes, and then read with the stop flag
// checked; a huge CSV, settling and shaking are all left within a second of
// the signal.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include "tests/reliability/support.h"
#include "traj/reader.h"

namespace shakebox::reliability {
namespace {

using Clock = std::chrono::steady_clock;

// The read position of the process's descriptor open on `path`, -1 if none.
long long readPosition(pid_t pid, const std::string& path) {
  const std::string fds = "/proc/" + std::to_string(pid) + "/fd";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fds, ec)) {
    if (fs::read_symlink(entry.path(), ec) != fs::path(path)) continue;
    std::ifstream info("/proc/" + std::to_string(pid) + "/fdinfo/" +
                       entry.path().filename().string());
    std::string key;
    long long pos = -1;
    while (info >> key)
      if (key == "pos:" && info >> pos) return pos;
  }
  return -1;
}

// Sends `signal` and returns the seconds until the process ended.
double secondsToHonour(Child& child, int signal) {
  const auto sent = Clock::now();
  ::kill(child.pid(), signal);
  if (!child.waitFor(10.0)) return 1e9;
  return std::chrono::duration<double>(Clock::now() - sent).count();
}

TEST(TinyIntervals, SampleEveryStepInsteadOfHanging) {
  const std::string dir = testDir();
  const std::string config = write(dir + "/c.toml", kSmallBox);
  const std::string out = dir + "/every.h5";
  const auto r = shakebox("run " + config + " -o " + out +
                          " --set output.track_interval_s=1e-21 --set run.settle_s=0"
                          " --set run.duration_s=0.05");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("output.track_interval_s = 0.000000 s is shorter than run.dt_s"),
            std::string::npos)
      << r.output;
  // 1000 steps: a sample at each and one at t = 0.
  EXPECT_EQ(traj::Reader(out).observable(traj::path::kKineticEnergy).size(), 1001u);
  // The box at rest with frames 1e-21 s apart: a frame every step.
  const auto rest = shakebox("run " + config + " -o " + dir +
                             "/rest.h5 -q"
                             " --set box.amplitude_cm=0 --set output.frame_interval_s=1e-21"
                             " --set run.settle_s=0 --set run.duration_s=0.01");
  ASSERT_EQ(rest.exit_code, 0) << rest.output;
  EXPECT_EQ(traj::Reader(dir + "/rest.h5").frameCount(), 201u);
}

TEST(TinyIntervals, CountsNoTrajectoryCouldHoldAreRefusedWithTheBound) {
  const std::string dir = testDir();
  const std::string config = write(dir + "/c.toml", "");
  // 3000 s at 5e-5 s a step: 6e7 samples, one a step.
  const auto track = shakebox("run " + config + " -o " + dir +
                              "/x.h5 -q"
                              " --set output.track_interval_s=1e-21 --set run.duration_s=3000");
  expectRefused(
      track,
      {"output.track_interval_s = 1e-21", "60000001 track samples", "allowed at most 50000000"},
      "track");
  const auto frames = shakebox("run " + config + " -o " + dir +
                               "/x.h5 -q --set box.amplitude_cm=0"
                               " --set output.frame_interval_s=1e-21 --set run.duration_s=3000");
  expectRefused(frames,
                {"output.frame_interval_s = 1e-21", "60000001 frames", "allowed at most 50000000"},
                "frames at rest");
  const auto phase = shakebox("run " + config + " -o " + dir +
                              "/x.h5 -q"
                              " --set output.frames_per_period=10000 --set run.duration_s=3000");
  expectRefused(phase, {"output.frames_per_period = 10000", "allowed at most 50000000"},
                "per period");
  EXPECT_FALSE(fs::exists(dir + "/x.h5"));
}

TEST(Signals, AreHonouredWithinASecondWhileSamplingEveryStep) {
  const std::string dir = testDir();
  const std::string config = write(dir + "/c.toml", kSmallBox);
  const std::string out = dir + "/busy.h5";
  Child run({"run", config, "-o", out, "-q", "--set", "output.track_interval_s=1e-21", "--set",
             "run.duration_s=200"},
            dir + "/run.log");
  ASSERT_TRUE(waitUntil([&] { return fs::exists(out + ".checkpoint"); }, 60)) << run.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_LT(secondsToHonour(run, SIGINT), 1.0);
  EXPECT_TRUE(run.exited(130)) << run.output();
  EXPECT_NE(run.output().find("continue with the same command and --resume"), std::string::npos)
      << run.output();
}

TEST(Signals, AreHonouredWithinASecondWhileSettling) {
  const std::string dir = testDir();
  // 950 grains settling for up to 30 s: long stretches if nothing looked.
  const std::string config = write(dir + "/c.toml", "[run]\nsettle_s = 30\n");
  Child run({"run", config, "-o", dir + "/s.h5", "-q"}, dir + "/run.log");
  ASSERT_TRUE(waitUntil([&] { return fs::exists(dir + "/s.h5"); }, 60)) << run.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_LT(secondsToHonour(run, SIGTERM), 1.0);
  EXPECT_TRUE(run.exited(130)) << run.output();
  EXPECT_NE(run.output().find("interrupted while settling"), std::string::npos) << run.output();
}

TEST(SpecialInputs, AFifoOrADeviceIsRefusedUnlessAsked) {
  const std::string dir = testDir();
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string config = write(dir + "/c.toml", "");
  const auto start = Clock::now();
  expectRefused(shakebox("run " + fifo + " -o " + dir + "/x.h5 -q"),
                {fifo, "is a FIFO (named pipe), not a config file", "--read-pipes"}, "fifo config");
  expectRefused(shakebox("run " + config + " -o " + dir + "/x.h5 -q --set initial.csv=" + fifo),
                {fifo, "FIFO", "initial-particles CSV"}, "fifo csv");
  expectRefused(shakebox("run " + config + " -o " + dir + "/x.h5 -q --read-pipes --from " + fifo),
                {fifo, "FIFO", "not a trajectory file", "read in place"}, "fifo --from");
  expectRefused(shakebox("inspect " + fifo), {fifo, "FIFO"}, "inspect fifo");
  expectRefused(shakebox("analyze " + fifo + " -o " + dir + "/a.h5 -q"), {fifo, "FIFO"},
                "analyze fifo");
  expectRefused(shakebox("render plot " + fifo + " --what flux -o " + dir + "/p.png"),
                {fifo, "FIFO"}, "render fifo");
  expectRefused(shakebox("run " + config + " -o " + dir + "/x.h5 -q --set initial.csv=/dev/zero"),
                {"/dev/zero", "is a character device"}, "/dev/zero");
  // Asked for, /dev/zero ends at the first line that is too long.
  expectRefused(shakebox("run " + config + " -o " + dir +
                         "/x.h5 -q --read-pipes --set initial.csv=/dev/zero"),
                {"/dev/zero", "a line of the initial-particles CSV is longer than 4 KiB"},
                "/dev/zero asked for");
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 30.0);
  EXPECT_FALSE(fs::exists(dir + "/x.h5"));
}

TEST(SpecialInputs, AFifoAskedForIsLeftOnASignal) {
  const std::string dir = testDir();
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string config = write(dir + "/c.toml", "");
  for (const int signal : {SIGINT, SIGTERM}) {
    // No writer ever comes: the config...
    Child as_config({"run", fifo, "-o", dir + "/x.h5", "-q", "--read-pipes"}, dir + "/a.log");
    ASSERT_TRUE(waitUntil([&] { return readPosition(as_config.pid(), fifo) >= 0; }, 30));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_LT(secondsToHonour(as_config, signal), 1.0);
    EXPECT_TRUE(as_config.exited(130)) << as_config.output();
    EXPECT_NE(as_config.output().find("interrupted while reading " + fifo), std::string::npos)
        << as_config.output();
    // ... and initial.csv.
    Child as_csv(
        {"run", config, "-o", dir + "/x.h5", "-q", "--read-pipes", "--set", "initial.csv=" + fifo},
        dir + "/b.log");
    ASSERT_TRUE(waitUntil([&] { return readPosition(as_csv.pid(), fifo) >= 0; }, 30));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_LT(secondsToHonour(as_csv, signal), 1.0);
    EXPECT_TRUE(as_csv.exited(130)) << as_csv.output();
    EXPECT_NE(as_csv.output().find("nothing was written"), std::string::npos) << as_csv.output();
  }
  EXPECT_FALSE(fs::exists(dir + "/x.h5"));
  EXPECT_FALSE(fs::exists(dir + "/x.h5.lock"));
}

TEST(Signals, AreHonouredWithinASecondWhileAHugeCsvIsRead) {
  const std::string dir = testDir();
  const std::string csv = dir + "/huge.csv";
  {
    std::ofstream out(csv);
    for (int k = 0; k < 2'300'000; ++k) out << "1.5,2.5,0,0,0,1.0,grain\n";
  }
  const std::string config = write(dir + "/c.toml", "");
  Child run({"run", config, "-o", dir + "/x.h5", "-q", "--set", "initial.csv=" + csv},
            dir + "/run.log");
  ASSERT_TRUE(waitUntil([&] { return readPosition(run.pid(), csv) > 0; }, 30))
      << "the run never started reading\n"
      << run.output();
  EXPECT_LT(readPosition(run.pid(), csv), static_cast<long long>(fs::file_size(csv)));
  EXPECT_LT(secondsToHonour(run, SIGINT), 1.0);
  EXPECT_TRUE(run.exited(130)) << run.output();
  EXPECT_NE(run.output().find("interrupted while reading " + csv), std::string::npos)
      << run.output();
  EXPECT_FALSE(fs::exists(dir + "/x.h5"));
}

TEST(SizeLimits, AConfigOrCsvTooLargeIsRefusedSayingTheLimit) {
  const std::string dir = testDir();
  const std::string big = write(dir + "/big.toml", "# " + std::string(17u << 20, 'x') + "\n");
  expectRefused(shakebox("run " + big + " -o " + dir + "/x.h5 -q"),
                {big, "the config file is 17 MiB; a config file may be at most 16 MiB"}, "config");
}

}  // namespace
}  // namespace shakebox::reliability
