#include "render/schematic.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace shakebox::render {

namespace {

const Color kPacking = Color::rgb8(238, 232, 213);
const Color kCentralBand = Color::rgb8(0, 114, 178).withAlpha(0.22f);
const Color kWallBand = Color::rgb8(230, 159, 0).withAlpha(0.28f);
const Color kCentralArrow = Color::rgb8(0, 90, 150);
const Color kWallArrow = Color::rgb8(190, 110, 0);
const Color kRoll = Color::rgb8(120, 120, 120);

void requireIn(const char* name, double v, double lo, double hi, bool closed_hi) {
  const bool ok = std::isfinite(v) && v > lo && (closed_hi ? v <= hi : v < hi);
  if (!ok) {
    std::ostringstream msg;
    msg << "schematic: " << name << " = " << v << " must be in (" << lo << ", " << hi
        << (closed_hi ? "]" : ")");
    throw std::invalid_argument(msg.str());
  }
}

// A convection roll as an ellipse of arrows: counter-clockwise for the left
// roll (up on its inner side next to the centre, down at the wall).
void roll(Canvas& c, const WorldToPixel& map, double cx, double cy, double rx, double ry,
          bool counter_clockwise, double width_px) {
  constexpr int kSteps = 96;
  std::vector<Point> path;
  for (int i = 0; i <= kSteps; ++i) {
    const double t = 2.0 * M_PI * i / kSteps * (counter_clockwise ? 1.0 : -1.0);
    path.push_back(map({cx + rx * std::cos(t), cy + ry * std::sin(t)}));
  }
  c.polyline(path, {kRoll, width_px, Dash::none(), LineCap::Round});
  const double head_px = std::max(8.0, 6.0 * width_px);
  const ArrowStyle head{kRoll, width_px, head_px, 0.9 * head_px};
  for (const int quarter : {1, 3}) {  // arrowheads at the top and the bottom
    const std::size_t i = std::size_t(quarter * kSteps / 4);
    c.arrow(path[i - 2], path[i + 1], head);
  }
}

}  // namespace

void addFluxSchematic(Axes& axes, const SchematicSpec& spec) {
  requireIn("box_width_cm", spec.box_width_cm, 0.0, 1e9, true);
  requireIn("fill_height_cm", spec.fill_height_cm, 0.0, 1e9, true);
  requireIn("central_half_width", spec.central_half_width, 0.0, 0.5, false);
  requireIn("marked_height_fraction", spec.marked_height_fraction, 0.0, 1.0, false);
  requireIn("text_px", spec.text_px, 0.0, 1e3, true);
  if (spec.height_lines < 0) throw std::invalid_argument("schematic: height_lines must be >= 0");
  const double W = spec.box_width_cm, H = spec.fill_height_cm;
  const double wall_top = 1.2 * H;
  // Window: room left and right for the D mark, above for the labels.
  axes.frame = false;
  axes.equal_aspect = true;
  axes.clip = false;
  axes.x.min = -0.12 * W;
  axes.x.max = 1.12 * W;
  axes.y.min = -0.08 * H;
  axes.y.max = 1.3 * H;
  axes.addLayer([spec, W, H, wall_top](Canvas& c, const WorldToPixel& map) {
    const double a = 0.5 * W - spec.central_half_width * W;  // band edges
    const double b = 0.5 * W + spec.central_half_width * W;
    const double ppcm = map.pixelsPerUnitX();
    const double t = spec.text_px;
    auto rect = [&](double x0, double y0, double x1, double y1) {
      const Point p0 = map({x0, y1}), p1 = map({x1, y0});
      return Rect{p0.x, p0.y, p1.x - p0.x, p1.y - p0.y};
    };
    c.fillRect(rect(0, 0, W, H), kPacking);
    c.fillRect(rect(0, 0, a, H), kWallBand);
    c.fillRect(rect(b, 0, W, H), kWallBand);
    c.fillRect(rect(a, 0, b, H), kCentralBand);
    const Stroke band_edge{Color{0.35f, 0.35f, 0.35f, 1.0f}, 1.0, Dash::dashed(1.0), LineCap::Butt};
    c.line(map({a, 0}), map({a, H}), band_edge);
    c.line(map({b, 0}), map({b, H}), band_edge);
    // Height lines, thin; the marked one D heavier and labelled.
    const Stroke height_line{Color{0.5f, 0.5f, 0.5f, 1.0f}, 0.8, Dash::dotted(1.5), LineCap::Butt};
    for (int k = 1; k <= spec.height_lines; ++k) {
      const double y = H * k / (spec.height_lines + 1);
      c.line(map({0, y}), map({W, y}), height_line);
    }
    const double D = spec.marked_height_fraction * H;
    c.line(map({0, D}), map({W, D}), {colors::kBlack, 1.6, Dash::dashed(1.6), LineCap::Butt});
    // Dimension arrow for D, left of the box.
    const double xd = -0.06 * W;
    const ArrowStyle dim{colors::kBlack, 1.2, 8.0, 7.0};
    c.arrow(map({xd, 0.5 * D}), map({xd, D}), dim);
    c.arrow(map({xd, 0.5 * D}), map({xd, 0}), dim);
    c.text({map.px(xd) - 4.0, map.py(0.5 * D)}, "D",
           {t, colors::kBlack, HAlign::Right, VAlign::Middle});
    // Rolls: rising in the middle, sinking at the walls.
    const double roll_w = std::max(1.2, 0.25 * ppcm);
    roll(c, map, 0.25 * W, 0.55 * H, 0.17 * W, 0.33 * H, true, roll_w);
    roll(c, map, 0.75 * W, 0.55 * H, 0.17 * W, 0.33 * H, false, roll_w);
    // The flows through D.
    const double len = 0.22 * H;
    const ArrowStyle flow_c{kCentralArrow, std::max(3.0, 0.8 * ppcm), std::max(10.0, 3.0 * ppcm),
                            std::max(9.0, 2.6 * ppcm)};
    ArrowStyle flow_w = flow_c;
    flow_w.color = kWallArrow;
    c.arrow(map({0.5 * W, D - 0.5 * len}), map({0.5 * W, D + 0.5 * len}), flow_c);
    c.arrow(map({0.5 * a, D + 0.5 * len}), map({0.5 * a, D - 0.5 * len}), flow_w);
    c.arrow(map({0.5 * (b + W), D + 0.5 * len}), map({0.5 * (b + W), D - 0.5 * len}), flow_w);
    const TextStyle label{t, colors::kBlack, HAlign::Left, VAlign::Middle};
    c.text({map.px(0.5 * W) + 8.0, map.py(D + 0.4 * len)}, "j_{centre}", label);
    // Wall labels on the inner side of their arrows, away from the walls.
    c.text({map.px(0.5 * a) + 8.0, map.py(D - 0.4 * len)}, "j_{walls}", label);
    TextStyle right_label = label;
    right_label.halign = HAlign::Right;
    c.text({map.px(0.5 * (b + W)) - 8.0, map.py(D - 0.4 * len)}, "j_{walls}", right_label);
    // Band names above the packing.
    const TextStyle band{0.85 * t, Color{0.2f, 0.2f, 0.2f, 1.0f}, HAlign::Center, VAlign::Bottom};
    c.text({map.px(0.5 * W), map.py(H) - 4.0}, "|x \u2212 W/2| < W/4", band);
    c.text({map.px(0.5 * a), map.py(H) - 4.0}, "wall", band);
    c.text({map.px(0.5 * (b + W)), map.py(H) - 4.0}, "wall", band);
    // The box: floor and side walls.
    const std::vector<Point> box{map({0, wall_top}), map({0, 0}), map({W, 0}), map({W, wall_top})};
    c.polyline(box, {colors::kBlack, std::max(2.5, 0.5 * ppcm), Dash::none(), LineCap::Butt});
    c.text({map.px(0.5 * W), map.py(0) + 4.0}, "W",
           {t, colors::kBlack, HAlign::Center, VAlign::Top});
    c.text({map.px(0.5 * W), map.py(wall_top) - 2.0},
           "\u03a6(D) = (j_{centre} \u2212 j_{walls}) / periods",
           {t, colors::kBlack, HAlign::Center, VAlign::Bottom});
  });
}

}  // namespace shakebox::render
