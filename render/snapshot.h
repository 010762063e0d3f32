#pragma once
// Particle snapshots: disks at their radii in the box, world coordinates in
// cm with the aspect preserved. Walls are grey and the intruder vermillion
// with a black edge in every colouring, so that both stay distinguishable;
// grains are coloured by species, radius or speed (viridis, with a colour bar),
// or spin (coolwarm, symmetric about 0).
#include <cstdint>
#include <limits>
#include <optional>
#include <span>

#include "render/canvas.h"
#include "render/plot.h"

namespace shakebox::render {

// Species codes as in the trajectory (traj/layout.h): 0 grain, 1 intruder, 2 wall.
inline constexpr std::int32_t kSpeciesGrain = 0;
inline constexpr std::int32_t kSpeciesIntruder = 1;
inline constexpr std::int32_t kSpeciesWall = 2;

struct SnapshotData {
  std::span<const double> x_cm;  // box frame: x from the left wall line, y from the floor
  std::span<const double> y_cm;
  std::span<const double> radius_cm;
  std::span<const std::int32_t> species;
  std::span<const double> speed_cm_per_s;    // needed only for SnapshotColor::Speed
  std::span<const double> spin_rad_per_s{};  // needed only for SnapshotColor::Spin
};

// Spin: ω, counter-clockwise positive, on a diverging map symmetric about 0.
enum class SnapshotColor { Species, Size, Speed, Spin };

struct SnapshotOptions {
  SnapshotColor color = SnapshotColor::Species;
  std::optional<double> color_min;  // colour range; default: the grains' range (speed from 0)
  std::optional<double> color_max;
  bool colorbar = true;  // for Size and Speed
  // World window in cm; default: the walls' horizontal extent, the floor to
  // above the highest grain (tall side walls are cut off).
  std::optional<Bounds> view_cm;
  float fade = 0.0f;  // toward white: 0 full colour, 0.75 a faint background
};

// Validates (throws std::invalid_argument naming the array and index: sizes
// that differ, a NaN or infinite coordinate, a radius <= 0, an unknown
// species, a missing or NaN speed or spin when colouring by it), then sets up
// `axes` (equal aspect, cm labels, the view, a colour bar) and adds the disks
// as a layer. The data are copied.
void addSnapshot(Axes& axes, const SnapshotData& data, const SnapshotOptions& options = {});

// The default view of addSnapshot, in cm.
Bounds snapshotView(const SnapshotData& data);

// Convenience: a whole image area with one snapshot panel.
AxesLayout drawSnapshot(Canvas& canvas, const Rect& area, const SnapshotData& data,
                        const SnapshotOptions& options = {}, const std::string& title = {});

}  // namespace shakebox::render
