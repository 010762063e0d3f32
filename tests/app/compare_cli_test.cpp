// `shakebox compare` end to end: PNGs and analysis files written here, the
// command run as a user's CI would, its exit code, report and diff images read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/results_io.h"
#include "render/png_io.h"
#include "tests/common/command.h"
#include "tests/common/temp_dir.h"

namespace shakebox {
namespace {

namespace fs = std::filesystem;
using testing::runCommand;

std::string compare(const std::string& args) {
  return testing::shakebox() + " compare " + args;
}

// A 40x30 picture: white, a blue bar and a black frame line.
render::Image picture() {
  render::Image im(40, 30);
  for (int y = 10; y < 20; ++y)
    for (int x = 5; x < 35; ++x) {
      std::uint8_t* p = im.at(x, y);
      p[0] = 0, p[1] = 114, p[2] = 178;
    }
  for (int x = 0; x < 40; ++x) {
    std::uint8_t* p = im.at(x, 0);
    p[0] = p[1] = p[2] = 0;
  }
  return im;
}

std::string writePicture(const fs::path& path, const render::Image& im) {
  fs::create_directories(path.parent_path());
  render::writePng(path.string(), im);
  return path.string();
}

// Pixels of a diff image drawn in red (differences): red above green.
std::vector<std::pair<int, int>> redPixels(const render::Image& diff) {
  std::vector<std::pair<int, int>> out;
  for (int y = 0; y < diff.height(); ++y)
    for (int x = 0; x < diff.width(); ++x)
      if (diff.at(x, y)[0] > diff.at(x, y)[1]) out.emplace_back(x, y);
  return out;
}

TEST(CompareImages, IdenticalImagesPass) {
  const testing::TempDir t("shakebox_compare_");
  const std::string a = writePicture(t.path() / "a.png", picture());
  const std::string b = writePicture(t.path() / "b.png", picture());
  const auto r = runCommand(compare(a + " " + b + " -o " + (t.path() / "diff").string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("**PASS**"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| a.png | 40x30 | 0.000 | 0 | 0 | pass |"), std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(t.path() / "diff/report.md"));
  EXPECT_FALSE(fs::exists(t.path() / "diff/a.diff.png"));  // only failing pairs get one
}

TEST(CompareImages, OneChangedPixelBeyondToleranceFailsWithItsDiff) {
  const testing::TempDir t("shakebox_compare_");
  render::Image changed = picture();
  std::uint8_t* p = changed.at(17, 23);  // white -> black: 255 levels in three channels
  p[0] = p[1] = p[2] = 0;
  const std::string a = writePicture(t.path() / "e/fig.png", picture());
  const std::string b = writePicture(t.path() / "a/fig.png", changed);
  const fs::path out = t.path() / "diff";
  const auto r = runCommand(compare(a + " " + b + " -o " + out.string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("**FAIL**"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| 255 | 1 | FAIL | fig.diff.png |"), std::string::npos) << r.output;
  const render::Image diff = render::readPng((out / "fig.diff.png").string()).image;
  ASSERT_EQ(diff.width(), 40);
  ASSERT_EQ(diff.height(), 30);
  const auto red = redPixels(diff);
  ASSERT_EQ(red.size(), 1u);
  EXPECT_EQ(red[0], std::make_pair(17, 23));
}

TEST(CompareImages, ChangesWithinToleranceAndTighterTolerances) {
  const testing::TempDir t("shakebox_compare_");
  render::Image changed = picture();
  changed.at(3, 3)[0] = 245;  // 10 levels in one channel of one pixel
  const std::string a = writePicture(t.path() / "a.png", picture());
  const std::string b = writePicture(t.path() / "b.png", changed);
  auto r = runCommand(compare(a + " " + b));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| 10 | 1 | pass |"), std::string::npos) << r.output;
  r = runCommand(compare(a + " " + b + " --max-channel 9"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
}

TEST(CompareImages, SizeMismatchAndOneSidedFilesAreReported) {
  const testing::TempDir t("shakebox_compare_");
  writePicture(t.path() / "e/same.png", picture());
  writePicture(t.path() / "a/same.png", picture());
  writePicture(t.path() / "e/sub/resized.png", picture());
  writePicture(t.path() / "a/sub/resized.png", render::Image(41, 30));
  writePicture(t.path() / "e/gone.png", picture());
  writePicture(t.path() / "a/new.png", picture());
  t.write("e/notes.txt", "not compared");
  const std::string e = (t.path() / "e").string(), a = (t.path() / "a").string();
  auto r = runCommand(compare(e + " " + a));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("| sub/resized.png | 40x30 expected, 41x30 actual"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("- missing in actual: gone.png"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("- not in expected: new.png"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 other file(s) not compared"), std::string::npos) << r.output;
  r = runCommand(compare(e + " " + a + " --json"));
  EXPECT_EQ(r.exit_code, 1);
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["passed"], false);
  EXPECT_EQ(j["failures"], 3);  // the resized image and the two one-sided files
  EXPECT_EQ(j["expected_only"], nlohmann::json::array({"gone.png"}));
  EXPECT_EQ(j["actual_only"], nlohmann::json::array({"new.png"}));
  ASSERT_EQ(j["images"].size(), 2u);
  EXPECT_EQ(j["images"][1]["name"], "sub/resized.png");
  EXPECT_EQ(j["images"][1]["same_size"], false);
  EXPECT_EQ(j["tolerance"]["max_rms"], 1.0);
  EXPECT_EQ(j["tolerance"]["max_channel"], 128);
}

// Bad input exits with 2, names the problem, and writes nothing.
void expectBadInput(const std::string& args, const std::string& message,
                    const fs::path& must_not_exist = {}) {
  const auto r = runCommand(compare(args));
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
  if (!must_not_exist.empty()) {
    EXPECT_FALSE(fs::exists(must_not_exist)) << must_not_exist;
  }
}

TEST(CompareBadInput, NonPngUnknownKindsMixedKindsAndMissingPaths) {
  const testing::TempDir t("shakebox_compare_");
  const std::string png = writePicture(t.path() / "ok.png", picture());
  const std::string fake = t.write("fake.png", "not a png").string();
  const std::string text = t.write("table.txt", "1,2,3").string();
  const fs::path out = t.path() / "out";
  const std::string o = " -o " + out.string();
  expectBadInput(png + " " + fake + o, "not a PNG file", out);
  expectBadInput(png + " " + text + o, "is neither a PNG image", out);
  expectBadInput(png + " " + t.path().string() + o, "mixed kinds", out);
  expectBadInput(png + " " + (t.path() / "nope.png").string() + o, "does not exist", out);
  analysis::AnalysisResults r;
  const std::string h5 = (t.path() / "a.h5").string();
  analysis::writeAnalysis(h5, r);
  expectBadInput(png + " " + h5 + o, "mixed kinds: '" + png + "' is an image", out);
  // A broken PNG inside a folder is bad input too, found before any diff is written.
  writePicture(t.path() / "e/fig.png", picture());
  render::Image changed = picture();
  changed.at(1, 1)[1] = 0;
  writePicture(t.path() / "a/fig.png", changed);
  t.write("e/z.png", "broken");
  t.write("a/z.png", "broken");
  expectBadInput((t.path() / "e").string() + " " + (t.path() / "a").string() + o, "z.png", out);
}

TEST(CompareBadInput, OutputFolderNeverOnOrAmongTheInputs) {
  const testing::TempDir t("shakebox_compare_");
  writePicture(t.path() / "e/fig.png", picture());
  writePicture(t.path() / "a/fig.png", render::Image(40, 30, {0, 0, 0, 255}));
  const std::string e = (t.path() / "e").string(), a = (t.path() / "a").string();
  expectBadInput(e + " " + a + " -o " + a, "is or holds the input");
  expectBadInput(e + " " + a + " -o " + t.path().string(), "is or holds the input");
  expectBadInput(e + " " + a + " -o " + e + "/diff", "lies inside the input folder",
                 t.path() / "e/diff");
  EXPECT_FALSE(fs::exists(t.path() / "a/fig.diff.png"));
  t.write("file", "x");
  expectBadInput(e + " " + a + " -o " + (t.path() / "file").string(), "is not a folder");
  // Apart from the inputs, the failing pair gets its diff image.
  const auto r = runCommand(compare(e + " " + a + " -o " + (t.path() / "d").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(fs::exists(t.path() / "d/fig.diff.png"));
}

TEST(CompareBadInput, UnreadableFolder) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any folder";
  const testing::TempDir t("shakebox_compare_");
  writePicture(t.path() / "e/fig.png", picture());
  writePicture(t.path() / "a/fig.png", picture());
  fs::permissions(t.path() / "a", fs::perms::none);
  expectBadInput((t.path() / "e").string() + " " + (t.path() / "a").string(), "cannot read folder");
  fs::permissions(t.path() / "a", fs::perms::owner_all);
}

analysis::AnalysisResults ringResults(double upper_force_dyn) {
  analysis::AnalysisResults r;
  r.grains = 100;
  r.box_width_cm = 20.0;
  r.has_force_ring = true;
  r.force_ring.blocks = 5;
  r.force_ring.whole = {100.0, 2.0, 50.0, 1.0, 10.0, 10};
  r.force_ring.lower = r.force_ring.whole;
  r.force_ring.upper = r.force_ring.whole;
  r.force_ring.upper.mean_force_dyn = upper_force_dyn;
  return r;
}

TEST(CompareNumbers, AnalysisFilesPassOrNameWhatMoved) {
  const testing::TempDir t("shakebox_compare_");
  const std::string e = (t.path() / "e.h5").string(), same = (t.path() / "same.h5").string(),
                    moved = (t.path() / "moved.h5").string();
  analysis::writeAnalysis(e, ringResults(100.0));
  analysis::writeAnalysis(same, ringResults(105.0));   // +1.8 sigma (combined 2 sqrt 2)
  analysis::writeAnalysis(moved, ringResults(120.0));  // +7.1 sigma
  auto r = runCommand(compare(e + " " + same));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = runCommand(compare(e + " " + moved + " --json"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["numbers"].size(), 1u);
  EXPECT_EQ(j["numbers"][0]["moved"],
            nlohmann::json::array({"force_ring.upper.mean_force_dyn (+7.1 sigma)"}));
  r = runCommand(compare(e + " " + moved + " --sigmas 8"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

// Study summaries (summary.csv of `shakebox study`), in folders beside other files.
TEST(CompareNumbers, StudySummariesCaseByCase) {
  const testing::TempDir t("shakebox_compare_");
  const std::string header =
      "case,box.frequency_hz,runs,failed,peak_flux_n,peak_flux_mean,peak_flux_sd,peak_flux_sem,"
      "peak_flux_ci_low,peak_flux_ci_high\n";
  fs::create_directories(t.path() / "e");
  fs::create_directories(t.path() / "a");
  t.write("e/summary.csv", header + "f2.6,2.6,3,0,3,0.5,0.3,0.2,0.2,0.8\n" +
                               "f3.0,3.0,3,0,3,35,2,1.2,33,37\n");
  t.write("a/summary.csv", header + "f2.6,2.6,3,0,3,0.4,0.3,0.2,0.2,0.8\n" +
                               "f3.0,3.0,3,0,3,20,2,1.2,18,22\n");
  t.write("a/results.csv", "run,case\n");  // not a summary: not compared
  const std::string e = (t.path() / "e").string(), a = (t.path() / "a").string();
  auto r = runCommand(compare(e + " " + a));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("## Numbers: summary.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("- peak_flux [f3.0] (-8.8 sigma)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("peak_flux [f2.6] ("), std::string::npos) << r.output;
  r = runCommand(compare(e + "/summary.csv " + e + "/summary.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  expectBadInput(e + "/summary.csv " + a + "/results.csv", "is not a study summary");
}

}  // namespace
}  // namespace shakebox
