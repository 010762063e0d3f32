// `shakebox compare` on real results: short runs of a small box analysed by
// `shakebox analyze`, and `shakebox figures --check` on the fixture profile.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "render/png_io.h"
#include "tests/common/command.h"

namespace shakebox {
namespace {

namespace fs = std::filesystem;
using testing::runCommand;

const std::string kConfig = std::string(SHAKEBOX_SOURCE_DIR) + "/tests/app/fixtures/small_box.toml";

std::string dir(const std::string& name) {
  const std::string d =
      testing::outputDir() + "/compare-" + name + "-" + std::to_string(::getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs the small box with `overrides` and analyses it (5 periods skipped,
// then all that follow); returns the analysis file.
std::string analysedRun(const std::string& d, const std::string& name,
                        const std::string& overrides) {
  const std::string traj = d + "/" + name + ".traj.h5", out = d + "/" + name + ".h5";
  auto r =
      runCommand(testing::shakebox() + " run " + kConfig + " -o " + traj + " --quiet " + overrides);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = runCommand(testing::shakebox() + " analyze " + traj + " -o " + out +
                 " -q --from-period 5 --periods 1000");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

// Two packings (seeds) of the same system differ grain by grain, yet their
// flux profiles agree within the block errors; the same system shaken at
// 2.6 Hz instead of 3.0 (below the onset of the rolls, SPEC §6 claim 1) moves
// Φ(D). The second half is what shows the first could fail.
TEST(CompareRuns, OtherSeedPassesAndAChangeOfPhysicsFails) {
  const std::string d = dir("runs");
  const std::string seed1 = analysedRun(d, "seed1", "--set run.seed=1");
  const std::string seed2 = analysedRun(d, "seed2", "--set run.seed=2");
  const std::string slow = analysedRun(d, "slow", "--set run.seed=1 --set box.frequency_hz=2.6");
  auto r = runCommand(testing::shakebox() + " compare " + seed1 + " " + seed2 + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output);
  const auto& phi = j["numbers"][0]["profiles"][0];
  EXPECT_EQ(phi["name"], "flux.phi");
  EXPECT_EQ(phi["agreement"], "consistent");
  EXPECT_GE(phi["lines"].get<int>(), 70) << phi.dump();  // lines below the surface compared

  r = runCommand(testing::shakebox() + " compare " + seed1 + " " + slow + " --json");
  ASSERT_EQ(r.exit_code, 1) << r.output;
  j = nlohmann::json::parse(r.output);
  const auto moved = j["numbers"][0]["moved"];
  ASSERT_EQ(moved.size(), 1u) << moved.dump();
  EXPECT_EQ(moved[0].get<std::string>().rfind("flux.phi (", 0), 0u) << moved.dump();
  EXPECT_LT(j["numbers"][0]["profiles"][0]["consistent_fraction"].get<double>(), 0.9);
  // The Markdown report says the same for people.
  r = runCommand(testing::shakebox() + " compare " + seed1 + " " + slow);
  EXPECT_NE(r.output.find("Moved:\n- flux.phi ("), std::string::npos) << r.output;
}

TEST(FiguresCheck, RecomputedFiguresMatchAndATamperedOneFails) {
  const std::string d = dir("figures");
  const std::string figures =
      testing::shakebox() + " figures --profile fixture --only window_f3.0_none --jobs 1 ";
  auto r = runCommand(figures + "-o " + d + "/expected");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The recomputation starts from the same cached runs: it re-analyses and
  // redraws, and the engine is deterministic, so everything matches.
  fs::create_directories(d + "/actual");
  fs::copy(d + "/expected/cache", d + "/actual/cache", fs::copy_options::recursive);
  r = runCommand(figures + "-o " + d + "/actual --check " + d + "/expected");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("**PASS**"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("## Numbers: analysis/window_f3.0_none@s1.h5"), std::string::npos)
      << r.output;
  // Expectations with one figure changed: the check fails and leaves its diff.
  std::string png;
  for (const auto& e : fs::directory_iterator(d + "/expected"))
    if (e.path().extension() == ".png") png = e.path().filename().string();
  ASSERT_FALSE(png.empty());
  render::PngFile file = render::readPng(d + "/expected/" + png);
  for (int x = 0; x < 20; ++x) file.image.at(x, 5)[1] = 0;
  render::writePng(d + "/expected/" + png, file.image);
  r = runCommand(figures + "-o " + d + "/actual --check " + d + "/expected");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  fs::path diff = fs::path(d) / "actual/check" / png;
  diff.replace_extension(".diff.png");
  EXPECT_TRUE(fs::exists(diff)) << diff;
  // --check must never be the folder the recomputation writes to.
  r = runCommand(figures + "-o " + d + "/expected --check " + d + "/expected");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("overlap"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace shakebox
