// Figure regression: every figure drawn from committed fixture data
// (figures/fixtures/analysis, made by figures/fixtures/make-fixtures) against
// the golden PNGs in figures/golden/, and a short deterministic run whose
// analysis is compared with committed reference numbers.
//
// Regenerate goldens and reference numbers (in a commit that says why):
//   SHAKEBOX_UPDATE_GOLDEN=1 build/tests/figures/figures_tests
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../common/command.h"
#include "analysis/results_io.h"
#include "core/run.h"
#include "figures/claims.h"
#include "figures/draw.h"
#include "figures/plan.h"
#include "figures/report.h"
#include "figures/study.h"
#include "render/image_compare.h"
#include "render/png_io.h"

namespace shakebox::figures {
namespace {

namespace fs = std::filesystem;

const std::string kFigures = SHAKEBOX_FIGURES_DIR;

bool updating() {
  const char* v = std::getenv("SHAKEBOX_UPDATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

TEST(FigureRegression, EveryFigureMatchesItsGolden) {
  const Profile profile = loadProfile(kFigures, "fixture");
  const Study study = loadStudy(kFigures + "/fixtures/analysis", profile);
  ASSERT_FALSE(study.runs.empty()) << "no fixtures: run figures/fixtures/make-fixtures";
  const std::string out = testing::outputDir() + "/figures";
  fs::create_directories(out);
  const auto drawn = drawFigures(study, out);
  ASSERT_EQ(drawn.size(), 11u);
  // The goldens' tolerance (render/image_compare.h says why): room for
  // another Mesa build rasterising an edge differently, while a moved line, a
  // missing series or new text fails.
  const render::Tolerance tolerance = render::kDefaultTolerance;
  for (const DrawnFigure& f : drawn) {
    EXPECT_TRUE(f.drawn) << f.file << ": " << f.why_not;
    if (!f.drawn) continue;
    const render::PngFile png = render::readPng(out + "/" + f.file);
    const render::GoldenCheck check = render::checkAgainstGolden(
        png.image, kFigures + "/golden/" + f.file, out, tolerance, updating());
    EXPECT_TRUE(check.passed) << f.file << ": " << check.message;
  }
}

TEST(FigureRegression, ClaimsAreEvaluatedOnTheFixtures) {
  const Study study = loadStudy(kFigures + "/fixtures/analysis", loadProfile(kFigures, "fixture"));
  const auto claims = evaluateClaims(study);
  ASSERT_EQ(claims.size(), 8u);
  for (const Claim& c : claims) {
    EXPECT_FALSE(c.ours.empty()) << "claim " << c.number;
    EXPECT_FALSE(c.why.empty()) << "claim " << c.number;
    EXPECT_EQ(c.why.find("runs missing"), std::string::npos)
        << "claim " << c.number << ": " << c.why;
  }
}

// A run a later call found cached keeps the wall time its simulation took
// (cache/speed.tsv) in the report's runs table; one without a record says
// only that it was cached.
TEST(FiguresReport, KeepsACachedRunsEarlierWallTime) {
  Study study = loadStudy(kFigures + "/fixtures/analysis", loadProfile(kFigures, "fixture"));
  ASSERT_GE(study.runs.size(), 2u);
  study.runs[0].cached = study.runs[0].wall_recorded = true;
  study.runs[0].wall_s = 12.5;
  study.runs[1].cached = true;
  ReportContext context;
  context.figures_dir = kFigures;
  context.command = "shakebox figures (test)";
  const std::string path = testing::outputDir() + "/report-cached.md";
  writeReport(path, study, {}, context);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string md = text.str();
  EXPECT_NE(md.find("| wall time of its simulation |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 12.5 s (cached: an earlier call) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| cached |"), std::string::npos) << md;
}

// The smallest scenario of the pipeline, run for real: a few periods of a
// small box at 3.0 Hz. The engine is deterministic, so on this toolchain
// (Debian 12, g++ 12, -ffp-contract=off) the numbers are reproduced to the
// last bits; the tolerance 1e-9 (relative) only absorbs printing. A change of
// compiler or of the physics changes them (the dynamics is chaotic) and needs
// new reference numbers, in a commit that says why.
TEST(NumericRegression, SmallestScenarioMatchesReferenceNumbers) {
  const std::string out = testing::outputDir() + "/numeric";
  fs::remove_all(out);
  const auto r =
      testing::runCommand(testing::shakebox() +
                          " figures --profile fixture --only window_f3.0_none --jobs 1 -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const analysis::AnalysisResults a =
      analysis::readAnalysis(out + "/analysis/window_f3.0_none@s1.h5");
  ASSERT_TRUE(a.has_flux);
  ASSERT_TRUE(a.has_velocity_field);
  std::map<std::string, double> measured;
  measured["surface_height_cm"] = a.flux.surface.mean_cm;
  for (std::size_t k = 0; k < a.flux.phi_particles_per_period.size(); k += 8)
    measured["phi_" + std::to_string(k)] = a.flux.phi_particles_per_period[k];
  double sum_vx = 0, sum_vy = 0, sum_speed = 0;
  for (std::size_t k = 0; k < a.velocity_field.vx_cm_per_s.size(); ++k) {
    sum_vx += a.velocity_field.vx_cm_per_s[k];
    sum_vy += a.velocity_field.vy_cm_per_s[k];
    sum_speed += a.velocity_field.speed_cm_per_s[k];
  }
  measured["field_sum_vx"] = sum_vx;
  measured["field_sum_vy"] = sum_vy;
  measured["field_sum_speed"] = sum_speed;

  const std::string reference = kFigures + "/reference/window_f3.0_none_fixture.csv";
  if (updating()) {
    std::ofstream ref(reference);
    ref << "# quantity,value (tests/figures/figures_test.cpp, SHAKEBOX_UPDATE_GOLDEN=1)\n";
    ref.precision(17);
    for (const auto& [k, v] : measured) ref << k << "," << v << "\n";
  }
  std::ifstream in(reference);
  ASSERT_TRUE(in) << reference;
  std::size_t compared = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto comma = line.find(',');
    const std::string key = line.substr(0, comma);
    const double expected = std::stod(line.substr(comma + 1));
    ASSERT_TRUE(measured.count(key)) << key;
    EXPECT_NEAR(measured[key], expected, 1e-9 * std::max(1.0, std::fabs(expected))) << key;
    ++compared;
  }
  EXPECT_EQ(compared, measured.size());
}

TEST(FiguresCommand, UnknownProfileAndRecipeAreClearErrors) {
  auto r = testing::runCommand(testing::shakebox() + " figures --profile nope -o " +
                               testing::outputDir() + "/nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown profile 'nope'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("quick"), std::string::npos) << r.output;
  r = testing::runCommand(testing::shakebox() + " figures --only fig9 -o " + testing::outputDir() +
                          "/nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no recipe named 'fig9'"), std::string::npos) << r.output;
}

TEST(FiguresPlan, CacheKeysFollowConfigAndPacking) {
  const Plan a = makePlan(kFigures, "quick", "/tmp/cache");
  const Plan b = makePlan(kFigures, "paper", "/tmp/cache");
  // The same recipe under another profile has another config, hence key.
  const Job* qa = a.jobsOf("window_f2.8_r4.0").front();
  const Job* pb = b.jobsOf("window_f2.8_r4.0").front();
  EXPECT_NE(qa->hash, pb->hash);
  // A packing is the same under both profiles (no length applies to it).
  EXPECT_EQ(a.jobsOf("packing_r4.0").front()->hash, b.jobsOf("packing_r4.0").front()->hash);
  // Paper, on ensembles: five seeds per window case, eight per rise radius,
  // three ramp runs; fewer where the profile cuts.
  EXPECT_EQ(b.jobsOf("window_f2.6_none").size(), 5u);
  EXPECT_EQ(b.jobsOf("window_f2.8_r4.0").size(), 5u);
  EXPECT_EQ(b.jobsOf("rise_r2.0").size(), 8u);
  EXPECT_EQ(b.jobsOf("ramp_none").size(), 3u);
  EXPECT_EQ(b.jobsOf("scan_w40").size(), 3u);
  EXPECT_EQ(a.jobsOf("rise_r2.0").size(), 1u);
  // Every run starts from a packing of its own seed, listed before it.
  for (std::size_t k = 0; k < b.jobs.size(); ++k) {
    const Job& j = b.jobs[k];
    if (j.kind != Job::Kind::Run) continue;
    ASSERT_GE(j.packing_job, 0);
    EXPECT_LT(static_cast<std::size_t>(j.packing_job), k);
    EXPECT_EQ(b.jobs[j.packing_job].seed, j.seed);
  }
}

// The shared planner derives a run's packing from the run's config (every
// key that acts after settling at its default). For the paper's recipes that
// must be exactly the packing recipe's own config, so that the cache keys
// are the ones the figures pipeline always had: a run recipe may not change
// a key that acts before settling.
TEST(FiguresPlan, DerivedPackingsAreThePackingRecipes) {
  for (const char* profile : {"quick", "paper", "fixture"}) {
    const Plan plan = makePlan(kFigures, profile, "/tmp/cache");
    const std::string base = kFigures + "/recipes/base.toml";
    for (const Job& j : plan.jobs) {
      if (j.kind != Job::Kind::Packing) continue;
      const Recipe& r = plan.recipes.at(j.group);
      std::vector<std::string> overrides = r.overrides;
      overrides.insert(overrides.end(), plan.profile.overrides.begin(),
                       plan.profile.overrides.end());
      overrides.push_back("run.seed=" + std::to_string(j.seed));
      overrides.push_back("run.duration_s=0");
      const Config explicit_packing = loadConfig(base, overrides);
      EXPECT_EQ(hashText(std::to_string(kEngineRevision) + "\n" +
                         [&] {
                           std::string out, line;
                           std::istringstream in(toToml(explicit_packing));
                           while (std::getline(in, line))
                             if (line.rfind("#", 0) != 0) out += line + "\n";
                           return out;
                         }()),
                j.hash)
          << profile << " " << j.name;
    }
  }
}

TEST(FiguresPlan, CacheKeysDoNotDependOnWhereTheCheckoutIs) {
  const std::string copy = testing::outputDir() + "/figures-copy";
  fs::remove_all(copy);
  fs::create_directories(copy);
  fs::copy(kFigures + "/recipes", copy + "/recipes", fs::copy_options::recursive);
  fs::copy(kFigures + "/profiles", copy + "/profiles", fs::copy_options::recursive);
  const Plan here = makePlan(kFigures, "quick", "/tmp/cache");
  const Plan there = makePlan(copy, "quick", "/tmp/cache");
  ASSERT_EQ(here.jobs.size(), there.jobs.size());
  for (std::size_t k = 0; k < here.jobs.size(); ++k)
    EXPECT_EQ(here.jobs[k].hash, there.jobs[k].hash);
}

}  // namespace
}  // namespace shakebox::figures
