#pragma once
// The order in which the engine keeps particles in memory. Shaking mixes a
// bed within a minute of simulated time; particles kept in their first
// order then meet neighbours anywhere in memory, and a wide box of 10^6
// grains ran 4x slower than the same box freshly numbered. So the engine
// sorts its particles along the box every kResortEveryStep steps.
//
// The order: strips `strip_cm` wide across the longer side of the cloud
// (columns for a wide box, rows for a tall one), strip by strip, and along
// each strip by the other coordinate. Touching neighbours are then at most
// about one strip's worth of particles apart in memory, whatever the width.
// The order depends on the positions only (ties broken by the current
// index), so it is the same on any thread count and for any skin.
//
// With periodic sides the first and the last column touch across the seam.
// Taken in order they would lie a whole box apart in memory, and every
// step in flight would wait for the whole step before it (the pairs of the
// first block would reach the last); so the columns are folded: 0, n−1, 1,
// n−2, 2, ..., each column between two neighbours of its own, none more
// than two columns away from one it touches.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace shakebox {

// Fixed, so that trajectories do not depend on anything else: each re-sort
// changes the order of the force sums. About 0.2 s of simulated time at the
// paper's Δt, long before grains travel a strip width relative to each other.
inline constexpr std::int64_t kResortEveryStep = 4096;

class SpatialOrder {
 public:
  // order[k] is the current index of the particle that goes to place k,
  // for particles [0, n). Allocates only when n grows. fold_columns: fold
  // the columns as above (where the strips are columns; x wrapped into the
  // period).
  const std::vector<std::uint32_t>& sort(const double* x_cm, const double* y_cm, std::size_t n,
                                         double strip_cm, bool fold_columns = false);

 private:
  struct Key {
    double along;
    std::uint32_t strip, index;
  };
  std::vector<Key> keys_;
  std::vector<std::uint32_t> order_;
};

// Whether order is 0, 1, ..., n − 1.
bool isIdentity(const std::vector<std::uint32_t>& order);

}  // namespace shakebox
