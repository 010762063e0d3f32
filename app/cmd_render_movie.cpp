// shakebox render movie TRAJ.h5 -o OUT.mp4|OUT.gif [--fps F] [--color speed|species|spin]
//                       [--every K] [--size WxH] [--first-frame A] [--last-frame B]
//                       [--vmax V] [--quiet] [--json]
// A movie of the trajectory's frames in the box frame, drawn by the snapshot
// renderer (render/movie.h) and encoded by FFmpeg's libraries (render/video.h).
// Bad input exits 2 before anything is written; the movie goes through a
// temporary file, so that a failure leaves nothing half-written at OUT.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/error.h"
#include "app/commands.h"
#include "app/json.h"
#include "app/progress.h"
#include "files/error.h"
#include "files/identity.h"
#include "files/lock.h"
#include "render/movie.h"
#include "render/renderer.h"
#include "render/video.h"
#include "traj/box_frame.h"
#include "traj/reader.h"

namespace shakebox::app {

namespace {

namespace fs = std::filesystem;

struct MovieArgs {
  std::string input;
  std::string output;
  std::optional<double> fps;
  std::string color = "speed";
  std::size_t every = 1;
  std::string size;  // empty: 720 pixels high, as wide as the box needs
  long long first_frame = 0;
  long long last_frame = -1;
  std::optional<double> vmax;
  bool quiet = false;
  bool json = false;
};

struct MovieSize {
  int width = 0, height = 0;
};

MovieSize parseMovieSize(const std::string& text) {
  const std::string usage = "--size '" + text + "' is not WxH in pixels (e.g. 1280x720)";
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string::npos) throw std::invalid_argument(usage);
  int w = 0, h = 0;
  try {
    std::size_t used_w = 0, used_h = 0;
    w = std::stoi(text.substr(0, x), &used_w);
    h = std::stoi(text.substr(x + 1), &used_h);
    if (used_w != x || used_h != text.size() - x - 1) throw std::invalid_argument(usage);
  } catch (const std::logic_error&) {
    throw std::invalid_argument(usage);
  }
  if (w < 64 || h < 64 || w > 7680 || h > 4320)
    throw std::invalid_argument("--size " + text + ": each side must be 64 to 7680 (width) or " +
                                "4320 (height) pixels");
  return {w, h};
}

// Never overwrites the input; the folder must exist and take a file.
void checkMovieOutput(const std::string& input, const std::string& output) {
  render::videoFormatOf(output);
  std::error_code ec;
  if (fs::exists(output, ec) && fs::equivalent(input, output, ec))
    throw std::invalid_argument("-o '" + output + "' is the input trajectory '" + input +
                                "': refusing to overwrite it");
  if (fs::is_directory(output, ec))
    throw std::invalid_argument("cannot write movie '" + output + "': it is a folder");
  const fs::path parent = fs::path(output).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw std::invalid_argument("cannot write movie '" + output + "': folder '" + parent.string() +
                                "' does not exist");
  const std::string probe = output + ".probe" + std::to_string(::getpid());
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr)
    throw std::invalid_argument("cannot write movie '" + output + "': " + std::strerror(errno));
  std::fclose(f);
  std::remove(probe.c_str());
}

render::SnapshotColor movieColor(const std::string& name) {
  if (name == "species") return render::SnapshotColor::Species;
  if (name == "spin") return render::SnapshotColor::Spin;
  return render::SnapshotColor::Speed;
}

// The frames of the trajectory a movie shows, and what every frame shares:
// the box offsets and velocities at the frames, read once.
struct MovieSource {
  const traj::Reader& reader;
  std::vector<std::size_t> frames;
  std::vector<double> offset_cm, box_velocity_cm_per_s, frequency_hz;
};

// One frame in the box frame, with the value the colouring needs.
struct MovieFrame {
  std::vector<double> x, y, value;
  render::SnapshotData data(const traj::Reader& reader, render::SnapshotColor color) const {
    render::SnapshotData d{x, y, reader.radius_cm(), reader.species(), {}, {}};
    if (color == render::SnapshotColor::Speed) d.speed_cm_per_s = value;
    if (color == render::SnapshotColor::Spin) d.spin_rad_per_s = value;
    return d;
  }
};

void loadMovieFrame(const MovieSource& src, std::size_t k, render::SnapshotColor color,
                    MovieFrame& f, std::vector<double>& buffer) {
  const std::size_t frame = src.frames[k];
  src.reader.position_cm(frame, buffer);
  const std::size_t n = src.reader.particleCount();
  f.x.resize(n);
  f.y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    f.x[i] = buffer[2 * i];
    f.y[i] = buffer[2 * i + 1] - src.offset_cm[frame];
  }
  f.value.clear();
  if (color == render::SnapshotColor::Speed) {
    // Speed relative to the box, which moves with the walls.
    src.reader.velocity_cm_per_s(frame, buffer);
    f.value.resize(n);
    const double box_v = src.box_velocity_cm_per_s[frame];
    for (std::size_t i = 0; i < n; ++i)
      f.value[i] = std::hypot(buffer[2 * i], buffer[2 * i + 1] - box_v);
  } else if (color == render::SnapshotColor::Spin) {
    src.reader.omega_rad_per_s(frame, f.value);
  }
}

// The view and colour range fixed for the whole movie: the walls' width, the
// floor to above the highest grain of any frame shown; the colour scale to
// the 98th percentile of the grains' values over up to 64 frames spread
// through the movie (a few fast grains would otherwise wash the scale out).
render::SnapshotOptions movieScale(const MovieSource& src, render::SnapshotColor color,
                                   std::optional<double> vmax) {
  render::SnapshotOptions o;
  o.color = color;
  MovieFrame f;
  std::vector<double> buffer, values;
  std::optional<render::Bounds> view;
  const std::vector<std::int32_t>& species = src.reader.species();
  const std::size_t stride = std::max<std::size_t>(1, src.frames.size() / 64);
  for (std::size_t k = 0; k < src.frames.size(); ++k) {
    const bool sample = k % stride == 0;
    loadMovieFrame(src, k, sample ? color : render::SnapshotColor::Species, f, buffer);
    const render::Bounds b =
        render::snapshotView(f.data(src.reader, render::SnapshotColor::Species));
    if (!view) view = b;
    view->x0 = std::min(view->x0, b.x0);
    view->x1 = std::max(view->x1, b.x1);
    view->y0 = std::min(view->y0, b.y0);
    view->y1 = std::max(view->y1, b.y1);
    if (!sample || f.value.empty()) continue;
    for (std::size_t i = 0; i < f.value.size(); ++i)
      if (species[i] == render::kSpeciesGrain) values.push_back(std::fabs(f.value[i]));
  }
  o.view_cm = view;
  if (color != render::SnapshotColor::Species) {
    double hi = 0.0;
    if (vmax) {
      hi = *vmax;
    } else if (!values.empty()) {
      const auto at =
          values.begin() + static_cast<std::ptrdiff_t>(0.98 * double(values.size() - 1));
      std::nth_element(values.begin(), at, values.end());
      hi = *at;
    }
    if (!(hi > 0.0)) hi = 1.0;  // a bed at rest
    o.color_max = hi;
    o.color_min = color == render::SnapshotColor::Spin ? -hi : 0.0;
  }
  return o;
}

std::string timeStamp(const MovieSource& src, std::size_t k) {
  const std::size_t frame = src.frames[k];
  char text[160];
  const double f = frame < src.frequency_hz.size() ? src.frequency_hz[frame] : 0.0;
  if (f > 0.0)
    std::snprintf(text, sizeof text, "t = %.2f s    f = %.2f Hz    frame %zu",
                  src.reader.frameTime_s()[frame], f, frame);
  else
    std::snprintf(text, sizeof text, "t = %.2f s    frame %zu", src.reader.frameTime_s()[frame],
                  frame);
  return text;
}

std::vector<std::size_t> movieFrames(const MovieArgs& a, std::size_t count) {
  if (count == 0) throw std::invalid_argument("'" + a.input + "' has no complete frame");
  const long long n = static_cast<long long>(count);
  auto resolve = [&](long long index, const char* option) {
    const long long k = index < 0 ? n + index : index;
    if (k < 0 || k >= n)
      throw std::invalid_argument(std::string(option) + " " + std::to_string(index) +
                                  " is out of range: '" + a.input + "' has " + std::to_string(n) +
                                  " frames (0.." + std::to_string(n - 1) +
                                  ", negative counts from the end)");
    return static_cast<std::size_t>(k);
  };
  const std::size_t first = resolve(a.first_frame, "--first-frame");
  const std::size_t last = resolve(a.last_frame, "--last-frame");
  if (last < first)
    throw std::invalid_argument("--last-frame " + std::to_string(last) +
                                " is before --first-frame " + std::to_string(first));
  std::vector<std::size_t> frames;
  for (std::size_t k = first; k <= last; k += a.every) frames.push_back(k);
  return frames;
}

// Real time by default: as many frames a second as the trajectory has a
// simulated second (after --every), within what the format can show.
double movieFps(const MovieArgs& a, const traj::Reader& reader, render::VideoFormat format) {
  if (a.fps) return *a.fps;
  const double max_fps = format == render::VideoFormat::Gif ? 50.0 : 60.0;
  const std::vector<double>& t = reader.frameTime_s();
  if (t.size() < 2 || !(t.back() > t.front())) return 24.0;
  const double per_s = double(t.size() - 1) / (t.back() - t.front()) / double(a.every);
  return std::clamp(per_s, 1.0, max_fps);
}

// The default size: 720 pixels high, the width of the box's view at that
// height plus the axes' margins and the colour bar, even (H.264 needs it).
MovieSize autoSize(const render::SnapshotOptions& o) {
  constexpr int kHeight = 720;
  constexpr double kDataHeight = kHeight - 90.0;  // title, x axis
  const render::Bounds& v = *o.view_cm;
  const double data_width = kDataHeight * (v.x1 - v.x0) / (v.y1 - v.y0);
  const double margins = o.color == render::SnapshotColor::Species ? 110.0 : 250.0;
  const int width = static_cast<int>(std::clamp(data_width + margins, 320.0, 7680.0));
  return {width + width % 2, kHeight};
}

void runMovie(const MovieArgs& a) {
  if (a.every < 1) throw std::invalid_argument("--every must be at least 1");
  const render::VideoFormat format = render::videoFormatOf(a.output);
  std::optional<MovieSize> asked;
  if (!a.size.empty()) asked = parseMovieSize(a.size);
  if (format == render::VideoFormat::Mp4 && asked &&
      (asked->width % 2 != 0 || asked->height % 2 != 0))
    throw std::invalid_argument("--size " + a.size + ": H.264 (yuv420p) needs even sides");
  if (a.vmax && !(*a.vmax > 0.0)) throw std::invalid_argument("--vmax must be > 0");
  checkMovieOutput(a.input, a.output);
  files::refuseOverlaps({{"the trajectory", a.input}}, {{"-o", a.output}});
  // Held to the end: a second command writing the same movie is refused.
  const files::WriteLock lock = files::WriteLock::acquire(a.output, {a.output});
  const traj::Reader reader(a.input);
  MovieSource src{reader, movieFrames(a, reader.frameCount()), {}, {}, {}};
  // The box frame's one policy (traj/box_frame.h); the box velocity only for
  // speeds, the frequency only for the title (absent: not shown).
  src.offset_cm = traj::boxOffsets(reader);
  const render::SnapshotColor color = movieColor(a.color);
  if (color == render::SnapshotColor::Speed)
    src.box_velocity_cm_per_s = traj::observableAtFrames(reader, traj::path::kBoxVelocity);
  try {
    src.frequency_hz = traj::observableAtFrames(reader, traj::path::kDriveFrequency);
  } catch (const traj::MissingData&) {
    src.frequency_hz.clear();
  }
  if (color == render::SnapshotColor::Spin &&
      !reader.has(std::string(traj::path::kOmega) + "/value"))
    throw std::invalid_argument("'" + a.input + "' has no " + traj::path::kOmega);
  render::VideoOptions video;
  video.fps = movieFps(a, reader, format);

  render::MovieFrameOptions style;
  style.snapshot = movieScale(src, color, a.vmax);
  const MovieSize size = asked ? *asked : autoSize(style.snapshot);
  style.style_scale = std::clamp(size.height / 720.0, 0.5, 4.0);
  render::VideoWriter writer(a.output, size.width, size.height, video);
  render::Renderer renderer;
  ProgressLine progress("shakebox render movie", progressMode(a.quiet));
  const auto start = std::chrono::steady_clock::now();
  MovieFrame f;
  std::vector<double> buffer;
  for (std::size_t k = 0; k < src.frames.size(); ++k) {
    loadMovieFrame(src, k, color, f, buffer);
    style.time_stamp = timeStamp(src, k);
    const render::Canvas canvas =
        render::drawMovieFrame(size.width, size.height, f.data(reader, color), style);
    writer.addFrame(renderer.render(canvas));
    progress.items("frames", k + 1, src.frames.size(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  writer.finish();
  progress.finish();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double t0 = reader.frameTime_s()[src.frames.front()];
  const double t1 = reader.frameTime_s()[src.frames.back()];
  if (a.json) {
    Json j;
    j.begin('{').field("output", a.output).field("input", a.input).field("frames", writer.frames());
    j.field("first_frame", src.frames.front()).field("last_frame", src.frames.back());
    j.field("every", a.every).field("time_begin_s", t0).field("time_end_s", t1);
    j.field("width", size.width).field("height", size.height).field("fps", video.fps);
    j.field("codec", writer.codecName()).field("color", a.color);
    if (style.snapshot.color_max) j.field("color_max", *style.snapshot.color_max);
    j.field("wall_seconds", wall_s).end('}');
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "shakebox render: movie of %zu frames (t = %.3g .. %.3g s, coloured by %s) -> %s "
        "(%dx%d, %.3g fps, %s); %.1f s wall\n",
        writer.frames(), t0, t1, a.color.c_str(), a.output.c_str(), size.width, size.height,
        video.fps, writer.codecName(), wall_s);
  }
}

void movieBadInputExits2(const MovieArgs& args) {
  auto bad = [](const std::exception& e) {
    std::fprintf(stderr, "shakebox render movie: error: %s\n", e.what());
    return CommandExit{2};
  };
  try {
    runMovie(args);
  } catch (const std::invalid_argument& e) {
    throw bad(e);
  } catch (const traj::Error& e) {
    throw bad(e);
  } catch (const analysis::Error& e) {
    throw bad(e);
  } catch (const files::Error& e) {
    throw bad(e);
  }
}

}  // namespace

void addMovieCommand(CLI::App& render_cmd) {
  auto args = std::make_shared<MovieArgs>();
  auto* m = render_cmd.add_subcommand(
      "movie", "Movie of a trajectory's frames in the box frame (MP4 H.264 or GIF)");
  m->add_option("trajectory", args->input, "Trajectory (H5MD)")->required();
  m->add_option("-o,--output", args->output, "Movie to write: .mp4 (H.264) or .gif")->required();
  m->add_option("--fps", args->fps,
                "Frames per second of the movie (default: real time, the trajectory's frames "
                "per simulated second over --every, at most 60; GIF at most 50)");
  m->add_option("--color,--colour", args->color,
                "Colour grains by speed (relative to the box), species or spin (ω)")
      ->check(CLI::IsMember({"speed", "species", "spin"}))
      ->capture_default_str();
  m->add_option("--every", args->every, "Every K-th frame")->capture_default_str();
  m->add_option("--size", args->size,
                "Movie size WxH in pixels, even for MP4 (default: 720 high, as wide as the box "
                "needs)");
  m->add_option("--first-frame", args->first_frame, "First frame (negative counts from the end)")
      ->capture_default_str();
  m->add_option("--last-frame", args->last_frame, "Last frame (negative counts from the end)")
      ->capture_default_str();
  m->add_option("--vmax", args->vmax,
                "Top of the colour scale (speed cm/s, spin rad/s; default: the 98th percentile "
                "of the grains over the movie)");
  m->add_flag("-q,--quiet", args->quiet, "No progress bar");
  m->add_flag("--json", args->json, "The summary as one JSON object on stdout");
  m->callback([args] { movieBadInputExits2(*args); });
}

}  // namespace shakebox::app
