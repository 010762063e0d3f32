// The "Beyond the paper" section: [beyond] read and every bad input refused
// with the file, line and key named (exit 2 from `shakebox study`, nothing
// written); its findings and caveats from synthetic run records.
#include "study/beyond.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>

#include "../common/command.h"
#include "study/spec.h"
#include "tests/study/spec_errors.h"

namespace shakebox::study {
namespace {

namespace fs = std::filesystem;

const std::string kPath = "/tmp/studies/beyond.toml";
const std::string kHead = R"(seeds = 4
measure = ["waiting_s", "rise_speed_cm_per_s"]
[base]
"grains.count" = 120
"box.width_cm" = 20.0
"run.duration_s" = 5.0
[axes]
"intruder.radius_cm" = [2.0, 4.0, 6.0]
)";
const std::string kBeyond = R"([beyond]
question = "Is there a transition near R = 12?"
headline = "rise_speed_cm_per_s"
)";

void expectError(const std::string& text, std::initializer_list<const char*> parts) {
  expectStudyError(text, kPath, parts);
}

TEST(BeyondSpec, IsReadWhenGivenAndAbsentOtherwise) {
  const StudySpec s = parseStudySpec(kHead + kBeyond, kPath);
  ASSERT_TRUE(s.beyond.present());
  EXPECT_EQ(s.beyond.question, "Is there a transition near R = 12?");
  EXPECT_EQ(s.beyond.headline, "rise_speed_cm_per_s");
  EXPECT_EQ(s.beyond.where, kPath + ":9");
  EXPECT_FALSE(parseStudySpec(kHead, kPath).beyond.present());
}

TEST(BeyondSpec, BadInputNamesTheFileLineAndKey) {
  expectError(kHead + "[beyond]\nquestion = \"Q?\"\nheadline = \"peak_flux\"\n",
              {"beyond.toml:11", "beyond.headline = \"peak_flux\"", "not a quantity",
               "allowed: waiting_s, rise_speed_cm_per_s"});
  expectError(kHead + "[beyond]\nquestion = \"Q?\"\nheadline = \"rise_sped_cm_per_s\"\n",
              {"did you mean \"rise_speed_cm_per_s\""});
  expectError(kHead + "[beyond]\nquestion = \"Q?\"\nheadlin = \"waiting_s\"\n",
              {"beyond.toml:11", "unknown key beyond.headlin", "did you mean 'headline'"});
  expectError(kHead + "[beyond]\nquestion = 12\nheadline = \"waiting_s\"\n",
              {"beyond.toml:10", "beyond.question = 12", "wrong type"});
  expectError(kHead + "[beyond]\nquestion = \"  \"\nheadline = \"waiting_s\"\n",
              {"beyond.question is empty"});
  expectError(kHead + "[beyond]\nheadline = \"waiting_s\"\n", {"beyond.toml:9", "needs question"});
  expectError(kHead + "[beyond]\nquestion = \"Q?\"\n", {"needs headline"});
  expectError("beyond = \"waiting_s\"\n" + kHead, {"beyond.toml:1", "'beyond' must be a table"});
  // The falling branch exists only with box.ramp_back.
  expectError(
      "seeds = 3\nmeasure = [\"onset_hz\"]\n[base]\n\"grains.count\" = 120\n"
      "\"box.ramp_s\" = 10.0\n\"box.ramp_to_hz\" = 3.0\n\"box.frequency_hz\" = 2.5\n"
      "\"run.duration_s\" = 10.0\n[beyond]\nquestion = \"Q?\"\nheadline = \"hysteresis_hz\"\n",
      {"beyond.toml:9", "needs the falling branch", "box.ramp_back"});
}

TEST(BeyondSpec, ShakeboxStudyExitsTwoAndWritesNothing) {
  const std::string dir = testing::outputDir() + "/study/beyond_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "/s.toml") << kHead << "[beyond]\nquestion = \"Q?\"\nheadline = \"flux\"\n";
  const auto r =
      testing::runCommand(testing::shakebox() + " study " + dir + "/s.toml -o " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("s.toml:11: beyond.headline = \"flux\""), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Run records of the three cases (R1 = 2, 4, 6) with the given rise speeds
// (NaN: the run gave none) and waiting times (negative: censored at 5 s).
std::vector<RunRecord> records(const std::vector<std::vector<double>>& speeds,
                               const std::vector<std::vector<double>>& waits) {
  std::vector<RunRecord> out;
  for (std::size_t c = 0; c < speeds.size(); ++c)
    for (std::size_t k = 0; k < speeds[c].size(); ++k) {
      RunRecord r;
      r.case_index = c;
      r.seed = k + 1;
      r.ok = true;
      r.values["rise_speed_cm_per_s"] = {speeds[c][k], false};
      const double w = waits[c][k];
      r.values["waiting_s"] = w < 0 ? Value{5.0, true} : Value{w, false};
      out.push_back(r);
    }
  return out;
}

struct Fixture {
  StudyPlan plan;
  StudyResults results;
};

Fixture make(const std::string& headline, const std::vector<std::vector<double>>& speeds,
             const std::vector<std::vector<double>>& waits) {
  Fixture f;
  f.plan = makeStudyPlan(
      parseStudySpec(kHead + "[beyond]\nquestion = \"Q?\"\nheadline = \"" + headline + "\"\n",
                     kPath),
      "/tmp/studies/out");
  f.results.quantities = studyQuantities(f.plan);
  f.results.runs = records(speeds, waits);
  f.results.cases = aggregate(f.plan, f.results.quantities, f.results.runs);
  return f;
}

bool anyCaveat(const BeyondFindings& f, const std::string& text) {
  for (const auto& c : f.caveats)
    if (c.find(text) != std::string::npos) return true;
  return false;
}

const std::vector<std::vector<double>> kRisen = {{1, 2, 3, 4}, {1, 2, 3, 4}, {1, 2, 3, 4}};

TEST(BeyondFindings, SeparatedCasesAreNamedAndTheOthersSaidToOverlap) {
  // R1 = 2 and 4 overlap ([1, 2] and [1.5, 2.5]); R1 = 6 lies far above both.
  const Fixture f =
      make("rise_speed_cm_per_s",
           {{1.0, 1.5, 2.0, 1.5}, {1.5, 2.0, 2.5, 2.0}, {9.0, 10.0, 11.0, 10.0}}, kRisen);
  const BeyondFindings b = beyondFindings(f.plan, f.results);
  ASSERT_EQ(b.rows.size(), 3u);
  EXPECT_EQ(b.rows[2].n, 4u);
  EXPECT_DOUBLE_EQ(b.rows[2].value, 10.0);
  EXPECT_LT(b.rows[2].low, 10.0);
  EXPECT_EQ(b.compared_pairs, 3u);
  ASSERT_EQ(b.separated.size(), 2u);
  EXPECT_EQ(b.separated[0], (std::pair<std::size_t, std::size_t>{0, 2}));
  EXPECT_EQ(b.separated[1], (std::pair<std::size_t, std::size_t>{1, 2}));
  EXPECT_TRUE(anyCaveat(b, "2 of 3 pairs"));
  EXPECT_TRUE(anyCaveat(b, "radius_cm=2.0 and radius_cm=6.0"));
  EXPECT_FALSE(anyCaveat(b, "n too small"));
  const std::string md = beyondSection(f.plan, f.results);
  EXPECT_NE(md.find("## Beyond the paper"), std::string::npos);
  EXPECT_NE(md.find("**The paper's question:** Q?"), std::string::npos);
  EXPECT_NE(md.find("| radius_cm=6.0 | 6.0 | 4 | 10 cm/s |"), std::string::npos) << md;
}

TEST(BeyondFindings, OverlappingIntervalsTellNothingApart) {
  const Fixture f =
      make("rise_speed_cm_per_s",
           {{1.0, 2.0, 3.0, 2.0}, {1.2, 2.2, 3.2, 2.2}, {0.8, 1.8, 2.8, 1.8}}, kRisen);
  const BeyondFindings b = beyondFindings(f.plan, f.results);
  EXPECT_TRUE(b.separated.empty());
  EXPECT_TRUE(anyCaveat(b, "do not tell the cases apart"));
}

TEST(BeyondFindings, RunsWithoutASpeedAreLeftOutCountedAndSmallNFlagged) {
  const Fixture f =
      make("rise_speed_cm_per_s",
           {{1.0, kNaN, kNaN, kNaN}, {1.0, 2.0, kNaN, 3.0}, {1.0, 2.0, 3.0, 4.0}}, kRisen);
  const BeyondFindings b = beyondFindings(f.plan, f.results);
  EXPECT_EQ(b.rows[0].n, 1u);
  EXPECT_EQ(b.rows[0].left_out, 3u);
  EXPECT_TRUE(std::isnan(b.rows[0].low));  // n = 1: no interval
  EXPECT_EQ(b.rows[1].left_out, 1u);
  EXPECT_TRUE(anyCaveat(b, "n too small** in radius_cm=2.0 (n = 1)"));
  EXPECT_TRUE(anyCaveat(b, "4 of 12 analysed runs gave no value"));
  EXPECT_EQ(b.compared_pairs, 1u);
}

TEST(BeyondFindings, WaitingTimesAreKaplanMeierWithCensoredRunsCounted) {
  // R1 = 2: none rose (median not reached); R1 = 4: 3 of 4; R1 = 6: all quickly.
  const Fixture f =
      make("waiting_s", kRisen, {{-1, -1, -1, -1}, {1.0, 2.0, 3.0, -1}, {0.1, 0.2, 0.3, 0.4}});
  const BeyondFindings b = beyondFindings(f.plan, f.results);
  EXPECT_FALSE(b.rows[0].estimated);
  EXPECT_EQ(b.rows[0].censored, 4u);
  EXPECT_EQ(b.rows[1].censored, 1u);
  EXPECT_TRUE(b.rows[2].estimated);
  EXPECT_TRUE(anyCaveat(b, "5 of 12 runs did not rise within the run"));
  const std::string md = beyondSection(f.plan, f.results);
  EXPECT_NE(md.find("not reached (half or more did not rise)"), std::string::npos) << md;
}

TEST(BeyondFindings, OneRunGivesAWaitingTimeButNoInterval) {
  const Fixture f = make("waiting_s", {{1}, {1}, {1}}, {{12.0}, {-1}, {3.0}});
  const BeyondFindings b = beyondFindings(f.plan, f.results);
  EXPECT_TRUE(b.rows[0].estimated);
  EXPECT_DOUBLE_EQ(b.rows[0].value, 12.0);
  EXPECT_TRUE(std::isnan(b.rows[0].low));
  EXPECT_EQ(b.compared_pairs, 0u);
  EXPECT_TRUE(anyCaveat(b, "No two cases both have a 95 % interval"));
  EXPECT_TRUE(anyCaveat(b, "n too small"));
}

TEST(BeyondFindings, NoSectionWithoutTheTable) {
  Fixture f = make("waiting_s", kRisen, {{1, 2, 3, 4}, {1, 2, 3, 4}, {1, 2, 3, 4}});
  f.plan.spec.beyond = BeyondSpec{};
  EXPECT_TRUE(beyondFindings(f.plan, f.results).rows.empty());
  EXPECT_EQ(beyondSection(f.plan, f.results), "");
}

}  // namespace
}  // namespace shakebox::study

namespace shakebox::study {
namespace {

// The two studies of the paper's R = 12 and long-time questions ask what
// their files say, and head their reports with the question.
TEST(BeyondStudies, SizeRatioAndLongRisePlanWhatTheySay) {
  const std::string dir = std::string(SHAKEBOX_SOURCE_DIR) + "/studies";
  const StudyPlan ratio = makeStudyPlan(loadStudySpec(dir + "/size-ratio.toml"), "/tmp/s");
  EXPECT_GE(ratio.spec.seeds.size(), 5u);
  ASSERT_EQ(ratio.spec.axes.at(0).key, "intruder.radius_cm");
  EXPECT_EQ(ratio.spec.axes.at(0).values.back().number, 12.0);
  const Config& big = ratio.plan.jobs.back().config;
  EXPECT_EQ(big.intruder.radius_cm, 12.0);
  EXPECT_GE(big.box.width_cm / 2.0, 5.0 * big.intruder.radius_cm);  // far from the walls
  EXPECT_EQ(big.grains.radius_min_cm, 0.85);                        // the paper's grains
  EXPECT_EQ(big.grains.radius_max_cm, 1.15);
  EXPECT_EQ(ratio.spec.beyond.headline, "waiting_s");
  const StudyPlan rise = makeStudyPlan(loadStudySpec(dir + "/long-rise.toml"), "/tmp/s");
  EXPECT_GE(rise.spec.seeds.size(), 5u);
  // The paper profile's non-risers run 600 s: claim 8's floor start, below
  // the onset and the 80 cm box at 3.2 Hz.
  std::size_t long_runs = 0;
  for (const Job& j : rise.plan.jobs) {
    if (j.kind != Job::Kind::Run) continue;
    const IntruderConfig& in = j.config.intruder;
    const bool floor_start = in.y_cm.value_or(0.0) == in.radius_cm;
    const bool below_onset = j.config.box.frequency_hz < 2.7;
    const bool wide = j.config.box.width_cm > 60.0;
    if (floor_start || below_onset || wide) {
      EXPECT_GE(j.config.run.duration_s, 600.0) << j.name;
      ++long_runs;
    }
  }
  // Floor start 5 + below the onset 2 x 5 + wide 5.
  EXPECT_EQ(long_runs, 4 * rise.spec.seeds.size());
  EXPECT_TRUE(rise.spec.beyond.present());
}

}  // namespace
}  // namespace shakebox::study
