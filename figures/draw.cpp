#include "figures/draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "figures/ensemble.h"
#include "render/field.h"
#include "render/figure.h"
#include "render/plot.h"
#include "render/png_io.h"
#include "render/renderer.h"
#include "render/results_plot.h"
#include "render/scalar_field.h"
#include "render/schematic.h"
#include "render/snapshot.h"
#include "traj/box_frame.h"
#include "traj/reader.h"

namespace shakebox::figures {

namespace {

using render::Axes;
using render::Figure;
using render::fixed;

// One GL context for all figures of a call.
render::Renderer& renderer() {
  static render::Renderer instance;
  return instance;
}

void save(const render::Canvas& canvas, const std::string& path, const std::string& title,
          const std::string& source) {
  const render::Image image = renderer().render(canvas);
  render::writePng(path, image, render::figureText(title, source, renderer().glRenderer()), 100.0);
}

// Draws `fig` on a canvas of width × height pixels and writes it as out.file.
DrawnFigure finish(const Figure& fig, int width, int height, const std::string& dir,
                   DrawnFigure out, const std::string& source = "") {
  render::Canvas canvas(width, height);
  fig.draw(canvas);
  save(canvas, dir + "/" + out.file, out.title, source);
  out.drawn = true;
  return out;
}

// One panel, no panel letter.
Figure singlePanel() {
  Figure fig(1, 1);
  fig.panel_letters = false;
  return fig;
}

// The intruder's mean box-frame position over the analysis window.
std::optional<render::CircleCm> intruderDuringWindow(const analysis::AnalysisResults& r) {
  if (!r.has_intruder || r.intruder.time_s.empty()) return std::nullopt;
  const auto& in = r.intruder;
  double sx = 0, sy = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < in.time_s.size(); ++k)
    if (in.time_s[k] >= r.window.begin_s && in.time_s[k] <= r.window.end_s) {
      sx += in.x_cm[k];
      sy += in.height_cm[k];
      ++n;
    }
  if (n == 0) return std::nullopt;
  return render::CircleCm{sx / double(n), sy / double(n), in.radius_cm};
}

render::VectorFieldData fieldData(const analysis::VelocityField& v) {
  return {v.x_edges_cm, v.y_edges_cm, v.vx_cm_per_s, v.vy_cm_per_s, v.mask};
}

const double kFrequencies[] = {2.6, 2.8, 3.0};
std::string windowRecipe(double f, bool intruder) {
  return "window_f" + fixed(f, 1) + (intruder ? "_r4.0" : "_none");
}

DrawnFigure fig1(const Study& s, const std::string& dir) {
  DrawnFigure out{"fig1.png",
                  "Fig. 1: period-averaged velocity fields without (left) and with (right) the "
                  "intruder, f = 2.6, 2.8, 3.0 Hz",
                  false,
                  {}};
  std::vector<const RunResult*> runs;
  for (double f : kFrequencies)
    for (bool with : {false, true}) {
      const RunResult* r = s.first(windowRecipe(f, with));
      if (r == nullptr || !r->results.has_velocity_field) {
        out.why_not = "missing run " + windowRecipe(f, with);
        return out;
      }
      runs.push_back(r);
    }
  // One arrow scale and one reference arrow for all six panels, so that they
  // can be compared: those of the central case (2.8 Hz with the intruder).
  const double scale = render::autoArrowScale(fieldData(runs[3]->results.velocity_field));
  const double reference = 5.0;
  Figure fig(3, 2);
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 2; ++col) {
      const RunResult* r = runs[static_cast<std::size_t>(2 * row + col)];
      Axes& ax = fig.panel(row, col);
      ax.title =
          "f = " + fixed(r->frequency_hz, 1) + " Hz, " + (col == 0 ? "no intruder" : "R_1 = 4 cm");
      ax.x.label = row == 2 ? "x (cm)" : "";
      ax.y.label = col == 0 ? "y (cm)" : "";
      render::FieldOptions o;
      o.arrow_scale_s = scale;
      o.reference_cm_per_s = reference;
      o.intruder = intruderDuringWindow(r->results);
      render::addVectorField(ax, fieldData(r->results.velocity_field), o);
    }
  fig.title = "Convection rolls, averaged over " + std::to_string(runs[0]->results.window.periods) +
              " periods";
  return finish(fig, 1000, 1300, dir, out, runs[0]->trajectory);
}

DrawnFigure fig2(const Study& s, const std::string& dir) {
  DrawnFigure out{"fig2.png",
                  "Fig. 2: the central band and the wall bands, and the flows j_centre and j_walls",
                  false,
                  {}};
  render::SchematicSpec spec;
  if (const RunResult* r = s.first("window_f2.8_none"); r != nullptr && r->results.has_flux) {
    spec.box_width_cm = r->results.flux.box_width_cm;
    spec.fill_height_cm = r->results.flux.surface.mean_cm;
  }
  Figure fig = singlePanel();
  render::addFluxSchematic(fig.panel(0, 0), spec);
  return finish(fig, 700, 700, dir, out);
}

void addFlux(Axes& ax, const RunResult& r, const std::string& name, std::size_t color) {
  render::addFlux(ax, r.results.flux, name).color = render::seriesColor(color);
}

DrawnFigure fig3(const Study& s, const std::string& dir) {
  DrawnFigure out{"fig3.png",
                  "Fig. 3: convective flux Φ(D) against the height D, f = 2.6, 2.8, 3.0 Hz",
                  false,
                  {}};
  Figure fig(3, 1);
  for (int row = 0; row < 3; ++row) {
    const double f = kFrequencies[row];
    const RunResult* none = s.first(windowRecipe(f, false));
    const RunResult* with = s.first(windowRecipe(f, true));
    if (none == nullptr || with == nullptr || !none->results.has_flux || !with->results.has_flux) {
      out.why_not = "missing run at " + fixed(f, 1) + " Hz";
      return out;
    }
    Axes& ax = fig.panel(row, 0);
    ax.title = "f = " + fixed(f, 1) + " Hz";
    ax.x.label = row == 2 ? "D (cm)" : "";
    ax.y.label = "\u03a6 (particles/period)";
    addFlux(ax, *none, "no intruder", 0);
    addFlux(ax, *with, "with intruder R_1 = 4 cm", 1);
    ax.ref_lines.push_back({true, 0.0});
  }
  return finish(fig, 900, 1200, dir, out);
}

void addHeight(Axes& ax, const RunResult& r, const std::string& name, std::size_t color) {
  render::Series& s = render::addHeight(ax, r.results.intruder, name);
  s.color = render::seriesColor(color);
  s.line_width_px = 1.3;
}

DrawnFigure fig4(const Study& s, const std::string& dir) {
  DrawnFigure out{
      "fig4.png",
      "Fig. 4: height of the intruder against time at f = 3.2 Hz, (a) R_1 = 2.0, (b) R_1 = 3.0",
      false,
      {}};
  const RunResult* a = s.first("rise_r2.0");
  const RunResult* b = s.first("rise_r3.0");
  if (a == nullptr || b == nullptr || !a->results.has_intruder || !b->results.has_intruder) {
    out.why_not = "missing rise runs R1 = 2.0 and 3.0";
    return out;
  }
  Figure fig(1, 2);
  const RunResult* runs[] = {a, b};
  for (int col = 0; col < 2; ++col) {
    Axes& ax = fig.panel(0, col);
    ax.title = "R_1 = " + fixed(runs[col]->intruder_radius_cm, 1) + " cm, f = 3.2 Hz";
    ax.x.label = "t (s)";
    ax.y.label = col == 0 ? "height of the intruder (cm)" : "";
    ax.legend = render::LegendPlace::None;
    addHeight(ax, *runs[col], "", 0);
    if (runs[col]->results.has_flux)
      ax.ref_lines.push_back({true, runs[col]->results.flux.surface.mean_cm});
  }
  return finish(fig, 1200, 520, dir, out, a->trajectory);
}

DrawnFigure forceRing(const Study& s, const std::string& dir) {
  DrawnFigure out{"force_ring.png",
                  "Force ring: mean |F| of small grains 4.5–8 cm around the intruder (1 whole, 2 "
                  "lower half, 3 upper half), with and without the intruder",
                  false,
                  {}};
  Figure fig(1, 2);
  const double fs[] = {2.6, 2.8};
  for (int col = 0; col < 2; ++col) {
    const RunResult* r = s.first(windowRecipe(fs[col], true));
    if (r == nullptr || !r->results.has_force_ring || !r->results.force_ring.has_pair) {
      out.why_not = "missing paired runs at " + fixed(fs[col], 1) + " Hz";
      return out;
    }
    const auto& fr = r->results.force_ring;
    Axes& ax = fig.panel(0, col);
    ax.title = "f = " + fixed(fs[col], 1) + " Hz";
    ax.x.label = "region";
    ax.x.ticks = {1, 2, 3};
    ax.x.min = 0.5;
    ax.x.max = 3.5;
    ax.y.label = col == 0 ? "mean |F| (dyn)" : "";
    auto series = [&](const analysis::RingValues& w, const analysis::RingValues& l,
                      const analysis::RingValues& u, const std::string& name, std::size_t c,
                      double dx) {
      render::Series& sr = ax.plot({1 + dx, 2 + dx, 3 + dx},
                                   {w.mean_force_dyn, l.mean_force_dyn, u.mean_force_dyn}, name);
      sr.y_err = {w.mean_force_stderr_dyn, l.mean_force_stderr_dyn, u.mean_force_stderr_dyn};
      sr.error_style = render::ErrorStyle::Bars;
      sr.line = false;
      sr.marker = c == 0 ? render::Marker::Circle : render::Marker::Square;
      sr.color = render::seriesColor(c);
    };
    series(fr.whole, fr.lower, fr.upper, "with intruder", 1, 0.06);
    series(fr.pair_whole, fr.pair_lower, fr.pair_upper, "without", 0, -0.06);
  }
  return finish(fig, 1100, 520, dir, out);
}

// The window of a stress panel: 16 cm around the intruder, floor upwards.
render::Bounds aroundIntruder(const render::CircleCm& c, double width_cm) {
  return {std::max(0.0, c.x_cm - 16.0), std::min(width_cm, c.x_cm + 16.0), 0.0, c.y_cm + 16.0};
}

DrawnFigure stressField(const Study& s, const std::string& dir) {
  DrawnFigure out{"stress_field.png",
                  "Stress around the intruder: pressure and principal stresses at the strobe "
                  "phase, averaged over the window, without (left) and with (right) the intruder, "
                  "f = 2.6 and 2.8 Hz",
                  false,
                  {}};
  const double fs[] = {2.6, 2.8};
  const RunResult* runs[2][2] = {};
  render::CircleCm centre[2];
  for (int row = 0; row < 2; ++row) {
    for (int col = 0; col < 2; ++col) {
      const RunResult* r = s.first(windowRecipe(fs[row], col == 1));
      if (r == nullptr || !r->results.has_fields || !r->results.fields.has_contacts) {
        out.why_not = "no fields with contacts for " + windowRecipe(fs[row], col == 1);
        return out;
      }
      runs[row][col] = r;
    }
    const auto c = intruderDuringWindow(runs[row][1]->results);
    if (!c) {
      out.why_not = "no intruder track in " + windowRecipe(fs[row], true);
      return out;
    }
    centre[row] = *c;
  }
  // One colour scale and one cross scale for the four panels: the cells in
  // their windows, outside the intruder.
  double hi = 0.0;
  std::vector<double> sigma1;
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 2; ++col) {
      const analysis::ContinuumFields& f = runs[row][col]->results.fields;
      const render::Bounds b = aroundIntruder(centre[row], f.x_cm.back() + 0.5 * f.cell_cm);
      for (std::size_t j = 0; j < f.ny(); ++j)
        for (std::size_t i = 0; i < f.nx(); ++i) {
          const double x = f.x_cm[i], y = f.y_cm[j];
          if (x < b.x0 || x > b.x1 || y > b.y1 ||
              std::hypot(x - centre[row].x_cm, y - centre[row].y_cm) < centre[row].radius_cm)
            continue;
          const std::size_t c = f.index(i, j);
          hi = std::max(hi, f.pressure_dyn_per_cm[c]);
          sigma1.push_back(std::fabs(f.principal_stress_dyn_per_cm[2 * c]));
        }
    }
  std::sort(sigma1.begin(), sigma1.end());
  const double cross_scale =
      sigma1.empty() ? 0.0 : sigma1[static_cast<std::size_t>(0.95 * double(sigma1.size() - 1))];
  if (!(hi > 0.0) || !(cross_scale > 0.0)) {
    out.why_not = "no stress around the intruder";
    return out;
  }
  Figure fig(2, 2);
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 2; ++col) {
      const RunResult* r = runs[row][col];
      const analysis::ContinuumFields& f = r->results.fields;
      Axes& ax = fig.panel(row, col);
      ax.title = "f = " + fixed(fs[row], 1) + " Hz, " + (col == 0 ? "no intruder" : "R_1 = 4 cm");
      ax.x.label = row == 1 ? "x (cm)" : "";
      ax.y.label = col == 0 ? "y (cm)" : "";
      render::ScalarFieldOptions o;
      o.label = "pressure (dyn cm^{-1})";
      o.vmin = 0.0;
      o.vmax = hi;
      o.crosses = render::PrincipalCrosses{f.principal_stress_dyn_per_cm, f.principal_angle_rad, 2,
                                           cross_scale};
      if (col == 1) o.intruder = centre[row];
      render::addScalarField(ax, {f.x_cm, f.y_cm, f.cell_cm, f.pressure_dyn_per_cm, {}}, o);
      if (col == 0) {
        // Where the intruder sits in the other run: the same ring's place.
        const render::CircleCm c = centre[row];
        ax.addLayer([c](render::Canvas& canvas, const render::WorldToPixel& map) {
          const double rad = c.radius_cm * map.pixelsPerUnitX();
          const render::Point p = map({c.x_cm, c.y_cm});
          std::vector<render::Point> ring;
          for (int k = 0; k <= 96; ++k)
            ring.push_back({p.x + rad * std::cos(2 * M_PI * k / 96.0),
                            p.y + rad * std::sin(2 * M_PI * k / 96.0)});
          canvas.polyline(ring, {render::colors::kWhite, 1.5, render::Dash::dashed(1.5),
                                 render::LineCap::Butt});
        });
      }
      const render::Bounds b = aroundIntruder(centre[row], f.x_cm.back() + 0.5 * f.cell_cm);
      ax.x.min = b.x0;
      ax.x.max = b.x1;
      ax.y.min = b.y0;
      ax.y.max = b.y1;
    }
  fig.title = "Pressure and principal stresses around the intruder at the strobe phase, " +
              std::to_string(runs[0][0]->results.fields.frame.size()) +
              " strobe frames of one run each (seed " + std::to_string(runs[0][0]->seed) +
              "; white dashes: the intruder's place in the run with it)";
  return finish(fig, 1100, 820, dir, out, runs[1][1]->trajectory);
}

DrawnFigure waitingTimes(const Study& s, const std::string& dir) {
  DrawnFigure out{"waiting_time.png",
                  "Waiting time of the intruder at f = 3.2 Hz against its radius (open squares: "
                  "did not rise within the run)",
                  false,
                  {}};
  std::vector<double> r_rose, w_rose, r_not, w_not;
  for (const char* R : {"2.0", "2.5", "3.0", "3.5", "4.0"})
    for (const RunResult* r : s.all(std::string("rise_r") + R)) {
      if (!r->results.has_intruder) continue;
      const auto& in = r->results.intruder;
      const double run = in.time_s.empty() ? 0.0 : in.time_s.back() - in.time_s.front();
      (in.rose ? r_rose : r_not).push_back(r->intruder_radius_cm);
      (in.rose ? w_rose : w_not).push_back(in.rose ? in.waiting_time_s : run);
    }
  if (r_rose.empty() && r_not.empty()) {
    out.why_not = "missing rise runs";
    return out;
  }
  Figure fig = singlePanel();
  Axes& ax = fig.panel(0, 0);
  ax.x.label = "R_1 (cm)";
  ax.y.label = "waiting time (s)";
  ax.x.min = 1.5;
  ax.x.max = 4.5;
  ax.y.min = 0.0;
  if (!r_rose.empty()) {
    render::Series& a = ax.plot(r_rose, w_rose, "rose");
    a.line = false;
    a.marker = render::Marker::Circle;
  }
  if (!r_not.empty()) {
    render::Series& b = ax.plot(r_not, w_not, "not yet risen (run length)");
    b.line = false;
    b.marker = render::Marker::Square;
    b.color = render::seriesColor(3);
  }
  // With several seeds per radius: the Kaplan-Meier median and its 95 %
  // interval (an end beyond every run drawn to the longest run).
  std::vector<double> km_r, km_median, km_up, km_down;
  for (const char* R : {"2.0", "2.5", "3.0", "3.5", "4.0"}) {
    const RiseEnsemble e = risesOf(s, std::string("rise_r") + R);
    if (e.n() < 2 || !e.km.reached) continue;
    km_r.push_back(std::stod(R) + 0.08);
    km_median.push_back(e.km.median);
    km_up.push_back((std::isinf(e.km.ci_high) ? e.longest_s : e.km.ci_high) - e.km.median);
    km_down.push_back(e.km.median - e.km.ci_low);
  }
  if (!km_r.empty()) {
    out.title += "; bars: Kaplan–Meier median with its 95 % interval";
    render::Series& m = ax.plot(km_r, km_median, "Kaplan–Meier median");
    m.line = false;
    m.marker = render::Marker::Diamond;
    m.marker_size_px = 8.0;
    m.y_err = km_up;
    m.y_err_low = km_down;
    m.error_style = render::ErrorStyle::Bars;
    m.color = render::seriesColor(1);
  }
  return finish(fig, 800, 560, dir, out);
}

DrawnFigure ramp(const Study& s, const std::string& dir) {
  DrawnFigure out{"ramp.png",
                  "Frequency ramp: flux through the plane at half the surface height per period, "
                  "against f, rising and falling",
                  false,
                  {}};
  const RunResult* r = s.first("ramp_none");
  if (r == nullptr || !r->results.has_ramp) {
    out.why_not = "missing ramp run";
    return out;
  }
  const auto& rp = r->results.ramp;
  std::vector<double> fu, qu, fd, qd;
  for (std::size_t k = 0; k < rp.frequency_hz.size(); ++k) {
    if (rp.branch[k] > 0) fu.push_back(rp.frequency_hz[k]), qu.push_back(rp.flux_particles[k]);
    if (rp.branch[k] < 0) fd.push_back(rp.frequency_hz[k]), qd.push_back(rp.flux_particles[k]);
  }
  Figure fig = singlePanel();
  Axes& ax = fig.panel(0, 0);
  ax.x.label = "f (Hz)";
  ax.y.label = "flux through the plane (particles/period)";
  if (!fu.empty()) ax.plot(fu, qu, "rising f").line_width_px = 1.0;
  if (!fd.empty()) ax.plot(fd, qd, "falling f").line_width_px = 1.0;
  if (rp.rising.found)
    ax.ref_lines.push_back(
        {false,
         rp.rising.frequency_hz,
         {render::seriesColor(0), 1.5, render::Dash::dashed(1.5), render::LineCap::Butt}});
  if (rp.falling.found)
    ax.ref_lines.push_back(
        {false,
         rp.falling.frequency_hz,
         {render::seriesColor(1), 1.5, render::Dash::dotted(1.5), render::LineCap::Butt}});
  return finish(fig, 900, 560, dir, out, r->trajectory);
}

// The first frame of a trajectory in the box frame, owning its arrays.
struct Snapshot {
  std::vector<double> x, y, r, speed;
  std::vector<std::int32_t> species;
  render::SnapshotData data() const { return {x, y, r, species, speed}; }
};

std::optional<Snapshot> loadSnapshot(const std::string& path, bool last) {
  if (path.empty() || !std::filesystem::exists(path)) return std::nullopt;
  const traj::Reader reader(path);
  if (reader.frameCount() == 0) return std::nullopt;
  const std::size_t frame = last ? reader.frameCount() - 1 : 0;
  traj::BoxFrame at = traj::boxFrame(reader, frame);
  Snapshot s;
  s.x = std::move(at.x_cm);
  s.y = std::move(at.y_cm);
  s.r = reader.radius_cm();
  s.species = reader.species();
  s.speed.assign(s.r.size(), 0.0);
  return s;
}

DrawnFigure packings(const Study& s, const std::string& dir) {
  DrawnFigure out{
      "packings.png",
      "Settled packings: (a) small grains only, (b) R_1 = 4 cm, (c) R_1 = 4 cm one row lower",
      false,
      {}};
  const char* recipes[] = {"window_f2.8_none", "window_f2.8_r4.0", "onset_r4.0_low"};
  std::vector<Snapshot> snaps;
  for (const char* recipe : recipes) {
    const RunResult* r = s.first(recipe);
    auto snap = r ? loadSnapshot(r->packing, true) : std::nullopt;
    if (!snap) {
      out.why_not = std::string("no packing trajectory for ") + recipe;
      return out;
    }
    snaps.push_back(std::move(*snap));
  }
  render::Canvas canvas(1500, 620);
  const double w = canvas.width() / 3.0;
  const char* titles[] = {"(a) no intruder", "(b) R_1 = 4 cm", "(c) R_1 = 4 cm, one row lower"};
  for (std::size_t k = 0; k < snaps.size(); ++k)
    render::drawSnapshot(canvas, {w * double(k), 0.0, w, double(canvas.height())}, snaps[k].data(),
                         {}, titles[k]);
  save(canvas, dir + "/" + out.file, out.title, "");
  out.drawn = true;
  return out;
}

DrawnFigure widthScan(const Study& s, const std::string& dir) {
  DrawnFigure out{
      "width_scan.png",
      "Box-width scan: height of the R_1 = 4 cm intruder at f = 3.2 Hz for W = 40, 60, 80 cm",
      false,
      {}};
  Figure fig = singlePanel();
  Axes& ax = fig.panel(0, 0);
  ax.x.label = "t (s)";
  ax.y.label = "height of the intruder (cm)";
  const std::pair<const char*, const char*> cases[] = {
      {"scan_w40", "W = 40 cm"}, {"rise_r4.0", "W = 60 cm"}, {"scan_w80", "W = 80 cm"}};
  std::size_t c = 0, drawn = 0;
  for (const auto& [recipe, name] : cases) {
    if (const RunResult* r = s.first(recipe); r != nullptr && r->results.has_intruder) {
      addHeight(ax, *r, name, c);
      ++drawn;
    }
    ++c;
  }
  if (drawn == 0) {
    out.why_not = "missing scan runs";
    return out;
  }
  return finish(fig, 900, 560, dir, out);
}

DrawnFigure intruderPaths(const Study& s, const std::string& dir) {
  DrawnFigure out{"intruder_paths.png",
                  "Paths of the intruders at f = 3.2 Hz in the box (x against height)",
                  false,
                  {}};
  Figure fig = singlePanel();
  Axes& ax = fig.panel(0, 0);
  ax.x.label = "x (cm)";
  ax.y.label = "height (cm)";
  ax.equal_aspect = true;
  std::size_t c = 0, drawn = 0;
  for (const char* R : {"2.0", "3.0", "4.0"}) {
    if (const RunResult* r = s.first(std::string("rise_r") + R);
        r != nullptr && r->results.has_intruder) {
      render::Series& sr = ax.plot(r->results.intruder.x_cm, r->results.intruder.height_cm,
                                   std::string("R_1 = ") + R + " cm");
      sr.color = render::seriesColor(c);
      sr.line_width_px = 1.0;
      ++drawn;
    }
    ++c;
  }
  if (drawn == 0) {
    out.why_not = "missing rise runs";
    return out;
  }
  return finish(fig, 800, 800, dir, out);
}

}  // namespace

std::vector<DrawnFigure> drawFigures(const Study& study, const std::string& out_dir) {
  std::filesystem::create_directories(out_dir);
  using Draw = DrawnFigure (*)(const Study&, const std::string&);
  const Draw all[] = {fig1,         fig2, fig3,     fig4,      forceRing,    stressField,
                      waitingTimes, ramp, packings, widthScan, intruderPaths};
  std::vector<DrawnFigure> out;
  for (Draw d : all) out.push_back(d(study, out_dir));
  return out;
}

}  // namespace shakebox::figures
