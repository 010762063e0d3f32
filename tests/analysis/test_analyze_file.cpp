// File-level tests: synthetic trajectories written with traj::Writer, analysed
// through the library and the shakebox executable, and broken files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/analyze.h"
#include "analysis/error.h"
#include "analysis/h5.h"
#include "analysis/results_io.h"
#include "tests/analysis/synthetic.h"
#include "tests/analysis/trajectory_fixture.h"
#include "tests/common/test_output.h"

namespace shakebox::analysis {
namespace {

namespace fs = std::filesystem;
using testing::kGrain;
using testing::kIntruder;
using testing::kWall;
using testing::SyntheticRun;

std::string outPath(const std::string& name) {
  return shakebox::testing::perTestOutputPath("analysis", name);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CommandResult {
  int exit_code = -1;  // -1: killed by a signal (a crash)
  std::string out, err;
};

CommandResult shakebox(const std::string& args, const std::string& tag) {
  const std::string out = outPath(tag + ".stdout"), err = outPath(tag + ".stderr");
  const std::string cmd =
      std::string("\"") + SHAKEBOX_BINARY + "\" " + args + " >\"" + out + "\" 2>\"" + err + "\"";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// Grain 0 rises at 5 cm/s in the centre; grains 1..8 stand still on a row in
// both bands; the intruder (R = 3 cm) sits at 5 cm until t = 2.05 s, then
// rises at 10 cm/s; two wall particles on the floor. Box: A = 2 cm, f = 2.5 Hz,
// 4 frames per period, 12 periods.
SyntheticRun risingRun() {
  SyntheticRun run;
  run.species = {kGrain, kGrain, kGrain, kGrain,    kGrain, kGrain,
                 kGrain, kGrain, kGrain, kIntruder, kWall,  kWall};
  run.radius_cm.assign(run.species.size(), 1.0);
  run.radius_cm[9] = 3.0;
  run.intruder = 9;
  run.track = true;
  run.position = [](std::size_t i, double t) -> std::array<double, 2> {
    if (i == 0) return {10.0, 3.0 + 5.0 * t};
    if (i <= 8) return {1.0 + 2.0 * static_cast<double>(i - 1) + (i > 4 ? 3.0 : 0.0), 1.0};
    if (i == 9) return {10.0, t < 2.05 ? 5.0 : 5.0 + 10.0 * (t - 2.05)};
    return {static_cast<double>(i - 10) * 2.0, -1.0};
  };
  return run;
}

// Written afresh in the test's folder at the test's first call (a few ms).
std::string risingFile() {
  static std::string written_for;
  const std::string p = outPath("rising.h5");
  if (written_for != p) {
    testing::writeSyntheticRun(p, risingRun());
    written_for = p;
  }
  return p;
}

AnalysisOptions windowOptions() {
  AnalysisOptions o;
  o.first_period = 2;
  o.periods = 8;
  o.surface_cm = 40.0;  // lines at 0.25 + 0.5 k
  o.field.min_count = 1;
  return o;
}

// Strobe offset 1 of 4 frames: the strobes sit at φ = π/2, where the box is
// 2 cm up. Heights are from the floor only if the offset is subtracted.
TEST(AnalyzeFile, FluxFromWrittenTrajectoryCountsTheRisingGrainInBoxFrame) {
  AnalysisOptions o = windowOptions();
  o.strobe_offset = 1;
  const AnalysisResults r = analyzeTrajectory(risingFile(), o);
  ASSERT_TRUE(r.has_flux);
  EXPECT_EQ(r.window.periods, 8u);
  EXPECT_NEAR(r.window.begin_s, 0.9, 1e-12);  // strobe frame 2 = frame 9
  // Grain 0 goes from 3 + 5 * 0.9 = 7.5 to 3 + 5 * 4.1 = 23.5 cm: lines 7.75 .. 23.25 (k = 15..46)
  // once each over 8 periods. The rising intruder is not a grain and is not counted.
  for (std::size_t k = 0; k < 80; ++k) {
    const double expected = (k >= 15 && k <= 46) ? 1.0 / 8.0 : 0.0;
    EXPECT_NEAR(r.flux.phi_particles_per_period[k], expected, 1e-12) << k;
  }
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
}

TEST(AnalyzeFile, VelocityFieldFromWrittenTrajectoryHasStillCellsAndTheRisingGrain) {
  AnalysisOptions o = windowOptions();
  o.strobe_offset = 1;
  const AnalysisResults r = analyzeTrajectory(risingFile(), o);
  ASSERT_TRUE(r.has_velocity_field);
  const VelocityField& f = r.velocity_field;
  EXPECT_EQ(f.nx(), 10u);
  EXPECT_EQ(f.ny(), 20u);  // grid height: the 40 cm surface
  // Grain 1 at (1, 1): 8 samples, no motion.
  const std::size_t still = f.index(0, 0);
  EXPECT_EQ(f.count[still], 8);
  EXPECT_NEAR(f.vy_cm_per_s[still], 0.0, 1e-9);
  // Grain 0 moves at 5 cm/s through cells (5, 3..11).
  std::int64_t rising = 0;
  for (std::size_t j = 0; j < f.ny(); ++j) {
    const std::size_t c = f.index(5, j);
    if (f.count[c] == 0) continue;
    rising += f.count[c];
    EXPECT_NEAR(f.vy_cm_per_s[c], 5.0, 1e-9) << j;
  }
  EXPECT_EQ(rising, 8);
}

// Heights come from the track (every 10 ms) minus A sin φ(t): the rise starts
// at 2.05 s, where the box is not at y = 0, and the 4 cm threshold (two grain
// diameters) is passed at t = 2.45 s (the first sample after it is 2.45 or
// 2.46 s). Ignoring the box offset would give 2.42 s.
TEST(AnalyzeFile, IntruderHeightFromTrackSubtractsTheBoxOffset) {
  const AnalysisResults r = analyzeTrajectory(risingFile(), windowOptions());
  ASSERT_TRUE(r.has_intruder);
  const IntruderResult& in = r.intruder;
  EXPECT_EQ(in.source, "track");
  EXPECT_DOUBLE_EQ(in.radius_cm, 3.0);
  ASSERT_EQ(in.time_s.size(), 481u);
  for (std::size_t k = 0; k < in.time_s.size(); ++k) {
    const double t = in.time_s[k];
    const double h = t < 2.05 ? 5.0 : 5.0 + 10.0 * (t - 2.05);
    ASSERT_NEAR(in.height_cm[k], h, 1e-8) << t;
  }
  EXPECT_DOUBLE_EQ(in.threshold_cm, 4.0);
  ASSERT_TRUE(in.rose);
  EXPECT_GE(in.waiting_time_s, 2.45 - 1e-9);
  EXPECT_LE(in.waiting_time_s, 2.46 + 1e-9);
  EXPECT_FALSE(in.at_top);  // still rising at 10 cm/s when the run ends
  EXPECT_NEAR(in.top_drift_cm_per_s, 10.0, 1e-6);
}

TEST(AnalyzeFile, WithoutATrackTheIntruderHeightComesFromTheFrames) {
  SyntheticRun run = risingRun();
  run.track = false;
  const std::string path = outPath("no_track.h5");
  testing::writeSyntheticRun(path, run);
  const AnalysisResults r = analyzeTrajectory(path, windowOptions());
  ASSERT_TRUE(r.has_intruder);
  EXPECT_EQ(r.intruder.source, "frames");
  ASSERT_EQ(r.intruder.time_s.size(), 49u);  // 12 periods of 4 frames, and frame 0
  for (std::size_t k = 0; k < 49; ++k) {
    const double t = r.intruder.time_s[k];
    EXPECT_NEAR(r.intruder.height_cm[k], t < 2.05 ? 5.0 : 5.0 + 10.0 * (t - 2.05), 1e-9) << t;
  }
  bool warned = false;
  for (const auto& w : r.warnings) warned = warned || w.find("frames only") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(AnalyzeFile, StrobeOffsetMustBeBelowFramesPerPeriod) {
  AnalysisOptions o = windowOptions();
  o.strobe_offset = 4;
  try {
    analyzeTrajectory(risingFile(), o);
    FAIL() << "strobe offset 4 with 4 frames per period must fail";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("strobe offset 4"), std::string::npos) << e.what();
  }
}

TEST(AnalyzeFile, ShortTrajectoryUsesWhatIsThereAndWarns) {
  const AnalysisResults r = analyzeTrajectory(risingFile(), AnalysisOptions{});  // 20 + 50 periods
  EXPECT_TRUE(r.window.shortened);
  EXPECT_EQ(r.window.first_period, 0u);
  EXPECT_EQ(r.window.periods, 12u);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("NOT skipped"), std::string::npos);
}

TEST(AnalyzeFile, MissingForcesSkipRingWithANoteUnlessAsked) {
  const AnalysisResults r = analyzeTrajectory(risingFile(), windowOptions());
  EXPECT_FALSE(r.has_force_ring);
  bool noted = false;
  for (const auto& n : r.notes)
    noted = noted || n.find("/particles/all/force") != std::string::npos;
  EXPECT_TRUE(noted);
  AnalysisOptions o = windowOptions();
  o.only = {Measurement::Ring};
  try {
    analyzeTrajectory(risingFile(), o);
    FAIL() << "ring asked for without forces must fail";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/particles/all/force"), std::string::npos) << e.what();
  }
}

TEST(AnalyzeFile, ConstantFrequencySkipsRampWithANote) {
  const AnalysisResults r = analyzeTrajectory(risingFile(), windowOptions());
  EXPECT_FALSE(r.has_ramp);
  bool noted = false;
  for (const auto& n : r.notes) noted = noted || n.find("ramp skipped") != std::string::npos;
  EXPECT_TRUE(noted);
}

// The intruder at (10, 20) with four grains 6 cm away: below |F| = 10, above
// 4, left and right (level: upper half) 7 dyn; two far grains with 100 dyn
// outside the ring. The paired run has the same grains, no intruder and 5 dyn
// on every grain.
SyntheticRun ringRun(bool with_intruder) {
  SyntheticRun run;
  run.species = {kGrain, kGrain, kGrain, kGrain, kGrain, kGrain};
  if (with_intruder) run.species.push_back(kIntruder);
  run.radius_cm.assign(run.species.size(), 1.0);
  run.intruder = 6;
  run.periods = 6;
  run.position = [](std::size_t i, double) -> std::array<double, 2> {
    static const std::array<std::array<double, 2>, 7> p = {
        {{10, 14}, {10, 26}, {4, 20}, {16, 20}, {1, 1}, {19, 40}, {10, 20}}};
    return p[i];
  };
  run.force = [with_intruder](std::size_t i, double) -> std::array<double, 2> {
    if (!with_intruder) return {0.0, i < 4 ? 5.0 : 100.0};
    static const std::array<std::array<double, 2>, 7> f = {
        {{0, 10}, {4, 0}, {0, -7}, {7, 0}, {100, 0}, {0, 100}, {0, 0}}};
    return f[i];
  };
  return run;
}

TEST(AnalyzeFile, ForceRingAndPairedExcessFromWrittenTrajectories) {
  const std::string with = outPath("ring_with.h5"), without = outPath("ring_without.h5");
  testing::writeSyntheticRun(with, ringRun(true));
  testing::writeSyntheticRun(without, ringRun(false));
  AnalysisOptions o;
  o.first_period = 1;
  o.periods = 4;
  o.pair_path = without;
  const AnalysisResults r = analyzeTrajectory(with, o);
  ASSERT_TRUE(r.has_force_ring);
  const ForceRingResult& fr = r.force_ring;
  EXPECT_EQ(fr.frames, 16u);  // 4 periods of 4 frames
  EXPECT_NEAR(fr.whole.mean_force_dyn, 7.0, 1e-12);
  EXPECT_NEAR(fr.lower.mean_force_dyn, 10.0, 1e-12);
  EXPECT_NEAR(fr.upper.mean_force_dyn, 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(fr.whole.mean_grains, 4.0);
  EXPECT_NEAR(fr.whole.temperature_cm2_per_s2, 0.0, 1e-6);  // all grains move with the box
  ASSERT_TRUE(fr.has_pair);
  EXPECT_NEAR(fr.pair_whole.mean_force_dyn, 5.0, 1e-12);
  EXPECT_NEAR(fr.excess_whole.force_percent, 40.0, 1e-9);
  EXPECT_NEAR(fr.excess_lower.force_percent, 100.0, 1e-9);
  EXPECT_NEAR(fr.excess_upper.force_percent, 20.0, 1e-9);
  EXPECT_NEAR(fr.excess_whole.force_stderr_percent, 0.0, 1e-9);
}

TEST(AnalyzeFile, AnalysisFileRoundTripsThroughWriteAndRead) {
  const AnalysisResults r = analyzeTrajectory(risingFile(), windowOptions());
  const std::string path = outPath("rising_analysis.h5");
  writeAnalysis(path, r);
  ASSERT_TRUE(isAnalysisFile(path));
  EXPECT_FALSE(isAnalysisFile(risingFile()));
  const AnalysisResults back = readAnalysis(path);
  EXPECT_EQ(back.source, r.source);
  EXPECT_EQ(back.source_seed, 42u);
  EXPECT_EQ(back.notes, r.notes);
  EXPECT_EQ(back.warnings, r.warnings);
  EXPECT_EQ(back.window.periods, r.window.periods);
  EXPECT_EQ(back.velocity_field.count, r.velocity_field.count);
  EXPECT_EQ(back.velocity_field.mask, r.velocity_field.mask);
  EXPECT_EQ(back.velocity_field.vy_cm_per_s, r.velocity_field.vy_cm_per_s);
  EXPECT_EQ(back.velocity_field.x_edges_cm, r.velocity_field.x_edges_cm);
  EXPECT_EQ(back.flux.phi_particles_per_period, r.flux.phi_particles_per_period);
  EXPECT_EQ(back.flux.j_centre_count, r.flux.j_centre_count);
  EXPECT_EQ(back.flux.surface.definition, r.flux.surface.definition);
  EXPECT_EQ(back.intruder.height_cm, r.intruder.height_cm);
  EXPECT_EQ(back.intruder.waiting_time_s, r.intruder.waiting_time_s);
  EXPECT_EQ(back.has_force_ring, r.has_force_ring);
  EXPECT_EQ(back.has_ramp, r.has_ramp);
  EXPECT_EQ(back.source_config_toml, r.source_config_toml);
}

TEST(AnalyzeFile, ReadAnalysisOfATrajectoryOrGarbageGivesAClearError) {
  try {
    readAnalysis(risingFile());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a shakebox analysis file"), std::string::npos);
  }
  const std::string garbage = outPath("garbage.h5");
  std::ofstream(garbage) << "this is not HDF5\n";
  try {
    readAnalysis(garbage);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos) << e.what();
  }
}

// ---- the executable ----------------------------------------------------------

TEST(AnalyzeCli, AnalyzeWritesAFileThatInspectReads) {
  const std::string out = outPath("cli_analysis.h5"), csv = outPath("cli_csv");
  const CommandResult a = shakebox(
      "analyze \"" + risingFile() + "\" -o \"" + out +
          "\" --from-period 2 --periods 8 --surface-cm 40 --min-count 1 --csv \"" + csv + "\"",
      "cli_analyze");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.err.find("note: ring skipped"), std::string::npos) << a.err;
  const AnalysisResults r = readAnalysis(out);
  EXPECT_EQ(r.window.first_period, 2u);
  EXPECT_TRUE(r.has_flux);
  EXPECT_TRUE(fs::exists(fs::path(csv) / "flux.csv"));
  const std::string flux_csv = slurp((fs::path(csv) / "flux.csv").string());
  EXPECT_EQ(flux_csv.substr(0, flux_csv.find('\n')).find("height_cm,phi_particles_per_period"), 0u);

  const CommandResult at = shakebox("inspect \"" + out + "\" --at 1,1", "cli_at");
  ASSERT_EQ(at.exit_code, 0) << at.err;
  EXPECT_NE(at.out.find("8 samples"), std::string::npos) << at.out;
  const CommandResult flux = shakebox("inspect \"" + out + "\" --flux", "cli_flux");
  ASSERT_EQ(flux.exit_code, 0) << flux.err;
  EXPECT_NE(flux.out.find("D_cm"), std::string::npos);
  const CommandResult json = shakebox("inspect \"" + out + "\" --json --at 1,1", "cli_json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_EQ(json.out.front(), '{');
  EXPECT_NE(json.out.find("\"count\":8"), std::string::npos) << json.out;
}

TEST(AnalyzeCli, InspectDescribesATrajectory) {
  const CommandResult t = shakebox("inspect \"" + risingFile() + "\"", "cli_traj");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("9 grains, 1 intruder, 2 walls"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("A = 2 cm, f = 2.5 Hz"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("forces: no"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("4 per period (12 strobe periods)"), std::string::npos) << t.out;
  const CommandResult j = shakebox("inspect \"" + risingFile() + "\" --json", "cli_traj_json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_NE(j.out.find("\"kind\":\"trajectory\""), std::string::npos) << j.out;
  EXPECT_NE(j.out.find("\"frames\":49"), std::string::npos) << j.out;
}

TEST(AnalyzeCli, BrokenInputsGiveAClearErrorNotACrash) {
  const std::string text = outPath("not_hdf5.h5");
  std::ofstream(text) << "hello\n";
  const std::string truncated = outPath("truncated.h5");
  {
    const std::string bytes = slurp(risingFile());
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  }
  // An HDF5 file that is neither a trajectory nor an analysis file.
  const std::string foreign = outPath("foreign.h5");
  {
    h5::Handle file = h5::createFile(foreign);
    const h5::Location root{file.get(), foreign, "/"};
    h5::Handle group = h5::createGroup(root, "experiment");
    h5::writeDataset(h5::Location{group.get(), foreign, "/experiment"}, "data",
                     std::vector<double>{1, 2, 3}, "m");
  }
  struct Case {
    std::string path, expect;
  };
  // A file cut short is read up to its last complete frame (a third of this
  // one holds none): inspect says so, analyze refuses with the reason.
  const CommandResult cut_a =
      shakebox("analyze \"" + truncated + "\" -o \"" + outPath("x.h5") + "\"", "cli_broken");
  EXPECT_EQ(cut_a.exit_code, 2) << cut_a.err;
  EXPECT_NE(cut_a.err.find("no complete frame"), std::string::npos) << cut_a.err;
  EXPECT_NE(cut_a.err.find("cut short"), std::string::npos) << cut_a.err;
  const CommandResult cut_i = shakebox("inspect \"" + truncated + "\"", "cli_broken_inspect");
  EXPECT_EQ(cut_i.exit_code, 0) << cut_i.err;
  EXPECT_NE(cut_i.out.find("cut short"), std::string::npos) << cut_i.out;
  // Cut inside its first groups' headers: refused, and HDF5 (which cannot
  // shut down after failing to load half a header) is never asked to.
  const std::string stub = outPath("stub.h5");
  {
    const std::string bytes = slurp(risingFile());
    std::ofstream(stub, std::ios::binary) << bytes.substr(0, 3000);
  }
  const CommandResult stub_i = shakebox("inspect \"" + stub + "\"", "cli_broken_inspect");
  EXPECT_EQ(stub_i.exit_code, 2) << stub_i.err;
  EXPECT_NE(stub_i.err.find("cut short"), std::string::npos) << stub_i.err;
  EXPECT_EQ(stub_i.err.find("infinite loop"), std::string::npos) << stub_i.err;
  for (const Case& c :
       {Case{text, "not an HDF5 file"}, Case{foreign, "not an H5MD particle trajectory"}}) {
    const CommandResult a =
        shakebox("analyze \"" + c.path + "\" -o \"" + outPath("x.h5") + "\"", "cli_broken");
    EXPECT_EQ(a.exit_code, 2) << c.path << ": " << a.err;
    EXPECT_NE(a.err.find(c.expect), std::string::npos) << a.err;
    const CommandResult i = shakebox("inspect \"" + c.path + "\"", "cli_broken_inspect");
    EXPECT_EQ(i.exit_code, 2) << c.path << ": " << i.err;
    EXPECT_NE(i.err.find(c.expect), std::string::npos) << i.err;
  }
}

TEST(AnalyzeCli, AskingForAMeasurementTheFileCannotGiveFails) {
  const CommandResult a = shakebox(
      "analyze \"" + risingFile() + "\" -o \"" + outPath("only_ring.h5") + "\" --only ring",
      "cli_only_ring");
  EXPECT_EQ(a.exit_code, 2);
  EXPECT_NE(a.err.find("/particles/all/force"), std::string::npos) << a.err;
  const CommandResult bad = shakebox(
      "analyze \"" + risingFile() + "\" -o \"" + outPath("only_bad.h5") + "\" --only vortex",
      "cli_only_bad");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown measurement"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace shakebox::analysis
