// `shakebox render` end to end: a small trajectory and analysis file written
// here, the subcommands run as a user would, their PNGs decoded.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "analysis/results_io.h"
#include "render/png_io.h"
#include "render/snapshot.h"
#include "shakebox/version.h"
#include "tests/common/command.h"
#include "tests/render/fixtures.h"
#include "tests/render/support.h"
#include "traj/contacts.h"
#include "traj/writer.h"

namespace shakebox::render {
namespace {

namespace fs = std::filesystem;
using shakebox::testing::runCommand;

constexpr double kOffsetAtFrame1 = 1.5;  // cm: the box is up at frame 1

// One folder per process: ctest runs each test as its own process, in parallel.
std::string dir() {
  const std::string d = testing::outputDir() + "/cli-" + std::to_string(::getpid());
  fs::create_directories(d);
  return d;
}

// Three frames of the packing fixture, lab frame: box frame + offset.
const std::string& trajectory() {
  static const std::string path = [] {
    const std::string p = dir() + "/packing.h5";
    const testing::PackingFixture f = testing::makePacking();
    const std::size_t n = f.x_cm.size();
    const std::vector<double> mass(n, 1.0), zeros(n, 0.0);
    traj::WriterSetup setup;
    setup.radius_cm = f.radius_cm;
    setup.mass_g = mass;
    setup.species = f.species;
    setup.box_width_cm = f.box_width_cm;
    setup.wall_height_cm = 40.0;
    setup.frames_per_period = 1;
    setup.dt_s = 5e-5;
    traj::Writer writer(p, setup);
    for (int k = 0; k < 3; ++k) {
      const double offset = k == 1 ? kOffsetAtFrame1 : 0.0;
      std::vector<double> pos(2 * n), vel(2 * n, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        pos[2 * i] = f.x_cm[i];
        pos[2 * i + 1] = f.y_cm[i] + offset;
      }
      traj::Frame frame;
      frame.step = 1000 * k;
      frame.time_s = 0.05 * k;
      frame.position_cm = pos;
      frame.velocity_cm_per_s = vel;
      frame.angle_rad = zeros;
      frame.omega_rad_per_s = zeros;
      frame.box_offset_cm = offset;
      frame.drive_frequency_hz = 2.8;
      writer.appendFrame(frame);
    }
    writer.close();
    return p;
  }();
  return path;
}

// An analysis file with the fixture's velocity field and a flux profile.
const std::string& analysisFile() {
  static const std::string path = [] {
    const std::string p = dir() + "/analysis.h5";
    const testing::FieldFixture f = testing::makeField();
    analysis::AnalysisResults r;
    r.source = "synthetic";
    r.box_width_cm = 30.0;
    r.window.periods = 50;
    r.window.mean_frequency_hz = 2.8;
    r.has_velocity_field = true;
    analysis::VelocityField& v = r.velocity_field;
    v.x_edges_cm = f.x_edges_cm;
    v.y_edges_cm = f.y_edges_cm;
    v.mask = f.masked;
    const std::size_t cells = f.masked.size();
    for (std::size_t i = 0; i < cells; ++i) {
      v.vx_cm_per_s.push_back(f.masked[i] ? 0.0 : f.vx_cm_per_s[i]);
      v.vy_cm_per_s.push_back(f.masked[i] ? 0.0 : f.vy_cm_per_s[i]);
      v.speed_cm_per_s.push_back(std::hypot(v.vx_cm_per_s.back(), v.vy_cm_per_s.back()));
      v.count.push_back(f.masked[i] ? 0 : 20);
    }
    v.mean_abs_speed_cm_per_s = v.speed_cm_per_s;
    v.vorticity_per_s.assign(cells, 0.0);
    v.vorticity_mask.assign(cells, 1);
    v.cell_cm = 2.0;
    r.has_flux = true;
    analysis::FluxProfile& fl = r.flux;
    for (int i = 0; i < 80; ++i) {
      const double d = 20.0 * (i + 0.5) / 80.0;
      fl.height_cm.push_back(d);
      fl.j_centre_count.push_back(0);
      fl.j_walls_count.push_back(0);
      fl.j_centre_particles_per_period.push_back(0.5 * std::sin(M_PI * d / 20.0));
      fl.j_walls_particles_per_period.push_back(-0.4 * std::sin(M_PI * d / 20.0));
      fl.phi_particles_per_period.push_back(0.9 * std::sin(M_PI * d / 20.0));
      fl.phi_stderr_particles_per_period.push_back(0.1);
    }
    fl.has_stderr = true;
    fl.periods = 50;
    fl.surface.mean_cm = 20.0;
    analysis::writeAnalysis(p, r);
    return p;
  }();
  return path;
}

// The packing fixture at rest with three contacts of 10, 20, 40 dyn.
const std::string& contactsTrajectory() {
  static const std::string path = [] {
    const std::string p = dir() + "/contacts.h5";
    const testing::PackingFixture f = testing::makePacking();
    const std::size_t n = f.x_cm.size();
    const std::vector<double> mass(n, 1.0), zeros(n, 0.0), vel(2 * n, 0.0);
    traj::WriterSetup setup;
    setup.radius_cm = f.radius_cm;
    setup.mass_g = mass;
    setup.species = f.species;
    setup.box_width_cm = f.box_width_cm;
    setup.wall_height_cm = 40.0;
    setup.frames_per_period = 1;
    setup.contacts = true;
    traj::Writer writer(p, setup);
    std::vector<double> pos(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      pos[2 * i] = f.x_cm[i];
      pos[2 * i + 1] = f.y_cm[i];
    }
    traj::Contacts c;
    for (int k = 0; k < 3; ++k) {
      c.pair.insert(c.pair.end(), {k, k + 1});
      c.normal_dyn.push_back(10.0 * (1 << k));
      c.shear_dyn.push_back(0.0);
      c.branch_cm.insert(c.branch_cm.end(),
                         {pos[2 * k] - pos[2 * k + 2], pos[2 * k + 1] - pos[2 * k + 3]});
      c.overlap_cm.push_back(0.01);
    }
    traj::Frame frame;
    frame.position_cm = pos;
    frame.velocity_cm_per_s = vel;
    frame.angle_rad = zeros;
    frame.omega_rad_per_s = zeros;
    frame.contacts = c.rows();
    writer.appendFrame(frame);
    writer.close();
    return p;
  }();
  return path;
}

// An analysis file with continuum fields: 10 x 8 cells of 2 cm, a pressure
// rising with depth, principal axes vertical.
const std::string& fieldsFile() {
  static const std::string path = [] {
    const std::string p = dir() + "/fields.h5";
    analysis::AnalysisResults r;
    r.source = "synthetic";
    r.window.mean_frequency_hz = 2.8;
    r.has_fields = true;
    analysis::ContinuumFields& f = r.fields;
    f.kernel = "gauss";
    f.width_cm = 1.0;
    f.cell_cm = 2.0;
    f.has_contacts = true;
    f.frame = {0, 4};
    f.frame_time_s = {0.0, 1.0};
    for (int i = 0; i < 10; ++i) f.x_cm.push_back(1.0 + 2.0 * i);
    for (int j = 0; j < 8; ++j) f.y_cm.push_back(1.0 + 2.0 * j);
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 10; ++i) {
        const double p_ = 100.0 * (8 - j);
        f.density_g_per_cm2.push_back(1.5);
        f.velocity_cm_per_s.insert(f.velocity_cm_per_s.end(), {0.0, 0.0});
        f.temperature_cm2_per_s2.push_back(0.1 * j);
        for (auto* t : {&f.kinetic_stress_dyn_per_cm, &f.contact_stress_dyn_per_cm,
                        &f.stress_dyn_per_cm, &f.fabric})
          t->insert(t->end(), {0.5 * p_, 0.0, 0.0, 1.5 * p_});
        f.pressure_dyn_per_cm.push_back(p_);
        f.shear_stress_dyn_per_cm.push_back(0.5 * p_);
        f.principal_stress_dyn_per_cm.insert(f.principal_stress_dyn_per_cm.end(),
                                             {1.5 * p_, 0.5 * p_});
        f.principal_angle_rad.push_back(0.5 * M_PI);
        f.fabric_anisotropy.push_back(0.2);
        f.contact_density_per_cm2.push_back(1.0);
        f.mask.push_back(j == 7 ? 1 : 0);
      }
    analysis::writeAnalysis(p, r);
    return p;
  }();
  return path;
}

std::map<std::string, std::string> textOf(const PngFile& png) {
  std::map<std::string, std::string> m;
  for (const auto& t : png.text) m[t.key] = t.value;
  return m;
}

TEST(Cli, SnapshotIsDrawnInTheBoxFrameWithItsMetadata) {
  const std::string out = dir() + "/snapshot.png";
  fs::remove(out);
  const auto r = runCommand(shakebox::testing::shakebox() + " render snapshot " + trajectory() +
                            " --frame 1 --size 400x300 --title 'frame one' -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const PngFile png = readPng(out);
  ASSERT_EQ(png.image.width(), 400);
  ASSERT_EQ(png.image.height(), 300);
  EXPECT_NEAR(png.dpi, 100.0, 0.02);
  const auto text = textOf(png);
  EXPECT_NE(text.at("Title").find("snapshot of frame 1"), std::string::npos);
  EXPECT_EQ(text.at("Source"), trajectory());
  EXPECT_NE(text.at("Software").find(kGitVersion), std::string::npos);
  EXPECT_FALSE(text.at("Renderer").empty());
  // The box offset of frame 1 is subtracted: the same pixels as the fixture
  // drawn directly in the box frame.
  Canvas c(400, 300);
  drawSnapshot(c, c.bounds(), testing::makePacking().data(), {}, "frame one");
  const ImageDifference d = compareImages(png.image, testing::render(c));
  EXPECT_EQ(d.max_channel, 0) << d.differing_pixels << " pixels differ";
}

TEST(Cli, FieldAndFluxPlotFromAnAnalysisFile) {
  const std::string field = dir() + "/field.png", flux = dir() + "/flux.png";
  fs::remove(field);
  fs::remove(flux);
  const auto a = runCommand(shakebox::testing::shakebox() + " render field " + analysisFile() +
                            " --over " + trajectory() + " --frame 0 --size 420x340 -o " + field);
  EXPECT_EQ(a.exit_code, 0) << a.output;
  EXPECT_EQ(readPng(field).image.width(), 420);
  const auto b = runCommand(shakebox::testing::shakebox() + " render plot " + analysisFile() +
                            " --what flux --size 5x3in --dpi 120 -o " + flux);
  EXPECT_EQ(b.exit_code, 0) << b.output;
  const PngFile png = readPng(flux);
  EXPECT_EQ(png.image.width(), 600);  // 5 in at 120 dpi
  EXPECT_EQ(png.image.height(), 360);
  EXPECT_NEAR(png.dpi, 120.0, 0.02);  // pHYs: whole pixels per metre
  EXPECT_GT(testing::inkStats(png.image).total, 2000.0);
}

TEST(Cli, ContinuumFieldsAndForceNetwork) {
  const std::string sh = shakebox::testing::shakebox() + " render ";
  for (const char* what : {"density", "pressure", "shear", "temperature"}) {
    const std::string out = dir() + "/field_" + what + ".png";
    fs::remove(out);
    const auto r =
        runCommand(sh + "field " + fieldsFile() + " --what " + what + " --size 420x340 -o " + out);
    ASSERT_EQ(r.exit_code, 0) << what << "\n" << r.output;
    const PngFile png = readPng(out);
    EXPECT_NE(textOf(png).at("Title").find(std::string(what) + " field"), std::string::npos);
    EXPECT_GT(testing::inkStats(png.image).total, 5000.0) << what;
  }
  // The network: drawn over the faded particles, and the PNG says so.
  const std::string with = dir() + "/network.png";
  const auto r =
      runCommand(sh + "snapshot " + contactsTrajectory() + " --contacts --size 420x340 -o " + with);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(textOf(readPng(with)).at("Title").find("with its force network"), std::string::npos);
}

TEST(Cli, BadInputFailsWithAMessageNamingTheProblem) {
  const std::string out = dir() + "/bad.png";
  const std::string s = shakebox::testing::shakebox() + " render ";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"plot " + analysisFile() + " --what fluxx -o " + out, "fluxx not in"},
      {"plot " + analysisFile() + " --what height -o " + out, "holds no intruder height"},
      {"plot " + analysisFile() + " " + analysisFile() + " --what flux --label a -o " + out,
       "--label given 1 times for 2"},
      {"snapshot " + trajectory() + " --size 12x -o " + out, "--size '12x' is not WxH"},
      {"snapshot " + trajectory() + " --size 10x10 -o " + out, "each side must be 64 to 10000"},
      {"snapshot " + trajectory() + " --frame 3 -o " + out, "--frame 3 is out of range"},
      {"snapshot " + trajectory() + " --dpi 2 -o " + out, "--dpi 2 is outside"},
      {"snapshot " + trajectory() + " --color rainbow -o " + out, "rainbow not in"},
      {"snapshot " + trajectory() + " -o /nonexistent-dir/x.png",
       "folder '/nonexistent-dir' does not exist"},
      {"snapshot " + trajectory() + " -o " + dir(), "it is a folder"},
      {"snapshot " + analysisFile() + " -o " + out, "/particles/all"},
      {"field " + trajectory() + " -o " + out, "not a shakebox analysis file"},
      {"field " + analysisFile() + " --what pressure -o " + out, "holds no continuum fields"},
      {"field " + fieldsFile() + " --what stress -o " + out, "stress not in"},
      {"field " + fieldsFile() + " --what pressure --vmin 5 --vmax 5 -o " + out,
       "colour range [5, 5] is empty"},
      {"snapshot " + trajectory() + " --contacts -o " + out, "holds no contacts"},
  };
  for (const auto& [args, expected] : cases) {
    fs::remove(out);
    const auto r = runCommand(s + args);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.output.find(expected), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

}  // namespace
}  // namespace shakebox::render
