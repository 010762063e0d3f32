// What a new user meets at the command line: --version, a mistyped
// subcommand, progress in a batch log, and summaries as JSON on stdout.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

#include "../common/command.h"

namespace shakebox {
namespace {

using testing::outputDir;
using testing::runCommand;
using testing::shakebox;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

const char* kSmall =
    "[box]\nwidth_cm = 16.0\nfrequency_hz = 3.0\n[grains]\ncount = 60\n"
    "[run]\nsettle_s = 0.3\nduration_s = 1.0\nseed = 7\n";

std::string smallConfig() {
  const std::string path = outputDir() + "/habits_small.toml";
  std::ofstream(path) << kSmall;
  return path;
}

TEST(CliHabits, VersionNamesTheProgramAndTheCommit) {
  const auto r = runCommand(shakebox() + " --version");
  EXPECT_EQ(r.exit_code, 0);
  // The second line says whether MPI is built in (docs/mpi.md).
  EXPECT_TRUE(std::regex_match(
      r.output,
      std::regex(R"(shakebox \d+\.\d+\.\d+ \(\S+\)\nMPI: (Open MPI v\S+|not built in .*)\n)")))
      << r.output;
}

TEST(CliHabits, MistypedSubcommandsGetASuggestion) {
  const auto run = runCommand(shakebox() + " runn config.toml");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("unknown command 'runn' for 'shakebox'; did you mean 'run'?"),
            std::string::npos)
      << run.output;
  const auto movie = runCommand(shakebox() + " render moive traj.h5 -o x.mp4");
  EXPECT_EQ(movie.exit_code, 2);
  EXPECT_NE(movie.output.find("'moive' for 'shakebox render'; did you mean 'movie'?"),
            std::string::npos)
      << movie.output;
  const auto far = runCommand(shakebox() + " xyzzy");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_EQ(far.output.find("did you mean"), std::string::npos) << far.output;
  EXPECT_NE(far.output.find("(commands: run, analyze, inspect, render, figures"),
            std::string::npos)
      << far.output;
  // Right words pass through to the command's own checks.
  EXPECT_EQ(runCommand(shakebox() + " run --help").exit_code, 0);
}

TEST(CliHabits, ABatchLogGetsProgressLinesAndStdoutTheSummary) {
  const std::string err = outputDir() + "/habits_progress.err";
  const std::string out = outputDir() + "/habits_progress.out";
  // (runCommand adds 2>&1: the group keeps the streams apart.)
  const auto r =
      runCommand("(SHAKEBOX_PROGRESS_S=0.05 " + shakebox() + " run " + smallConfig() + " -o " +
                 outputDir() + "/habits_progress.h5 2>" + err + " >" + out + ")");
  ASSERT_EQ(r.exit_code, 0) << slurp(err);
  const std::string log = slurp(err);
  EXPECT_TRUE(std::regex_search(
      log,
      std::regex(R"(shakebox run: progress: shaking t = [0-9.]+ / 1\.00 s  \d+ steps/s  ETA)")))
      << log;
  EXPECT_EQ(log.find('\r'), std::string::npos) << "a log gets lines, not a redrawn line";
  EXPECT_EQ(log.find("particles ("), std::string::npos) << "the summary belongs on stdout";
  EXPECT_NE(slurp(out).find("shakebox run: 116 particles (60 grains"), std::string::npos)
      << slurp(out);
}

TEST(CliHabits, QuietMeansNoProgress) {
  const std::string err = outputDir() + "/habits_quiet.err";
  ASSERT_EQ(runCommand("(SHAKEBOX_PROGRESS_S=0.05 " + shakebox() + " run " + smallConfig() +
                       " -q -o " + outputDir() + "/habits_quiet.h5 2>" + err + " >/dev/null)")
                .exit_code,
            0);
  EXPECT_EQ(slurp(err).find("progress"), std::string::npos) << slurp(err);
}

TEST(CliHabits, RunJsonIsOneObjectOnStdout) {
  const std::string out = outputDir() + "/habits_json.out";
  const auto r = runCommand("(" + shakebox() + " run " + smallConfig() + " -q --json -o " +
                            outputDir() + "/habits_json.h5 >" + out + ")");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string json = slurp(out);
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.substr(json.size() - 2), "}\n");
  EXPECT_EQ(std::count(json.begin(), json.end(), '\n'), 1) << json;
  EXPECT_NE(json.find("\"grains\":60"), std::string::npos) << json;
  EXPECT_NE(json.find("\"frames\":4,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"failure\":\"\""), std::string::npos) << json;
}

}  // namespace
}  // namespace shakebox
