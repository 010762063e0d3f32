// `shakebox study --check` and `shakebox compare` on the summaries of real
// small studies (issue 44): a third of the paper's box (320 grains, 20 cm,
// 16 s; tests/app/fixtures/small_box.toml), three packings per study. Other
// packings of the same system pass the statistical comparison; the same
// study shaken at 2.6 Hz instead of 3.0 (below the onset of the rolls)
// fails it, naming peak_flux. The study runs once here, so the whole test
// costs some ten one-core runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../common/command.h"

namespace shakebox::study {
namespace {

namespace fs = std::filesystem;
using testing::runCommand;

std::string checkDir() {
  const std::string d = testing::outputDir() + "/study/check";
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string writeStudy(const std::string& path, const std::string& seeds, double frequency_hz) {
  std::ofstream(path) << "name = \"small box\"\nconfig = \"" << SHAKEBOX_SOURCE_DIR
                      << "/tests/app/fixtures/small_box.toml\"\nseeds = " << seeds
                      << "\nmeasure = [\"peak_flux\", \"flux_depth_cm\", \"surface_cm\"]\n"
                      << "[window]\nskip_periods = 5\n[base]\n\"box.frequency_hz\" = "
                      << frequency_hz << "\n";
  return path;
}

std::string study(const std::string& file, const std::string& out, const std::string& more = "") {
  return testing::shakebox() + " study " + file + " -o " + out + " --jobs 2 " + more;
}

TEST(StudyCheck, OtherSeedsPassAndALowerFrequencyFailsNamingPeakFlux) {
  const std::string d = checkDir();
  const std::string expected = d + "/expected";
  auto r = runCommand(study(writeStudy(d + "/a.toml", "[1, 2, 3]", 3.0), expected));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // Other packings of the same system: each case's mean within 3 combined
  // standard errors.
  const std::string seeds = d + "/seeds";
  r = runCommand(study(writeStudy(d + "/b.toml", "[4, 5, 6]", 3.0), seeds));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = runCommand(testing::shakebox() + " compare " + expected + "/summary.csv " + seeds +
                 "/summary.csv --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output);
  EXPECT_TRUE(j["numbers"][0]["moved"].empty()) << r.output;

  // The same study recomputed from a copy of its cache: re-analysed and
  // redrawn, everything matches (figures, summary and every run's analysis).
  const std::string again = d + "/again";
  fs::create_directories(again);
  fs::copy(expected + "/cache", again + "/cache", fs::copy_options::recursive);
  r = runCommand(study(d + "/a.toml", again, "--check " + expected));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("**PASS**"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("summary.csv"), std::string::npos) << r.output;

  // 2.6 Hz: the packings are the cached ones (the drive acts after
  // settling), the rolls are gone, and the check fails naming peak_flux.
  const std::string slow = d + "/slow";
  fs::create_directories(slow);
  fs::copy(expected + "/cache", slow + "/cache", fs::copy_options::recursive);
  r = runCommand(study(writeStudy(d + "/c.toml", "[1, 2, 3]", 2.6), slow, "--check " + expected));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("Moved:\n- peak_flux [base]"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(slow + "/check/report.md"));
  r = runCommand(testing::shakebox() + " compare " + expected + "/summary.csv " + slow +
                 "/summary.csv --json");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  j = nlohmann::json::parse(r.output);
  bool peak_moved = false;
  for (const auto& m : j["numbers"][0]["moved"])
    peak_moved |= m.get<std::string>().rfind("peak_flux [", 0) == 0;
  EXPECT_TRUE(peak_moved) << j["numbers"][0]["moved"].dump();

  // --check must exist and stay apart from the output.
  r = runCommand(study(d + "/a.toml", d + "/never", "--check " + d + "/missing"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is not a folder"), std::string::npos) << r.output;
  r = runCommand(study(d + "/a.toml", expected, "--check " + expected));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("overlap"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d + "/never"));
}

}  // namespace
}  // namespace shakebox::study
