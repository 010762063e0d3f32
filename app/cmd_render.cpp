// shakebox render snapshot TRAJ.h5 --frame K -o snap.png [--color species|size|speed] [--contacts]
// shakebox render field ANALYSIS.h5 -o field.png [--over TRAJ.h5 [--frame K]]
//                       [--what velocity|density|pressure|shear|temperature]
// shakebox render plot ANALYSIS.h5... --what flux|height|ring|ramp -o plot.png
// shakebox render movie TRAJ.h5 -o movie.mp4|movie.gif (app/cmd_render_movie.cpp)
// Common: [--size WxH | WxHin] [--dpi N] [--title T]. Figures are drawn
// headless (render/: OSMesa, FreeType, libpng); the PNG carries what was
// drawn, the source file, the shakebox version and the GL renderer.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "analysis/error.h"
#include "analysis/load.h"
#include "analysis/results_io.h"
#include "app/commands.h"
#include "app/json.h"
#include "files/error.h"
#include "files/identity.h"
#include "files/input.h"
#include "files/lock.h"
#include "files/write_failure.h"
#include "render/canvas.h"
#include "render/field.h"
#include "render/force_network.h"
#include "render/plot.h"
#include "render/png_io.h"
#include "render/renderer.h"
#include "render/results_plot.h"
#include "render/scalar_field.h"
#include "render/snapshot.h"
#include "traj/box_frame.h"
#include "traj/reader.h"

namespace shakebox::app {

namespace {

namespace fs = std::filesystem;
using render::Axes;
using render::fixed;

// Text sizes of render::AxesStyle are pixels at this resolution; --dpi scales them.
constexpr int kBaseDpi = 100;

struct OutputArgs {
  std::string output;
  std::string size = "1000x750";
  int dpi = kBaseDpi;
  std::string title;
  bool json = false;
};

struct PixelSize {
  int width = 0;
  int height = 0;
};

// "1200x900" (pixels) or "8x6in" (inches, times --dpi).
PixelSize parseSize(const std::string& text, int dpi) {
  const std::string usage =
      "--size '" + text + "' is not WxH in pixels (e.g. 1200x900) or in inches (e.g. 8x6in)";
  std::string body = text;
  const bool inches = body.size() > 2 && body.compare(body.size() - 2, 2, "in") == 0;
  if (inches) body.resize(body.size() - 2);
  const std::size_t x = body.find_first_of("xX");
  if (x == std::string::npos || x == 0 || x + 1 == body.size()) throw std::invalid_argument(usage);
  double w = 0.0, h = 0.0;
  try {
    std::size_t used_w = 0, used_h = 0;
    w = std::stod(body.substr(0, x), &used_w);
    h = std::stod(body.substr(x + 1), &used_h);
    if (used_w != x || used_h != body.size() - x - 1) throw std::invalid_argument(usage);
  } catch (const std::logic_error&) {
    throw std::invalid_argument(usage);
  }
  if (inches) {
    w *= dpi;
    h *= dpi;
  }
  const double lo = 64.0, hi = 10000.0;
  if (!(w >= lo && w <= hi && h >= lo && h <= hi)) {
    throw std::invalid_argument("--size '" + text + "' gives " + std::to_string(std::lround(w)) +
                                "x" + std::to_string(std::lround(h)) +
                                " pixels; each side must be 64 to 10000");
  }
  return {int(std::lround(w)), int(std::lround(h))};
}

void checkDpi(int dpi) {
  if (dpi < 36 || dpi > 1200) {
    throw std::invalid_argument("--dpi " + std::to_string(dpi) + " is outside 36..1200");
  }
}

// Fails before any work when the PNG could not be written: no folder, no
// permission, a folder in the way.
void checkWritable(const std::string& path) {
  if (path.empty()) throw std::invalid_argument("-o: the output path is empty");
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw std::invalid_argument("cannot write PNG '" + path + "': it is a folder");
  }
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw std::invalid_argument("cannot write PNG '" + path + "': folder '" + parent.string() +
                                "' does not exist");
  }
  const std::string probe = path + ".probe" + std::to_string(::getpid());
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr) {
    throw std::invalid_argument("cannot write PNG '" + path + "': " + std::strerror(errno));
  }
  std::fclose(f);
  std::remove(probe.c_str());
}

std::string baseName(const std::string& path) {
  return fs::path(path).filename().string();
}

double styleScale(const OutputArgs& out) {
  return double(out.dpi) / kBaseDpi;
}

// Before any work: the PNG may be none of the inputs, nor a file another
// shakebox process is writing. (writePng writes it aside and renames it: an
// older PNG is replaced only by a complete one.)
files::WriteLock claimOutput(const std::string& png, const std::vector<files::RolePath>& inputs) {
  files::refuseOverlaps(inputs, {{"-o", png}});
  return files::WriteLock::acquire(png, {png});
}

// Renders, writes the PNG with its metadata, and says so. A PNG that
// cannot be written (a full disk) is an output that cannot be written:
// exit 2, in one line.
void writeFigure(const render::Canvas& canvas, const OutputArgs& out, const std::string& what,
                 const std::string& source) {
  render::Renderer renderer;
  const render::Image image = renderer.render(canvas);
  try {
    render::writePng(out.output, image, render::figureText(what, source, renderer.glRenderer()),
                     out.dpi);
  } catch (const std::runtime_error& e) {
    throw files::Error(std::string(e.what()) + (files::diskFull(out.output)
                                                    ? ": the disk is full (No space left on device)"
                                                    : ""));
  }
  if (out.json) {
    Json j;
    j.begin('{').field("output", out.output).field("what", what).field("source", source);
    j.field("width", image.width()).field("height", image.height()).field("dpi", out.dpi);
    std::printf("%s\n", j.end('}').str().c_str());
    return;
  }
  std::printf("shakebox render: %s -> %s (%dx%d px, %d dpi)\n", what.c_str(), out.output.c_str(),
              image.width(), image.height(), out.dpi);
}

void addOutputOptions(CLI::App* cmd, OutputArgs& out) {
  cmd->add_option("-o,--output", out.output, "PNG file to write")->required();
  cmd->add_option("--size", out.size, "Image size: WxH pixels, or WxHin inches (times --dpi)")
      ->capture_default_str();
  cmd->add_option("--dpi", out.dpi,
                  "Resolution: text and lines are sized for it (100 = the base sizes), and the "
                  "PNG records it")
      ->capture_default_str();
  cmd->add_option("--title", out.title, "Title above the plot (default: says what is drawn)");
  cmd->add_flag("--json", out.json, "The summary as one JSON object on stdout");
}

std::size_t resolveFrame(long long frame, std::size_t frames, const std::string& path) {
  if (frames == 0) throw std::invalid_argument("'" + path + "' has no complete frame");
  const long long n = static_cast<long long>(frames);
  const long long index = frame < 0 ? n + frame : frame;
  if (index < 0 || index >= n) {
    throw std::invalid_argument("--frame " + std::to_string(frame) + " is out of range: '" + path +
                                "' has " + std::to_string(n) + " frames (0.." +
                                std::to_string(n - 1) + ", or -1 for the last)");
  }
  return static_cast<std::size_t>(index);
}

// One frame of a trajectory in the box frame (y above the floor line).
struct Frame {
  std::vector<double> x, y, radius, speed;
  std::vector<std::int32_t> species;
  double time_s = 0.0;
  render::SnapshotData data() const { return {x, y, radius, species, speed}; }
};

Frame loadFrame(const traj::Reader& reader, std::size_t frame, bool with_speed) {
  Frame f;
  traj::BoxFrame at = traj::boxFrame(reader, frame);
  f.x = std::move(at.x_cm);
  f.y = std::move(at.y_cm);
  f.time_s = at.time_s;
  const std::size_t n = reader.particleCount();
  f.radius = reader.radius_cm();
  f.species = reader.species();
  if (with_speed) {
    // Speed relative to the box, which moves with the walls.
    std::vector<double> velocity;
    reader.velocity_cm_per_s(frame, velocity);
    const double box_v = analysis::frameDrive(reader).box_velocity_cm_per_s.at(frame);
    f.speed.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      f.speed[i] = std::hypot(velocity[2 * i], velocity[2 * i + 1] - box_v);
    }
  }
  return f;
}

// --- snapshot ---------------------------------------------------------------

struct SnapshotArgs {
  std::string input;
  long long frame = -1;
  std::string color = "species";
  std::optional<double> vmin, vmax;
  bool contacts = false;
  OutputArgs out;
};

// The frame's touching pairs as lines between the centres (box frame).
void addContacts(Axes& axes, const traj::Reader& reader, std::size_t frame, const Frame& f,
                 double scale) {
  if (!reader.hasContacts())
    throw std::invalid_argument("'" + reader.path() +
                                "' holds no contacts (/connectivity/contacts;" +
                                " run with output.contacts = true)");
  traj::Contacts c;
  reader.contacts(frame, c);
  std::vector<double> x1, y1, x2, y2;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const auto i = static_cast<std::size_t>(c.pair[2 * k]);
    const auto j = static_cast<std::size_t>(c.pair[2 * k + 1]);
    x1.push_back(f.x[i]);
    y1.push_back(f.y[i]);
    x2.push_back(f.x[j]);
    y2.push_back(f.y[j]);
  }
  render::ForceNetworkOptions o;
  // The strongest line 0.4 of a mean grain's diameter wide.
  double radius_sum = 0.0;
  std::size_t grains = 0;
  for (std::size_t i = 0; i < f.species.size(); ++i)
    if (f.species[i] == render::kSpeciesGrain) {
      radius_sum += f.radius[i];
      ++grains;
    }
  if (grains > 0) o.max_width_cm = 0.8 * radius_sum / static_cast<double>(grains);
  o.text_scale = scale;
  render::addForceNetwork(axes, {x1, y1, x2, y2, c.normal_dyn}, o);
}

void runSnapshot(const SnapshotArgs& a) {
  checkDpi(a.out.dpi);
  const PixelSize size = parseSize(a.out.size, a.out.dpi);
  checkWritable(a.out.output);
  const files::WriteLock lock = claimOutput(a.out.output, {{"the trajectory", a.input}});
  const traj::Reader reader(a.input);
  const std::size_t frame = resolveFrame(a.frame, reader.frameCount(), a.input);
  render::SnapshotOptions o;
  o.color = a.color == "size"    ? render::SnapshotColor::Size
            : a.color == "speed" ? render::SnapshotColor::Speed
                                 : render::SnapshotColor::Species;
  o.color_min = a.vmin;
  o.color_max = a.vmax;
  if (a.contacts) o.fade = 0.65f;
  const Frame f = loadFrame(reader, frame, o.color == render::SnapshotColor::Speed);
  Axes axes;
  axes.title = !a.out.title.empty() ? a.out.title
                                    : baseName(a.input) + ", frame " + std::to_string(frame) +
                                          ", t = " + fixed(f.time_s, 3) + " s";
  render::addSnapshot(axes, f.data(), o);
  if (a.contacts) addContacts(axes, reader, frame, f, styleScale(a.out));
  render::Canvas canvas(size.width, size.height);
  render::drawAxes(canvas, canvas.bounds(), axes, render::AxesStyle{}.scaled(styleScale(a.out)));
  writeFigure(canvas, a.out,
              "snapshot of frame " + std::to_string(frame) + " coloured by " + a.color +
                  (a.contacts ? ", with its force network" : ""),
              a.input);
}

// --- field -----------------------------------------------------------------

struct FieldArgs {
  std::string input;
  std::string over;
  std::optional<long long> frame;
  std::optional<double> arrow_scale_s;
  std::optional<double> reference_cm_per_s;
  std::string what = "velocity";
  std::optional<double> vmin, vmax;
  bool no_crosses = false;
  int crosses_every = 2;
  OutputArgs out;
};

std::string notesAbout(const analysis::AnalysisResults& r) {
  std::string all;
  for (const auto& n : r.notes) all += (all.empty() ? " (" : "; ") + n;
  return all.empty() ? "" : all + ")";
}

// Mean position of the intruder over [begin, end], when the file tracks it.
std::optional<render::CircleCm> intruderOver(const analysis::AnalysisResults& r, double begin_s,
                                             double end_s) {
  if (!r.has_intruder || r.intruder.time_s.empty()) return std::nullopt;
  const auto& in = r.intruder;
  double x = 0.0, y = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < in.time_s.size(); ++i) {
    if (in.time_s[i] < begin_s || in.time_s[i] > end_s) continue;
    x += in.x_cm[i];
    y += in.height_cm[i];
    ++n;
  }
  if (n == 0) return std::nullopt;
  return render::CircleCm{x / double(n), y / double(n), in.radius_cm};
}

// A coarse-grained field (--fields) as a colour map; pressure and shear with
// the principal stresses' crosses.
void runScalarField(const FieldArgs& a, const analysis::AnalysisResults& r, const PixelSize& size) {
  if (!r.has_fields)
    throw std::invalid_argument("'" + a.input + "' holds no continuum fields (analyze --fields)" +
                                notesAbout(r));
  if (!a.over.empty()) throw std::invalid_argument("--over draws under velocity fields only");
  const analysis::ContinuumFields& f = r.fields;
  struct Kind {
    const char* name;
    const char* label;
    const std::vector<double>* values;
    bool masked, crosses;
  };
  const Kind kinds[] = {
      {"density", "density (g cm^{-2})", &f.density_g_per_cm2, false, false},
      {"pressure", "pressure (dyn cm^{-1})", &f.pressure_dyn_per_cm, false, true},
      {"shear", "shear stress (dyn cm^{-1})", &f.shear_stress_dyn_per_cm, false, true},
      {"temperature", "granular temperature (cm^{2} s^{-2})", &f.temperature_cm2_per_s2, true,
       false},
  };
  const Kind* kind = nullptr;
  for (const Kind& k : kinds)
    if (a.what == k.name) kind = &k;
  if (kind == nullptr)
    throw std::invalid_argument("--what '" + a.what +
                                "' is not one of velocity, density, pressure, shear, temperature");
  const double scale = styleScale(a.out);
  render::ScalarFieldOptions o;
  o.label = kind->label;
  o.vmin = a.vmin;
  o.vmax = a.vmax;
  o.line_scale = scale;
  o.intruder = intruderOver(r, r.window.begin_s, r.window.end_s);
  if (kind->crosses && !a.no_crosses)
    o.crosses = render::PrincipalCrosses{f.principal_stress_dyn_per_cm, f.principal_angle_rad,
                                         a.crosses_every, std::nullopt};
  const std::vector<std::uint8_t> none;
  Axes axes;
  axes.title = !a.out.title.empty()
                   ? a.out.title
                   : std::string(kind->name == std::string("shear") ? "shear stress" : kind->name) +
                         ", f = " + fixed(r.window.mean_frequency_hz, 2) + " Hz, " +
                         std::to_string(f.frame.size()) + " strobe frames, " + f.kernel + " " +
                         fixed(f.width_cm, 2) + " cm";
  render::addScalarField(
      axes, {f.x_cm, f.y_cm, f.cell_cm, *kind->values, kind->masked ? f.mask : none}, o);
  render::Canvas canvas(size.width, size.height);
  render::drawAxes(canvas, canvas.bounds(), axes, render::AxesStyle{}.scaled(scale));
  writeFigure(canvas, a.out,
              std::string(kind->name) + " field averaged over " + std::to_string(f.frame.size()) +
                  " strobe frames",
              a.input);
}

void runField(const FieldArgs& a) {
  checkDpi(a.out.dpi);
  const PixelSize size = parseSize(a.out.size, a.out.dpi);
  checkWritable(a.out.output);
  files::requireRegularFile(a.input, "analysis");
  const files::WriteLock lock =
      claimOutput(a.out.output, {{"the analysis file", a.input}, {"--over", a.over}});
  const analysis::AnalysisResults r = analysis::readAnalysis(a.input);
  if (a.what != "velocity") {
    runScalarField(a, r, size);
    return;
  }
  if (!r.has_velocity_field) {
    throw std::invalid_argument("'" + a.input + "' holds no velocity field" + notesAbout(r));
  }
  const analysis::VelocityField& v = r.velocity_field;
  render::FieldOptions o;
  o.arrow_scale_s = a.arrow_scale_s;
  o.reference_cm_per_s = a.reference_cm_per_s;
  o.intruder = intruderOver(r, r.window.begin_s, r.window.end_s);
  std::optional<Frame> background;
  if (!a.over.empty()) {
    const traj::Reader reader(a.over);
    // Default: the first strobe frame of the averaging window.
    const long long first_strobe = static_cast<long long>(
        r.window.strobe_offset +
        r.window.first_period * std::size_t(std::max(1, r.window.frames_per_period)));
    const std::size_t frame =
        resolveFrame(a.frame.value_or(first_strobe), reader.frameCount(), a.over);
    background = loadFrame(reader, frame, false);
    o.background = background->data();
    o.intruder.reset();  // the snapshot draws it
  }
  Axes axes;
  axes.title = !a.out.title.empty()
                   ? a.out.title
                   : "velocity field, f = " + fixed(r.window.mean_frequency_hz, 2) + " Hz, " +
                         std::to_string(r.window.periods) + " periods";
  render::addVectorField(axes, {v.x_edges_cm, v.y_edges_cm, v.vx_cm_per_s, v.vy_cm_per_s, v.mask},
                         o);
  render::Canvas canvas(size.width, size.height);
  render::drawAxes(canvas, canvas.bounds(), axes, render::AxesStyle{}.scaled(styleScale(a.out)));
  writeFigure(canvas, a.out,
              "velocity field averaged over " + std::to_string(r.window.periods) + " periods",
              a.input);
}

// --- plot ------------------------------------------------------------------

struct PlotArgs {
  std::vector<std::string> inputs;
  std::vector<std::string> labels;
  std::string what;
  std::vector<double> xlim, ylim;
  OutputArgs out;
};

void applyLimits(const std::vector<double>& lim, render::Axis& axis, const char* name) {
  if (lim.empty()) return;
  if (lim.size() != 2) {
    throw std::invalid_argument(std::string(name) + " needs two numbers, LO HI");
  }
  axis.min = lim[0];
  axis.max = lim[1];
}

render::Series& styled(render::Series& s, double scale) {
  s.line_width_px *= scale;
  s.marker_size_px *= scale;
  return s;
}

void addFlux(Axes& ax, const analysis::AnalysisResults& r, const std::string& label, bool alone,
             double scale) {
  styled(render::addFlux(ax, r.flux, alone ? "\u03a6 = j_{centre} \u2212 j_{walls}" : label),
         scale);
  if (alone) render::addFluxTerms(ax, r.flux, scale);
}

void addHeight(Axes& ax, const analysis::AnalysisResults& r, const std::string& label, bool alone,
               double scale) {
  styled(render::addHeight(ax, r.intruder, alone ? "" : label), scale).line_width_px = 1.2 * scale;
  if (alone) render::addRiseMarks(ax, r.intruder, scale);
}

void addRing(Axes& ax, const analysis::AnalysisResults& r, const std::string& label, bool alone,
             double scale) {
  const analysis::ForceRingResult& f = r.force_ring;
  styled(ax.plot(f.time_s, f.mean_force_dyn, alone ? "" : label), scale).line_width_px =
      1.2 * scale;
  if (alone) {
    ax.ref_lines.push_back(
        {true,
         f.whole.mean_force_dyn,
         {render::colors::kBlack, scale, render::Dash::dashed(scale), render::LineCap::Butt}});
    if (f.has_pair) {
      ax.ref_lines.push_back({true,
                              f.pair_whole.mean_force_dyn,
                              {render::Color::rgb8(0, 114, 178), scale,
                               render::Dash::dotted(2 * scale), render::LineCap::Butt}});
    }
  }
}

void addRamp(Axes& ax, const analysis::AnalysisResults& r, const std::string& label, bool alone,
             double scale) {
  const analysis::RampResult& ramp = r.ramp;
  for (const int branch : {1, -1, 0}) {
    std::vector<double> f, flux;
    for (std::size_t i = 0; i < ramp.frequency_hz.size(); ++i) {
      if (ramp.branch[i] != branch) continue;
      f.push_back(ramp.frequency_hz[i]);
      flux.push_back(ramp.flux_particles[i]);
    }
    if (f.empty()) continue;
    const char* name = branch > 0 ? "rising f" : branch < 0 ? "falling f" : "constant f";
    render::Series& s =
        styled(ax.plot(f, flux, alone ? std::string(name) : label + ", " + name), scale);
    s.line = false;
    s.marker = branch > 0 ? render::Marker::Triangle : render::Marker::Circle;
    s.marker_size_px = 4.0 * scale;
    s.color = render::seriesColor(branch > 0 ? 2 : branch < 0 ? 3 : 0).withAlpha(0.7f);
  }
  for (const auto* t : {&ramp.rising, &ramp.falling}) {
    if (!t->found || !alone) continue;
    ax.ref_lines.push_back({false,
                            t->frequency_hz,
                            {render::seriesColor(t == &ramp.rising ? 2 : 3), scale,
                             render::Dash::dashed(scale), render::LineCap::Butt}});
  }
}

struct Measure {
  const char* name;
  const char* description;
  bool analysis::AnalysisResults::*present;
  void (*add)(Axes&, const analysis::AnalysisResults&, const std::string&, bool, double);
  const char* x_label;
  const char* y_label;
};

const Measure& measure(const std::string& what) {
  static const Measure kMeasures[] = {
      {"flux", "convective flux", &analysis::AnalysisResults::has_flux, addFlux, "D (cm)",
       "\u03a6 (particles period^{-1})"},
      {"height", "intruder height", &analysis::AnalysisResults::has_intruder, addHeight, "t (s)",
       "height of the intruder (cm)"},
      {"ring", "force ring", &analysis::AnalysisResults::has_force_ring, addRing, "t (s)",
       "mean |F| in the ring (dyn)"},
      {"ramp", "frequency ramp", &analysis::AnalysisResults::has_ramp, addRamp, "f (Hz)",
       "flux through the plane (particles period^{-1})"},
  };
  for (const Measure& m : kMeasures) {
    if (what == m.name) return m;
  }
  throw std::invalid_argument("--what '" + what + "' is not one of flux, height, ring, ramp");
}

std::string plotTitle(const Measure& m, const analysis::AnalysisResults& r, bool alone) {
  std::string title =
      std::string(m.description) + ", f = " + fixed(r.window.mean_frequency_hz, 2) + " Hz";
  if (std::string(m.name) == "ramp")
    title = "frequency ramp, plane at D = " + fixed(r.ramp.plane_height_cm, 1) + " cm";
  if (std::string(m.name) == "ring" && alone && r.force_ring.has_pair) {
    title += ", excess " + fixed(r.force_ring.excess_whole.force_percent, 1) + " \u00b1 " +
             fixed(r.force_ring.excess_whole.force_stderr_percent, 1) + " %";
  }
  return title;
}

void runPlot(const PlotArgs& a) {
  const Measure& m = measure(a.what);
  checkDpi(a.out.dpi);
  const PixelSize size = parseSize(a.out.size, a.out.dpi);
  if (!a.labels.empty() && a.labels.size() != a.inputs.size()) {
    throw std::invalid_argument("--label given " + std::to_string(a.labels.size()) + " times for " +
                                std::to_string(a.inputs.size()) +
                                " analysis files; give one per file or none");
  }
  checkWritable(a.out.output);
  std::vector<files::RolePath> inputs;
  for (const std::string& in : a.inputs) {
    files::requireRegularFile(in, "analysis");
    inputs.push_back({"the analysis file", in});
  }
  const files::WriteLock lock = claimOutput(a.out.output, inputs);
  const bool alone = a.inputs.size() == 1;
  const double scale = styleScale(a.out);
  Axes axes;
  axes.x.label = m.x_label;
  axes.y.label = m.y_label;
  applyLimits(a.xlim, axes.x, "--xlim");
  applyLimits(a.ylim, axes.y, "--ylim");
  std::string sources;
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    const analysis::AnalysisResults r = analysis::readAnalysis(a.inputs[i]);
    if (!(r.*m.present)) {
      throw std::invalid_argument("'" + a.inputs[i] + "' holds no " + m.description +
                                  " measurement" + notesAbout(r));
    }
    const std::string label =
        a.labels.empty() ? fs::path(a.inputs[i]).stem().string() : a.labels[i];
    m.add(axes, r, label, alone, scale);
    if (i == 0) axes.title = a.out.title.empty() ? plotTitle(m, r, alone) : a.out.title;
    sources += (sources.empty() ? "" : ", ") + a.inputs[i];
  }
  if (m.name == std::string("flux") || m.name == std::string("ramp")) {
    axes.ref_lines.push_back({true,
                              0.0,
                              {render::Color{0.6f, 0.6f, 0.6f, 1.0f}, scale, render::Dash::none(),
                               render::LineCap::Butt}});
  }
  render::Canvas canvas(size.width, size.height);
  render::drawAxes(canvas, canvas.bounds(), axes, render::AxesStyle{}.scaled(scale));
  writeFigure(canvas, a.out, std::string(m.description) + " plot", sources);
}

// Bad input (an option out of range, an unwritable PNG, a file of the wrong
// kind) exits with 2, as `shakebox run`; a failure to draw stays 1.
template <class Args>
void badInputExits2(void (*run)(const Args&), const Args& args) {
  try {
    run(args);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "shakebox render: error: %s\n", e.what());
    throw CommandExit{2};
  } catch (const traj::Error& e) {
    std::fprintf(stderr, "shakebox render: error: %s\n", e.what());
    throw CommandExit{2};
  } catch (const analysis::Error& e) {
    std::fprintf(stderr, "shakebox render: error: %s\n", e.what());
    throw CommandExit{2};
  } catch (const files::Error& e) {
    std::fprintf(stderr, "shakebox render: error: %s\n", e.what());
    throw CommandExit{2};
  }
}

}  // namespace

void addRenderCommand(CLI::App& app) {
  auto* render_cmd =
      app.add_subcommand("render", "Draw figures (PNG) from trajectories and analysis files");
  render_cmd->require_subcommand(1);
  // No CLI::ExistingFile on the inputs: the readers name a missing file and
  // exit with 2.

  auto snap = std::make_shared<SnapshotArgs>();
  auto* s = render_cmd->add_subcommand("snapshot", "Particles of one frame, in the box frame");
  s->add_option("trajectory", snap->input, "Trajectory (H5MD)")->required();
  s->add_option("--frame", snap->frame, "Frame index (negative counts from the end)")
      ->capture_default_str();
  s->add_option("--color,--colour", snap->color, "Colour grains by species, size or speed")
      ->check(CLI::IsMember({"species", "size", "speed"}))
      ->capture_default_str();
  s->add_option("--vmin", snap->vmin, "Lower end of the colour scale (size: cm, speed: cm/s)");
  s->add_option("--vmax", snap->vmax, "Upper end of the colour scale");
  s->add_flag("--contacts", snap->contacts,
              "Draw the force network over the faded particles: a line between the centres of "
              "each touching pair, its width proportional to the normal force (needs "
              "output.contacts = true)");
  addOutputOptions(s, snap->out);
  s->callback([snap] { badInputExits2(runSnapshot, *snap); });

  auto field = std::make_shared<FieldArgs>();
  auto* f = render_cmd->add_subcommand(
      "field",
      "Velocity field (arrows) or a coarse-grained field (colour map) of an analysis file");
  f->add_option("analysis", field->input, "Analysis file written by 'shakebox analyze'")
      ->required();
  f->add_option("--over", field->over, "Draw over a faded snapshot of this trajectory");
  f->add_option("--frame", field->frame,
                "Frame of --over (default: the first strobe frame of the averaging window)");
  f->add_option("--arrow-scale", field->arrow_scale_s,
                "Arrow length per speed, cm per cm/s (default: the 95th percentile fills 0.9 "
                "cell); give the same value to figures that are compared");
  f->add_option("--reference", field->reference_cm_per_s, "Speed of the reference arrow (cm/s)");
  f->add_option("--what", field->what,
                "velocity (SPEC 5.1 arrows), or a field of 'analyze --fields': density, pressure, "
                "shear, temperature")
      ->check(CLI::IsMember({"velocity", "density", "pressure", "shear", "temperature"}))
      ->capture_default_str();
  f->add_option("--vmin", field->vmin, "Lower end of the colour scale (the field's unit)");
  f->add_option("--vmax", field->vmax, "Upper end of the colour scale");
  f->add_flag("--no-crosses", field->no_crosses,
              "Pressure and shear without the crosses of the principal stresses");
  f->add_option("--crosses-every", field->crosses_every, "A cross every N cells each way")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  addOutputOptions(f, field->out);
  f->callback([field] { badInputExits2(runField, *field); });

  auto plot = std::make_shared<PlotArgs>();
  auto* p = render_cmd->add_subcommand("plot", "Line plot of a measurement of analysis files");
  p->add_option("analysis", plot->inputs, "Analysis file(s); several are overlaid")->required();
  p->add_option("--what", plot->what, "flux (Φ(D)), height (intruder), ring (force), ramp")
      ->required()
      ->check(CLI::IsMember({"flux", "height", "ring", "ramp"}));
  p->add_option("--label", plot->labels, "Legend label per file (default: file name)");
  p->add_option("--xlim", plot->xlim, "x axis range: LO HI")->expected(2);
  p->add_option("--ylim", plot->ylim, "y axis range: LO HI")->expected(2);
  addOutputOptions(p, plot->out);
  p->callback([plot] { badInputExits2(runPlot, *plot); });

  addMovieCommand(*render_cmd);
}

}  // namespace shakebox::app
