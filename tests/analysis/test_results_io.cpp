#include "analysis/results_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/error.h"
#include "tests/analysis/described.h"
#include "tests/common/test_output.h"

namespace shakebox::analysis {
namespace {

namespace fs = std::filesystem;

std::string outPath(const std::string& name) {
  return shakebox::testing::perTestOutputPath("analysis", name);
}

RingValues ring(double base) {
  return RingValues{base, base / 10, base + 1, base / 20, base + 2, static_cast<std::size_t>(base)};
}

// Every field set to a distinct value, every group present.
AnalysisResults everything() {
  AnalysisResults r;
  r.source = "run.h5";
  r.creator = "shakebox test";
  r.source_config_toml = "[box]\nwidth_cm = 60.0\n";
  r.source_seed = 18446744073709551615ULL;  // the largest seed survives
  r.box_width_cm = 60.0;
  r.grains = 950;
  r.has_intruder_particle = true;
  r.window = Window{4, 1, 20, 50, 10, 40, 50, 3.5, 17.8, 0.357, 2.8, true};
  r.notes = {"a note", "another, with \"quotes\""};
  r.warnings = {"a warning"};

  r.has_velocity_field = true;
  VelocityField& f = r.velocity_field;
  f.x_edges_cm = {0, 2, 4, 5};
  f.y_edges_cm = {0, 2, 4};
  for (int c = 0; c < 6; ++c) {
    f.vx_cm_per_s.push_back(c + 0.5);
    f.vy_cm_per_s.push_back(-c - 0.25);
    f.speed_cm_per_s.push_back(c * 2.0);
    f.mean_abs_speed_cm_per_s.push_back(c * 3.0);
    f.vorticity_per_s.push_back(c * 0.1);
    f.count.push_back(c * 7);
    f.mask.push_back(static_cast<std::uint8_t>(c % 2));
    f.vorticity_mask.push_back(static_cast<std::uint8_t>((c + 1) % 2));
  }
  f.min_count = 5;
  f.samples_outside = 3;
  f.cell_cm = 2.0;
  f.include_intruder = true;

  r.has_flux = true;
  FluxProfile& fl = r.flux;
  fl.height_cm = {0.5, 1.5, 2.5};
  fl.j_centre_count = {1, -2, 3};
  fl.j_walls_count = {-4, 5, -6};
  fl.j_centre_particles_per_period = {0.1, 0.2, 0.3};
  fl.j_walls_particles_per_period = {0.4, 0.5, 0.6};
  fl.phi_particles_per_period = {-0.3, -0.3, -0.3};
  fl.phi_stderr_particles_per_period = {0.01, 0.02, 0.03};
  fl.has_stderr = true;
  fl.blocks = 5;
  fl.periods = 50;
  fl.box_width_cm = 60;
  fl.centre_half_width_cm = 15;
  fl.surface = SurfaceHeight{57.5, 0.4, 2.0, false, "definition text"};
  fl.include_intruder = true;

  r.has_intruder = true;
  IntruderResult& in = r.intruder;
  in.time_s = {0, 0.01, 0.02};
  in.height_cm = {5, 6, 7};
  in.x_cm = {30, 30.1, 30.2};
  in.source = "track";
  in.radius_cm = 4;
  in.start_height_cm = 5;
  in.threshold_cm = 4;
  in.rose = true;
  in.waiting_time_s = 30.5;
  in.has_top_phase = true;
  in.at_top = true;
  in.top_fraction = 0.9;
  in.arrival_time_s = 40;
  in.top_duration_s = 60;
  in.top_drift_cm_per_s = 0.01;
  in.top_mean_height_cm = 55;
  in.top_std_height_cm = 1.2;
  in.top_amplitude_cm = 1.7;
  in.has_period = true;
  in.top_period_s = 4.5;
  in.top_regularity = 0.7;
  in.top_autocorrelation_lag_s = {0, 0.01};
  in.top_autocorrelation = {1, 0.99};

  r.has_force_ring = true;
  ForceRingResult& fr = r.force_ring;
  fr.inner_cm = 4.5;
  fr.outer_cm = 8;
  fr.frames = 200;
  fr.blocks = 5;
  fr.whole = ring(11);
  fr.lower = ring(12);
  fr.upper = ring(13);
  fr.time_s = {1, 2};
  fr.mean_force_dyn = {100, 200};
  fr.has_pair = true;
  fr.pair_source = "pair.h5";
  fr.pair_whole = ring(21);
  fr.pair_lower = ring(22);
  fr.pair_upper = ring(23);
  fr.excess_whole = RingExcess{15, 3, 1, 2};
  fr.excess_lower = RingExcess{25, 4, 2, 3};
  fr.excess_upper = RingExcess{5, 5, 3, 4};

  r.has_ramp = true;
  RampResult& rp = r.ramp;
  rp.plane_height_cm = 28;
  rp.time_s = {0.1, 0.5, 0.9};
  rp.frequency_hz = {2.5, 2.6, 2.5};
  rp.flux_particles = {0, 3, -1};
  rp.branch = {1, 0, -1};
  rp.running_mean_periods = 10;
  rp.threshold_sigmas = 3;
  rp.reference_fraction = 0.25;
  rp.rising = RampTransition{true, 2.85, 0.01, true, 2.84, 0.1, 0.5, 0.6, 300};
  rp.falling = RampTransition{false, 0, 0, true, 2.81, 0.2, 0.6, 0.7, 301};
  rp.has_hysteresis = false;
  rp.hysteresis_hz = 0;
  return r;
}

void expectRing(const RingValues& a, const RingValues& b) {
  EXPECT_EQ(a.mean_force_dyn, b.mean_force_dyn);
  EXPECT_EQ(a.mean_force_stderr_dyn, b.mean_force_stderr_dyn);
  EXPECT_EQ(a.temperature_cm2_per_s2, b.temperature_cm2_per_s2);
  EXPECT_EQ(a.temperature_stderr_cm2_per_s2, b.temperature_stderr_cm2_per_s2);
  EXPECT_EQ(a.mean_grains, b.mean_grains);
  EXPECT_EQ(a.frames, b.frames);
}
void expectExcess(const RingExcess& a, const RingExcess& b) {
  EXPECT_EQ(a.force_percent, b.force_percent);
  EXPECT_EQ(a.force_stderr_percent, b.force_stderr_percent);
  EXPECT_EQ(a.temperature_percent, b.temperature_percent);
  EXPECT_EQ(a.temperature_stderr_percent, b.temperature_stderr_percent);
}
void expectTransition(const RampTransition& a, const RampTransition& b) {
  EXPECT_EQ(a.found, b.found);
  EXPECT_EQ(a.frequency_hz, b.frequency_hz);
  EXPECT_EQ(a.resolution_hz, b.resolution_hz);
  EXPECT_EQ(a.step_fit_found, b.step_fit_found);
  EXPECT_EQ(a.step_fit_hz, b.step_fit_hz);
  EXPECT_EQ(a.low_mean_particles, b.low_mean_particles);
  EXPECT_EQ(a.low_std_particles, b.low_std_particles);
  EXPECT_EQ(a.threshold_particles, b.threshold_particles);
  EXPECT_EQ(a.periods, b.periods);
}

TEST(ResultsIo, EveryFieldRoundTrips) {
  const AnalysisResults a = everything();
  const std::string path = outPath("everything.h5");
  writeAnalysis(path, a);
  const AnalysisResults b = readAnalysis(path);
  EXPECT_EQ(b.format_version, kResultsFormatVersion);
  EXPECT_EQ(b.source, a.source);
  EXPECT_EQ(b.creator, a.creator);
  EXPECT_EQ(b.source_config_toml, a.source_config_toml);
  EXPECT_EQ(b.source_seed, a.source_seed);
  EXPECT_EQ(b.box_width_cm, a.box_width_cm);
  EXPECT_EQ(b.grains, a.grains);
  EXPECT_EQ(b.has_intruder_particle, a.has_intruder_particle);
  EXPECT_EQ(b.notes, a.notes);
  EXPECT_EQ(b.warnings, a.warnings);
  const Window &wa = a.window, &wb = b.window;
  EXPECT_EQ(wb.frames_per_period, wa.frames_per_period);
  EXPECT_EQ(wb.strobe_offset, wa.strobe_offset);
  EXPECT_EQ(wb.requested_first_period, wa.requested_first_period);
  EXPECT_EQ(wb.requested_periods, wa.requested_periods);
  EXPECT_EQ(wb.first_period, wa.first_period);
  EXPECT_EQ(wb.periods, wa.periods);
  EXPECT_EQ(wb.periods_available, wa.periods_available);
  EXPECT_EQ(wb.begin_s, wa.begin_s);
  EXPECT_EQ(wb.end_s, wa.end_s);
  EXPECT_EQ(wb.mean_period_s, wa.mean_period_s);
  EXPECT_EQ(wb.mean_frequency_hz, wa.mean_frequency_hz);
  EXPECT_EQ(wb.shortened, wa.shortened);

  ASSERT_TRUE(b.has_velocity_field);
  const VelocityField &fa = a.velocity_field, &fb = b.velocity_field;
  EXPECT_EQ(fb.x_edges_cm, fa.x_edges_cm);
  EXPECT_EQ(fb.y_edges_cm, fa.y_edges_cm);
  EXPECT_EQ(fb.vx_cm_per_s, fa.vx_cm_per_s);
  EXPECT_EQ(fb.vy_cm_per_s, fa.vy_cm_per_s);
  EXPECT_EQ(fb.speed_cm_per_s, fa.speed_cm_per_s);
  EXPECT_EQ(fb.mean_abs_speed_cm_per_s, fa.mean_abs_speed_cm_per_s);
  EXPECT_EQ(fb.vorticity_per_s, fa.vorticity_per_s);
  EXPECT_EQ(fb.count, fa.count);
  EXPECT_EQ(fb.mask, fa.mask);
  EXPECT_EQ(fb.vorticity_mask, fa.vorticity_mask);
  EXPECT_EQ(fb.min_count, fa.min_count);
  EXPECT_EQ(fb.samples_outside, fa.samples_outside);
  EXPECT_EQ(fb.cell_cm, fa.cell_cm);
  EXPECT_EQ(fb.include_intruder, fa.include_intruder);

  ASSERT_TRUE(b.has_flux);
  const FluxProfile &la = a.flux, &lb = b.flux;
  EXPECT_EQ(lb.height_cm, la.height_cm);
  EXPECT_EQ(lb.j_centre_count, la.j_centre_count);
  EXPECT_EQ(lb.j_walls_count, la.j_walls_count);
  EXPECT_EQ(lb.j_centre_particles_per_period, la.j_centre_particles_per_period);
  EXPECT_EQ(lb.j_walls_particles_per_period, la.j_walls_particles_per_period);
  EXPECT_EQ(lb.phi_particles_per_period, la.phi_particles_per_period);
  EXPECT_EQ(lb.phi_stderr_particles_per_period, la.phi_stderr_particles_per_period);
  EXPECT_EQ(lb.has_stderr, la.has_stderr);
  EXPECT_EQ(lb.blocks, la.blocks);
  EXPECT_EQ(lb.periods, la.periods);
  EXPECT_EQ(lb.box_width_cm, la.box_width_cm);
  EXPECT_EQ(lb.centre_half_width_cm, la.centre_half_width_cm);
  EXPECT_EQ(lb.surface.mean_cm, la.surface.mean_cm);
  EXPECT_EQ(lb.surface.std_cm, la.surface.std_cm);
  EXPECT_EQ(lb.surface.column_cm, la.surface.column_cm);
  EXPECT_EQ(lb.surface.given, la.surface.given);
  EXPECT_EQ(lb.surface.definition, la.surface.definition);
  EXPECT_EQ(lb.include_intruder, la.include_intruder);

  ASSERT_TRUE(b.has_intruder);
  const IntruderResult &ia = a.intruder, &ib = b.intruder;
  EXPECT_EQ(ib.time_s, ia.time_s);
  EXPECT_EQ(ib.height_cm, ia.height_cm);
  EXPECT_EQ(ib.x_cm, ia.x_cm);
  EXPECT_EQ(ib.source, ia.source);
  EXPECT_EQ(ib.radius_cm, ia.radius_cm);
  EXPECT_EQ(ib.start_height_cm, ia.start_height_cm);
  EXPECT_EQ(ib.threshold_cm, ia.threshold_cm);
  EXPECT_EQ(ib.rose, ia.rose);
  EXPECT_EQ(ib.waiting_time_s, ia.waiting_time_s);
  EXPECT_EQ(ib.has_top_phase, ia.has_top_phase);
  EXPECT_EQ(ib.at_top, ia.at_top);
  EXPECT_EQ(ib.top_fraction, ia.top_fraction);
  EXPECT_EQ(ib.arrival_time_s, ia.arrival_time_s);
  EXPECT_EQ(ib.top_duration_s, ia.top_duration_s);
  EXPECT_EQ(ib.top_drift_cm_per_s, ia.top_drift_cm_per_s);
  EXPECT_EQ(ib.top_mean_height_cm, ia.top_mean_height_cm);
  EXPECT_EQ(ib.top_std_height_cm, ia.top_std_height_cm);
  EXPECT_EQ(ib.top_amplitude_cm, ia.top_amplitude_cm);
  EXPECT_EQ(ib.has_period, ia.has_period);
  EXPECT_EQ(ib.top_period_s, ia.top_period_s);
  EXPECT_EQ(ib.top_regularity, ia.top_regularity);
  EXPECT_EQ(ib.top_autocorrelation_lag_s, ia.top_autocorrelation_lag_s);
  EXPECT_EQ(ib.top_autocorrelation, ia.top_autocorrelation);

  ASSERT_TRUE(b.has_force_ring);
  const ForceRingResult &ra = a.force_ring, &rb = b.force_ring;
  EXPECT_EQ(rb.inner_cm, ra.inner_cm);
  EXPECT_EQ(rb.outer_cm, ra.outer_cm);
  EXPECT_EQ(rb.frames, ra.frames);
  EXPECT_EQ(rb.blocks, ra.blocks);
  expectRing(rb.whole, ra.whole);
  expectRing(rb.lower, ra.lower);
  expectRing(rb.upper, ra.upper);
  EXPECT_EQ(rb.time_s, ra.time_s);
  EXPECT_EQ(rb.mean_force_dyn, ra.mean_force_dyn);
  EXPECT_EQ(rb.has_pair, ra.has_pair);
  EXPECT_EQ(rb.pair_source, ra.pair_source);
  expectRing(rb.pair_whole, ra.pair_whole);
  expectRing(rb.pair_lower, ra.pair_lower);
  expectRing(rb.pair_upper, ra.pair_upper);
  expectExcess(rb.excess_whole, ra.excess_whole);
  expectExcess(rb.excess_lower, ra.excess_lower);
  expectExcess(rb.excess_upper, ra.excess_upper);

  ASSERT_TRUE(b.has_ramp);
  const RampResult &pa = a.ramp, &pb = b.ramp;
  EXPECT_EQ(pb.plane_height_cm, pa.plane_height_cm);
  EXPECT_EQ(pb.time_s, pa.time_s);
  EXPECT_EQ(pb.frequency_hz, pa.frequency_hz);
  EXPECT_EQ(pb.flux_particles, pa.flux_particles);
  EXPECT_EQ(pb.branch, pa.branch);
  EXPECT_EQ(pb.running_mean_periods, pa.running_mean_periods);
  EXPECT_EQ(pb.threshold_sigmas, pa.threshold_sigmas);
  EXPECT_EQ(pb.reference_fraction, pa.reference_fraction);
  expectTransition(pb.rising, pa.rising);
  expectTransition(pb.falling, pa.falling);
  EXPECT_EQ(pb.has_hysteresis, pa.has_hysteresis);
  EXPECT_EQ(pb.hysteresis_hz, pa.hysteresis_hz);
}

TEST(ResultsIo, EveryDatasetDescribesItself) {
  const std::string path = outPath("described.h5");
  writeAnalysis(path, everything());
  std::size_t datasets = 0;
  EXPECT_EQ(testing::datasetsWithoutDescription(path, &datasets), std::vector<std::string>{});
  EXPECT_GT(datasets, 25u);
}

TEST(ResultsIo, AbsentMeasurementsStayAbsent) {
  AnalysisResults a;
  a.source = "empty.h5";
  const std::string path = outPath("nothing.h5");
  writeAnalysis(path, a);
  const AnalysisResults b = readAnalysis(path);
  EXPECT_FALSE(b.has_velocity_field);
  EXPECT_FALSE(b.has_flux);
  EXPECT_FALSE(b.has_intruder);
  EXPECT_FALSE(b.has_force_ring);
  EXPECT_FALSE(b.has_ramp);
  EXPECT_TRUE(b.notes.empty());
}

TEST(ResultsIo, TruncatedAnalysisFileGivesAClearError) {
  const std::string path = outPath("everything_for_truncation.h5");
  writeAnalysis(path, everything());
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string cut = outPath("truncated_analysis.h5");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  (void)isAnalysisFile(cut);  // may say either, but must return rather than crash
  try {
    readAnalysis(cut);
    FAIL() << "a truncated file must not read back";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(cut), std::string::npos) << e.what();
  }
}

TEST(ResultsIo, CsvFilesHaveAHeaderWithUnits) {
  const std::string dir = outPath("csv_everything");
  const auto files = writeCsv(dir, everything());
  EXPECT_EQ(files.size(), 9u);
  std::ifstream ring(fs::path(dir) / "force_ring_excess.csv");
  std::string header;
  std::getline(ring, header);
  EXPECT_EQ(header,
            "region,force_percent,force_stderr_percent,temperature_percent,"
            "temperature_stderr_percent");
  std::ifstream field(fs::path(dir) / "velocity_field.csv");
  std::getline(field, header);
  EXPECT_EQ(header.rfind("i,j,x_lo_cm", 0), 0u);
  std::size_t rows = 0;
  for (std::string line; std::getline(field, line);) ++rows;
  EXPECT_EQ(rows, 6u);
}

}  // namespace
}  // namespace shakebox::analysis
