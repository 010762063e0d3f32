#include "core/neighbor.h"

#include "core/cpu.h"
#include "core/periodic.h"

#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace shakebox {

namespace {
// The cell, along one axis, of coordinate p on a grid from lo with `cells`
// cells of size `cell`; positions off the grid go to its edge cells.
std::size_t cellAlong(double p, double lo, double cell, std::size_t cells) {
  const double f = std::floor((p - lo) / cell);
  return static_cast<std::size_t>(std::clamp(f, 0.0, static_cast<double>(cells - 1)));
}
// d, a difference of two coordinates wrapped into [0, period), brought to
// its minimum image. Odd in d to the bit (IEEE rounding is symmetric), so a
// pair's test is the same with its two particles swapped.
inline double minimumImage(double d, double period, double half) {
  d -= d > half ? period : 0.0;
  d += d < -half ? period : 0.0;
  return d;
}

}  // namespace

void NeighborList::configure(const std::vector<double>& radius_cm,
                             const std::vector<std::uint8_t>& fixed, double skin_cm) {
  radius_ = radius_cm;
  fixed_ = fixed;
  skin_cm_ = skin_cm;
  ordinary_.clear();
  large_.clear();
  large_flag_.assign(radius_.size(), 0);
  if (radius_.empty()) return;
  // "Large" = more than 1.5x the median radius: the intruder, never a grain
  // of a narrow polydisperse distribution.
  std::vector<double> sorted = radius_;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  ordinary_max_radius_ = 0.0;
  for (std::uint32_t p = 0; p < radius_.size(); ++p) {
    if (radius_[p] > 1.5 * median) {
      large_.push_back(p);
      large_flag_[p] = 1;
    } else {
      ordinary_.push_back(p);
      ordinary_max_radius_ = std::max(ordinary_max_radius_, radius_[p]);
    }
  }
  cell_cm_ = 2.0 * ordinary_max_radius_ + skin_cm_;
  x_at_build_.clear();
}

namespace {
// 1 where the pair-list build keeps the candidate pair (a, b): not both walls
// and closer than R_a + R_b + skin, spelled so that a NaN distance is kept
// as in the large particles' test; 0 otherwise. The same bits with a and b
// swapped (R_a + R_b = R_b + R_a, (x_a − x_b)² = (x_b − x_a)²). The tests
// are combined bitwise, not with && (which GCC turned into branches that
// mispredict: the build's j > i is a coin toss).
// With kFoldX (kFoldY) the x (y) difference is taken by its minimum image
// in a period wrapped round (both coordinates in [0, period)).
template <bool kFoldX = false, bool kFoldY = false>
inline unsigned listable(double xa, double ya, double ra, bool fixed_a, double xb, double yb,
                         double rb, bool fixed_b, double skin, double period = 0.0,
                         double half = 0.0) {
  const double reach = ra + rb + skin;
  double dx = xa - xb, dy = ya - yb;
  if constexpr (kFoldX) dx = minimumImage(dx, period, half);
  if constexpr (kFoldY) dy = minimumImage(dy, period, half);
  return static_cast<unsigned>(!(fixed_a && fixed_b)) &
         static_cast<unsigned>(!(dx * dx + dy * dy >= reach * reach));
}

// Sorts one particle's partners second[begin, end) by id: a handful, by
// insertion.
inline void sortPartners(std::uint32_t* second, std::uint32_t begin, std::uint32_t end) {
  for (std::uint32_t a = begin + 1; a < end; ++a) {
    const std::uint32_t j = second[a];
    std::uint32_t b = a;
    for (; b > begin && second[b - 1] > j; --b) second[b] = second[b - 1];
    second[b] = j;
  }
}

// The four leaders of largestDisplacements as one AVX2 register each, lane l
// taking elements p + l as the portable loop does; max_pd(v, m) and
// min_pd(v, m) are exactly std::max(m, v) and std::min(m, v), NaN included.
// Returns where the whole groups of four end.
__attribute__((target("avx2"))) std::size_t largestInLanesAvx2(const double* x, const double* y,
                                                               const double* x0, const double* y0,
                                                               double frame_dy, std::size_t begin,
                                                               std::size_t end,
                                                               NeighborList::Largest lane[4]) {
  __m256d first = _mm256_setzero_pd(), second = _mm256_setzero_pd();
  const __m256d shift = _mm256_set1_pd(frame_dy);
  std::size_t p = begin;
  for (; p + 4 <= end; p += 4) {
    const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(x + p), _mm256_loadu_pd(x0 + p));
    const __m256d dy =
        _mm256_sub_pd(_mm256_sub_pd(_mm256_loadu_pd(y + p), shift), _mm256_loadu_pd(y0 + p));
    const __m256d d2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    second = _mm256_max_pd(_mm256_min_pd(d2, first), second);
    first = _mm256_max_pd(d2, first);
  }
  alignas(32) double f[4], s[4];
  _mm256_store_pd(f, first);
  _mm256_store_pd(s, second);
  for (int l = 0; l < 4; ++l) lane[l] = {f[l], s[l]};
  return p;
}
}  // namespace

NeighborList::Largest NeighborList::largestDisplacements(const double* x, const double* y,
                                                         double frame_dy, std::size_t begin,
                                                         std::size_t end) const {
  return largestDisplacements(x, y, frame_dy, begin, end, cpuHasAvx2());
}

NeighborList::Largest NeighborList::largestDisplacements(const double* x, const double* y,
                                                         double frame_dy, std::size_t begin,
                                                         std::size_t end, bool avx2) const {
  // Four independent leaders, so that the max/min chains overlap; merged at
  // the end (max and min are exact: the order does not matter).
  Largest lane[4];
  const double* x0 = x_at_build_.data();
  const double* y0 = y_at_build_.data();
  std::size_t p = begin;
  if (avx2 && !cpuHasAvx2())
    throw std::invalid_argument("NeighborList::largestDisplacements: this CPU has no AVX2");
  if (avx2) {
    p = largestInLanesAvx2(x, y, x0, y0, frame_dy, begin, end, lane);
  } else {
    for (; p + 4 <= end; p += 4)
      for (std::size_t l = 0; l < 4; ++l) {
        const double dx = x[p + l] - x0[p + l], dy = (y[p + l] - frame_dy) - y0[p + l];
        lane[l].add(dx * dx + dy * dy);
      }
  }
  for (; p < end; ++p) {
    const double dx = x[p] - x0[p], dy = (y[p] - frame_dy) - y0[p];
    lane[0].add(dx * dx + dy * dy);
  }
  for (std::size_t l = 1; l < 4; ++l) lane[0].add(lane[l]);
  return lane[0];
}

namespace {
// The cells an interval [from, to] of one axis touches, on a grid from lo
// with `cells` cells of size `cell`: clamped to the grid, or, on an axis
// that wraps round, as at most two runs [first[r], last[r]] that together
// meet each cell once.
struct CellRuns {
  std::size_t first[2] = {0, 0}, last[2] = {0, 0};
  int count = 1;
};
CellRuns cellRuns(double from, double to, double lo, double cell, std::size_t cells, bool wraps) {
  CellRuns runs;
  if (!wraps) {
    runs.first[0] = cellAlong(from, lo, cell, cells);
    runs.last[0] = cellAlong(to, lo, cell, cells);
    return runs;
  }
  const double f = std::floor((from - lo) / cell), t = std::floor((to - lo) / cell);
  const auto n = static_cast<long long>(cells);
  if (!(t - f + 1.0 < static_cast<double>(cells))) {  // all of them (or a NaN)
    runs.last[0] = cells - 1;
    return runs;
  }
  const auto a = static_cast<std::size_t>(((static_cast<long long>(f) % n) + n) % n);
  const auto b = static_cast<std::size_t>(((static_cast<long long>(t) % n) + n) % n);
  runs.first[0] = a;
  if (a <= b) {
    runs.last[0] = b;
  } else {
    runs.last[0] = cells - 1;
    runs.first[1] = 0;
    runs.last[1] = b;
    runs.count = 2;
  }
  return runs;
}

// How many cells of at least `cell` a wrapping axis of length `period`
// holds: 1, or 3 and more (two columns would be each other's left and right
// neighbour, and the stencil would meet them twice).
std::size_t wrappingCells(double period, double cell) {
  const double fit = std::floor(period / cell);
  return fit >= 3.0 ? static_cast<std::size_t>(fit) : 1;
}
}  // namespace

void NeighborList::setPeriod(double period_cm) {
  if (period_cm < 0.0 || !std::isfinite(period_cm))
    throw std::invalid_argument("NeighborList::setPeriod: the period must be finite and >= 0");
  if (period_cm > 0.0 && !(period_cm > 2.0 * largestPairReach_cm()))
    throw std::invalid_argument(
        "NeighborList::setPeriod: a period of " + std::to_string(period_cm) +
        " cm is not more than twice the largest reach of a pair (R_i + R_j + 2 skin = " +
        std::to_string(largestPairReach_cm()) + " cm): a pair could meet two images");
  period_cm_ = period_cm;
  x_at_build_.clear();
}

double NeighborList::largestPairReach_cm() const {
  // The two largest radii among the particles that move, and the largest of
  // the fixed ones (two fixed particles never pair).
  double first = 0.0, second = 0.0, fixed = 0.0;
  for (std::size_t p = 0; p < radius_.size(); ++p) {
    if (fixed_[p]) {
      fixed = std::max(fixed, radius_[p]);
      continue;
    }
    second = std::max(second, std::min(first, radius_[p]));
    first = std::max(first, radius_[p]);
  }
  return first + std::max(second, fixed) + 2.0 * skin_cm_;
}

void NeighborList::findLargePairs(const double* x, const double* y, const Grid& grid) {
  large_pairs_.clear();
  const double period = grid.period, half = 0.5 * grid.period;
  const bool fold_x = grid.wrap == Wrap::kGridX, fold_y = grid.wrap == Wrap::kGridY;
  auto keep = [&](std::uint32_t i, std::uint32_t j) {
    if (fixed_[i] && fixed_[j]) return;
    const double reach = radius_[i] + radius_[j] + skin_cm_;
    double dx = x[i] - x[j], dy = y[i] - y[j];
    if (fold_x) dx = minimumImage(dx, period, half);
    if (fold_y) dy = minimumImage(dy, period, half);
    if (dx * dx + dy * dy >= reach * reach) return;
    large_pairs_.emplace_back(std::min(i, j), std::max(i, j));
  };
  const std::size_t nx = grid.nx, ny = grid.ny;
  if (!ordinary_.empty())
    for (std::uint32_t big : large_) {
      const double reach = radius_[big] + ordinary_max_radius_ + skin_cm_;
      const CellRuns columns =
          cellRuns(x[big] - reach, x[big] + reach, grid.x_lo, grid.cell_x, nx, fold_x);
      const CellRuns rows =
          cellRuns(y[big] - reach, y[big] + reach, grid.y_lo, grid.cell_y, ny, fold_y);
      for (int r = 0; r < rows.count; ++r)
        for (std::size_t yy = rows.first[r]; yy <= rows.last[r]; ++yy)
          for (int c = 0; c < columns.count; ++c)
            for (std::uint32_t k = cell_start_[yy * nx + columns.first[c]];
                 k < cell_start_[yy * nx + columns.last[c] + 1]; ++k)
              keep(big, cell_items_[k]);
    }
  for (std::size_t a = 0; a < large_.size(); ++a)
    for (std::size_t b = a + 1; b < large_.size(); ++b) keep(large_[a], large_[b]);
  std::sort(large_pairs_.begin(), large_pairs_.end());
}

void NeighborList::build(const double* x, const double* y, double frame_dy, int threads) {
  const std::size_t n = radius_.size();
  ++builds_;
  x_at_build_.resize(n);
  y_at_build_.resize(n);
  first_.clear();
  second_.clear();
  image_shift_.clear();
  if (n == 0) return;

  // With a period the grid is built on x wrapped into it.
  const bool periodic = period_cm_ > 0.0;
  if (periodic) wrapped_x_.resize(n);
  const double* place_x = periodic ? wrapped_x_.data() : x;
  // The copies, the bounding box and (below) each particle's cell go on the
  // threads: per particle, or a box per part merged (the one-thread box).
  const int team = n >= kThreadedFrom ? std::max(1, threads) : 1;
  const std::size_t ordinary = ordinary_.size();
  bounds_of_part_.assign(static_cast<std::size_t>(team), Bounds{});
#pragma omp parallel num_threads(team) if (team > 1)
  {
    const auto part = static_cast<std::size_t>(omp_get_thread_num());
    const auto parts = static_cast<std::size_t>(omp_get_num_threads());
    for (std::size_t p = n * part / parts; p < n * (part + 1) / parts; ++p) {
      x_at_build_[p] = x[p];
      y_at_build_[p] = y[p] - frame_dy;
      if (periodic) wrapped_x_[p] = wrapIntoPeriod(x[p], period_cm_);
    }
    Bounds box;
    for (std::size_t k = ordinary * part / parts; k < ordinary * (part + 1) / parts; ++k)
      box.add(place_x[ordinary_[k]], y[ordinary_[k]]);
    bounds_of_part_[part] = box;
  }
  Bounds box;
  for (const Bounds& b : bounds_of_part_) box.add(b);
  double xmin = box.xmin, xmax = box.xmax, ymin = box.ymin, ymax = box.ymax;
  if (periodic && !ordinary_.empty()) {
    xmin = 0.0;  // the period, whatever the grains fill of it
    xmax = period_cm_;
  }
  // The grid's rows (its cells numbered along grid_x, row after row) run
  // along the cloud's shorter side, as the particles do in memory
  // (core/memory_order.h): a wide box's cells then go column by column, and
  // the build walks through memory once instead of once per row of cells
  // (10^6 grains: 1.9x faster, bench/micro BM_NeighborRebuild/1053). The
  // pairs met and kept are the same either way: listable() is symmetric in
  // the two coordinates.
  const double* grid_x = place_x;
  const double* grid_y = y;
  Grid grid;
  grid.period = period_cm_;
  grid.wrap = periodic ? Wrap::kGridX : Wrap::kNone;
  if (xmax - xmin >= ymax - ymin) {
    std::swap(grid_x, grid_y);
    std::swap(xmin, ymin);
    std::swap(xmax, ymax);
    if (periodic) grid.wrap = Wrap::kGridY;
  }
  const bool wrap_x = grid.wrap == Wrap::kGridX, wrap_y = grid.wrap == Wrap::kGridY;
  double cell = cell_cm_;
  std::size_t nx = wrap_x ? wrappingCells(period_cm_, cell) : 1;
  std::size_t ny = wrap_y ? wrappingCells(period_cm_, cell) : 1;
  if (!ordinary_.empty() && std::isfinite(xmax - xmin) && std::isfinite(ymax - ymin)) {
    // A grain flung far away must not make the grid huge: grow the cells
    // until the grid has at most a few cells per particle.
    const std::size_t max_cells = 4 * n + 64;
    for (;;) {
      nx = wrap_x ? wrappingCells(period_cm_, cell)
                  : static_cast<std::size_t>((xmax - xmin) / cell) + 1;
      ny = wrap_y ? wrappingCells(period_cm_, cell)
                  : static_cast<std::size_t>((ymax - ymin) / cell) + 1;
      if (nx * ny <= max_cells) break;
      cell *= 2.0;
    }
  }
  if (!std::isfinite(xmin) || !std::isfinite(ymin)) xmin = ymin = 0.0;  // caller reports NaN
  grid.nx = nx;
  grid.ny = ny;
  grid.x_lo = wrap_x ? 0.0 : xmin;
  grid.y_lo = wrap_y ? 0.0 : ymin;
  grid.cell_x = wrap_x ? period_cm_ / static_cast<double>(nx) : cell;
  grid.cell_y = wrap_y ? period_cm_ / static_cast<double>(ny) : cell;
  const std::size_t cells = nx * ny;

  // Counting sort of the ordinary particles into cells, in index order.
  // (cell_of_ is read for the ordinary particles only.)
  cell_start_.assign(cells + 1, 0);
  cell_of_.resize(n);
#pragma omp parallel for num_threads(team) schedule(static) if (team > 1)
  for (std::size_t k = 0; k < ordinary; ++k) {
    const std::uint32_t p = ordinary_[k];
    cell_of_[p] = static_cast<std::uint32_t>(cellAlong(grid_y[p], grid.y_lo, grid.cell_y, ny) * nx +
                                             cellAlong(grid_x[p], grid.x_lo, grid.cell_x, nx));
  }
  for (std::uint32_t p : ordinary_) ++cell_start_[cell_of_[p] + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(ordinary_.size());
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t p : ordinary_) cell_items_[fill_[cell_of_[p]]++] = p;
  findLargePairs(grid_x, grid_y, grid);

  switch (grid.wrap) {
    case Wrap::kNone:
      buildHalfStencil<Wrap::kNone>(grid_x, grid_y, grid, threads);
      break;
    case Wrap::kGridX:
      buildHalfStencil<Wrap::kGridX>(grid_x, grid_y, grid, threads);
      break;
    case Wrap::kGridY:
      buildHalfStencil<Wrap::kGridY>(grid_x, grid_y, grid, threads);
      break;
  }
  if (periodic) computeImageShifts(x, threads);
}

void NeighborList::computeImageShifts(const double* x, int threads) {
  const std::size_t pairs = first_.size();
  image_shift_.resize(pairs);
  const int team = radius_.size() >= kThreadedFrom ? std::max(1, threads) : 1;
  const double period = period_cm_;
#pragma omp parallel for num_threads(team) schedule(static) if (team > 1)
  for (std::size_t k = 0; k < pairs; ++k)
    image_shift_[k] = period * std::nearbyint((x[first_[k]] - x[second_[k]]) / period);
}

template <NeighborList::Wrap kWrap>
void NeighborList::buildHalfStencil(const double* x, const double* y, const Grid& grid,
                                    int threads) {
  // Every particle against the later ones of its own cell, all of the cell
  // to its right and the three cells above: each two neighbouring cells are
  // met once. listable() is the same to the bit with the roles of the two
  // swapped, and candidates are written whether kept or not (the count
  // advances by the test's outcome: no branch per candidate, whose outcome
  // is a coin toss). Threads take runs of whole rows of cells with about
  // equal numbers of particles; the canonical order below makes the list
  // independent of how they were cut. On an axis that wraps round (of 3
  // cells or more) the last column's right neighbour is the first, the
  // last row's row above the first, and pairs are tested by their minimum
  // image.
  constexpr bool kWrapX = kWrap == Wrap::kGridX, kWrapY = kWrap == Wrap::kGridY;
  const std::size_t nx = grid.nx, ny = grid.ny;
  const double skin = skin_cm_, period = grid.period, half = 0.5 * grid.period;
  const auto parts = static_cast<std::size_t>(std::max(1, threads));
  if (part_low_.size() < parts) {
    part_low_.resize(parts);
    part_high_.resize(parts);
  }
  part_kept_.assign(parts, 0);
  const std::uint32_t items = cell_start_[nx * ny];
  // The first row whose particles start at or after `target` (a bisection:
  // std::ranges::partition_point over views::iota does not build with clang
  // 14 and libstdc++ 12, the fuzz and sanitizer builds' pair).
  auto rowFrom = [&](std::uint32_t target) {
    std::size_t lo = 0, hi = ny;
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (cell_start_[mid * nx] < target)
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo;
  };
  const bool wraps_x = kWrapX && nx >= 3, wraps_y = kWrapY && ny >= 3;

#pragma omp parallel for num_threads(static_cast <int>(parts)) schedule(static, 1) if (parts > 1)
  for (std::size_t part = 0; part < parts; ++part) {
    std::vector<std::uint32_t>& met_low = part_low_[part];
    std::vector<std::uint32_t>& met_high = part_high_[part];
    std::size_t m = 0;
    auto reserve = [&](std::size_t more) {
      if (m + more > met_low.size()) {
        met_low.resize(2 * (m + more));
        met_high.resize(met_low.size());
      }
    };
    const std::size_t row_begin =
        part == 0 ? 0 : rowFrom(static_cast<std::uint32_t>(items * part / parts));
    const std::size_t row_end =
        part + 1 == parts ? ny : rowFrom(static_cast<std::uint32_t>(items * (part + 1) / parts));
    for (std::size_t cy = row_begin; cy < row_end; ++cy)
      for (std::size_t cx = 0; cx < nx; ++cx) {
        const std::size_t c = cy * nx + cx;
        // The own cell's later items and the cell to the right are one run
        // of cell_items_ (a second run where the right one wraps round to
        // the row's first); the three cells above another (or two, where
        // they wrap round).
        const bool right_wraps = wraps_x && cx + 1 == nx;
        const std::uint32_t same_row_end = cell_start_[cx + 1 < nx && !right_wraps ? c + 2 : c + 1];
        const std::size_t row_first = cy * nx;
        const std::uint32_t wrapped_begin = right_wraps ? cell_start_[row_first] : 0;
        const std::uint32_t wrapped_end = right_wraps ? cell_start_[row_first + 1] : 0;
        const bool above = cy + 1 < ny || wraps_y;
        const std::size_t up = (cy + 1 < ny ? cy + 1 : 0) * nx;
        std::uint32_t above_begin[2] = {0, 0}, above_end[2] = {0, 0};
        if (above && wraps_x && (cx == 0 || cx + 1 == nx)) {
          const std::size_t left = cx == 0 ? nx - 1 : cx - 1;  // the runs [left, nx), [0, right]
          const std::size_t right = cx == 0 ? 1 : 0;
          above_begin[0] = cell_start_[up + left];
          above_end[0] = cell_start_[up + nx];
          above_begin[1] = cell_start_[up];
          above_end[1] = cell_start_[up + right + 1];
        } else if (above) {
          above_begin[0] = cell_start_[up + (cx > 0 ? cx - 1 : 0)];
          above_end[0] = cell_start_[up + std::min(cx + 1, nx - 1) + 1];
        }
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const std::uint32_t p = cell_items_[k];
          const double xp = x[p], yp = y[p], rp = radius_[p];
          const bool fixed_p = fixed_[p] != 0;
          auto scan = [&](std::uint32_t begin, std::uint32_t end) {
            reserve(end - begin);
            std::uint32_t* low = met_low.data();
            std::uint32_t* high = met_high.data();
            for (std::uint32_t e = begin; e < end; ++e) {
              const std::uint32_t q = cell_items_[e];
              const unsigned keep = listable<kWrapX, kWrapY>(
                  xp, yp, rp, fixed_p, x[q], y[q], radius_[q], fixed_[q] != 0, skin, period, half);
              low[m] = std::min(p, q);
              high[m] = std::max(p, q);
              m += keep;
            }
          };
          scan(k + 1, same_row_end);
          if (right_wraps) scan(wrapped_begin, wrapped_end);
          scan(above_begin[0], above_end[0]);
          if (above_end[1] > above_begin[1]) scan(above_begin[1], above_end[1]);
        }
      }
    part_kept_[part] = m;
  }
  putInCanonicalOrder(parts);
}

void NeighborList::putInCanonicalOrder(std::size_t parts) {
  const std::size_t n = radius_.size();
  // Canonical order: a counting sort on the first id, then each particle's
  // partners sorted. Each part counts its own pairs by first id (the last
  // part the large ones too) and puts them in place, after the earlier
  // parts' pairs of the same id: the order in which one thread would put
  // the parts' pairs and then the large ones, whatever the thread count.
  if (part_run_.size() < parts) part_run_.resize(parts);
#pragma omp parallel for num_threads(static_cast <int>(parts)) schedule(static, 1) if (parts > 1)
  for (std::size_t part = 0; part < parts; ++part) {
    std::vector<std::uint32_t>& count = part_run_[part];
    count.assign(n, 0);
    const std::uint32_t* low = part_low_[part].data();
    for (std::size_t e = 0; e < part_kept_[part]; ++e) ++count[low[e]];
    if (part + 1 == parts)
      for (const auto& pair : large_pairs_) ++count[pair.first];
  }
  // Where each id's run starts, and in it each part's pairs: a running sum
  // over ids and parts, by ranges of ids on the threads (each range's total
  // first, then the sums within it from where the earlier ranges end).
  run_start_.resize(n + 1);
  range_total_.assign(parts + 1, 0);
#pragma omp parallel num_threads(static_cast <int>(parts)) if (parts > 1)
  {
    const auto range = static_cast<std::size_t>(omp_get_thread_num());
    const auto ranges = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t begin = n * range / ranges, end = n * (range + 1) / ranges;
    std::uint32_t total = 0;
    for (std::size_t part = 0; part < parts; ++part) {
      const std::uint32_t* count = part_run_[part].data();
      for (std::size_t i = begin; i < end; ++i) total += count[i];
    }
    range_total_[range + 1] = total;
#pragma omp barrier
#pragma omp single
    for (std::size_t r = 0; r < ranges; ++r) range_total_[r + 1] += range_total_[r];
    std::uint32_t at = range_total_[range];
    for (std::size_t i = begin; i < end; ++i) {
      run_start_[i] = at;
      for (std::size_t part = 0; part < parts; ++part) {
        const std::uint32_t here = part_run_[part][i];
        part_run_[part][i] = at;
        at += here;
      }
    }
  }
  std::size_t pairs = large_pairs_.size();
  for (std::size_t part = 0; part < parts; ++part) pairs += part_kept_[part];
  run_start_[n] = static_cast<std::uint32_t>(pairs);
  first_.resize(pairs);
  second_.resize(pairs);
#pragma omp parallel for num_threads(static_cast <int>(parts)) schedule(static, 1) if (parts > 1)
  for (std::size_t part = 0; part < parts; ++part) {
    std::uint32_t* at = part_run_[part].data();
    const std::uint32_t* low = part_low_[part].data();
    const std::uint32_t* high = part_high_[part].data();
    for (std::size_t e = 0; e < part_kept_[part]; ++e) second_[at[low[e]]++] = high[e];
    if (part + 1 == parts)
      for (const auto& [i, j] : large_pairs_) second_[at[i]++] = j;
  }
#pragma omp parallel for num_threads(static_cast <int>(parts)) schedule(static) if (parts > 1)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t run = run_start_[i], end = run_start_[i + 1];
    for (std::uint32_t a = run; a < end; ++a) first_[a] = static_cast<std::uint32_t>(i);
    sortPartners(second_.data(), run, end);
  }
}

long NeighborList::medianGap(std::size_t below) const {
  std::vector<long> gaps;
  for (std::size_t k = 0; k < first_.size(); ++k)
    if (second_[k] < below)
      gaps.push_back(static_cast<long>(second_[k]) - static_cast<long>(first_[k]));
  if (gaps.empty()) return 0;
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
  return gaps[gaps.size() / 2];
}

void NeighborList::restore(const State& state) {
  const std::size_t n = radius_.size();
  if (state.x_at_build.size() != n || state.y_at_build.size() != n ||
      state.first.size() != state.second.size())
    throw std::invalid_argument("NeighborList::restore: state of another system");
  for (std::size_t k = 0; k < state.first.size(); ++k) {
    if (state.first[k] >= n || state.second[k] >= n)
      throw std::invalid_argument("NeighborList::restore: pair index out of range");
    const bool ordered =
        state.first[k] < state.second[k] &&
        (k == 0 || state.first[k - 1] < state.first[k] ||
         (state.first[k - 1] == state.first[k] && state.second[k - 1] < state.second[k]));
    if (!ordered)
      throw std::invalid_argument("NeighborList::restore: pairs not in canonical order");
  }
  x_at_build_ = state.x_at_build;
  y_at_build_ = state.y_at_build;
  first_ = state.first;
  second_ = state.second;
  builds_ = state.builds;
  // The shifts follow from the positions at the build, as build() made them.
  image_shift_.clear();
  if (period_cm_ > 0.0) computeImageShifts(x_at_build_.data(), 1);
}

}  // namespace shakebox
