#include "study/draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "render/figure.h"
#include "render/heatmap.h"
#include "render/plot.h"
#include "render/png_io.h"
#include "render/renderer.h"

namespace shakebox::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

render::Renderer& renderer() {
  static render::Renderer instance;
  return instance;
}

std::string sig(double v, int digits = 3) {
  if (std::isnan(v)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

// What a case shows for one quantity: a centre and its 95 % interval.
struct Point {
  double centre = kNaN, low = kNaN, high = kNaN;
  std::size_t n = 0, censored = 0;
};

Point pointOf(const QuantitySummary& q, double longest_run) {
  Point p;
  p.n = q.summary.n;
  if (q.survival) {
    p.censored = q.km.censored;
    p.n = q.km.n;
    p.centre = q.km.median;
    // An interval end beyond every run is drawn to the longest run of the
    // case (its cases may run for different times), else of the study.
    double longest_here = 0.0;
    for (double v : q.values) longest_here = std::max(longest_here, v);
    const double beyond = longest_here > 0.0 ? longest_here : longest_run;
    p.low = std::isinf(q.km.ci_low) ? beyond : q.km.ci_low;
    p.high = std::isinf(q.km.ci_high) ? beyond : q.km.ci_high;
  } else {
    p.centre = q.summary.mean;
    p.low = q.summary.ci_low;
    p.high = q.summary.ci_high;
  }
  return p;
}

double longestValue(const StudyResults& res, std::size_t q) {
  double longest = 0.0;
  for (const CaseSummary& c : res.cases)
    for (double v : c.quantities[q].values) longest = std::max(longest, v);
  return longest;
}

std::string axisLabel(const Axis& a) {
  return a.key;
}

std::string quantityLabel(const Quantity& q, bool survival) {
  const std::string name = survival ? q.name + " (Kaplan-Meier median)" : q.name;
  return q.unit == "1" ? name : name + " (" + q.unit + ")";
}

// x positions of an axis's values: the numbers, or 0, 1, ... with labels.
std::vector<double> positions(const Axis& a) {
  std::vector<double> x;
  for (std::size_t i = 0; i < a.values.size(); ++i)
    x.push_back(a.numeric() ? a.values[i].number : static_cast<double>(i));
  return x;
}

// A numeric axis keeps its numbers, padded so that the end points are not
// cut by the frame; any other lists its values at 0, 1, ...
void categorical(render::Axis& axis, const Axis& a) {
  if (a.numeric()) {
    double lo = a.values.front().number, hi = lo;
    for (const AxisValue& v : a.values) lo = std::min(lo, v.number), hi = std::max(hi, v.number);
    const double pad = hi > lo ? 0.06 * (hi - lo) : std::max(0.5, 0.1 * std::fabs(lo));
    axis.min = lo - pad;
    axis.max = hi + pad;
    return;
  }
  axis.ticks.clear();
  axis.tick_texts.clear();
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    axis.ticks.push_back(static_cast<double>(i));
    axis.tick_texts.push_back(a.values[i].label);
  }
  axis.min = -0.5;
  axis.max = static_cast<double>(a.values.size()) - 0.5;
}

// The centre line with its intervals over `cases` (indices into res.cases),
// at the x positions given; `joined` false: the points alone, for cases side
// by side that are no sequence (linked tables on a categorical axis).
void addCentre(render::Axes& ax, const std::vector<double>& x, const std::vector<Point>& points,
               const std::string& name, std::size_t color, bool joined) {
  std::vector<double> y, up, down;
  bool any = false;
  for (const Point& p : points) {
    y.push_back(p.centre);
    const bool interval = !std::isnan(p.centre) && !std::isnan(p.low) && !std::isnan(p.high);
    up.push_back(interval ? std::max(0.0, p.high - p.centre) : kNaN);
    down.push_back(interval ? std::max(0.0, p.centre - p.low) : kNaN);
    any = any || !std::isnan(p.centre);
  }
  if (!any) return;
  render::Series& s = ax.plot(x, y, name);
  s.y_err = up;
  s.y_err_low = down;
  s.error_style = render::ErrorStyle::Bars;
  s.gaps_at_nan = true;
  s.marker = render::Marker::Circle;
  s.marker_size_px = 7.0;
  s.color = render::seriesColor(color);
  s.dash = render::Dash::none();
  s.line_width_px = 1.5;
  s.line = joined;
}

// Every realisation as a faint dot; censored ones as triangles at their length.
void addDots(render::Axes& ax, const std::vector<double>& x,
             const std::vector<const QuantitySummary*>& qs, std::size_t color, bool legend) {
  std::vector<double> xr, yr, xc, yc;
  for (std::size_t i = 0; i < qs.size(); ++i)
    for (std::size_t k = 0; k < qs[i]->values.size(); ++k) {
      (qs[i]->censored[k] ? xc : xr).push_back(x[i]);
      (qs[i]->censored[k] ? yc : yr).push_back(qs[i]->values[k]);
    }
  if (!xr.empty()) {
    render::Series& s = ax.plot(xr, yr, legend ? "each seed" : "");
    s.line = false;
    s.marker = render::Marker::Circle;
    s.marker_size_px = 5.0;
    s.color = render::seriesColor(color).faded(0.5f);
  }
  if (!xc.empty()) {
    render::Series& s = ax.plot(xc, yc, legend ? "not risen (at the run's length)" : "");
    s.line = false;
    s.marker = render::Marker::Triangle;
    s.marker_size_px = 8.0;
    s.color = render::seriesColor(3).faded(0.3f);
  }
}

void save(const render::Figure& fig, int w, int h, const std::string& path,
          const std::string& title) {
  render::Canvas canvas(w, h);
  fig.draw(canvas);
  render::writePng(path, renderer().render(canvas),
                   render::figureText(title, "summary.h5", renderer().glRenderer()), 100.0);
}

std::vector<const QuantitySummary*> column(const StudyResults& res, std::size_t q,
                                           const std::vector<std::size_t>& cases) {
  std::vector<const QuantitySummary*> out;
  for (std::size_t c : cases) out.push_back(&res.cases[c].quantities[q]);
  return out;
}

// Pixels a categorical axis needs for its tick labels side by side (about
// 6 px a character and a gap); 0 for a numeric one.
int tickRowWidth(const Axis& a) {
  if (a.numeric()) return 0;
  std::size_t longest = 0;
  for (const AxisValue& v : a.values) longest = std::max(longest, v.label.size());
  return static_cast<int>(a.values.size() * (6 * longest + 24));
}

// The axes figures draw: one per dimension (a linked [[cases]] group drawn
// by its first key).
std::vector<Axis> plotAxes(const StudyPlan& sp) {
  std::vector<Axis> out;
  for (const Dimension& d : dimensions(sp.spec)) out.push_back(plotAxis(sp.spec, d));
  return out;
}

// Case index of a combination of dimension value indices.
std::size_t caseOf(const StudyPlan& sp, const std::vector<std::size_t>& point) {
  for (std::size_t c = 0; c < sp.cases.size(); ++c)
    if (sp.cases[c].point == point) return c;
  return 0;
}

void linePanel(render::Axes& ax, const StudyPlan& sp, const StudyResults& res, std::size_t q,
               const std::vector<std::size_t>& fixed, bool legend) {
  const std::vector<Axis> axes = plotAxes(sp);
  const Axis& a0 = axes[0];
  const std::vector<double> x = positions(a0);
  const double longest = longestValue(res, q);
  const bool survival = res.cases.front().quantities[q].survival;
  const std::size_t series = axes.size() > 1 ? axes[1].values.size() : 1;
  for (std::size_t s = 0; s < series; ++s) {
    std::vector<std::size_t> cases;
    for (std::size_t i = 0; i < a0.values.size(); ++i) {
      std::vector<std::size_t> value = fixed;
      value[0] = i;
      if (axes.size() > 1) value[1] = s;
      cases.push_back(caseOf(sp, value));
    }
    const auto qs = column(res, q, cases);
    std::vector<Point> points;
    for (const auto* qq : qs) points.push_back(pointOf(*qq, longest));
    addDots(ax, x, qs, s, legend && s == 0);
    const std::string name =
        axes.size() > 1 ? axes[1].key + " = " + axes[1].values[s].label
                        : (survival ? "median, 95 % interval" : "mean, 95 % bootstrap interval");
    addCentre(ax, x, points, legend ? name : "", s, a0.numeric() || !a0.linked);
  }
  ax.x.label = axisLabel(a0);
  categorical(ax.x, a0);
  if (survival) {
    ax.y.min = 0.0;
    ax.y.max = 1.08 * std::max(longest, 1e-3);
  }
  if (ax.series.empty()) {
    ax.y.min = 0.0;
    ax.y.max = 1.0;
  }
}

StudyFigure drawOneAxisOrMore(const StudyPlan& sp, const StudyResults& res, std::size_t q,
                              const std::string& dir, StudyFigure out) {
  const std::vector<Axis> axes = plotAxes(sp);
  // Panels: every combination of the third and later axes.
  std::vector<std::vector<std::size_t>> panels;
  std::vector<std::size_t> value(axes.size(), 0);
  for (;;) {
    panels.push_back(value);
    std::size_t a = axes.size();
    bool done = axes.size() <= 2;
    while (!done && a > 2) {
      --a;
      if (++value[a] < axes[a].values.size()) break;
      value[a] = 0;
      if (a == 2) done = true;
    }
    if (done) break;
  }
  const int n = static_cast<int>(panels.size());
  const int cols = n == 1 ? 1 : static_cast<int>(std::ceil(std::sqrt(double(n))));
  const int rows = (n + cols - 1) / cols;
  render::Figure fig(rows, cols);
  fig.panel_letters = n > 1;
  const bool survival = res.cases.front().quantities[q].survival;
  for (int p = 0; p < rows * cols; ++p) {
    render::Axes& ax = fig.panel(p / cols, p % cols);
    if (p >= n) {
      ax.frame = false;
      ax.x.min = ax.y.min = 0.0;
      ax.x.max = ax.y.max = 1.0;
      continue;
    }
    linePanel(ax, sp, res, q, panels[static_cast<std::size_t>(p)], p == 0);
    ax.y.label = p % cols == 0 ? quantityLabel(res.quantities[q], survival) : "";
    std::string title;
    for (std::size_t a = 2; a < axes.size(); ++a)
      title += (title.empty() ? "" : ", ") + axes[a].key + " = " +
               axes[a].values[panels[static_cast<std::size_t>(p)][a]].label;
    ax.title = title;
  }
  fig.title = out.title;
  save(fig, std::max(420 + 380 * cols, 160 + cols * tickRowWidth(axes[0])), 120 + 380 * rows,
       dir + "/" + out.file, out.title);
  out.drawn = true;
  return out;
}

StudyFigure drawHeatMap(const StudyPlan& sp, const StudyResults& res, std::size_t q,
                        const std::string& dir, StudyFigure out) {
  const std::vector<Axis> axes = plotAxes(sp);
  const Axis& ax0 = axes[0];
  const Axis& ax1 = axes[1];
  render::HeatMapData d;
  d.nx = ax0.values.size();
  d.ny = ax1.values.size();
  const double longest = longestValue(res, q);
  for (std::size_t j = 0; j < d.ny; ++j)
    for (std::size_t i = 0; i < d.nx; ++i) {
      const QuantitySummary& qs = res.cases[caseOf(sp, {i, j})].quantities[q];
      const Point p = pointOf(qs, longest);
      d.values.push_back(p.centre);
      std::string text;
      if (qs.survival) {
        text = p.n == 0        ? "n = 0"
               : qs.km.reached ? sig(p.centre) + " s"
                               : "> " + sig(longest) + " s";
        if (p.n > 0)
          text += "\n" + std::to_string(p.censored) + "/" + std::to_string(p.n) + " not risen";
        d.marked.push_back(p.censored > 0);
      } else {
        text = p.n == 0 ? "n = 0"
                        : sig(p.centre) + (std::isnan(qs.summary.sem)
                                               ? std::string("\nn = 1")
                                               : "\n\u00b1 " + sig(qs.summary.sem, 2));
        d.marked.push_back(0);
      }
      d.texts.push_back(text);
    }
  for (const auto& v : ax0.values) d.x_labels.push_back(v.label);
  for (const auto& v : ax1.values) d.y_labels.push_back(v.label);
  render::Figure fig(1, 1);
  fig.panel_letters = false;
  render::Axes& ax = fig.panel(0, 0);
  ax.x.label = axisLabel(ax0);
  ax.y.label = axisLabel(ax1);
  render::HeatMapOptions o;
  o.colorbar_label = quantityLabel(res.quantities[q], res.cases.front().quantities[q].survival);
  render::addHeatMap(ax, d, o);
  fig.title = out.title;
  const int w = std::clamp(static_cast<int>(260 + 110 * d.nx), 560, 1600);
  const int h = std::clamp(static_cast<int>(200 + 80 * d.ny), 420, 1400);
  save(fig, w, h, dir + "/" + out.file, out.title);
  out.drawn = true;
  return out;
}

// No axes: every realisation and the ensemble's centre at one place.
StudyFigure drawEnsemble(const StudyPlan& sp, const StudyResults& res, std::size_t q,
                         const std::string& dir, StudyFigure out) {
  render::Figure fig(1, 1);
  fig.panel_letters = false;
  render::Axes& ax = fig.panel(0, 0);
  const auto qs = column(res, q, {0});
  addDots(ax, {0.0}, qs, 0, true);
  addCentre(ax, {0.0}, {pointOf(*qs[0], longestValue(res, q))},
            qs[0]->survival ? "median, 95 % interval" : "mean, 95 % bootstrap interval", 0, true);
  ax.x.ticks = {0.0};
  ax.x.tick_texts = {sp.cases[0].name};
  ax.x.min = -1.0;
  ax.x.max = 1.0;
  ax.y.label = quantityLabel(res.quantities[q], qs[0]->survival);
  if (ax.series.empty()) {
    ax.y.min = 0.0;
    ax.y.max = 1.0;
  }
  fig.title = out.title;
  save(fig, 600, 520, dir + "/" + out.file, out.title);
  out.drawn = true;
  return out;
}

}  // namespace

std::vector<StudyFigure> drawStudy(const StudyPlan& sp, const StudyResults& res,
                                   const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::vector<StudyFigure> out;
  const std::size_t axes = dimensions(sp.spec).size();
  for (std::size_t q = 0; q < res.quantities.size(); ++q) {
    const Quantity& quantity = res.quantities[q];
    const bool survival = res.cases.front().quantities[q].survival;
    StudyFigure f;
    f.file = quantity.name + ".png";
    const std::string seeds =
        std::to_string(sp.spec.seeds.size()) + " seed" + (sp.spec.seeds.size() == 1 ? "" : "s");
    f.title = sp.spec.name + ": " + quantity.name +
              (survival ? ", Kaplan-Meier median over " + seeds : ", mean over " + seeds) +
              " with 95 % interval";
    bool any = false;
    for (const CaseSummary& c : res.cases) any = any || c.quantities[q].summary.n > 0;
    if (!any) {
      f.why_not = "no run gave a value";
      out.push_back(f);
      continue;
    }
    try {
      out.push_back(axes == 0   ? drawEnsemble(sp, res, q, dir, f)
                    : axes == 2 ? drawHeatMap(sp, res, q, dir, f)
                                : drawOneAxisOrMore(sp, res, q, dir, f));
    } catch (const std::exception& e) {
      f.why_not = e.what();
      out.push_back(f);
    }
  }
  return out;
}

}  // namespace shakebox::study
