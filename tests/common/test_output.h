#pragma once
// Where a test writes its files: a folder per test under the build's
// test-output folder, so that tests run in parallel (ctest -j) never share
// a file.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace shakebox::testing {

// SHAKEBOX_TEST_OUTPUT_DIR/<area>/<suite>.<test>/<name>; the folder is made.
inline std::string perTestOutputPath(const std::string& area, const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(SHAKEBOX_TEST_OUTPUT_DIR) / area /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

}  // namespace shakebox::testing
