// Linked cases ([[cases]]): keys that vary together (a wider box with more
// grains), crossed with [axes]; the cases, their runs and packings, the
// figures' dimensions, and every bad input refused with the file, line,
// key and value.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "study/cases.h"
#include "study/spec.h"
#include "tests/study/spec_errors.h"

namespace shakebox::study {
namespace {

const std::string kPath = "/tmp/studies/linked.toml";

const std::string kHead = R"(seeds = 2
measure = ["peak_flux"]
[window]
skip_periods = 2
[base]
"box.amplitude_cm" = 2.0
"run.duration_s" = 5.0
)";
// Lines 8-13.
const std::string kCases = R"([[cases]]
"box.width_cm" = 20
"grains.count" = 120
[[cases]]
"box.width_cm" = 40
"grains.count" = 240
)";
const std::string kAxes = R"([axes]
"box.frequency_hz" = [2.6, 3.0]
)";

void expectError(const std::string& text, std::initializer_list<const char*> parts) {
  expectStudyError(text, kPath, parts);
}

TEST(LinkedCases, VaryTogetherAndCrossTheAxes) {
  const StudySpec s = parseStudySpec(kHead + kCases + kAxes, kPath);
  EXPECT_EQ(s.linked_cases, 2u);
  ASSERT_EQ(s.axes.size(), 3u);
  EXPECT_TRUE(s.axes[0].linked);
  EXPECT_TRUE(s.axes[1].linked);
  EXPECT_FALSE(s.axes[2].linked);
  EXPECT_EQ(s.axes[1].key, "grains.count");
  EXPECT_EQ(s.axes[1].values[1].label, "240");
  EXPECT_EQ(s.axes[1].values[1].where, kPath + ":13 ([[cases]] 2 of 2, grains.count)");

  const StudyPlan p = makeStudyPlan(s, "/tmp/o");
  // 2 linked cases x 2 frequencies, not the 2 x 2 x 2 grid of three axes.
  ASSERT_EQ(p.cases.size(), 4u);
  EXPECT_EQ(p.cases[0].name, "width_cm=20,count=120,frequency_hz=2.6");
  EXPECT_EQ(p.cases[1].name, "width_cm=20,count=120,frequency_hz=3.0");
  EXPECT_EQ(p.cases[3].name, "width_cm=40,count=240,frequency_hz=3.0");
  EXPECT_EQ(p.cases[3].point, (std::vector<std::size_t>{1, 1}));
  EXPECT_EQ(p.cases[3].value, (std::vector<std::size_t>{1, 1, 1}));
  EXPECT_EQ(p.differences(2), "box.width_cm=40 grains.count=240 box.frequency_hz=2.6");
  EXPECT_EQ(p.runs.size(), 8u);
  for (std::size_t k = 0; k < p.runs.size(); ++k) {
    const Job& run = p.plan.jobs[static_cast<std::size_t>(p.plan.job_of_wanted[k])];
    const bool wide = p.runs[k].case_index >= 2;
    EXPECT_EQ(run.config.box.width_cm, wide ? 40.0 : 20.0) << run.name;
    EXPECT_EQ(run.config.grains.count, wide ? 240 : 120) << run.name;
  }
  // Width and count act before settling, frequency after: one packing per
  // linked case and seed.
  std::size_t packings = 0;
  for (const Job& j : p.plan.jobs) packings += j.kind == Job::Kind::Packing;
  EXPECT_EQ(packings, 4u);

  const std::vector<Dimension> dims = dimensions(s);
  ASSERT_EQ(dims.size(), 2u);
  EXPECT_EQ(dims[0].axes, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(dims[0].size, 2u);
  EXPECT_EQ(plotAxis(s, dims[0]).key, "box.width_cm (with grains.count)");
  EXPECT_EQ(plotAxis(s, dims[1]).key, "box.frequency_hz");
}

// Linked tables that share the first key's value get one place each on the
// figures' axis, labelled with the keys that vary.
TEST(LinkedCases, ARepeatedFirstValueGivesEachTableItsPlace) {
  const StudySpec s = parseStudySpec(kHead +
                                         "[[cases]]\n\"box.frequency_hz\" = 2.8\n"
                                         "\"intruder.radius_cm\" = 2.0\n\"grains.count\" = 120\n"
                                         "[[cases]]\n\"box.frequency_hz\" = 2.8\n"
                                         "\"intruder.radius_cm\" = 3.0\n\"grains.count\" = 120\n"
                                         "[[cases]]\n\"box.frequency_hz\" = 3.2\n"
                                         "\"intruder.radius_cm\" = 2.0\n\"grains.count\" = 120\n",
                                     kPath);
  const Axis a = plotAxis(s, dimensions(s).front());
  EXPECT_EQ(a.key, "box.frequency_hz / intruder.radius_cm");  // grains.count: the same in all
  ASSERT_EQ(a.values.size(), 3u);
  EXPECT_EQ(a.values[0].label, "2.8 / 2.0");
  EXPECT_EQ(a.values[1].label, "2.8 / 3.0");
  EXPECT_EQ(a.values[2].label, "3.2 / 2.0");
  EXPECT_FALSE(a.numeric());
}

TEST(LinkedCases, AloneAndInSubTables) {
  const StudyPlan p = makeStudyPlan(
      parseStudySpec(kHead +
                         "[[cases]]\nbox.width_cm = 20\ngrains.count = 120\n"
                         "[[cases]]\n[cases.box]\nwidth_cm = 30.0\n[cases.grains]\ncount = 180\n",
                     kPath),
      "/tmp/o");
  ASSERT_EQ(p.cases.size(), 2u);
  EXPECT_EQ(p.cases[1].name, "width_cm=30.0,count=180");
  EXPECT_EQ(dimensions(p.spec).size(), 1u);
}

TEST(LinkedCasesErrors, UnknownKeysAndValues) {
  expectError(
      kHead + "[[cases]]\n\"box.widht_cm\" = 20\n",
      {"linked.toml:9", "[[cases]] 1 of 1", "unknown key 'widht_cm'", "did you mean 'width_cm'"});
  expectError(kHead + "[[cases]]\nwidth_cm = 20\n", {"linked.toml:9", "not section.key"});
  expectError(kHead + "[[cases]]\n\"grains.count\" = -5\n",
              {"linked.toml:9", "grains.count = -5", "out of range"});
  expectError(kHead + "[[cases]]\n\"grains.count\" = [120, 240]\n",
              {"linked.toml:9", "is not a single value", "[axes]"});
  expectError(kHead + "[[cases]]\n\"run.seed\" = 4\n", {"linked.toml:9", "set by the study"});
  expectError("cases = [1, 2]\n" + kHead, {"linked.toml:1", "array of tables", "[[cases]]"});
  expectError(kHead + "[cases]\n\"box.width_cm\" = 20\n", {"linked.toml:8", "array of tables"});
  expectError(kHead + "[[cases]]\n", {"linked.toml:8", "an empty case"});
}

TEST(LinkedCasesErrors, EveryCaseSetsTheSameKeysOnce) {
  // A key missing from a later case (the mismatched lengths of a zip).
  expectError(kHead + kCases + "[[cases]]\n\"box.width_cm\" = 80\n",
              {"linked.toml:14", "[[cases]] 3 of 3", "does not set \"grains.count\"",
               "every [[cases]] table sets the same keys"});
  // A key the first case does not set.
  expectError(kHead + kCases +
                  "[[cases]]\n\"box.width_cm\" = 80\n\"grains.count\" = 480\n"
                  "\"box.frequency_hz\" = 3.0\n",
              {"linked.toml:17", "\"box.frequency_hz\" is not in the first case",
               "box.width_cm = 20, grains.count = 120"});
  expectError(kHead + "[[cases]]\n\"box.width_cm\" = 20\n[cases.box]\nwidth_cm = 30\n",
              {"linked.toml:11", "set twice in this case"});
  // The same case twice, even in another order and with 20.0 for 20.
  expectError(kHead + kCases + "[[cases]]\n\"grains.count\" = 120\n\"box.width_cm\" = 20.0\n",
              {"linked.toml:14", "[[cases]] 3 of 3", "the same case as [[cases]] 1",
               "box.width_cm = 20, grains.count = 120"});
}

TEST(LinkedCasesErrors, AKeyInOnePlaceOnly) {
  expectError(kHead + "\"grains.count\" = 100\n" + kCases,
              {"linked.toml:11", "both in [base] and in [[cases]]"});
  expectError(kHead + kCases + "[axes]\n\"grains.count\" = [100, 200]\n",
              {"linked.toml:15", "both in [[cases]]", "linked.toml:10", "and in [axes]"});
}

TEST(LinkedCasesErrors, ACaseIsCheckedAsAWhole) {
  // x_cm = 90 is beyond the default 60 cm box, but not the 120 cm one of
  // its own case; x_cm = 30 is refused in the 20 cm box of its case.
  const std::string intruder = kHead + "\"intruder.radius_cm\" = 2.0\n";
  const StudyPlan p = makeStudyPlan(
      parseStudySpec(intruder + "[[cases]]\n\"box.width_cm\" = 120\n\"intruder.x_cm\" = 90\n",
                     kPath),
      "/tmp/o");
  EXPECT_EQ(p.plan.jobs.back().config.intruder.x_cm, 90.0);
  expectError(intruder + "[[cases]]\n\"box.width_cm\" = 40\n\"intruder.x_cm\" = 30\n" +
                  "[[cases]]\n\"box.width_cm\" = 20\n\"intruder.x_cm\" = 30\n",
              {"linked.toml:14", "[[cases]] 2 of 2", "intruder.x_cm = 30", "box.width_cm"});
}

}  // namespace
}  // namespace shakebox::study
