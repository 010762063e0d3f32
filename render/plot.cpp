#include "render/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace shakebox::render {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kColorBarGap = 14.0;
constexpr double kColorBarWidth = 14.0;
constexpr double kLegendSample = 30.0;
constexpr float kBandAlpha = 0.22f;

std::string seriesName(const Series& s, std::size_t index) {
  return s.name.empty() ? "series #" + std::to_string(index)
                        : "series '" + s.name + "' (#" + std::to_string(index) + ")";
}

[[noreturn]] void seriesError(const Series& s, std::size_t index, const std::string& what) {
  throw std::invalid_argument(seriesName(s, index) + ": " + what);
}

void checkValues(const Series& s, std::size_t index, const std::vector<double>& v, const char* name,
                 bool nan_allowed) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isnan(v[i]) && nan_allowed) continue;
    if (!std::isfinite(v[i])) {
      std::ostringstream msg;
      msg << name << "[" << i << "] is " << v[i];
      if (std::isnan(v[i]) && !nan_allowed && name[0] != 'x') {
        msg << " (set gaps_at_nan to break the line there instead)";
      }
      seriesError(s, index, msg.str());
    }
  }
}

void checkAxis(const Axis& a, const char* name) {
  for (const auto& end : {a.min, a.max}) {
    if (end && !std::isfinite(*end)) {
      std::ostringstream msg;
      msg << name << " axis limit " << *end << " is not finite";
      throw std::invalid_argument(msg.str());
    }
  }
  if (a.min && a.max && !(*a.max > *a.min)) {
    std::ostringstream msg;
    msg << name << " axis range [" << *a.min << ", " << *a.max
        << "] is empty; the maximum must exceed the minimum";
    throw std::invalid_argument(msg.str());
  }
  if (a.max_ticks < 2) {
    throw std::invalid_argument(std::string(name) + " axis max_ticks must be at least 2");
  }
  if (!a.tick_texts.empty() && a.tick_texts.size() != a.ticks.size()) {
    throw std::invalid_argument(std::string(name) + " axis has " +
                                std::to_string(a.tick_texts.size()) + " tick labels for " +
                                std::to_string(a.ticks.size()) + " explicit ticks");
  }
  for (const double t : a.ticks) {
    if (!std::isfinite(t))
      throw std::invalid_argument(std::string(name) + " axis has a tick that is not finite");
  }
}

Color colorOf(const Series& s, std::size_t index) {
  return s.color ? *s.color : seriesColor(index);
}

Dash dashOf(const Series& s, std::size_t index) {
  if (s.dash) return *s.dash;
  switch (index % 4) {
    case 0:
      return Dash::none();
    case 1:
      return Dash::dashed(s.line_width_px);
    case 2:
      return Dash::dotted(s.line_width_px);
    default:
      return Dash::dashDot(s.line_width_px);
  }
}

// Decimals that explicit ticks need, as a TickSet for formatTick; `labels`
// (empty, or one per value) follow their values into ascending order.
TickSet explicitTicks(const Axis& axis) {
  std::vector<std::size_t> order(axis.ticks.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return axis.ticks[a] < axis.ticks[b]; });
  std::vector<double> values;
  TickSet t;
  for (std::size_t i : order) {
    values.push_back(axis.ticks[i]);
    if (i < axis.tick_texts.size()) t.labels.push_back(axis.tick_texts[i]);
  }
  t.values = values;
  for (int d = 0; d <= 6; ++d) {
    bool exact = true;
    for (const double v : values) {
      const double scaled = v * std::pow(10.0, d);
      exact =
          exact && std::fabs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, std::fabs(scaled));
    }
    t.exponent = -d;
    if (exact) break;
  }
  return t;
}

struct Limits {
  Bounds world;
  TickSet x_ticks;
  TickSet y_ticks;
};

void resolve(const Axis& a, double data_lo, double data_hi, double& lo, double& hi) {
  lo = a.min.value_or(data_lo);
  hi = a.max.value_or(data_hi);
  const bool autoscaled = !a.min || !a.max;
  if (autoscaled && !(hi > lo)) {
    // Constant data (or data beyond the one given limit): open up around it.
    const double pad = std::fabs(hi) > 0.0 ? 0.1 * std::fabs(hi) : 1.0;
    if (!a.min && !a.max) {
      lo = data_lo - pad;
      hi = data_hi + pad;
    } else if (a.min) {
      hi = lo + 2.0 * pad;
    } else {
      lo = hi - 2.0 * pad;
    }
  }
  if (autoscaled && a.nice_limits) {
    const auto [nlo, nhi] = niceRange(lo, hi, a.max_ticks);
    if (!a.min) lo = nlo;
    if (!a.max) hi = nhi;
  }
}

Limits computeLimits(const Axes& axes) {
  axes.validate();
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  for (const Series& s : axes.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double e = s.y_err.empty() || std::isnan(s.y_err[i]) ? 0.0 : s.y_err[i];
      const double e_low =
          s.y_err_low.empty() ? e : (std::isnan(s.y_err_low[i]) ? 0.0 : s.y_err_low[i]);
      if (std::isnan(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i] - e_low);
      y1 = std::max(y1, s.y[i] + e);
    }
  }
  for (const auto& layer : axes.layers()) {
    if (!layer.bounds) continue;
    x0 = std::min(x0, layer.bounds->x0);
    x1 = std::max(x1, layer.bounds->x1);
    y0 = std::min(y0, layer.bounds->y0);
    y1 = std::max(y1, layer.bounds->y1);
  }
  const bool have_x = x0 <= x1, have_y = y0 <= y1;
  if ((!have_x && !(axes.x.min && axes.x.max)) || (!have_y && !(axes.y.min && axes.y.max))) {
    throw std::invalid_argument("axes '" + axes.title +
                                "': nothing to draw (all series empty or NaN) and no explicit "
                                "range for both axes");
  }
  Limits l;
  resolve(axes.x, have_x ? x0 : 0.0, have_x ? x1 : 0.0, l.world.x0, l.world.x1);
  resolve(axes.y, have_y ? y0 : 0.0, have_y ? y1 : 0.0, l.world.y0, l.world.y1);
  l.x_ticks = axes.x.ticks.empty() ? niceTicks(l.world.x0, l.world.x1, axes.x.max_ticks)
                                   : explicitTicks(axes.x);
  l.y_ticks = axes.y.ticks.empty() ? niceTicks(l.world.y0, l.world.y1, axes.y.max_ticks)
                                   : explicitTicks(axes.y);
  return l;
}

double lineHeight(double size_px) {
  return 1.25 * size_px;
}

struct TickLabelSize {
  double width = 0.0;  // widest label
  double first = 0.0;  // width of the first and last label (overhang at the ends)
  double last = 0.0;
};

TickLabelSize tickLabelSize(const Canvas& canvas, const TickSet& ticks, double size_px) {
  TickLabelSize out;
  for (std::size_t i = 0; i < ticks.values.size(); ++i) {
    const double w = canvas.measureText(tickLabel(ticks, i), size_px).width_px;
    out.width = std::max(out.width, w);
    if (i == 0) out.first = w;
    out.last = w;
  }
  return out;
}

// The size at which `text` fits in `length` px: `size_px` when it fits,
// smaller down to 60 % of it (below that it is left to overhang).
double fitSize(const Canvas& canvas, const std::string& text, double size_px, double length) {
  const double w = canvas.measureText(text, size_px).width_px;
  return w <= length || w <= 0.0 ? size_px : std::max(0.6 * size_px, size_px * length / w);
}

std::string scaleLabel(int exponent) {
  return "\u00d710^{" + std::to_string(exponent) + "}";
}

double colorBarWidth(const Canvas& canvas, const ColorBar& bar, const AxesStyle& st) {
  const TickSet ticks = niceTicks(bar.scale.lo, bar.scale.hi, 6);
  const double labels = tickLabelSize(canvas, ticks, st.tick_px).width;
  return kColorBarGap + kColorBarWidth + 0.8 * st.tick_length_px + st.pad_px + labels +
         (bar.label.empty() ? 0.0 : st.pad_px + lineHeight(st.label_px));
}

Margins marginsFor(const Canvas& canvas, const Axes& axes, const Limits& l, const AxesStyle& st) {
  Margins m{st.outer_px, st.outer_px, st.outer_px, st.outer_px};
  if (!axes.title.empty()) m.top += lineHeight(st.title_px) + st.pad_px;
  if (axes.colorbar) m.right += colorBarWidth(canvas, *axes.colorbar, st);
  if (!axes.frame) return m;
  const double cap = canvas.font().capHeight(st.tick_px);
  const TickLabelSize xs = tickLabelSize(canvas, l.x_ticks, st.tick_px);
  const TickLabelSize ys = tickLabelSize(canvas, l.y_ticks, st.tick_px);
  m.left += st.tick_length_px + st.pad_px + (axes.y.tick_labels ? ys.width : 0.0);
  if (!axes.y.label.empty()) m.left += st.pad_px + lineHeight(st.label_px);
  m.bottom += st.tick_length_px + st.pad_px + (axes.x.tick_labels ? 1.3 * cap : 0.0);
  if (!axes.x.label.empty()) m.bottom += st.pad_px + lineHeight(st.label_px);
  // Tick labels centred on the end ticks overhang the frame by half their width.
  // (With a colour bar, its gap takes the overhang on the right.)
  if (axes.x.tick_labels) {
    if (!axes.colorbar) m.right = std::max(m.right, st.outer_px + 0.5 * xs.last);
    m.left = std::max(m.left, st.outer_px + 0.5 * xs.first);
  }
  m.top = std::max(m.top, st.outer_px + 0.6 * cap);  // half the top y label
  if (l.y_ticks.scale_exponent != 0) m.top += lineHeight(st.tick_px);
  return m;
}

bool inRange(double v, double lo, double hi) {
  const double slack = 1e-9 * (hi - lo);
  return v >= lo - slack && v <= hi + slack;
}

// Pixel centre nearest to v, kept within [lo + 0.5, hi - 0.5].
double snap(double v, double lo, double hi) {
  return std::clamp(std::round(v - 0.5) + 0.5, lo + 0.5, hi - 0.5);
}

void drawMarker(Canvas& c, Marker marker, Point p, double size, const Color& color) {
  const double r = 0.5 * size;
  switch (marker) {
    case Marker::None:
      return;
    case Marker::Circle:
      c.fillDisk(p, r, color);
      return;
    case Marker::Square:
      c.fillRect({p.x - 0.9 * r, p.y - 0.9 * r, 1.8 * r, 1.8 * r}, color);
      return;
    case Marker::Triangle: {
      const std::array<Point, 3> t{Point{p.x, p.y - 1.15 * r}, Point{p.x + r, p.y + 0.6 * r},
                                   Point{p.x - r, p.y + 0.6 * r}};
      c.fillConvex(t, color);
      return;
    }
    case Marker::Diamond: {
      const std::array<Point, 4> d{Point{p.x, p.y - 1.2 * r}, Point{p.x + r, p.y},
                                   Point{p.x, p.y + 1.2 * r}, Point{p.x - r, p.y}};
      c.fillConvex(d, color);
      return;
    }
  }
}

bool valid(const Series& s, std::size_t i) {
  return std::isfinite(s.y[i]) && (s.y_err.empty() || std::isfinite(s.y_err[i])) &&
         (s.y_err_low.empty() || std::isfinite(s.y_err_low[i]));
}

// The error below point i.
double errLow(const Series& s, std::size_t i) {
  return s.y_err_low.empty() ? s.y_err[i] : s.y_err_low[i];
}

void drawSeries(Canvas& c, const WorldToPixel& map, const Series& s, std::size_t index) {
  const Color color = colorOf(s, index);
  const std::size_t n = s.x.size();
  if (!s.y_err.empty() && s.error_style == ErrorStyle::Band) {
    const Color band = color.withAlpha(kBandAlpha * color.a);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      if (!valid(s, i) || !valid(s, i + 1)) continue;
      const std::array<Point, 4> q{
          map({s.x[i], s.y[i] - errLow(s, i)}), map({s.x[i + 1], s.y[i + 1] - errLow(s, i + 1)}),
          map({s.x[i + 1], s.y[i + 1] + s.y_err[i + 1]}), map({s.x[i], s.y[i] + s.y_err[i]})};
      c.fillConvex(q, band);
    }
  }
  if (!s.y_err.empty() && s.error_style == ErrorStyle::Bars) {
    const Stroke bar{color, std::max(1.0, 0.7 * s.line_width_px), Dash::none(), LineCap::Butt};
    for (std::size_t i = 0; i < n; ++i) {
      if (!valid(s, i)) continue;
      const Point lo = map({s.x[i], s.y[i] - errLow(s, i)}),
                  hi = map({s.x[i], s.y[i] + s.y_err[i]});
      c.line(lo, hi, bar);
      const double cap = 0.5 * std::max(4.0, s.marker_size_px);
      c.line({lo.x - cap, lo.y}, {lo.x + cap, lo.y}, bar);
      c.line({hi.x - cap, hi.y}, {hi.x + cap, hi.y}, bar);
    }
  }
  if (s.line) {
    const Stroke stroke{color, s.line_width_px, dashOf(s, index), LineCap::Round};
    std::vector<Point> run;
    auto flush = [&] {
      if (!run.empty()) c.polyline(run, stroke);
      run.clear();
    };
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(s.y[i])) {
        run.push_back(map({s.x[i], s.y[i]}));
      } else {
        flush();
      }
    }
    flush();
  }
  for (std::size_t i = 0; i < n && s.marker != Marker::None; ++i) {
    if (std::isfinite(s.y[i]))
      drawMarker(c, s.marker, map({s.x[i], s.y[i]}), s.marker_size_px, color);
  }
}

void drawLegend(Canvas& c, const Axes& axes, const WorldToPixel& map, const AxesStyle& st) {
  std::vector<std::size_t> entries;
  for (std::size_t i = 0; i < axes.series.size(); ++i) {
    if (!axes.series[i].name.empty()) entries.push_back(i);
  }
  if (entries.empty() || axes.legend == LegendPlace::None) return;
  double text_w = 0.0;
  for (const std::size_t i : entries) {
    text_w = std::max(text_w, c.measureText(axes.series[i].name, st.legend_px).width_px);
  }
  const double row = 1.5 * st.legend_px, pad = 0.6 * st.legend_px, gap = 0.5 * st.legend_px;
  const double w = pad + kLegendSample + gap + text_w + pad;
  const double h = pad + row * double(entries.size()) + pad - 0.3 * st.legend_px;
  const Rect data = map.pixels();
  const double inset = 8.0;
  auto boxAt = [&](LegendPlace place) {
    const bool left = place == LegendPlace::TopLeft || place == LegendPlace::BottomLeft;
    const bool top = place == LegendPlace::TopLeft || place == LegendPlace::TopRight;
    return Rect{left ? data.x + inset : data.right() - inset - w,
                top ? data.y + inset : data.bottom() - inset - h, w, h};
  };
  LegendPlace place = axes.legend;
  if (place == LegendPlace::Auto) {
    // The corner that covers the fewest data points (first of equals wins).
    std::size_t best = std::numeric_limits<std::size_t>::max();
    for (const LegendPlace candidate : {LegendPlace::TopRight, LegendPlace::TopLeft,
                                        LegendPlace::BottomRight, LegendPlace::BottomLeft}) {
      const Rect box = boxAt(candidate).inset(-4, -4, -4, -4);
      std::size_t covered = 0;
      for (const Series& s : axes.series) {
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          if (!std::isfinite(s.y[i])) continue;
          const Point a = map({s.x[i], s.y[i]});
          covered += box.contains(a) ? 1 : 0;
          if (i + 1 == s.x.size() || !std::isfinite(s.y[i + 1]) || !s.line) continue;
          // Points every 4 px along the segment, so that a line crossing the box counts.
          const Point b = map({s.x[i + 1], s.y[i + 1]});
          const int steps = std::min(256, int(std::hypot(b.x - a.x, b.y - a.y) / 4.0));
          for (int k = 1; k <= steps; ++k) {
            const double t = double(k) / (steps + 1);
            covered += box.contains({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}) ? 1 : 0;
          }
        }
      }
      if (covered < best) {
        best = covered;
        place = candidate;
      }
    }
  }
  const Rect box = boxAt(place);
  c.fillRect(box, Color{1.0f, 1.0f, 1.0f, 0.9f});
  c.strokeRect(box.inset(0.5, 0.5, 0.5, 0.5),
               {Color{0.7f, 0.7f, 0.7f, 1.0f}, 1.0, Dash::none(), LineCap::Butt});
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Series& s = axes.series[entries[k]];
    const Color color = colorOf(s, entries[k]);
    const double yc = box.y + pad + row * double(k) + 0.5 * st.legend_px;
    const double x0 = box.x + pad, x1 = x0 + kLegendSample;
    if (!s.y_err.empty() && s.error_style == ErrorStyle::Band) {
      c.fillRect({x0, yc - 0.45 * st.legend_px, kLegendSample, 0.9 * st.legend_px},
                 color.withAlpha(kBandAlpha * color.a));
    }
    if (s.line) {
      c.line({x0, yc}, {x1, yc}, {color, s.line_width_px, dashOf(s, entries[k]), LineCap::Butt});
    }
    drawMarker(c, s.marker, {0.5 * (x0 + x1), yc}, s.marker_size_px, color);
    c.text({x1 + gap, yc}, s.name, {st.legend_px, colors::kBlack, HAlign::Left, VAlign::Middle});
  }
}

void drawColorBar(Canvas& c, const ColorBar& bar, const Rect& data, const AxesStyle& st) {
  const Rect r{std::round(data.right() + kColorBarGap), data.y, kColorBarWidth, data.h};
  constexpr int kSlices = 256;
  for (int i = 0; i < kSlices; ++i) {
    // Slice i spans [i, i+1]/kSlices of the height, bottom up; edges shared, no seams.
    const double y_top = r.bottom() - r.h * double(i + 1) / kSlices;
    const double y_bottom = r.bottom() - r.h * double(i) / kSlices;
    c.fillRect({r.x, y_top, r.w, y_bottom - y_top}, (*bar.scale.map)((i + 0.5) / kSlices));
  }
  c.strokeRect(r.inset(0.5, 0.5, 0.5, 0.5),
               {colors::kBlack, st.frame_px, Dash::none(), LineCap::Butt});
  const TickSet ticks = niceTicks(bar.scale.lo, bar.scale.hi, 6);
  const double tick = 0.8 * st.tick_length_px;
  double labels_right = r.right() + tick + st.pad_px;
  for (const double v : ticks.values) {
    const double y = snap(r.bottom() - (v - bar.scale.lo) / (bar.scale.hi - bar.scale.lo) * r.h,
                          r.y, r.bottom());
    c.line({r.right(), y}, {r.right() + tick, y},
           {colors::kBlack, st.frame_px, Dash::none(), LineCap::Butt});
    const Rect t = c.text({r.right() + tick + st.pad_px, y}, formatTick(v, ticks),
                          {st.tick_px, colors::kBlack, HAlign::Left, VAlign::Middle});
    labels_right = std::max(labels_right, t.right());
  }
  if (!bar.label.empty()) {
    c.text({labels_right + st.pad_px, r.y + 0.5 * r.h}, bar.label,
           {fitSize(c, bar.label, st.label_px, r.h), colors::kBlack, HAlign::Center, VAlign::Top,
            90.0});
  }
}

void drawFrameAndTicks(Canvas& c, const Axes& axes, const WorldToPixel& map, const Limits& l,
                       const AxesStyle& st) {
  const Rect d = map.pixels();
  const Stroke line{colors::kBlack, st.frame_px, Dash::none(), LineCap::Butt};
  c.strokeRect(d.inset(0.5 * st.frame_px, 0.5 * st.frame_px, 0.5 * st.frame_px, 0.5 * st.frame_px),
               {colors::kBlack, st.frame_px, Dash::none(), LineCap::Butt});
  const double tl = st.tick_length_px;
  double x_labels_bottom = d.bottom() + tl + st.pad_px;
  for (std::size_t i = 0; i < l.x_ticks.values.size(); ++i) {
    const double v = l.x_ticks.values[i];
    if (!inRange(v, l.world.x0, l.world.x1)) continue;
    const double x = snap(map.px(v), d.x, d.right());
    c.line({x, d.bottom()}, {x, d.bottom() + tl}, line);
    if (axes.x.tick_labels) {
      const Rect t = c.text({x, d.bottom() + tl + st.pad_px}, tickLabel(l.x_ticks, i),
                            {st.tick_px, colors::kBlack, HAlign::Center, VAlign::Top});
      x_labels_bottom = std::max(x_labels_bottom, t.bottom());
    }
  }
  const double cap = c.font().capHeight(st.tick_px);
  x_labels_bottom = std::max(x_labels_bottom, d.bottom() + tl + st.pad_px + 1.3 * cap);
  double y_labels_left = d.x - tl - st.pad_px;
  const double y_label_w = tickLabelSize(c, l.y_ticks, st.tick_px).width;
  for (std::size_t i = 0; i < l.y_ticks.values.size(); ++i) {
    const double v = l.y_ticks.values[i];
    if (!inRange(v, l.world.y0, l.world.y1)) continue;
    const double y = snap(map.py(v), d.y, d.bottom());
    c.line({d.x - tl, y}, {d.x, y}, line);
    if (axes.y.tick_labels) {
      c.text({d.x - tl - st.pad_px, y}, tickLabel(l.y_ticks, i),
             {st.tick_px, colors::kBlack, HAlign::Right, VAlign::Middle});
    }
  }
  if (axes.y.tick_labels) y_labels_left -= y_label_w;
  if (l.x_ticks.scale_exponent != 0) {
    c.text({d.right(), x_labels_bottom + st.pad_px}, scaleLabel(l.x_ticks.scale_exponent),
           {st.tick_px, colors::kBlack, HAlign::Right, VAlign::Top});
  }
  if (l.y_ticks.scale_exponent != 0) {
    c.text({d.x, d.y - st.pad_px}, scaleLabel(l.y_ticks.scale_exponent),
           {st.tick_px, colors::kBlack, HAlign::Left, VAlign::Bottom});
  }
  if (!axes.x.label.empty()) {
    c.text(
        {d.x + 0.5 * d.w, x_labels_bottom + st.pad_px}, axes.x.label,
        {fitSize(c, axes.x.label, st.label_px, d.w), colors::kBlack, HAlign::Center, VAlign::Top});
  }
  if (!axes.y.label.empty()) {
    // Rotated a quarter turn: the text's top faces left, its baseline right.
    // A label longer than the frame is high shrinks to fit beside it.
    const double size = fitSize(c, axes.y.label, st.label_px, d.h);
    const double x = y_labels_left - st.pad_px - lineHeight(st.label_px) + 0.15 * st.label_px +
                     (lineHeight(st.label_px) - lineHeight(size));
    c.text({x, d.y + 0.5 * d.h}, axes.y.label,
           {size, colors::kBlack, HAlign::Center, VAlign::Top, 90.0});
  }
}

}  // namespace

Series& Axes::plot(std::vector<double> xs, std::vector<double> ys, std::string name) {
  Series s;
  s.x = std::move(xs);
  s.y = std::move(ys);
  s.name = std::move(name);
  series.push_back(std::move(s));
  return series.back();
}

void Axes::addLayer(Layer layer, std::optional<Bounds> bounds) {
  layers_.push_back({std::move(layer), bounds, false});
}

void Axes::addBackgroundLayer(Layer layer, std::optional<Bounds> bounds) {
  layers_.push_back({std::move(layer), bounds, true});
}

void Axes::validate() const {
  checkAxis(x, "x");
  checkAxis(y, "y");
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    if (s.x.empty()) seriesError(s, k, "is empty (no points)");
    if (s.x.size() != s.y.size()) {
      seriesError(s, k,
                  "x has " + std::to_string(s.x.size()) + " values but y has " +
                      std::to_string(s.y.size()));
    }
    if (!s.y_err.empty() && s.y_err.size() != s.y.size()) {
      seriesError(s, k,
                  "y_err has " + std::to_string(s.y_err.size()) + " values but y has " +
                      std::to_string(s.y.size()));
    }
    if (!s.y_err_low.empty() && (s.y_err.empty() || s.y_err_low.size() != s.y.size())) {
      seriesError(s, k,
                  "y_err_low has " + std::to_string(s.y_err_low.size()) + " values, y has " +
                      std::to_string(s.y.size()) + " and y_err " + std::to_string(s.y_err.size()) +
                      ": give y_err_low with y_err, one each");
    }
    if (!(s.line_width_px >= 0.0) || !(s.marker_size_px >= 0.0)) {
      seriesError(s, k, "line width and marker size must be >= 0");
    }
    checkValues(s, k, s.x, "x", false);
    checkValues(s, k, s.y, "y", s.gaps_at_nan);
    checkValues(s, k, s.y_err, "y_err", s.gaps_at_nan);
    checkValues(s, k, s.y_err_low, "y_err_low", s.gaps_at_nan);
    for (const auto* errors : {&s.y_err, &s.y_err_low})
      for (std::size_t i = 0; i < errors->size(); ++i) {
        if ((*errors)[i] < 0.0) {
          std::ostringstream msg;
          msg << (errors == &s.y_err ? "y_err[" : "y_err_low[") << i << "] is " << (*errors)[i]
              << "; errors must be >= 0";
          seriesError(s, k, msg.str());
        }
      }
  }
  if (colorbar && !(colorbar->scale.hi > colorbar->scale.lo)) {
    std::ostringstream msg;
    msg << "colour bar range [" << colorbar->scale.lo << ", " << colorbar->scale.hi << "] is empty";
    throw std::invalid_argument(msg.str());
  }
}

Bounds axesLimits(const Axes& axes) {
  return computeLimits(axes).world;
}

Margins measureMargins(const Canvas& canvas, const Axes& axes, const AxesStyle& style) {
  return marginsFor(canvas, axes, computeLimits(axes), style);
}

AxesLayout drawAxes(Canvas& canvas, const Rect& area, const Axes& axes, const AxesStyle& style,
                    const std::optional<Margins>& margins) {
  const Limits l = computeLimits(axes);
  const Margins m = margins ? *margins : marginsFor(canvas, axes, l, style);
  Rect data = area.inset(m.left, m.top, m.right, m.bottom);
  if (data.w < 4.0 || data.h < 4.0) {
    std::ostringstream msg;
    msg << "axes '" << axes.title << "': the panel of " << area.w << "x" << area.h
        << " px leaves no room for data after margins for labels; make the image larger";
    throw std::invalid_argument(msg.str());
  }
  if (axes.equal_aspect) {
    data = WorldToPixel::equalAspect(l.world.x0, l.world.x1, l.world.y0, l.world.y1, data).pixels();
    if (!axes.title.empty() || axes.frame) data.y = area.y + m.top;  // keep panels top-aligned
  }
  // Whole pixels, so that a one-pixel frame is crisp.
  const double x0 = std::round(data.x), y0 = std::round(data.y);
  data = {x0, y0, std::round(data.right()) - x0, std::round(data.bottom()) - y0};
  const WorldToPixel map(l.world.x0, l.world.x1, l.world.y0, l.world.y1, data);

  if (axes.clip) canvas.pushClip(data);
  for (const auto& layer : axes.layers()) {
    if (layer.background) layer.draw(canvas, map);
  }
  for (const RefLine& r : axes.ref_lines) {
    if (r.horizontal) {
      canvas.line({data.x, snap(map.py(r.value), data.y, data.bottom())},
                  {data.right(), snap(map.py(r.value), data.y, data.bottom())}, r.stroke);
    } else {
      canvas.line({snap(map.px(r.value), data.x, data.right()), data.y},
                  {snap(map.px(r.value), data.x, data.right()), data.bottom()}, r.stroke);
    }
  }
  for (std::size_t i = 0; i < axes.series.size(); ++i) drawSeries(canvas, map, axes.series[i], i);
  for (const auto& layer : axes.layers()) {
    if (!layer.background) layer.draw(canvas, map);
  }
  if (axes.clip) canvas.popClip();

  if (axes.frame) drawFrameAndTicks(canvas, axes, map, l, style);
  if (!axes.title.empty()) {
    canvas.text(
        {data.x + 0.5 * data.w,
         data.y - style.pad_px -
             (l.y_ticks.scale_exponent != 0 && axes.frame ? lineHeight(style.tick_px) : 0.0)},
        axes.title,
        {fitSize(canvas, axes.title, style.title_px, area.w - 2.0 * style.outer_px), colors::kBlack,
         HAlign::Center, VAlign::Bottom});
  }
  if (axes.colorbar) drawColorBar(canvas, *axes.colorbar, data, style);
  drawLegend(canvas, axes, map, style);
  return {map, l.x_ticks, l.y_ticks, m};
}

}  // namespace shakebox::render
