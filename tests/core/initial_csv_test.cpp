#include "core/initial_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/common/temp_dir.h"

namespace shakebox {
namespace {

namespace fs = std::filesystem;

// From the configured source tree: __FILE__ is relative where ccache rewrites
// paths (base_dir), and ctest runs from the build directory.
const fs::path kSourceDir = fs::path(SHAKEBOX_SOURCE_DIR) / "tests" / "core";

// A fresh directory for each test, removed at the end.
class TempDir : public shakebox::testing::TempDir {
 public:
  TempDir() : shakebox::testing::TempDir("shakebox_csv_") {}
};

// The ConfigError message of loading `text` as p.csv, or "" (with a failure).
std::string errorOf(const std::string& text, std::string* path = nullptr) {
  const TempDir dir;
  const std::string p = dir.write("p.csv", text);
  if (path) *path = p;
  try {
    loadInitialCsv(p);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << text;
  return "";
}

// The message with the temporary path replaced by "p.csv".
std::string shortError(const std::string& text) {
  std::string path;
  std::string message = errorOf(text, &path);
  if (message.rfind(path, 0) == 0) message.replace(0, path.size(), "p.csv");
  return message;
}

constexpr const char* kHeader =
    "x_cm,y_cm,vx_cm_per_s,vy_cm_per_s,omega_rad_per_s,radius_cm,kind\n";

TEST(InitialCsv, ReadsTheFixtureWithHeaderAndComment) {
  const InitialParticles p =
      loadInitialCsv((kSourceDir / "fixtures" / "initial_small.csv").string());
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.x_cm, (std::vector<double>{1.0, 10.5, 30.0}));
  EXPECT_EQ(p.y_cm, (std::vector<double>{0.0, 3.25, 6.0}));
  EXPECT_EQ(p.vx_cm_per_s, (std::vector<double>{0.0, -1.5, 0.0}));
  EXPECT_EQ(p.vy_cm_per_s, (std::vector<double>{0.0, 2e-3, 0.0}));
  EXPECT_EQ(p.omega_rad_per_s, (std::vector<double>{0.0, 0.25, 0.0}));
  EXPECT_EQ(p.radius_cm, (std::vector<double>{1.0, 0.85, 4.0}));
  EXPECT_EQ(p.kind, (std::vector<traj::Species>{traj::Species::Wall, traj::Species::Grain,
                                                traj::Species::Intruder}));
}

TEST(InitialCsv, ParsesValuesExactlyWithoutHeader) {
  const TempDir dir;
  const InitialParticles p = loadInitialCsv(
      dir.write("p.csv", "0.1,1e-300,+2.5,-0,1.7976931348623157e308,0.30000000000000004,grain\n"));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.x_cm[0], 0.1);
  EXPECT_EQ(p.y_cm[0], 1e-300);
  EXPECT_EQ(p.vx_cm_per_s[0], 2.5);
  EXPECT_EQ(p.vy_cm_per_s[0], 0.0);
  EXPECT_TRUE(std::signbit(p.vy_cm_per_s[0]));
  EXPECT_EQ(p.omega_rad_per_s[0], 1.7976931348623157e308);
  EXPECT_EQ(p.radius_cm[0], 0.30000000000000004);
}

TEST(InitialCsv, AcceptsCrlfSpacesBlankLinesAndBom) {
  const TempDir dir;
  const InitialParticles p = loadInitialCsv(
      dir.write("p.csv", std::string("\xEF\xBB\xBF") + "x_cm, y_cm ,vx_cm_per_s,vy_cm_per_s," +
                             "omega_rad_per_s,radius_cm,kind\r\n\r\n" +
                             "  # a comment\r\n 1 , 2 ,3,4,5, 0.5 , wall \r\n"));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.x_cm[0], 1.0);
  EXPECT_EQ(p.y_cm[0], 2.0);
  EXPECT_EQ(p.radius_cm[0], 0.5);
  EXPECT_EQ(p.kind[0], traj::Species::Wall);
}

TEST(InitialCsv, NonNumericValueNamesLineColumnAndValue) {
  EXPECT_EQ(shortError(std::string(kHeader) + "1,2,0,0,0,1,grain\n1,2,abc,0,0,1,grain\n"),
            "p.csv:3: column 'vx_cm_per_s' = 'abc' is not a number");
  EXPECT_EQ(shortError("1,2,0,0,0,1.5cm,grain\n"),
            "p.csv:1: column 'radius_cm' = '1.5cm' is not a number");
  EXPECT_EQ(shortError("1,,0,0,0,1,grain\n"), "p.csv:1: column 'y_cm' = '' is not a number");
  EXPECT_EQ(shortError("1,2,0,0,1e999,1,grain\n"),
            "p.csv:1: column 'omega_rad_per_s' = '1e999' is not representable as a double");
}

TEST(InitialCsv, NonFiniteValuesAreRefused) {
  EXPECT_EQ(shortError("nan,2,0,0,0,1,grain\n"), "p.csv:1: column 'x_cm' = 'nan' is not finite");
  EXPECT_EQ(shortError("1,2,0,-inf,0,1,grain\n"),
            "p.csv:1: column 'vy_cm_per_s' = '-inf' is not finite");
}

TEST(InitialCsv, NonPositiveRadiusIsRefused) {
  EXPECT_EQ(shortError("1,2,0,0,0,0,grain\n"), "p.csv:1: column 'radius_cm' = '0' must be > 0");
  EXPECT_EQ(shortError("1,2,0,0,0,-1.5,wall\n"),
            "p.csv:1: column 'radius_cm' = '-1.5' must be > 0");
}

TEST(InitialCsv, UnknownKindIsRefused) {
  EXPECT_EQ(shortError("1,2,0,0,0,1,sand\n"),
            "p.csv:1: column 'kind' = 'sand' is not a kind: expected grain, intruder or wall");
  EXPECT_EQ(shortError("1,2,0,0,0,1,0\n"),
            "p.csv:1: column 'kind' = '0' is not a kind: expected grain, intruder or wall");
}

TEST(InitialCsv, WrongColumnCountIsRefused) {
  EXPECT_EQ(shortError("1,2,0,0,0,1\n"),
            "p.csv:1: expected 7 columns "
            "(x_cm,y_cm,vx_cm_per_s,vy_cm_per_s,omega_rad_per_s,radius_cm,kind), got 6");
  EXPECT_EQ(shortError("# c\n1,2,0,0,0,1,grain,extra\n"),
            "p.csv:2: expected 7 columns "
            "(x_cm,y_cm,vx_cm_per_s,vy_cm_per_s,omega_rad_per_s,radius_cm,kind), got 8");
}

TEST(InitialCsv, HeaderInAnotherColumnOrderIsRefused) {
  EXPECT_EQ(shortError("x_cm,y_cm,radius_cm,vx_cm_per_s,vy_cm_per_s,omega_rad_per_s,kind\n"
                       "1,2,1,0,0,0,grain\n"),
            "p.csv:1: header column 3 is 'radius_cm', expected 'vx_cm_per_s' (header: "
            "x_cm,y_cm,vx_cm_per_s,vy_cm_per_s,omega_rad_per_s,radius_cm,kind)");
  EXPECT_EQ(shortError(std::string("x_cm,y_cm,vx_cm_per_s,vy_cm_per_s,omega_rad_per_s,radius_cm,"
                                   "kind,mass_g\n") +
                       "1,2,0,0,0,1,grain\n"),
            "p.csv:1: header has 8 columns, expected 7 "
            "(x_cm,y_cm,vx_cm_per_s,vy_cm_per_s,omega_rad_per_s,radius_cm,kind)");
}

TEST(InitialCsv, FileWithoutParticlesIsRefused) {
  EXPECT_EQ(shortError(std::string(kHeader) + "# nothing\n"),
            "p.csv: no particle rows (expected "
            "x_cm,y_cm,vx_cm_per_s,vy_cm_per_s,omega_rad_per_s,radius_cm,kind)");
}

TEST(InitialCsv, MissingFileAndDirectoryAreNamed) {
  const std::string missing = "/nonexistent-shakebox-dir/p.csv";
  try {
    loadInitialCsv(missing);
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              missing + ": cannot open the initial-particles CSV: No such file or directory");
  }
  const TempDir dir;
  try {
    loadInitialCsv(dir.path().string());
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.path().string() + ": is a directory, not an initial-particles CSV file");
  }
}

}  // namespace
}  // namespace shakebox
