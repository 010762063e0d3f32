#include "render/force_network.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/ticks.h"

namespace shakebox::render {

namespace {

[[noreturn]] void networkError(const std::string& what) {
  throw std::invalid_argument("force network: " + what);
}

struct Lines {
  std::vector<double> x1, y1, x2, y2, force;
};

}  // namespace

void addForceNetwork(Axes& axes, const ForceNetworkData& d, const ForceNetworkOptions& o) {
  const std::size_t n = d.normal_dyn.size();
  for (const auto& [size, name] : {std::pair{d.x1_cm.size(), "x1_cm"},
                                   {d.y1_cm.size(), "y1_cm"},
                                   {d.x2_cm.size(), "x2_cm"},
                                   {d.y2_cm.size(), "y2_cm"}})
    if (size != n)
      networkError(std::string(name) + " has " + std::to_string(size) +
                   " values but normal_dyn has " + std::to_string(n));
  if (!(o.max_width_px > 0.0) || !std::isfinite(o.max_width_px))
    networkError("largest width " + std::to_string(o.max_width_px) + " px must be > 0");
  if (o.max_width_cm && !(*o.max_width_cm > 0.0 && std::isfinite(*o.max_width_cm)))
    networkError("largest width " + std::to_string(*o.max_width_cm) + " cm must be > 0");
  auto lines = std::make_shared<Lines>();
  double largest = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(d.x1_cm[k]) || !std::isfinite(d.y1_cm[k]) || !std::isfinite(d.x2_cm[k]) ||
        !std::isfinite(d.y2_cm[k]) || !std::isfinite(d.normal_dyn[k]))
      networkError("contact " + std::to_string(k) +
                   " has a coordinate or force that is not finite");
    largest = std::max(largest, std::fabs(d.normal_dyn[k]));
  }
  lines->x1.assign(d.x1_cm.begin(), d.x1_cm.end());
  lines->y1.assign(d.y1_cm.begin(), d.y1_cm.end());
  lines->x2.assign(d.x2_cm.begin(), d.x2_cm.end());
  lines->y2.assign(d.y2_cm.begin(), d.y2_cm.end());
  lines->force.assign(d.normal_dyn.begin(), d.normal_dyn.end());
  if (!(largest > 0.0)) return;  // nothing pushes: nothing to draw
  if (o.key_dyn && !(*o.key_dyn > 0.0 && std::isfinite(*o.key_dyn)))
    networkError("key force " + std::to_string(*o.key_dyn) + " dyn must be > 0");
  const double key = o.key ? o.key_dyn.value_or(niceFloor(largest)) : 0.0;
  const ForceNetworkOptions opt = o;
  axes.addLayer([lines, largest, key, opt](Canvas& canvas, const WorldToPixel& map) {
    const double max_px =
        opt.max_width_cm ? *opt.max_width_cm * map.pixelsPerUnitX() : opt.max_width_px;
    const double px_per_dyn = max_px / largest;
    // Thin lines first, so that the strong chains lie on top.
    std::vector<std::size_t> order(lines->force.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return std::fabs(lines->force[a]) < std::fabs(lines->force[b]);
    });
    for (std::size_t k : order) {
      const double f = lines->force[k];
      const double width = std::fabs(f) * px_per_dyn;
      if (width < 0.05) continue;  // would not change a pixel
      canvas.line(map({lines->x1[k], lines->y1[k]}), map({lines->x2[k], lines->y2[k]}),
                  {f >= 0.0 ? opt.color : opt.pulling_color, width, Dash::none(), LineCap::Round});
    }
    if (!(key > 0.0)) return;
    const double text_px = 12.0 * opt.text_scale, pad = 6.0 * opt.text_scale;
    char label[48];
    std::snprintf(label, sizeof label, "F_{N} = %g dyn", key);
    const double length_px = 30.0 * opt.text_scale;
    const double label_w = canvas.measureText(label, text_px).width_px;
    const Rect data = map.pixels();
    const double w = pad + length_px + pad + label_w + pad, h = 2.0 * pad + 1.4 * text_px;
    const Rect box{data.right() - 4.0 - w, data.y + 4.0, w, h};
    canvas.fillRect(box, Color{1.0f, 1.0f, 1.0f, 0.92f});
    canvas.strokeRect(box.inset(0.5, 0.5, 0.5, 0.5),
                      {Color{0.6f, 0.6f, 0.6f, 1.0f}, 1.0, Dash::none(), LineCap::Butt});
    const double yc = box.y + 0.5 * h;
    canvas.line({box.x + pad, yc}, {box.x + pad + length_px, yc},
                {opt.color, key * px_per_dyn, Dash::none(), LineCap::Butt});
    canvas.text({box.x + 2.0 * pad + length_px, yc}, label,
                {text_px, colors::kBlack, HAlign::Left, VAlign::Middle});
  });
}

}  // namespace shakebox::render
