// `shakebox study --check` and `shakebox compare` on the summaries of real
// small studies (issue 44): a third of the paper's box (320 grains, 20 cm,
// 16 s; tests/app/fixtures/small_box.toml), three packings per study. Other
// packings of the same system pass the statistical comparison; the same
// study shaken at 2.6 Hz instead of 3.0 (below the onset of the rolls)
// fails it, naming peak_flux. The study runs once here, so the whole test
// costs some ten one-core runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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

// The rolls of real short runs of the same box (one packing, 16 s): at
// 3.0 Hz the bed rises in the middle and sinks at both walls, two rolls of
// 10 cm; at 2.6 Hz, below the onset, no flow passes the noise threshold.
// Runs in the Release pass only, as the ensembles above (StudyCheck.*).
TEST(StudyCheck, RollsOfRealShortRunsAboveAndBelowTheOnset) {
  // Its own folder: ctest runs the test above beside it, in check/.
  const std::string d = testing::outputDir() + "/study/check-rolls";
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string file = d + "/rolls.toml";
  std::ofstream(file) << "config = \"" << SHAKEBOX_SOURCE_DIR
                      << "/tests/app/fixtures/small_box.toml\"\nseeds = [1]\n"
                      << "measure = [\"roll_count\"]\n[window]\nskip_periods = 5\n"
                      << "[axes]\n\"box.frequency_hz\" = [2.6, 3.0]\n";
  const auto r = runCommand(study(file, d + "/out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(d + "/out/results.csv");
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row(1);
    for (char ch : line) {
      if (ch == ',')
        row.emplace_back();
      else
        row.back().push_back(ch);
    }
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 3u);
  auto value = [&](std::size_t row, const std::string& column) {
    const auto& h = rows[0];
    const auto at = std::find(h.begin(), h.end(), column);
    EXPECT_NE(at, h.end()) << column;
    return at == h.end() ? std::string("?") : rows[row][static_cast<std::size_t>(at - h.begin())];
  };
  EXPECT_EQ(value(1, "run"), "frequency_hz=2.6@s1");
  EXPECT_EQ(value(1, "roll_count"), "0");
  EXPECT_EQ(value(1, "roll_width_cm"), "");
  EXPECT_EQ(value(1, "roll_mode"), "");
  EXPECT_EQ(value(2, "run"), "frequency_hz=3.0@s1");
  EXPECT_EQ(value(2, "roll_count"), "2");
  EXPECT_EQ(value(2, "roll_width_cm"), "10");
  EXPECT_EQ(value(2, "roll_mode"), "2");
  // The wider of the two rolls: the up-flow's centre within a few cm of
  // the middle.
  EXPECT_GT(std::stod(value(2, "roll_width_max_cm")), 10.0);
  EXPECT_LT(std::stod(value(2, "roll_width_max_cm")), 13.0);
}

}  // namespace
}  // namespace shakebox::study
