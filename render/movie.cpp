#include "render/movie.h"

#include <algorithm>
#include <memory>
#include <vector>

namespace shakebox::render {

namespace {

const Color kRing = Color::rgb8(213, 94, 0);

// A ring around each intruder, a third of its radius out.
void ringIntruders(Axes& axes, const SnapshotData& data, double scale) {
  auto centres = std::make_shared<std::vector<std::array<double, 3>>>();
  for (std::size_t i = 0; i < data.species.size(); ++i)
    if (data.species[i] == kSpeciesIntruder)
      centres->push_back({data.x_cm[i], data.y_cm[i], data.radius_cm[i]});
  if (centres->empty()) return;
  axes.addLayer([centres, scale](Canvas& canvas, const WorldToPixel& map) {
    const double ppcm = map.pixelsPerUnitX();
    for (const auto& c : *centres) {
      const double r = 1.35 * c[2] * ppcm;
      canvas.disk(map({c[0], c[1]}), r, Color{1.0f, 1.0f, 1.0f, 0.0f}, kRing,
                  std::clamp(0.08 * r, 1.5, 3.0) * scale);
    }
  });
}

}  // namespace

Canvas drawMovieFrame(int width_px, int height_px, const SnapshotData& data,
                      const MovieFrameOptions& options) {
  Axes axes;
  axes.title = options.time_stamp;
  addSnapshot(axes, data, options.snapshot);
  ringIntruders(axes, data, options.style_scale);
  CanvasOptions canvas_options;
  canvas_options.supersample = options.supersample;
  Canvas canvas(width_px, height_px, canvas_options);
  drawAxes(canvas, canvas.bounds(), axes, AxesStyle{}.scaled(options.style_scale));
  return canvas;
}

}  // namespace shakebox::render
