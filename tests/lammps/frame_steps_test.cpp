// The deck's strobe steps are the steps of shakebox's own strobe frames:
// computed from the config, compared with what `shakebox run` wrote.
#include <gtest/gtest.h>

#include <cmath>

#include "core/config.h"
#include "core/run.h"
#include "lammps/frame_steps.h"
#include "tests/common/temp_dir.h"
#include "traj/reader.h"

namespace shakebox::lammps {
namespace {

// A few grains shaken briefly: enough frames to compare, seconds to run.
Config smallRun(const std::vector<std::string>& overrides) {
  std::vector<std::string> all = {"grains.count=20", "box.width_cm=12", "run.settle_s=0",
                                  "run.duration_s=1.3", "output.frames_per_period=3"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  return parseConfig("", "test", all);
}

std::vector<std::int64_t> writtenFrameSteps(const Config& c, const std::string& path) {
  RunRequest request;
  request.config = c;
  request.output_path = path;
  const RunSummary s = runSimulation(request);
  EXPECT_TRUE(s.failure.empty()) << s.failure;
  return traj::Reader(path).frameStep();
}

class FrameSteps : public ::testing::TestWithParam<std::vector<std::string>> {};

TEST_P(FrameSteps, AreTheStepsShakeboxWritesItsFramesAt) {
  const testing::TempDir dir("shakebox_lammps_");
  const Config c = smallRun(GetParam());
  const auto written = writtenFrameSteps(c, (dir.path() / "run.h5").string());
  ASSERT_GE(written.size(), 4u);
  EXPECT_EQ(frameSteps(c), written);
  const auto strobes = strobeSteps(c);
  const std::size_t every = c.box.amplitude_cm > 0 ? c.output.frames_per_period : 1;
  ASSERT_EQ(strobes.size(), (written.size() + every - 1) / every);
  for (std::size_t k = 0; k < strobes.size(); ++k) EXPECT_EQ(strobes[k], written[k * every]);
}

INSTANTIATE_TEST_SUITE_P(
    Drives, FrameSteps,
    ::testing::Values(std::vector<std::string>{},
                      // 2.5 Hz at dt = 5e-5 s: 8000 steps a period, every target on a step.
                      std::vector<std::string>{"box.frequency_hz=2.5"},
                      std::vector<std::string>{"box.frequency_hz=2.6", "box.ramp_to_hz=3.4",
                                               "box.ramp_s=0.5", "box.ramp_back=true"},
                      std::vector<std::string>{"box.amplitude_cm=0",
                                               "output.frame_interval_s=0.15"}));

TEST(StrobeSteps, StartAtZeroAndLieAPeriodApart) {
  const Config c = parseConfig("", "test", {"run.duration_s=3", "box.frequency_hz=2.8"});
  const auto s = strobeSteps(c);
  ASSERT_EQ(s.size(), 9u);  // 0, 1/f, ..., 8/f <= 3 s
  EXPECT_EQ(s[0], 0);
  for (std::size_t k = 0; k < s.size(); ++k)
    EXPECT_EQ(s[k],
              static_cast<std::int64_t>(std::ceil(static_cast<double>(k) / 2.8 / 5e-5 - 1e-9)))
        << k;
}

}  // namespace
}  // namespace shakebox::lammps
