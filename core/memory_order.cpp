#include "core/memory_order.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace shakebox {

const std::vector<std::uint32_t>& SpatialOrder::sort(const double* x, const double* y,
                                                     std::size_t n, double strip_cm,
                                                     bool fold_columns) {
  std::vector<std::uint32_t>& order = order_;
  order.resize(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n < 2) return order;
  // A NaN or infinite state sorts nowhere sensible; the run stops on it
  // anyway (Simulation::checkState), so keep the order it has.
  bool finite = strip_cm > 0.0 && std::isfinite(strip_cm);
  double x_lo = x[0], x_hi = x[0], y_lo = y[0], y_hi = y[0];
  for (std::size_t p = 0; p < n; ++p) {
    finite = finite && std::isfinite(x[p]) && std::isfinite(y[p]);
    x_lo = std::min(x_lo, x[p]);
    x_hi = std::max(x_hi, x[p]);
    y_lo = std::min(y_lo, y[p]);
    y_hi = std::max(y_hi, y[p]);
  }
  if (!finite) return order;
  const bool columns = x_hi - x_lo >= y_hi - y_lo;
  const double* across = columns ? x : y;  // picks the strip
  const double* along = columns ? y : x;   // order within it
  const double lo = columns ? x_lo : y_lo;
  std::vector<Key>& keys = keys_;
  keys.resize(n);
  // A grain absurdly far away (the run is about to stop on it) shares the
  // last strip rather than overflowing the count.
  const double last_strip = 4294967295.0;
  auto stripOf = [&](double v) {
    return static_cast<std::uint32_t>(std::min(std::floor((v - lo) / strip_cm), last_strip));
  };
  for (std::size_t p = 0; p < n; ++p)
    keys[p] = {along[p], stripOf(across[p]), static_cast<std::uint32_t>(p)};
  if (fold_columns && columns) {
    // Column s of `strips` goes to 2s in the first half, 2 (strips − 1 − s)
    // + 1 in the second.
    const std::uint64_t strips = std::uint64_t{stripOf(x_hi)} + 1;
    for (Key& k : keys) {
      const std::uint64_t s = k.strip;
      k.strip = static_cast<std::uint32_t>(2 * s < strips ? 2 * s : 2 * (strips - 1 - s) + 1);
    }
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.strip != b.strip) return a.strip < b.strip;
    if (a.along != b.along) return a.along < b.along;
    return a.index < b.index;
  });
  for (std::size_t k = 0; k < n; ++k) order[k] = keys[k].index;
  return order;
}

bool isIdentity(const std::vector<std::uint32_t>& order) {
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] != k) return false;
  return true;
}

}  // namespace shakebox
