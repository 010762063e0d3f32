// The soak of issue 43: SIGKILL, SIGTERM and SIGINT at random moments of run
// and --resume cycles on a small box -- while the input CSV is read, while
// settling, while shaking and checkpointing, while a resumed trajectory is
// rebuilt, while an older output is being replaced -- and every final
// trajectory the same, dataset for dataset under /particles and
// /observables, as the uninterrupted run's.
//
// SHAKEBOX_SOAK_MOMENTS sets how many signals land (default 12, for CI;
// scripts/soak runs 200), SHAKEBOX_SOAK_SEED the sequence of moments.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "tests/reliability/support.h"
#include "traj/reader.h"

namespace shakebox::reliability {
namespace {

using Clock = std::chrono::steady_clock;

int momentsWanted() {
  const char* text = std::getenv("SHAKEBOX_SOAK_MOMENTS");
  return text != nullptr && std::atoi(text) > 0 ? std::atoi(text) : 12;
}

unsigned seedWanted() {
  const char* text = std::getenv("SHAKEBOX_SOAK_SEED");
  return text != nullptr && *text != '\0' ? static_cast<unsigned>(std::strtoul(text, nullptr, 10))
                                          : 20261224u;
}

// The small box's packing as an initial-particles CSV, after enough comment
// lines that reading it takes a while (a window for signals).
std::string paddedCsv(const std::string& dir) {
  const std::string config = write(dir + "/lattice.toml", kSmallBox);
  const std::string lattice = dir + "/lattice.h5";
  const auto r = shakebox("run " + config + " -o " + lattice +
                          " -q --set run.settle_s=0 --set run.duration_s=0");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const traj::Reader reader(lattice);
  std::vector<double> xy;
  reader.position_cm(0, xy);
  std::ofstream csv(dir + "/soak.csv");
  for (int k = 0; k < 150'000; ++k) csv << "# padding so that reading takes a moment ...........\n";
  csv << "x_cm,y_cm,vx_cm_per_s,vy_cm_per_s,omega_rad_per_s,radius_cm,kind\n";
  csv.precision(17);
  for (std::size_t p = 0; p < reader.particleCount(); ++p) {
    const int species = reader.species()[p];
    if (species == 2) continue;  // walls: the config's
    csv << xy[2 * p] << "," << xy[2 * p + 1] << ",0,0,0," << reader.radius_cm()[p] << ","
        << (species == 1 ? "intruder" : "grain") << "\n";
  }
  return dir + "/soak.csv";
}

struct Tally {
  int landed = 0, killed = 0, stopped = 0, finished_first = 0, trials = 0;
};

TEST(Soak, RandomSignalsOverRunAndResumeCyclesChangeNoByte) {
  const std::string dir = testDir();
  const std::string csv = paddedCsv(dir);
  const std::string config =
      write(dir + "/soak.toml", std::string(kSmallBox) + "[initial]\ncsv = \"" + csv + "\"\n");
  const std::string reference = dir + "/reference.h5";
  const auto t0 = Clock::now();
  const auto whole = shakebox("run " + config + " -o " + reference + " -q");
  const double whole_s = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const std::string older = dir + "/lattice.h5";  // an older output to be replaced

  const int wanted = momentsWanted();
  const unsigned seed = seedWanted();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> anywhere(0.0, whole_s), early(0.0, 0.15);
  const int signals[] = {SIGKILL, SIGTERM, SIGINT};
  Tally tally;
  while (tally.landed < wanted) {
    const std::string out = dir + "/trial" + std::to_string(tally.trials) + ".h5";
    if (tally.trials % 3 == 1) fs::copy_file(older, out);
    ++tally.trials;
    bool done = false;
    for (int attempt = 0; attempt < 6 && !done && tally.landed < wanted; ++attempt) {
      // A quarter of the moments early in a process's life: reading its inputs.
      const double delay = random() % 4 == 0 ? early(random) : anywhere(random);
      const int signal = signals[random() % 3];
      Child run({"run", config, "-o", out, "-q", "--resume"}, out + ".log");
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      ::kill(run.pid(), signal);
      run.wait();
      if (run.exited(0)) {
        ++tally.finished_first;
        done = true;
        continue;
      }
      ASSERT_TRUE(run.killed() || run.exited(130))
          << "signal " << signal << " after " << delay << " s: " << run.output();
      ++tally.landed;
      ++(run.killed() ? tally.killed : tally.stopped);
    }
    if (!done) {
      const auto rest = shakebox("run " + config + " -o " + out + " -q --resume");
      ASSERT_EQ(rest.exit_code, 0) << rest.output;
    }
    EXPECT_EQ(compareTrajectories(reference, out), "") << out;
    for (const char* left :
         {".lock", ".partial", ".resume.tmp", ".partial.resume.tmp", ".checkpoint.tmp"})
      EXPECT_FALSE(fs::exists(out + left)) << out << left;
  }
  std::printf(
      "soak (seed %u): %d signals landed over %d trials (%d SIGKILL, %d SIGTERM/SIGINT "
      "honoured with exit 130), %d came after the run had finished; every final "
      "trajectory identical to the uninterrupted run's\n",
      seed, tally.landed, tally.trials, tally.killed, tally.stopped, tally.finished_first);
  EXPECT_GE(tally.landed, wanted);
}

}  // namespace
}  // namespace shakebox::reliability
