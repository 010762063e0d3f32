// Issue 43, case 2: an output that is one of the command's inputs, by
// identity and not spelling (the same name, ./x, a symlink, a hard link), or
// a file derived from the output (the sidecar) landing on one, is refused
// with exit 2 before anything is written; every input keeps every byte.
#include <gtest/gtest.h>

#include "tests/reliability/support.h"
#include "traj/reader.h"

namespace shakebox::reliability {
namespace {

const char* kTiny =
    "[box]\nwidth_cm = 12.0\n[grains]\ncount = 20\n"
    "[run]\nsettle_s = 0.05\nduration_s = 0.4\n[output]\nframes_per_period = 2\n";

struct Made {
  std::string dir, config, trajectory, analysis;
};

Made make() {
  Made m;
  m.dir = testDir();
  m.config = write(m.dir + "/keep.toml", kTiny);
  m.trajectory = m.dir + "/long.h5";
  m.analysis = m.dir + "/a.h5";
  const auto r = shakebox("run " + m.config + " -o " + m.trajectory + " -q");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto a = shakebox("analyze " + m.trajectory + " -o " + m.analysis + " --from-period 0 -q");
  EXPECT_EQ(a.exit_code, 0) << a.output;
  return m;
}

TEST(OutputIsAnInput, RunOntoItsConfigIsRefusedWhateverTheSpelling) {
  const Made m = make();
  fs::create_symlink(m.config, m.dir + "/link.toml");
  fs::create_hard_link(m.config, m.dir + "/hard.toml");
  const Unchanged inputs{m.config};
  for (const std::string& out :
       {m.config, m.dir + "/./keep.toml", m.dir + "/link.toml", m.dir + "/hard.toml"}) {
    const auto r = shakebox("run " + m.config + " -o " + out + " -q");
    expectRefused(r, {"-o " + out, "the config file", "would destroy an input"}, out);
  }
  // From the folder itself: "keep.toml" and "./keep.toml".
  const auto here = testing::runCommand("cd " + m.dir + " && " + testing::shakebox() +
                                        " run keep.toml -o ./keep.toml -q");
  expectRefused(here, {"-o ./keep.toml", "the same file as the config file keep.toml"}, "./x");
  inputs.expect("run -o CONFIG");
}

TEST(OutputIsAnInput, RunFromATrajectoryOntoItselfIsRefused) {
  const Made m = make();
  const std::size_t frames = traj::Reader(m.trajectory).frameCount();
  const Unchanged inputs{m.trajectory, m.config};
  const auto r =
      shakebox("run " + m.config + " --from " + m.trajectory + " -o " + m.trajectory + " -q");
  expectRefused(r, {"-o " + m.trajectory, "--from", "would destroy an input"}, "--from X -o X");
  inputs.expect("run --from X -o X");
  EXPECT_EQ(traj::Reader(m.trajectory).frameCount(), frames);
}

TEST(OutputIsAnInput, RunOntoItsInitialCsvIsRefused) {
  const std::string dir = testDir();
  const std::string csv = write(dir + "/p.csv", "5,5,0,0,0,1.0,grain\n");
  const std::string config = write(dir + "/c.toml", "[grains]\ncount = 1\n[box]\nwidth_cm = 10\n");
  const Unchanged inputs{csv, config};
  const auto r = shakebox("run " + config + " --set initial.csv=" + csv + " -o " + csv + " -q");
  expectRefused(r, {"-o " + csv, "initial.csv"}, "-o CSV");
  inputs.expect("run -o CSV");
}

TEST(OutputIsAnInput, ASidecarLandingOnTheTrajectoryOrAnInputIsRefused) {
  const std::string dir = testDir();
  const std::string config = write(dir + "/tiny.toml", kTiny);
  // -o t.xmf: the sidecar of t.xmf is t.xmf itself.
  const auto r = shakebox("run " + config + " -o " + dir + "/t.xmf -q");
  expectRefused(r, {"the ParaView sidecar " + dir + "/t.xmf", "-o"}, "-o t.xmf");
  EXPECT_FALSE(fs::exists(dir + "/t.xmf"));
  // A config named like the sidecar of the output.
  const std::string xmf_config = write(dir + "/u.xmf", kTiny);
  const Unchanged inputs{xmf_config};
  const auto u = shakebox("run " + xmf_config + " -o " + dir + "/u.h5 -q");
  expectRefused(u, {"the ParaView sidecar " + dir + "/u.xmf", "the config file"}, "config u.xmf");
  EXPECT_FALSE(fs::exists(dir + "/u.h5"));
  inputs.expect("sidecar onto config");
}

TEST(OutputIsAnInput, AnalyzeAndRenderOntoTheirInputsAreRefused) {
  const Made m = make();
  fs::create_symlink(m.trajectory, m.dir + "/traj-link.h5");
  const Unchanged inputs{m.trajectory, m.analysis};
  expectRefused(shakebox("analyze " + m.trajectory + " -o " + m.trajectory + " -q"),
                {"-o " + m.trajectory, "the trajectory"}, "analyze -o TRAJ");
  expectRefused(shakebox("analyze " + m.trajectory + " -o " + m.dir + "/traj-link.h5 -q"),
                {"the same file as the trajectory"}, "analyze -o LINK");
  expectRefused(
      shakebox("analyze " + m.trajectory + " --pair " + m.analysis + " -o " + m.analysis + " -q"),
      {"--pair"}, "analyze -o PAIR");
  expectRefused(shakebox("render snapshot " + m.trajectory + " -o " + m.trajectory),
                {"-o " + m.trajectory, "the trajectory"}, "render snapshot -o TRAJ");
  expectRefused(shakebox("render field " + m.analysis + " -o " + m.analysis),
                {"-o " + m.analysis, "the analysis file"}, "render field -o ANALYSIS");
  expectRefused(
      shakebox("render field " + m.analysis + " --over " + m.trajectory + " -o " + m.trajectory),
      {"--over"}, "render field -o OVER");
  expectRefused(shakebox("render plot " + m.analysis + " --what flux -o " + m.analysis),
                {"-o " + m.analysis}, "render plot -o ANALYSIS");
  fs::create_symlink(m.trajectory, m.dir + "/traj-link.mp4");
  expectRefused(shakebox("render movie " + m.trajectory + " -o " + m.dir + "/traj-link.mp4 -q"),
                {"is the input trajectory"}, "render movie -o LINK");
  expectRefused(shakebox("repair " + m.trajectory + " -o " + m.dir + "/traj-link.h5"),
                {"is the input"}, "repair -o LINK");
  expectRefused(shakebox("repair " + m.trajectory + " -o " + m.dir + "/r.xmf"),
                {"the ParaView sidecar", "is also -o"}, "repair -o X.xmf");
  EXPECT_FALSE(fs::exists(m.dir + "/r.xmf"));
  inputs.expect("analyze/render/repair onto inputs");
}

// Existing outputs are replaced only by complete ones: a run into an
// existing trajectory writes beside it and renames at the end.
TEST(ExistingOutput, ARunReplacesItOnlyWhenComplete) {
  const Made m = make();
  const std::string before = readAll(m.trajectory);
  // A second run that fails (a runaway, exit 3) leaves the old file as it was.
  const auto bad = shakebox("run " + m.config + " -o " + m.trajectory +
                            " -q --set contact.stiffness_g_per_s2=1 --set run.settle_s=0"
                            " --set run.duration_s=2");
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  EXPECT_NE(bad.output.find(m.trajectory + ".partial holds"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("from an earlier run, is left as it was"), std::string::npos)
      << bad.output;
  EXPECT_TRUE(readAll(m.trajectory) == before);
  // One that completes replaces it, and says so.
  const auto good = shakebox("run " + m.config + " -o " + m.trajectory + " --set run.seed=9");
  EXPECT_EQ(good.exit_code, 0) << good.output;
  EXPECT_NE(good.output.find("replaced the earlier"), std::string::npos) << good.output;
  EXPECT_FALSE(readAll(m.trajectory) == before);
  EXPECT_FALSE(fs::exists(m.trajectory + ".partial"));
  EXPECT_FALSE(fs::exists(m.trajectory + ".lock"));
  // Analyze replaces its file through a partial one too.
  const std::string analysis_before = readAll(m.analysis);
  const auto again =
      shakebox("analyze " + m.trajectory + " -o " + m.analysis + " --from-period 0 -q");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_FALSE(fs::exists(m.analysis + ".partial"));
}

}  // namespace
}  // namespace shakebox::reliability
