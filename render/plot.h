#pragma once
// Line plots: axes with ticks at round numbers, labels with units, a title, a
// legend, several series with distinct colours and dash patterns, error bars
// or bands, reference lines, an optional colour bar, and layers that draw
// anything else in world coordinates (snapshots, vector fields, schematics).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/colormap.h"
#include "render/geometry.h"
#include "render/ticks.h"

namespace shakebox::render {

enum class Marker { None, Circle, Square, Triangle, Diamond };
enum class ErrorStyle { Bars, Band };

struct Series {
  std::string name;  // legend entry; empty: not in the legend
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> y_err;  // empty, or one symmetric error (>= 0) per point
  // Empty, or the error below each point (>= 0), y_err then being the error
  // above: an asymmetric interval such as a bootstrap's.
  std::vector<double> y_err_low;
  ErrorStyle error_style = ErrorStyle::Band;
  std::optional<Color> color;  // default: seriesColor(index of the series)
  std::optional<Dash> dash;    // default by index: solid, dashed, dotted, dash-dot
  double line_width_px = 1.8;
  bool line = true;
  Marker marker = Marker::None;
  double marker_size_px = 6.0;
  // A NaN y (or y_err) is an error by default; with gaps_at_nan the line breaks there.
  bool gaps_at_nan = false;
};

struct Axis {
  std::string label;          // with its unit, e.g. "D (cm)"
  std::optional<double> min;  // explicit limits; otherwise from the data
  std::optional<double> max;
  bool nice_limits = true;    // autoscaled limits widen to the nearest ticks
  std::vector<double> ticks;  // explicit ticks; otherwise niceTicks
  // With explicit ticks: one text per tick shown instead of its number (a
  // categorical axis: the values of a study's axis at 0, 1, 2, ...).
  std::vector<std::string> tick_texts;
  int max_ticks = 7;
  bool tick_labels = true;
};

struct RefLine {
  bool horizontal = true;  // y = value; false: x = value
  double value = 0.0;
  Stroke stroke{Color{0.45f, 0.45f, 0.45f, 1.0f}, 1.0, Dash::none(), LineCap::Butt};
};

enum class LegendPlace { Auto, TopLeft, TopRight, BottomLeft, BottomRight, None };

struct ColorBar {
  ColorScale scale;
  std::string label;
};

// World-space extent a layer needs to be visible, for autoscaling.
struct Bounds {
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
};

// Draws in world coordinates, clipped to the data rectangle (the map's pixels()).
using Layer = std::function<void(Canvas&, const WorldToPixel&)>;

struct AxesStyle {
  double label_px = 14.0;  // axis labels
  double tick_px = 12.0;   // tick labels
  double title_px = 15.0;
  double legend_px = 12.0;
  double tick_length_px = 5.0;
  double frame_px = 1.0;
  double pad_px = 5.0;    // between tick, tick label, axis label
  double outer_px = 6.0;  // around the whole panel

  // Every size times `factor` (e.g. dpi / 100 for text sizes given in points at 100 dpi).
  AxesStyle scaled(double factor) const {
    return {label_px * factor,       tick_px * factor,  title_px * factor, legend_px * factor,
            tick_length_px * factor, frame_px * factor, pad_px * factor,   outer_px * factor};
  }
};

struct Margins {
  double left = 0.0, top = 0.0, right = 0.0, bottom = 0.0;
};

class Axes {
 public:
  Axis x;
  Axis y;
  std::string title;
  LegendPlace legend = LegendPlace::Auto;
  bool equal_aspect = false;  // one world unit has the same length on both axes
  bool frame = true;          // false: no frame, ticks or axis labels (a schematic)
  bool clip = true;           // clip series and layers to the data rectangle
  std::vector<Series> series;
  std::vector<RefLine> ref_lines;
  std::optional<ColorBar> colorbar;

  // Adds a series and returns it for further settings.
  Series& plot(std::vector<double> xs, std::vector<double> ys, std::string name = {});
  // `bounds` take part in autoscaling; layers draw after the series, in order.
  void addLayer(Layer layer, std::optional<Bounds> bounds = std::nullopt);
  // Layers drawn before the series (backgrounds).
  void addBackgroundLayer(Layer layer, std::optional<Bounds> bounds = std::nullopt);

  // Throws std::invalid_argument naming the series or axis: an empty series,
  // x and y of different lengths, a NaN or infinite value (see gaps_at_nan), a
  // negative error, an explicit range that is empty, or nothing to draw and
  // no range given.
  void validate() const;

  struct LayerEntry {
    Layer draw;
    std::optional<Bounds> bounds;
    bool background = false;
  };
  const std::vector<LayerEntry>& layers() const { return layers_; }

 private:
  std::vector<LayerEntry> layers_;
};

// What drawAxes decided: the world window and where it landed on the image.
struct AxesLayout {
  WorldToPixel map;
  TickSet x_ticks;
  TickSet y_ticks;
  Margins margins;
};

// The margins the axes need around their data rectangle inside `area`.
Margins measureMargins(const Canvas& canvas, const Axes& axes, const AxesStyle& style = {});

// Draws the axes into `area`. With `margins` given (a Figure aligning panels),
// uses those instead of measuring. Returns the layout used.
AxesLayout drawAxes(Canvas& canvas, const Rect& area, const Axes& axes, const AxesStyle& style = {},
                    const std::optional<Margins>& margins = {});

// The world window drawAxes would choose (after autoscaling and validation).
Bounds axesLimits(const Axes& axes);

}  // namespace shakebox::render
