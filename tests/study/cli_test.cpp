// `shakebox study` end to end on a tiny box (120 grains, 20 cm, a few
// periods): every output file of a 2 x 2 cases x 2 seeds study, the second
// call from the cache, --plan, bad input refused before anything is written,
// and a failing run reported while the others complete.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../common/command.h"
#include "analysis/h5.h"
#include "study/stats.h"

namespace shakebox::study {
namespace {

namespace fs = std::filesystem;
namespace h5 = analysis::h5;

const char* kTinyBase = R"([window]
skip_periods = 2
[base]
"grains.count" = 120
"box.width_cm" = 20.0
"run.settle_s" = 3.0
"run.duration_s" = 3.0
"run.max_overlap_ratio" = 0.9
)";

std::string dirFor(const std::string& name) {
  const std::string d = testing::outputDir() + "/study/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::string field;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') {
        quoted = !quoted;
      } else if (ch == ',' && !quoted) {
        row.push_back(field);
        field.clear();
      } else {
        field += ch;
      }
    }
    row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << "no column " << name;
  return static_cast<std::size_t>(it - header.begin());
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(StudyCommand, TwoByTwoCasesTimesTwoSeedsWritesEveryFileAndRedrawsFromTheCache) {
  const std::string dir = dirFor("two_by_two");
  const std::string study = writeFile(
      dir + "/s.toml", std::string("name = \"two by two\"\nseeds = 2\n"
                                   "measure = [\"peak_flux\", \"flux_depth_cm\", "
                                   "\"surface_cm\", \"waiting_s\", \"whale_period_s\"]\n") +
                           kTinyBase +
                           "[axes]\n\"box.frequency_hz\" = [2.8, 3.2]\n"
                           "\"intruder.radius_cm\" = [2.0, 3.0]\n");
  const std::string out = dir + "/out";
  const auto t0 = std::chrono::steady_clock::now();
  const auto first =
      testing::runCommand(testing::shakebox() + " study " + study + " -o " + out + " --jobs 2");
  const double first_s = seconds(t0);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  // Progress on stderr although it is not a terminal: done/total and an ETA.
  EXPECT_NE(first.output.find("/12 done, elapsed"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("ETA"), std::string::npos);
  for (const char* f : {"results.csv", "summary.csv", "summary.h5", "report.md", "peak_flux.png",
                        "flux_depth_cm.png", "surface_cm.png", "waiting_s.png"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f << "\n" << first.output;

  // results.csv: one row per run with the axes, the seed, every measurement
  // and the censored flag.
  const auto results = readCsv(out + "/results.csv");
  ASSERT_EQ(results.size(), 9u);
  const auto& rh = results[0];
  for (const char* c : {"run", "case", "box.frequency_hz", "intruder.radius_cm", "seed", "status",
                        "peak_flux", "flux_depth_cm", "surface_cm", "waiting_s", "whale_period_s",
                        "whale_regularity", "waiting_s_censored", "message"})
    column(rh, c);
  std::map<std::string, std::vector<double>> surface_by_case;
  for (std::size_t r = 1; r < results.size(); ++r) {
    EXPECT_EQ(results[r][column(rh, "status")], "ok");
    const std::string censored = results[r][column(rh, "waiting_s_censored")];
    EXPECT_TRUE(censored == "0" || censored == "1");
    if (censored == "1") {  // censored at the run's length
      EXPECT_NEAR(std::stod(results[r][column(rh, "waiting_s")]), 3.0, 0.02);
    }
    surface_by_case[results[r][column(rh, "case")]].push_back(
        std::stod(results[r][column(rh, "surface_cm")]));
  }

  // summary.csv: the issue's column names; the numbers agree with results.csv.
  const auto summary = readCsv(out + "/summary.csv");
  ASSERT_EQ(summary.size(), 5u);
  const auto& sh = summary[0];
  for (const char* c :
       {"case", "box.frequency_hz", "intruder.radius_cm", "peak_flux_n", "peak_flux_mean",
        "peak_flux_sd", "peak_flux_sem", "peak_flux_ci_low", "peak_flux_ci_high",
        "waiting_s_km_median", "waiting_s_km_ci_low", "waiting_s_km_ci_high",
        "waiting_s_risen_fraction", "waiting_s_censored", "surface_cm_mean"})
    column(sh, c);
  for (std::size_t r = 1; r < summary.size(); ++r) {
    const auto& values = surface_by_case.at(summary[r][column(sh, "case")]);
    ASSERT_EQ(values.size(), 2u);
    const Summary expected = summarize(values);
    EXPECT_EQ(summary[r][column(sh, "surface_cm_n")], "2");
    EXPECT_NEAR(std::stod(summary[r][column(sh, "surface_cm_mean")]), expected.mean, 1e-8);
    EXPECT_NEAR(std::stod(summary[r][column(sh, "surface_cm_sd")]), expected.sd, 1e-8);
    // Two values: the 95 % bootstrap interval is their range.
    EXPECT_NEAR(std::stod(summary[r][column(sh, "surface_cm_ci_low")]),
                std::min(values[0], values[1]), 1e-8);
  }

  // summary.h5: the same, self-describing.
  {
    h5::Handle file = h5::openFileReadOnly(out + "/summary.h5");
    const h5::Location root{file.get(), "summary.h5", "/"};
    EXPECT_EQ(h5::stringAttribute(root, "study_name"), "two by two");
    EXPECT_NE(h5::stringAttribute(root, "study_toml").find("intruder.radius_cm"),
              std::string::npos);
    EXPECT_NE(h5::stringAttribute(root, "statistics").find("Kaplan-Meier"), std::string::npos);
    h5::Handle group = h5::openGroup(root, "summary");
    const h5::Location s{group.get(), "summary.h5", "/summary"};
    const auto mean = h5::readDataset<double>(s, "surface_cm_mean");
    ASSERT_EQ(mean.size(), 4u);
    EXPECT_NEAR(mean[0], std::stod(summary[1][column(sh, "surface_cm_mean")]), 1e-8);
    h5::Handle set(H5Dopen2(group.get(), "peak_flux_mean", H5P_DEFAULT));
    const h5::Location ds{set.get(), "summary.h5", "/summary/peak_flux_mean"};
    EXPECT_EQ(h5::stringAttribute(ds, "unit"), "particles/period");
    EXPECT_NE(h5::stringAttribute(ds, "description").find("mean"), std::string::npos);
    h5::Handle cases_group = h5::openGroup(root, "cases");
    const h5::Location cases{cases_group.get(), "summary.h5", "/cases"};
    EXPECT_EQ(h5::readDataset<double>(cases, "box.frequency_hz"),
              (std::vector<double>{2.8, 2.8, 3.2, 3.2}));
    EXPECT_EQ(h5::readStrings(cases, "name").front(), "frequency_hz=2.8,radius_cm=2.0");
  }
  const std::string report = readFile(out + "/report.md");
  EXPECT_NE(report.find("### waiting_s"), std::string::npos);
  EXPECT_NE(report.find("Kaplan–Meier median"), std::string::npos);
  EXPECT_NE(report.find("![two by two: peak_flux"), std::string::npos);
  EXPECT_NE(report.find("**n too small:**"), std::string::npos);  // two seeds

  // The second call simulates and analyses nothing.
  const auto analysis_time =
      fs::last_write_time(out + "/analysis/frequency_hz=2.8,radius_cm=2.0@s1.h5");
  const auto t1 = std::chrono::steady_clock::now();
  const auto second =
      testing::runCommand(testing::shakebox() + " study " + study + " -o " + out + " --jobs 2");
  const double second_s = seconds(t1);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_EQ(second.output.find(" start "), std::string::npos) << second.output;
  std::size_t cached = 0;
  for (std::size_t at = 0; (at = second.output.find(" cached ", at)) != std::string::npos; ++at)
    ++cached;
  EXPECT_EQ(cached, 12u) << second.output;
  EXPECT_EQ(fs::last_write_time(out + "/analysis/frequency_hz=2.8,radius_cm=2.0@s1.h5"),
            analysis_time);
  EXPECT_EQ(readCsv(out + "/summary.csv"), summary);
  // Its report still says how long each run's simulation took.
  const std::string again = readFile(out + "/report.md");
  std::size_t recorded = 0;
  const std::string earlier = " s (cached: an earlier call) |";
  for (std::size_t at = 0; (at = again.find(earlier, at)) != std::string::npos; ++at) ++recorded;
  EXPECT_EQ(recorded, readCsv(out + "/results.csv").size() - 1) << again;
  EXPECT_EQ(again.find("| cached |"), std::string::npos) << again;
  RecordProperty("first_call_s", std::to_string(first_s));
  RecordProperty("cached_call_s", std::to_string(second_s));
  std::printf("first call %.2f s, cached call %.2f s\n", first_s, second_s);
}

TEST(StudyCommand, PlanPrintsTheRunsAndWritesNothing) {
  const std::string dir = dirFor("plan");
  const std::string study =
      writeFile(dir + "/s.toml", std::string("seeds = [3, 5]\nmeasure = [\"surface_cm\"]\n") +
                                     kTinyBase + "[axes]\n\"box.frequency_hz\" = [2.8, 3.2]\n");
  const auto r = testing::runCommand(testing::shakebox() + " study " + study + " -o " + dir +
                                     "/out --plan --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* s : {"frequency_hz=2.8@s3", "packing@s5", "box.frequency_hz=3.2, seed 5",
                        "to run", "6 job(s): 4 run(s), 2 packing(s); 0 cached, 6 to run",
                        "estimated time on this machine", "particle-steps/s per job"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(StudyCommand, BadInputExitsTwoBeforeAnythingIsWritten) {
  const std::string dir = dirFor("bad");
  const std::string out = dir + "/out";
  auto run = [&](const std::string& study_text, const std::string& output) {
    const std::string study = writeFile(dir + "/s.toml", study_text);
    return testing::runCommand(testing::shakebox() + " study " + study + " -o " + output);
  };
  const std::string good = std::string("seeds = 2\nmeasure = [\"surface_cm\"]\n") + kTinyBase;
  auto r = run(good + "\"box.widht_cm\" = 30\n", out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("did you mean 'width_cm'"), std::string::npos) << r.output;
  r = run(good + "[axes]\n\"box.frequency_hz\" = []\n", out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is empty"), std::string::npos) << r.output;
  r = run(std::string("seeds = 2\nmeasure = [\"waiting_s\"]\n") + kTinyBase, out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("needs an intruder"), std::string::npos) << r.output;
  // Trajectories far larger than the disk: 10^4 s at 1000 frames a period
  // (within the most frames a run may write, 5e7).
  r =
      run("seeds = 2\nmeasure = [\"surface_cm\"]\n[base]\n\"grains.count\" = 120\n"
          "\"box.width_cm\" = 20.0\n\"output.frames_per_period\" = 1000\n"
          "\"run.duration_s\" = 1.0e4\n\"run.dt_s\" = 1.0e-4\n",
          out);
  EXPECT_NE(r.output.find("GiB free"), std::string::npos) << r.output;
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(out)) << "written before the error";
  // The output folder is a file; an input lies where the study writes.
  writeFile(dir + "/a-file", "x");
  r = run(good, dir + "/a-file");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is not a folder"), std::string::npos) << r.output;
  fs::create_directories(out + "/cache");
  const std::string inside = writeFile(out + "/cache/s.toml", good);
  r = testing::runCommand(testing::shakebox() + " study " + inside + " -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("which the study writes into"), std::string::npos) << r.output;
  const std::string as_report = writeFile(out + "/report.md", good);
  r = testing::runCommand(testing::shakebox() + " study " + as_report + " -o " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("which is the study file"), std::string::npos) << r.output;
  EXPECT_EQ(readFile(as_report), good);
}

TEST(StudyCommand, AFailingRunIsReportedAndTheOthersComplete) {
  const std::string dir = dirFor("failing");
  // An overlap limit of 0.1 % of the smaller radius stops a shaken run at once.
  const std::string study =
      writeFile(dir + "/s.toml",
                "seeds = 1\nmeasure = [\"surface_cm\"]\n[window]\nskip_periods = 2\n[base]\n"
                "\"grains.count\" = 120\n\"box.width_cm\" = 20.0\n\"run.settle_s\" = 3.0\n"
                "\"run.duration_s\" = 3.0\n[axes]\n\"run.max_overlap_ratio\" = [0.9, 0.001]\n");
  const auto r =
      testing::runCommand(testing::shakebox() + " study " + study + " -o " + dir + "/out --jobs 2");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const auto results = readCsv(dir + "/out/results.csv");
  ASSERT_EQ(results.size(), 3u);
  const auto& h = results[0];
  EXPECT_EQ(results[1][column(h, "status")], "ok");
  EXPECT_FALSE(results[1][column(h, "surface_cm")].empty());
  EXPECT_EQ(results[2][column(h, "status")], "failed");
  EXPECT_NE(results[2][column(h, "message")].find("overlap"), std::string::npos)
      << results[2][column(h, "message")];
  const std::string report = readFile(dir + "/out/report.md");
  EXPECT_NE(report.find("## Failed runs"), std::string::npos);
  EXPECT_NE(report.find("max_overlap_ratio=0.001@s1"), std::string::npos);
}

}  // namespace
}  // namespace shakebox::study
