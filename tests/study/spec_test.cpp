// The study file: what it accepts, and every bad input refused with the
// file, line, key and value named (the issue's list, plus the rest of the
// format).
#include <gtest/gtest.h>

#include <filesystem>
#include <initializer_list>
#include <string>

#include "study/cases.h"
#include "study/spec.h"
#include "tests/study/spec_errors.h"

namespace shakebox::study {
namespace {

const std::string kPath = "/tmp/studies/s.toml";

// A small valid study the bad cases are edits of.
const std::string kHead = R"(name = "onset-vs-width"
seeds = 3
measure = ["peak_flux", "surface_cm"]
[window]
skip_periods = 2
)";
const std::string kBase = R"([base]
"box.amplitude_cm" = 2.0
"run.duration_s" = 5.0
"grains.count" = 120
)";
const std::string kAxes = R"([axes]
"box.frequency_hz" = [2.6, 2.8, 3.0]
"box.width_cm" = [20, 24]
)";

void expectError(const std::string& text, std::initializer_list<const char*> parts) {
  expectStudyError(text, kPath, parts);
}

TEST(StudySpec, TheIssuesExampleParses) {
  const StudySpec s = parseStudySpec(kHead + kBase + kAxes, kPath);
  EXPECT_EQ(s.name, "onset-vs-width");
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  ASSERT_EQ(s.measures.size(), 2u);
  EXPECT_EQ(s.measures[0], Measure::PeakFlux);
  EXPECT_EQ(s.window.skip_periods, 2);
  EXPECT_EQ(s.window.average_periods, 0);
  ASSERT_EQ(s.base.size(), 3u);
  EXPECT_EQ(s.base[0].spec, "box.amplitude_cm=2.0");
  EXPECT_EQ(s.base[0].where, kPath + ":7 ([base])");
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].key, "box.frequency_hz");
  EXPECT_EQ(s.axes[1].values[1].label, "24");
  EXPECT_TRUE(s.axes[1].numeric());
}

TEST(StudySpec, SectionsAndDottedKeysAreTheSameKeys) {
  const StudySpec a = parseStudySpec(
      "seeds = [4, 9]\nmeasure = \"surface_cm\"\n[base.box]\namplitude_cm = 2.0\n[base]\n"
      "grains.count = 120\n[axes]\nbox.width_cm = [20.0]\n",
      kPath);
  EXPECT_EQ(a.seeds, (std::vector<std::uint64_t>{4, 9}));
  ASSERT_EQ(a.base.size(), 2u);
  EXPECT_EQ(a.base[0].spec, "box.amplitude_cm=2.0");
  EXPECT_EQ(a.base[1].spec, "grains.count=120");
  EXPECT_EQ(a.axes[0].key, "box.width_cm");
}

TEST(StudyPlan, CasesCrossTheAxesAndSharePackings) {
  const StudyPlan p = makeStudyPlan(parseStudySpec(kHead + kBase + kAxes, kPath), "/tmp/o");
  ASSERT_EQ(p.cases.size(), 6u);
  EXPECT_EQ(p.cases[0].name, "frequency_hz=2.6,width_cm=20");
  EXPECT_EQ(p.cases[1].name, "frequency_hz=2.6,width_cm=24");
  EXPECT_EQ(p.differences(5), "box.frequency_hz=3.0 box.width_cm=24");
  EXPECT_EQ(p.runs.size(), 18u);
  // Width acts before settling, frequency after: 2 widths x 3 seeds packings.
  std::size_t packings = 0;
  for (const Job& j : p.plan.jobs) packings += j.kind == Job::Kind::Packing;
  EXPECT_EQ(packings, 6u);
  EXPECT_EQ(p.plan.jobs.size(), 6u + 18u);
  const Job& run = p.plan.jobs[static_cast<std::size_t>(p.plan.job_of_wanted[0])];
  EXPECT_EQ(run.name, "frequency_hz=2.6,width_cm=20@s1");
  EXPECT_EQ(run.config.box.frequency_hz, 2.6);
  EXPECT_EQ(run.config.box.width_cm, 20.0);
  EXPECT_EQ(run.config.grains.count, 120);
  EXPECT_EQ(p.plan.jobs[static_cast<std::size_t>(run.packing_job)].name, "packing_width_cm=20@s1");
  EXPECT_EQ(p.runsOf(0).size(), 3u);
}

TEST(StudyPlan, RingExcessPlansThePairedRunWithoutTheIntruder) {
  const StudyPlan p = makeStudyPlan(
      parseStudySpec("seeds = 2\nmeasure = [\"ring_excess\"]\n[window]\nskip_periods = 1\n"
                     "[base]\n\"grains.count\" = 120\n\"run.duration_s\" = 3.0\n"
                     "\"output.forces\" = true\n[axes]\n\"intruder.radius_cm\" = [3.0, 4.0]\n",
                     kPath),
      "/tmp/o");
  EXPECT_EQ(p.runs.size(), 8u);  // 2 cases x 2 seeds, each with its pair
  ASSERT_TRUE(p.runs[1].pair);
  EXPECT_EQ(p.runs[0].pair_run, 1);
  const auto& pair_job = p.plan.jobs[static_cast<std::size_t>(p.plan.job_of_wanted[1])];
  EXPECT_EQ(pair_job.config.intruder.radius_cm, 0.0);
  // The pairs of R1 = 3 and 4 are the same run: planned once per seed.
  EXPECT_EQ(p.plan.job_of_wanted[1], p.plan.job_of_wanted[5]);
}

TEST(StudySpecErrors, UnknownConfigKeysSayWhatWasMeant) {
  expectError(
      kHead + "[base]\n\"box.frequncy_hz\" = 2.8\n" + kAxes,
      {"s.toml:7 ([base])", "unknown key 'frequncy_hz' in [box]", "did you mean 'frequency_hz'"});
  expectError(kHead + kBase + "[axes]\n\"box.widht_cm\" = [20, 24]\n",
              {"s.toml:11", "[axes]", "unknown key 'widht_cm'", "did you mean 'width_cm'"});
  expectError(kHead + "[base]\n\"bx.width_cm\" = 30\n",
              {"s.toml:7", "unknown section [bx]", "did you mean 'box.width_cm'"});
  expectError(kHead + "[base]\nfrequency_hz = 2.8\n",
              {"s.toml:7", "not section.key", "did you mean 'box.frequency_hz'"});
}

TEST(StudySpecErrors, UnknownTopLevelAndWindowKeys) {
  expectError("seed = 3\n" + kHead.substr(kHead.find('\n') + 1),
              {"s.toml:1", "unknown key 'seed'", "did you mean 'seeds'"});
  expectError(kHead + "average = 3\n",
              {"s.toml:6", "unknown key window.average", "did you mean 'average_periods'"});
  expectError("name = 3\n" + kHead.substr(kHead.find('\n') + 1),
              {"s.toml:1", "name = 3", "expected a string"});
}

TEST(StudySpecErrors, EmptyAndMalformedAxes) {
  expectError(kHead + kBase + "[axes]\n\"box.width_cm\" = []\n",
              {"s.toml:11", "\"box.width_cm\" = [] is empty", "at least one value"});
  expectError(kHead + kBase + "[axes]\n\"box.width_cm\" = 40\n",
              {"s.toml:11", "is not a list", "\"box.width_cm\" = [40, ...]"});
  expectError(kHead + kBase + "[axes]\n\"box.width_cm\" = [20, 20]\n",
              {"value 2 of 2", "listed twice"});
  expectError(kHead + kBase + "[axes]\n\"box.width_cm\" = [[20]]\n", {"not a single value"});
  expectError(kHead + kBase + "[axes]\n\"run.duration_s\" = [3.0]\n",
              {"both in [base] and in [axes]"});
}

TEST(StudySpecErrors, WrongTypesAndRanges) {
  expectError(kHead + "[base]\n\"box.width_cm\" = \"wide\"\n",
              {"s.toml:7 ([base])", "box.width_cm = \"wide\"", "wrong type", "expected a number"});
  expectError(kHead + kBase + "[axes]\n\"box.width_cm\" = [20, \"wide\"]\n",
              {"s.toml:11 ([axes] box.width_cm, value 2 of 2)", "wrong type"});
  expectError(kHead + kBase + "[axes]\n\"box.width_cm\" = [20, -5]\n",
              {"value 2 of 2", "box.width_cm = -5", "out of range"});
  expectError(kHead + kBase + "[axes]\n\"grains.mass_rule\" = [\"paper\", \"disc\"]\n",
              {"value 2 of 2", "\"disc\" is not allowed"});
  // A combination of two valid values that is not: the radii of a case.
  expectError(kHead + kBase + "[axes]\n\"grains.radius_min_cm\" = [0.8, 1.2]\n",
              {"grains.radius_min_cm", "radius_max_cm"});
}

TEST(StudySpecErrors, Seeds) {
  const std::string rest = "measure = [\"surface_cm\"]\n" + kBase;
  expectError("seeds = 0\n" + rest, {"s.toml:1", "seeds = 0 is out of range"});
  expectError("seeds = []\n" + rest, {"at least one seed"});
  expectError("seeds = [1, 2, 1]\n" + rest, {"holds 1 twice"});
  expectError("seeds = [1, -2]\n" + rest, {"holds -2", "integers >= 0"});
  expectError("seeds = \"3\"\n" + rest, {"wrong type"});
  expectError(rest, {"missing seeds"});
  expectError("seeds = 2\n" + rest + "\"run.seed\" = 4\n", {"run.seed is set by the study"});
}

TEST(StudySpecErrors, Measurements) {
  const std::string tail = "[window]\nskip_periods = 2\n" + kBase;
  expectError(
      "seeds = 2\nmeasure = [\"peak_flx\"]\n" + tail,
      {"s.toml:2", "unknown measurement \"peak_flx\"", "did you mean \"peak_flux\"", "waiting_s"});
  expectError("seeds = 2\nmeasure = []\n" + tail, {"name at least one measurement"});
  expectError("seeds = 2\nmeasure = [\"surface_cm\", \"surface_cm\"]\n" + tail, {"twice"});
  expectError("seeds = 2\nmeasure = [3]\n" + tail, {"not a name"});
  expectError("seeds = 2\n" + tail, {"missing measure"});
}

TEST(StudySpecErrors, MeasurementsTheRunsCannotGive) {
  const std::string tail = "[window]\nskip_periods = 2\n" + kBase + kAxes;
  expectError("seeds = 2\nmeasure = [\"waiting_s\"]\n" + tail,
              {"s.toml:2", "measure \"waiting_s\" in case box.frequency_hz=2.6 box.width_cm=20",
               "needs an intruder", "intruder.radius_cm = 0"});
  expectError("seeds = 2\nmeasure = [\"onset_hz\"]\n" + tail,
              {"onset_hz needs a frequency ramp", "box.ramp_s = 0"});
  expectError("seeds = 2\nmeasure = [\"ring_excess\"]\n" + tail + "", {"needs an intruder"});
  expectError("seeds = 2\nmeasure = [\"ring_excess\"]\n[window]\nskip_periods = 2\n" + kBase +
                  "\"intruder.radius_cm\" = 3.0\n",
              {"ring_excess needs the contact forces", "output.forces = false"});
  // The window: 5 s at 2.6 Hz is 12 complete periods.
  expectError(
      "seeds = 2\nmeasure = [\"peak_flux\"]\n[window]\nskip_periods = 10\n"
      "average_periods = 5\n" +
          kBase + kAxes,
      {"peak_flux averages over strobe periods 10 to 15", "12 complete periods",
       "box.frequency_hz = 2.6"});
}

TEST(StudySpecErrors, SyntaxAndFiles) {
  expectError("seeds = [1, 2\nmeasure = []\n", {"s.toml:", "TOML syntax error"});
  expectError("config = \"missing.toml\"\n" + kHead.substr(kHead.find('\n') + 1),
              {"/tmp/studies/missing.toml", "cannot open"});
  EXPECT_THROW(loadStudySpec("/nonexistent/study.toml"), ConfigError);
}

}  // namespace
}  // namespace shakebox::study

namespace shakebox::study {
namespace {

// The studies shipped in studies/ are valid and ask what they say.
TEST(ShippedStudies, EveryExamplePlans) {
  const std::string dir = std::string(SHAKEBOX_SOURCE_DIR) + "/studies";
  std::size_t checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    const StudyPlan p = makeStudyPlan(loadStudySpec(e.path().string()), "/tmp/shipped-study");
    EXPECT_GE(p.spec.seeds.size(), 3u) << e.path();
    EXPECT_FALSE(p.spec.description.empty()) << e.path();
    ++checked;
  }
  EXPECT_GE(checked, 3u);
  const StudyPlan rise = makeStudyPlan(loadStudySpec(dir + "/rise-vs-radius.toml"), "/tmp/s");
  EXPECT_GE(rise.spec.seeds.size(), 8u);
  EXPECT_EQ(rise.plan.jobs.back().config.run.duration_s, 90.0);
  EXPECT_EQ(rise.plan.jobs.back().config.box.frequency_hz, 3.2);
  const StudyPlan onset = makeStudyPlan(loadStudySpec(dir + "/onset-vs-width.toml"), "/tmp/s");
  EXPECT_EQ(onset.spec.axes.at(0).values.front().number, 40.0);
  EXPECT_EQ(onset.spec.axes.at(0).values.back().number, 120.0);
  EXPECT_TRUE(onset.plan.jobs.back().config.box.ramp_back);
  const StudyPlan depth = makeStudyPlan(loadStudySpec(dir + "/start-depth.toml"), "/tmp/s");
  EXPECT_GE(depth.spec.seeds.size(), 8u);
  EXPECT_EQ(depth.spec.axes.at(0).key, "intruder.y_cm");
  for (const char* name : {"/periodic-vs-walls.toml", "/periodic-small.toml"}) {
    const StudyPlan sides = makeStudyPlan(loadStudySpec(dir + name), "/tmp/s");
    std::size_t periodic = 0, walls = 0;
    for (const auto& job : sides.plan.jobs)
      (job.config.box.sides == Sides::Periodic ? periodic : walls) += 1;
    EXPECT_GE(periodic, 3u) << name;
    EXPECT_EQ(periodic, walls) << name;
  }
}

}  // namespace
}  // namespace shakebox::study
