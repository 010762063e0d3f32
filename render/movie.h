#pragma once
// One frame of a trajectory movie: the snapshot of render/snapshot.h in the
// box frame, a time stamp as its title, the colour bar of the colouring, and
// the intruder ringed so that the eye finds it in every frame. The view and
// the colour range are fixed by the caller for the whole movie, so that
// frames do not jump or change their scale.
#include <string>

#include "render/canvas.h"
#include "render/snapshot.h"

namespace shakebox::render {

struct MovieFrameOptions {
  SnapshotOptions snapshot;  // colouring, its range, the view (all fixed for the movie)
  std::string time_stamp;    // e.g. "t = 12.34 s   f = 3.00 Hz"
  double style_scale = 1.0;  // text and line sizes (1: AxesStyle's base sizes)
  // Samples per pixel side (CanvasOptions). The disks' edges are smoothed by
  // the shader anyway; 2 instead of the figures' 4 draws a frame in about a
  // third of the time, and H.264 and GIF blur more than the difference.
  int supersample = 2;
};

// Draws the frame onto a new canvas of the given size.
Canvas drawMovieFrame(int width_px, int height_px, const SnapshotData& data,
                      const MovieFrameOptions& options);

}  // namespace shakebox::render
