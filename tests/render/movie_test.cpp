// Movies: a movie frame against its golden image; frames encoded to MP4 and
// GIF and decoded back, compared with what the renderer drew; and
// `shakebox render movie` end to end on a small trajectory.
//
// Tolerances of the round trips (decoded pixels against the rendered frame,
// 8-bit levels): GIF holds the movie's 256 colours (render/palette.h) with
// Floyd–Steinberg dithering, so every pixel is near but not at its colour
// (measured: RMS 1.4-1.6): RMS at most kGifRms. MP4 is yuv420p, which halves
// the colour resolution: on this small frame of saturated disks with one- and
// two-pixel edges the conversion alone costs an RMS of 5.1-5.4 levels
// (measured with lossless H.264, crf 0), crf 18 adds 0.6-0.8 (measured
// 5.8-6.1): RMS at most kMp4Rms. The next frame of the same movie differs
// from a frame by an RMS of 31, more than twice either tolerance
// (MovieRoundTripScale.ADifferentFrameIsFarOff), and each decoded frame must
// lie nearer its own rendered frame than the next one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "render/image_compare.h"
#include "render/movie.h"
#include "render/video.h"
#include "tests/common/command.h"
#include "tests/render/fixtures.h"
#include "tests/render/support.h"
#include "traj/writer.h"

namespace shakebox::render {
namespace {

namespace fs = std::filesystem;
using shakebox::testing::runCommand;

constexpr double kGifRms = 2.5;
constexpr double kMp4Rms = 6.5;

std::string dir() {
  const std::string d = testing::outputDir() + "/movie-" + std::to_string(::getpid());
  fs::create_directories(d);
  return d;
}

// The packing fixture with every grain moving at a speed that depends on
// its height and the frame, so that successive frames differ.
MovieFrameOptions frameOptions(const testing::PackingFixture& p, double t_s) {
  MovieFrameOptions o;
  o.snapshot.color = SnapshotColor::Speed;
  o.snapshot.color_min = 0.0;
  o.snapshot.color_max = 20.0;
  o.snapshot.view_cm = Bounds{-1.0, p.box_width_cm + 1.0, -1.0, 26.0};
  char stamp[64];
  std::snprintf(stamp, sizeof stamp, "t = %.2f s    f = 3.00 Hz", t_s);
  o.time_stamp = stamp;
  o.style_scale = 0.6;
  return o;
}

std::vector<double> speeds(const testing::PackingFixture& p, int frame) {
  std::vector<double> v(p.x_cm.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::fmod(p.y_cm[i] + 4.0 * frame, 20.0);
  return v;
}

Image frameImage(const testing::PackingFixture& p, int frame) {
  const std::vector<double> v = speeds(p, frame);
  SnapshotData d = p.data();
  d.speed_cm_per_s = v;
  return testing::render(drawMovieFrame(320, 240, d, frameOptions(p, 0.1 * frame)));
}

TEST(Golden, MovieFrame) {
  const testing::PackingFixture p = testing::makePacking();
  testing::expectMatchesGolden(frameImage(p, 1), "movie_frame");
}

class MovieRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(MovieRoundTrip, DecodedFramesAreTheRenderedOnes) {
  const testing::PackingFixture p = testing::makePacking();
  const std::string path = dir() + "/round_trip." + GetParam();
  std::vector<Image> rendered;
  {
    VideoOptions o;
    o.fps = 10.0;
    VideoWriter writer(path, 320, 240, o);
    for (int k = 0; k < 4; ++k) {
      rendered.push_back(frameImage(p, k));
      writer.addFrame(rendered.back());
    }
    EXPECT_FALSE(fs::exists(path)) << "written in place before finish()";
    writer.finish();
  }
  const DecodedVideo movie = decodeVideo(path);
  ASSERT_EQ(movie.frames.size(), rendered.size());
  EXPECT_NEAR(movie.fps, 10.0, 1e-6);
  const double tolerance = std::string(GetParam()) == "gif" ? kGifRms : kMp4Rms;
  for (std::size_t k = 0; k < rendered.size(); ++k) {
    const ImageDifference d = compareImages(movie.frames[k], rendered[k]);
    ASSERT_TRUE(d.same_size);
    std::printf("%s frame %zu: rms %.2f, max channel %d\n", GetParam(), k, d.rms, d.max_channel);
    EXPECT_LE(d.rms, tolerance) << GetParam() << " frame " << k << ": max channel "
                                << d.max_channel;
    // Each decoded frame is nearer its own rendered frame than the next one.
    if (k + 1 < rendered.size()) {
      EXPECT_LT(d.rms, compareImages(movie.frames[k], rendered[k + 1]).rms) << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, MovieRoundTrip, ::testing::Values("gif", "mp4"));

TEST(MovieRoundTripScale, ADifferentFrameIsFarOff) {
  const testing::PackingFixture p = testing::makePacking();
  const double rms = compareImages(frameImage(p, 0), frameImage(p, 1)).rms;
  std::printf("frame 0 against frame 1: rms %.2f\n", rms);
  EXPECT_GT(rms, 2 * std::max(kGifRms, kMp4Rms));
}

TEST(VideoWriter, RefusesWhatItCannotWrite) {
  EXPECT_THROW(videoFormatOf("a.avi"), std::invalid_argument);
  EXPECT_EQ(videoFormatOf("A.MP4"), VideoFormat::Mp4);
  EXPECT_THROW(VideoWriter(dir() + "/odd.mp4", 321, 240), std::invalid_argument);
  VideoOptions fast;
  fast.fps = 80.0;
  EXPECT_THROW(VideoWriter(dir() + "/fast.gif", 320, 240, fast), std::invalid_argument);
  {
    VideoWriter abandoned(dir() + "/abandoned.mp4", 320, 240);
    abandoned.addFrame(Image(320, 240));
  }
  EXPECT_FALSE(fs::exists(dir() + "/abandoned.mp4"));
  EXPECT_FALSE(fs::exists(dir() + "/abandoned.mp4.part"));
}

// --- the command -------------------------------------------------------------

// Six frames of the packing fixture, phase-locked at 3 Hz, the box moving.
const std::string& trajectory() {
  static const std::string path = [] {
    const std::string file = dir() + "/movie_packing.h5";
    const testing::PackingFixture f = testing::makePacking();
    const std::size_t n = f.x_cm.size();
    const std::vector<double> mass(n, 1.0), zeros(n, 0.0);
    traj::WriterSetup setup;
    setup.radius_cm = f.radius_cm;
    setup.mass_g = mass;
    setup.species = f.species;
    setup.box_width_cm = f.box_width_cm;
    setup.wall_height_cm = 40.0;
    setup.frames_per_period = 2;
    setup.dt_s = 5e-5;
    traj::Writer writer(file, setup);
    for (int k = 0; k < 6; ++k) {
      const double offset = k % 2 == 1 ? 1.0 : 0.0;
      std::vector<double> pos(2 * n), vel(2 * n, 0.0), omega(n);
      for (std::size_t i = 0; i < n; ++i) {
        pos[2 * i] = f.x_cm[i];
        pos[2 * i + 1] = f.y_cm[i] + offset;
        vel[2 * i] = 2.0 * k + f.y_cm[i] * 0.5;
        omega[i] = (f.x_cm[i] - 15.0) * (k + 1);
      }
      traj::Frame frame;
      frame.step = 3333 * k;
      frame.time_s = k / 6.0;
      frame.position_cm = pos;
      frame.velocity_cm_per_s = vel;
      frame.angle_rad = zeros;
      frame.omega_rad_per_s = omega;
      frame.box_offset_cm = offset;
      frame.drive_phase_rad = 3.14159265358979323846 * k;
      frame.drive_frequency_hz = 3.0;
      writer.appendFrame(frame);
    }
    writer.close();
    return file;
  }();
  return path;
}

std::string movieCommand(const std::string& args) {
  return shakebox::testing::shakebox() + " render movie " + trajectory() + " " + args;
}

TEST(MovieCommand, WritesEveryKthFrameAtRealTime) {
  for (const char* ext : {"mp4", "gif"}) {
    const std::string out = dir() + "/cmd." + ext;
    const auto r = runCommand(movieCommand("-o " + out + " --size 320x240 --every 2 --json"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("\"frames\":3"), std::string::npos) << r.output;
    const DecodedVideo movie = decodeVideo(out);
    ASSERT_EQ(movie.frames.size(), 3u) << ext;
    EXPECT_EQ(movie.frames[0].width(), 320);
    EXPECT_EQ(movie.frames[0].height(), 240);
    // 6 frames a simulated second, every 2nd: 3 frames a second.
    // (GIF counts delays in 1/100 s: 1/3 s is 33 or 34 of them.)
    EXPECT_NEAR(1.0 / movie.fps, 1.0 / 3.0, std::string(ext) == "gif" ? 0.01 : 1e-9) << ext;
  }
}

TEST(MovieCommand, EveryColouringDraws) {
  for (const char* color : {"speed", "species", "spin"}) {
    const std::string out = dir() + "/color_" + color + ".gif";
    const auto r = runCommand(movieCommand("-o " + out + " --size 200x150 --color " + color +
                                           " --fps 5 --last-frame 1 -q"));
    ASSERT_EQ(r.exit_code, 0) << color << ": " << r.output;
    EXPECT_NE(r.output.find("movie of 2 frames"), std::string::npos) << r.output;
    EXPECT_EQ(decodeVideo(out).frames.size(), 2u);
  }
}

TEST(MovieCommand, BadInputExits2BeforeWriting) {
  const std::string out = dir() + "/never.mp4";
  const std::string input_copy = dir() + "/input_copy.h5";
  fs::copy_file(trajectory(), input_copy, fs::copy_options::overwrite_existing);
  const auto before = fs::file_size(input_copy);
  struct Case {
    std::string command, message;
  };
  const std::string s = shakebox::testing::shakebox() + " render movie ";
  const std::vector<Case> cases = {
      {s + input_copy + " -o " + input_copy, "must end in .mp4"},
      {s + trajectory() + " -o " + dir() + "/x.avi", "must end in .mp4 (H.264) or .gif"},
      {s + trajectory() + " -o " + out + " --size 321x240", "needs even sides"},
      {s + trajectory() + " -o " + out + " --size 12x", "is not WxH"},
      {s + trajectory() + " -o " + out + " --fps 500", "--fps 500"},
      {s + trajectory() + " -o " + out + " --every 0", "--every must be at least 1"},
      {s + trajectory() + " -o " + out + " --first-frame 9", "--first-frame 9 is out of range"},
      {s + trajectory() + " -o " + out + " --color rainbow", "rainbow not in"},
      {s + trajectory() + " -o /nonexistent-dir/x.mp4", "does not exist"},
      {s + dir() + "/missing.h5 -o " + out, "missing.h5"},
  };
  for (const Case& c : cases) {
    const auto r = runCommand(c.command);
    EXPECT_EQ(r.exit_code, 2) << c.command << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.command << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(fs::file_size(input_copy), before);
}

TEST(MovieCommand, RefusesToOverwriteItsInput) {
  // An input whose name ends in .gif: the identity check, not the extension, stops it.
  const std::string input = dir() + "/trajectory_named.gif";
  fs::copy_file(trajectory(), input, fs::copy_options::overwrite_existing);
  const auto r =
      runCommand(shakebox::testing::shakebox() + " render movie " + input + " -o " + input);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("refusing to overwrite it"), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(input), fs::file_size(trajectory()));
}

}  // namespace
}  // namespace shakebox::render
