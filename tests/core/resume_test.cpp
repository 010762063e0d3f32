// Checkpoint and resume through the executable: a run killed with SIGKILL at
// random moments, resumed as often as it takes, ends with the same data as
// an uninterrupted run, bit for bit; SIGTERM stops cleanly; a checkpoint
// never continues another run.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "../common/command.h"
#include "core/checkpoint.h"
#include "traj/reader.h"

extern char** environ;

namespace shakebox {
namespace {

using testing::outputDir;
using testing::runCommand;
using testing::shakebox;
namespace fs = std::filesystem;

const char* kConfig =
    "[box]\nwidth_cm = 16.0\nfrequency_hz = 3.0\n"
    "[grains]\ncount = 60\n"
    "[intruder]\nradius_cm = 2.0\n"
    "[run]\nsettle_s = 0.5\nduration_s = 12.0\nseed = 7\n"
    "[output]\nframes_per_period = 4\nforces = true\ncontacts = true\n"
    "checkpoint_interval_s = 0.02\n";

std::string writeConfig(const std::string& name, const std::string& text) {
  const std::string path = outputDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

void removeRun(const std::string& path) {
  for (const char* suffix : {"", ".checkpoint", ".checkpoint.tmp", ".resume.tmp"})
    fs::remove(path + suffix);
}

// Every particle dataset of every frame and every observable, compared exactly.
void expectSameData(const std::string& a_path, const std::string& b_path) {
  const traj::Reader a(a_path), b(b_path);
  ASSERT_EQ(a.frameCount(), b.frameCount());
  EXPECT_EQ(a.frameStep(), b.frameStep());
  EXPECT_EQ(a.frameTime_s(), b.frameTime_s());
  std::vector<double> va, vb;
  for (std::size_t f = 0; f < a.frameCount(); ++f) {
    a.position_cm(f, va), b.position_cm(f, vb);
    ASSERT_EQ(va, vb) << "position, frame " << f;
    a.velocity_cm_per_s(f, va), b.velocity_cm_per_s(f, vb);
    ASSERT_EQ(va, vb) << "velocity, frame " << f;
    a.angle_rad(f, va), b.angle_rad(f, vb);
    ASSERT_EQ(va, vb) << "angle, frame " << f;
    a.omega_rad_per_s(f, va), b.omega_rad_per_s(f, vb);
    ASSERT_EQ(va, vb) << "omega, frame " << f;
    a.force_dyn(f, va), b.force_dyn(f, vb);
    ASSERT_EQ(va, vb) << "force, frame " << f;
    ASSERT_EQ(a.hasContacts(), b.hasContacts());
    if (!a.hasContacts()) continue;
    traj::Contacts ca, cb;
    a.contacts(f, ca), b.contacts(f, cb);
    ASSERT_EQ(ca.pair, cb.pair) << "contacts, frame " << f;
    ASSERT_EQ(ca.normal_dyn, cb.normal_dyn) << "contacts, frame " << f;
    ASSERT_EQ(ca.shear_dyn, cb.shear_dyn) << "contacts, frame " << f;
    ASSERT_EQ(ca.branch_cm, cb.branch_cm) << "contacts, frame " << f;
    ASSERT_EQ(ca.overlap_cm, cb.overlap_cm) << "contacts, frame " << f;
  }
  for (const char* group :
       {traj::path::kBoxOffset, traj::path::kBoxVelocity, traj::path::kDrivePhase,
        traj::path::kDriveFrequency, traj::path::kIntruderPosition, traj::path::kIntruderVelocity,
        traj::path::kKineticEnergy, traj::path::kPotentialEnergy, traj::path::kEnergyAudit}) {
    const traj::Series sa = a.observable(group), sb = b.observable(group);
    EXPECT_GT(sa.size(), 0u) << group;
    EXPECT_EQ(sa.step, sb.step) << group;
    EXPECT_EQ(sa.time_s, sb.time_s) << group;
    EXPECT_EQ(sa.value, sb.value) << group;
  }
  EXPECT_EQ(a.configToml(), b.configToml());
}

pid_t spawnRun(const std::string& config, const std::string& out, bool resume) {
  std::string exe = shakebox();
  std::vector<std::string> args{exe, "run", config, "-o", out, "-q"};
  if (resume) args.push_back("--resume");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  return pid;
}

struct Reference {
  std::string config, path;
  double wall_s = 0;
};

// An uninterrupted run, one per test (ctest runs the tests in parallel).
const Reference& reference() {
  static const Reference r = [] {
    Reference ref;
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    ref.config = writeConfig("resume_" + name + ".toml", kConfig);
    ref.path = outputDir() + "/resume_" + name + "_reference.h5";
    removeRun(ref.path);
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = runCommand(shakebox() + " run " + ref.config + " -o " + ref.path + " -q");
    ref.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return ref;
  }();
  return r;
}

TEST(Resume, RunKilledAtRandomMomentsEndsBitForBitLikeAnUninterruptedRun) {
  const Reference& ref = reference();
  ASSERT_GT(ref.wall_s, 0.0);
  const std::string out = outputDir() + "/resume_killed.h5";
  removeRun(out);
  const unsigned seed = 20261212;
  std::mt19937 random(seed);
  // Kills anywhere in the run's life: while settling, between and during
  // checkpoints, while the trajectory is being rebuilt on resume. Each
  // attempt lasts at most a quarter of a whole run, so several land.
  std::uniform_real_distribution<double> delay(0.01, 0.25 * ref.wall_s);
  int kills = 0;
  for (int round = 0; round < 8; ++round) {
    const double wait_s = delay(random);
    const pid_t pid = spawnRun(ref.config, out, round > 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) ++kills;
    // Whatever the moment, what is on disk reads back.
    if (fs::exists(out + ".checkpoint")) {
      const traj::Reader r(out);
      (void)r.frameCount();
    }
    std::printf("round %d (seed %u): killed after %.3f s%s\n", round, seed, wait_s,
                WIFSIGNALED(status) ? "" : " (had already finished)");
  }
  EXPECT_GE(kills, 4) << "most kills land while the run is going";
  const auto done = runCommand(shakebox() + " run " + ref.config + " -o " + out + " -q --resume");
  ASSERT_EQ(done.exit_code, 0) << done.output;
  expectSameData(ref.path, out);
  EXPECT_FALSE(fs::exists(out + ".checkpoint.tmp"));
}

// A checkpoint taken at a step whose frame is still to be written (always
// the case for the one at the start of shaking): the resumed run writes that
// frame, forces included, as the uninterrupted run did.
TEST(Resume, ResumedWhereAFrameIsDueWritesItsForces) {
  // Only the checkpoint at the start of shaking and the final one.
  std::string text = kConfig;
  const std::string interval = "checkpoint_interval_s = 0.02";
  text.replace(text.find(interval), interval.size(), "checkpoint_interval_s = 1.0e6");
  const std::string config = writeConfig("resume_at_frame.toml", text);
  const std::string reference_path = outputDir() + "/resume_at_frame_reference.h5";
  const std::string out = outputDir() + "/resume_at_frame.h5";
  removeRun(reference_path);
  removeRun(out);
  const auto whole = runCommand(shakebox() + " run " + config + " -o " + reference_path + " -q");
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const pid_t pid = spawnRun(config, out, false);
  for (int k = 0; k < 20000 && !fs::exists(out + ".checkpoint"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  ASSERT_TRUE(fs::exists(out + ".checkpoint"));
  const auto done = runCommand(shakebox() + " run " + config + " -o " + out + " -q --resume");
  ASSERT_EQ(done.exit_code, 0) << done.output;
  expectSameData(reference_path, out);
}

TEST(Resume, SigtermSavesACheckpointAndExits130) {
  const Reference& ref = reference();
  const std::string out = outputDir() + "/resume_term.h5";
  removeRun(out);
  const pid_t pid = spawnRun(ref.config, out, false);
  // Until shaking has begun (the first checkpoint exists), then a little more.
  for (int k = 0; k < 2000 && !fs::exists(out + ".checkpoint"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::duration<double>(0.2 * ref.wall_s));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the run finished before the signal";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_LT(traj::Reader(out).frameCount(), traj::Reader(ref.path).frameCount());
  const auto done = runCommand(shakebox() + " run " + ref.config + " -o " + out + " -q --resume");
  ASSERT_EQ(done.exit_code, 0) << done.output;
  EXPECT_NE(done.output.find("resumed at shaking step"), std::string::npos) << done.output;
  expectSameData(ref.path, out);
}

TEST(Resume, AFinishedRunIsLeftAloneAndCanBeExtended) {
  const Reference& ref = reference();
  const std::string out = outputDir() + "/resume_extend.h5";
  removeRun(out);
  const std::string cmd = shakebox() + " run " + ref.config + " -o " + out + " -q";
  ASSERT_EQ(runCommand(cmd + " --set run.duration_s=6.0").exit_code, 0);
  const auto again = runCommand(cmd + " --set run.duration_s=6.0 --resume");
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(again.output.find("nothing to do"), std::string::npos) << again.output;
  // 6 s, then extended to the reference's 12 s: the same as 12 s at once.
  const auto extended = runCommand(cmd + " --resume");
  ASSERT_EQ(extended.exit_code, 0) << extended.output;
  expectSameData(ref.path, out);
}

TEST(Resume, ACheckpointDoesNotContinueAnotherRun) {
  const Reference& ref = reference();
  const std::string out = outputDir() + "/resume_other.h5";
  removeRun(out);
  const std::string cmd = shakebox() + " run " + ref.config + " -o " + out + " -q";
  ASSERT_EQ(runCommand(cmd + " --set run.duration_s=1.0").exit_code, 0);
  const auto other = runCommand(cmd + " --set run.duration_s=2.0 --set contact.mu=0.4 --resume");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.output.find("contact.mu = 0.5"), std::string::npos) << other.output;
  EXPECT_NE(other.output.find("contact.mu = 0.4"), std::string::npos) << other.output;
  const auto shorter = runCommand(cmd + " --set run.duration_s=0.5 --resume");
  EXPECT_EQ(shorter.exit_code, 2);
  EXPECT_NE(shorter.output.find("run.duration_s"), std::string::npos) << shorter.output;
  // A damaged checkpoint is named, not trusted.
  std::ofstream(out + ".checkpoint") << "not a checkpoint";
  const auto damaged = runCommand(cmd + " --set run.duration_s=2.0 --resume");
  EXPECT_EQ(damaged.exit_code, 2);
  EXPECT_NE(damaged.output.find(out + ".checkpoint"), std::string::npos) << damaged.output;
  // One whose memory order names a grain twice: refused before the
  // trajectory is touched.
  ASSERT_EQ(runCommand(cmd + " --set run.duration_s=1.0").exit_code, 0);
  Checkpoint bad = loadCheckpoint(out + ".checkpoint");
  bad.loop.complete = false;
  bad.simulation.id_of_place[1] = bad.simulation.id_of_place[0];
  saveCheckpoint(out + ".checkpoint", bad);
  const auto before = fs::file_size(out);
  const auto twice = runCommand(cmd + " --set run.duration_s=2.0 --resume");
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.output.find(out + ".checkpoint"), std::string::npos) << twice.output;
  EXPECT_NE(twice.output.find("id_of_place"), std::string::npos) << twice.output;
  EXPECT_EQ(fs::file_size(out), before);
  // No checkpoint at all: --resume starts from the beginning and says so.
  removeRun(out);
  const auto fresh = runCommand(cmd + " --set run.duration_s=1.0 --resume");
  EXPECT_EQ(fresh.exit_code, 0);
  EXPECT_NE(fresh.output.find("started from the beginning"), std::string::npos) << fresh.output;
}

}  // namespace
}  // namespace shakebox
