#pragma once
// The contact network of one frame (force chains): a line between the
// centres of every touching pair, its width proportional to the normal
// force, over whatever the axes already hold (a faded snapshot), with a key
// giving the force of a reference width.
#include <optional>
#include <span>

#include "render/plot.h"

namespace shakebox::render {

struct ForceNetworkData {
  // One segment per contact, box frame (cm), and its normal force F_N (dyn).
  std::span<const double> x1_cm, y1_cm, x2_cm, y2_cm;
  std::span<const double> normal_dyn;
};

struct ForceNetworkOptions {
  // Width of the largest |F_N|; every line is |F_N| / max |F_N| of it. A
  // pair pulling (F_N < 0, the damping at a contact's end) is drawn as
  // pushing, thin as it is, in another colour.
  double max_width_px = 7.0;
  // Or in the world's units (cm), to scale with the particles as drawn.
  std::optional<double> max_width_cm;
  // Force of the key's line; default the largest 1-2-5 value not above the
  // largest force.
  std::optional<double> key_dyn;
  Color color = Color::rgb8(20, 20, 20);
  Color pulling_color = Color::rgb8(213, 40, 40);
  bool key = true;
  double text_scale = 1.0;  // the key's text (dpi / 100)
};

// Validates (std::invalid_argument naming the array: sizes that differ, a
// coordinate or force that is not finite, a width that is not > 0) and adds
// the lines as a layer; the axes' range is left to what is under them.
void addForceNetwork(Axes& axes, const ForceNetworkData& network,
                     const ForceNetworkOptions& options = {});

}  // namespace shakebox::render
