#pragma once
// The schematic of SPEC's fig2: how j_centre and j_walls make up Φ(D). The
// box (floor and side walls), the packing, the central band |x − W/2| < W/4
// and the two wall bands, height lines with one line D marked, the flows
// j_centre (up in the middle) and j_walls (down at the walls), the two
// convection rolls they belong to, and labels.
#include <vector>

#include "render/plot.h"

namespace shakebox::render {

struct SchematicSpec {
  double box_width_cm = 60.0;           // W
  double fill_height_cm = 55.0;         // height of the packing
  double central_half_width = 0.25;     // of W: the central band is |x − W/2| < this × W
  int height_lines = 6;                 // evenly spaced lines drawn across the packing
  double marked_height_fraction = 0.5;  // the line labelled D, as a fraction of the fill height
  double text_px = 14.0;
};

// Sets up `axes` (no frame, equal aspect, a window around the box with room
// for labels) and adds the drawing. Throws std::invalid_argument naming the
// field when a size is not positive or a fraction is outside (0, 0.5) / (0, 1).
void addFluxSchematic(Axes& axes, const SchematicSpec& spec = {});

}  // namespace shakebox::render
