// The shared planner: packings shared by runs that differ only after
// settling, identical runs planned once, dependencies, costs and the
// schedule estimate.
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "core/config.h"
#include "study/plan.h"
#include "study/plan_text.h"
#include "study/pool.h"

namespace shakebox::study {
namespace {

const char* kSmallBox = R"(
[box]
width_cm = 20.0
[grains]
count = 120
[run]
settle_s = 3.0
duration_s = 2.0
)";

Config small(const std::vector<std::string>& overrides = {}) {
  return parseConfig(kSmallBox, "small.toml", overrides);
}

WantedRun want(const std::string& name, const Config& c, const std::string& packing = "packing") {
  WantedRun w;
  w.name = name;
  w.group = name.substr(0, name.find('@'));
  w.packing_name = packing + "@s" + std::to_string(c.run.seed);
  w.packing_group = packing;
  w.config = c;
  return w;
}

std::string packingText(const Config& c) {
  return toToml(packingConfigOf(c));
}

// A valid value different from the current one, for every key of the config.
std::string changedValue(const ConfigKeyInfo& k, const std::string& current) {
  switch (k.type) {
    case ConfigKeyInfo::Type::Boolean:
      return current == "true" ? "false" : "true";
    case ConfigKeyInfo::Type::Choice:
      return "\"" + (current == "\"" + k.choices[0] + "\"" ? k.choices[1] : k.choices[0]) + "\"";
    case ConfigKeyInfo::Type::Path:
      return "\"/tmp/particles.csv\"";
    case ConfigKeyInfo::Type::Text:
      return "\"A. Researcher\"";
    case ConfigKeyInfo::Type::Integer:
      return std::to_string(std::stoll(current) + 1);
    default: {
      if (current.empty()) {  // an optional key that is absent
        if (k.name == "x_cm") return "7.0";
        return "5.0";
      }
      const double v = std::stod(current);
      std::ostringstream out;
      out.precision(17);
      out << (v > 0 ? v * 1.05 : v + 0.5);
      return out.str();
    }
  }
}

// Every key's resolved value in the default box, "" for an absent optional.
std::map<std::string, std::string> resolvedValues(const Config& c) {
  std::map<std::string, std::string> out;
  std::istringstream in(toToml(c));
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.rfind("[", 0) == 0) section = line.substr(1, line.size() - 2);
    if (line.rfind("# ", 0) == 0 && line.find(" = (") != std::string::npos)
      out[section + "." + line.substr(2, line.find(' ', 2) - 2)] = "";
    const auto eq = line.find(" = ");
    if (eq != std::string::npos && line[0] != '#')
      out[section + "." + line.substr(0, eq)] = line.substr(eq + 3);
  }
  return out;
}

TEST(PackingConfig, EveryKeyIsClassifiedByWhetherSettlingReadsIt) {
  // Changing a key that acts after settling leaves the packing as it is;
  // changing any other key gives another packing.
  const Config base = small();
  const auto values = resolvedValues(base);
  std::size_t after = 0, before = 0;
  for (const ConfigKeyInfo& k : configKeys()) {
    const std::string key = k.qualified();
    ASSERT_TRUE(values.count(key)) << key;
    std::vector<std::string> overrides = {key + "=" + changedValue(k, values.at(key))};
    if (key == "box.ramp_s") overrides.push_back("box.ramp_to_hz=3.0");
    const Config changed = small(overrides);
    ASSERT_NE(toToml(changed), toToml(base)) << key << ": the change did not take";
    const bool same = packingText(changed) == packingText(base);
    EXPECT_EQ(same, actsAfterSettling(key)) << key;
    (same ? after : before) += 1;
  }
  std::size_t output_keys = 0;
  for (const ConfigKeyInfo& k : configKeys()) output_keys += k.section == "output";
  EXPECT_EQ(after, 6u + output_keys);  // five of [box]'s drive keys, run.duration_s, [output]
  EXPECT_GT(before, 20u);
}

TEST(Planner, RunsThatDifferOnlyAfterSettlingShareOnePacking) {
  const Plan plan = planRuns({want("f2.6@s1", small({"box.frequency_hz=2.6"})),
                              want("f3.0@s1", small({"box.frequency_hz=3.0"}))},
                             "/tmp/cache");
  ASSERT_EQ(plan.jobs.size(), 3u);
  EXPECT_EQ(plan.jobs[0].kind, Job::Kind::Packing);
  EXPECT_EQ(plan.jobs[1].packing_job, 0);
  EXPECT_EQ(plan.jobs[2].packing_job, 0);
  EXPECT_EQ(plan.jobs[0].config.run.duration_s, 0.0);
  EXPECT_NE(plan.jobs[1].hash, plan.jobs[2].hash);
  EXPECT_EQ(plan.jobs[1].trajectory, "/tmp/cache/f2.6@s1-" + plan.jobs[1].hash + ".h5");
}

TEST(Planner, ASettlingKeyOrASeedGivesItsOwnPacking) {
  const Plan plan =
      planRuns({want("a@s1", small()), want("b@s1", small({"grains.count=130"}), "p130"),
                want("a@s2", small({"run.seed=2"}))},
               "/tmp/cache");
  std::size_t packings = 0;
  for (const Job& j : plan.jobs) packings += j.kind == Job::Kind::Packing;
  EXPECT_EQ(packings, 3u);
  // The run's key chains through its packing's.
  const Plan other = planRuns({want("a@s1", small({"run.settle_s=2.5"}))}, "/tmp/cache");
  EXPECT_NE(other.jobs.back().hash, plan.jobs[plan.job_of_wanted[0]].hash);
}

TEST(Planner, IdenticalRunsUnderTwoNamesAreOneJob) {
  const Plan plan =
      planRuns({want("x@s1", small()), want("y@s1", small()), want("x@s1", small())}, "/tmp/c");
  ASSERT_EQ(plan.jobs.size(), 2u);
  EXPECT_EQ(plan.job_of_wanted, (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(plan.jobs[1].name, "x@s1");
  EXPECT_EQ(plan.findWanted("y@s1"), 1);
}

TEST(Planner, PairsAndNameClashesAreChecked) {
  WantedRun with = want("ring@s1", small({"intruder.radius_cm=3.0"}), "with");
  with.pair = "none@s1";
  const Plan plan = planRuns({with, want("none@s1", small(), "without")}, "/tmp/c");
  EXPECT_EQ(plan.jobs[static_cast<std::size_t>(plan.job_of_wanted[0])].pair_job,
            plan.job_of_wanted[1]);
  with.pair = "missing@s1";
  EXPECT_THROW(planRuns({with}, "/tmp/c"), ConfigError);
  try {
    planRuns({want("a@s1", small()), want("b@s1", small({"grains.count=130"}))}, "/tmp/c");
    FAIL() << "two packings under one name were planned";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'a@s1' and 'b@s1'"), std::string::npos) << m;
    EXPECT_NE(m.find("count"), std::string::npos) << m;
  }
  try {
    planRuns({want("a@s1", small()), want("a@s1", small({"box.frequency_hz=3.3"}))}, "/tmp/c");
    FAIL() << "two different runs under one name were planned";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("frequency_hz"), std::string::npos) << e.what();
  }
}

TEST(Planner, CostsAndTheScheduleEstimate) {
  const Plan plan = planRuns(
      {want("a@s1", small({"run.duration_s=4.0"})), want("b@s1", small({"box.frequency_hz=3.0"}))},
      "/nonexistent/cache");
  const Job& packing = plan.jobs[0];
  const double particles = static_cast<double>(packing.particles);
  EXPECT_GT(packing.particles, 120u);                                      // the walls too
  const double unit = 1.0 / 5e-5 * particles;                              // one simulated second
  EXPECT_NEAR(packing.cost_particle_steps, 1.0 * unit, 1e-9 * unit);       // settle_s / 3
  EXPECT_NEAR(plan.jobs[1].cost_particle_steps, 4.0 * unit, 1e-9 * unit);  // duration
  EXPECT_NEAR(plan.jobs[2].cost_particle_steps, 2.0 * unit, 1e-9 * unit);
  const auto chain = chainCost(plan);
  EXPECT_NEAR(chain[0], 5.0 * unit, 1e-9 * unit);
  const double speed = 1e6;
  // One worker: everything in turn. Two: the packing, then both runs side by side.
  EXPECT_NEAR(estimatedWallTime(plan, 1, speed), 7.0 * unit / speed, 1e-9 * unit / speed);
  EXPECT_NEAR(estimatedWallTime(plan, 2, speed), 5.0 * unit / speed, 1e-9 * unit / speed);
}

// The one-thread speed sample scaled to the jobs that will share the cores
// with the load the machine had when it was taken.
TEST(Estimate, ScalesTheSampleByTheCoresLeftBesideTheLoad) {
  EXPECT_DOUBLE_EQ(loadShareRatio(0.0, 2, 2), 1.0);   // idle, one core per job
  EXPECT_DOUBLE_EQ(loadShareRatio(0.0, 2, 4), 0.5);   // four jobs on two cores
  EXPECT_DOUBLE_EQ(loadShareRatio(2.0, 2, 2), 0.75);  // sampled at 2/3, run at 1/2
  EXPECT_DOUBLE_EQ(loadShareRatio(10.0, 2, 1), 1.0);  // one job: as slow as sampled
  EXPECT_DOUBLE_EQ(loadShareRatio(-1.0, 0, 0), 1.0);  // nonsense in, no scaling
}

}  // namespace
}  // namespace shakebox::study
