#include "core/neighbor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace shakebox {

void NeighborList::configure(const std::vector<double>& radius_cm,
                             const std::vector<std::uint8_t>& fixed, double skin_cm,
                             bool with_incidence) {
  with_incidence_ = with_incidence;
  radius_ = radius_cm;
  fixed_ = fixed;
  skin_cm_ = skin_cm;
  ordinary_.clear();
  large_.clear();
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
    } else {
      ordinary_.push_back(p);
      ordinary_max_radius_ = std::max(ordinary_max_radius_, radius_[p]);
    }
  }
  cell_cm_ = 2.0 * ordinary_max_radius_ + skin_cm_;
  x_at_build_.clear();
}

bool NeighborList::needsRebuild(const double* x, const double* y, double frame_dy,
                                std::size_t begin, std::size_t end) const {
  if (x_at_build_.size() != radius_.size()) return true;
  const double limit2 = 0.25 * skin_cm_ * skin_cm_;
  for (std::size_t p = begin; p < end; ++p) {
    const double dx = x[p] - x_at_build_[p], dy = (y[p] - frame_dy) - y_at_build_[p];
    if (dx * dx + dy * dy > limit2) return true;
  }
  return false;
}

void NeighborList::addPair(std::uint32_t i, std::uint32_t j, const double* x, const double* y,
                           std::vector<std::uint32_t>& first,
                           std::vector<std::uint32_t>& second) const {
  if (fixed_[i] && fixed_[j]) return;
  const double reach = radius_[i] + radius_[j] + skin_cm_;
  const double dx = x[i] - x[j], dy = y[i] - y[j];
  if (dx * dx + dy * dy >= reach * reach) return;
  first.push_back(i);
  second.push_back(j);
}

void NeighborList::build(const double* x, const double* y, double frame_dy, int threads) {
  const std::size_t n = radius_.size();
  ++builds_;
  x_at_build_.assign(x, x + n);
  y_at_build_.resize(n);
  for (std::size_t p = 0; p < n; ++p) y_at_build_[p] = y[p] - frame_dy;
  first_.clear();
  second_.clear();
  if (n == 0) {
    incidence_offset_.assign(1, 0);
    incidence_.clear();
    return;
  }

  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (std::uint32_t p : ordinary_) {
    xmin = std::min(xmin, x[p]);
    xmax = std::max(xmax, x[p]);
    ymin = std::min(ymin, y[p]);
    ymax = std::max(ymax, y[p]);
  }
  double cell = cell_cm_;
  std::size_t nx = 1, ny = 1;
  if (!ordinary_.empty() && std::isfinite(xmax - xmin) && std::isfinite(ymax - ymin)) {
    // A grain flung far away must not make the grid huge: grow the cells
    // until the grid has at most a few cells per particle.
    const std::size_t max_cells = 4 * n + 64;
    for (;;) {
      nx = static_cast<std::size_t>((xmax - xmin) / cell) + 1;
      ny = static_cast<std::size_t>((ymax - ymin) / cell) + 1;
      if (nx * ny <= max_cells) break;
      cell *= 2.0;
    }
  }
  if (!std::isfinite(xmin) || !std::isfinite(ymin)) xmin = ymin = 0.0;  // caller reports NaN
  const std::size_t cells = nx * ny;
  auto cellIndex = [&](double px, double py, std::size_t& cx, std::size_t& cy) {
    const double fx = std::floor((px - xmin) / cell), fy = std::floor((py - ymin) / cell);
    cx = static_cast<std::size_t>(std::clamp(fx, 0.0, static_cast<double>(nx - 1)));
    cy = static_cast<std::size_t>(std::clamp(fy, 0.0, static_cast<double>(ny - 1)));
  };

  // Counting sort of the ordinary particles into cells, in index order.
  cell_start_.assign(cells + 1, 0);
  cell_of_.assign(n, 0);
  for (std::uint32_t p : ordinary_) {
    std::size_t cx, cy;
    cellIndex(x[p], y[p], cx, cy);
    cell_of_[p] = static_cast<std::uint32_t>(cy * nx + cx);
    ++cell_start_[cell_of_[p] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(ordinary_.size());
  {
    std::vector<std::uint32_t>& fill = incidence_offset_;  // reused as scratch
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::uint32_t p : ordinary_) cell_items_[fill[cell_of_[p]]++] = p;
  }

  // Ordinary–ordinary pairs from the 3x3 block of cells around each
  // particle. The cells of a row are consecutive in the grid, so each row of
  // the block is one run of cell_items_ (in cell scan order, j ascending in
  // each cell). Threads take contiguous runs of i and their pairs are joined
  // in run order: the list is the one a single thread makes.
  const int chunks = std::max(1, threads);
  if (chunk_first_.size() < static_cast<std::size_t>(chunks)) {
    chunk_first_.resize(chunks);
    chunk_second_.resize(chunks);
  }
  chunk_count_.assign(static_cast<std::size_t>(chunks) + 1, 0);
  const std::size_t ordinary_count = ordinary_.size();
  const double skin = skin_cm_;
#pragma omp parallel for num_threads(chunks) schedule(static, 1) if (chunks > 1)
  for (int chunk = 0; chunk < chunks; ++chunk) {
    // One thread writes the list itself; more write runs that are joined.
    std::vector<std::uint32_t>& out_first = chunks == 1 ? first_ : chunk_first_[chunk];
    std::vector<std::uint32_t>& out_second = chunks == 1 ? second_ : chunk_second_[chunk];
    // Candidates are written whether they are kept or not and the count
    // advances by the test's outcome: no branch per candidate, whose outcome
    // is a coin toss. The buffers are kept at least one row's run longer
    // than the count.
    std::size_t m = 0;
    out_first.resize(std::max<std::size_t>(out_first.capacity(), 1024));
    out_second.resize(out_first.size());
    const std::size_t lo = ordinary_count * chunk / chunks;
    const std::size_t hi = ordinary_count * (chunk + 1) / chunks;
    for (std::size_t a = lo; a < hi; ++a) {
      const std::uint32_t i = ordinary_[a];
      const double xi = x[i], yi = y[i], ri = radius_[i];
      const bool fixed_i = fixed_[i] != 0;
      const std::size_t c = cell_of_[i];
      const std::size_t cx = c % nx, cy = c / nx;
      const std::size_t x0 = cx > 0 ? cx - 1 : 0, x1 = std::min(cx + 1, nx - 1);
      for (std::size_t yy = cy > 0 ? cy - 1 : 0; yy <= std::min(cy + 1, ny - 1); ++yy) {
        const std::uint32_t begin = cell_start_[yy * nx + x0], end = cell_start_[yy * nx + x1 + 1];
        if (m + (end - begin) > out_first.size()) {
          out_first.resize(2 * (m + (end - begin)));
          out_second.resize(out_first.size());
        }
        std::uint32_t* pf = out_first.data();
        std::uint32_t* ps = out_second.data();
        for (std::uint32_t k = begin; k < end; ++k) {
          const std::uint32_t j = cell_items_[k];
          // The test of addPair(), spelled so that NaN compares alike.
          const double reach = ri + radius_[j] + skin;
          const double dx = xi - x[j], dy = yi - y[j];
          const bool keep =
              j > i && !(fixed_i && fixed_[j] != 0) && !(dx * dx + dy * dy >= reach * reach);
          pf[m] = i;
          ps[m] = j;
          m += keep ? 1 : 0;
        }
      }
    }
    out_first.resize(m);
    out_second.resize(m);
    chunk_count_[static_cast<std::size_t>(chunk) + 1] = m;
  }
  if (chunks > 1) {
    for (int chunk = 0; chunk < chunks; ++chunk) chunk_count_[chunk + 1] += chunk_count_[chunk];
    first_.resize(chunk_count_[chunks]);
    second_.resize(chunk_count_[chunks]);
#pragma omp parallel for num_threads(chunks) schedule(static, 1)
    for (int chunk = 0; chunk < chunks; ++chunk) {
      std::copy(chunk_first_[chunk].begin(), chunk_first_[chunk].end(),
                first_.begin() + static_cast<std::ptrdiff_t>(chunk_count_[chunk]));
      std::copy(chunk_second_[chunk].begin(), chunk_second_[chunk].end(),
                second_.begin() + static_cast<std::ptrdiff_t>(chunk_count_[chunk]));
    }
  }
  // Large particles search every cell within their reach, then each other.
  for (std::uint32_t big : large_) {
    if (ordinary_.empty()) break;
    const double reach = radius_[big] + ordinary_max_radius_ + skin_cm_;
    std::size_t x0, y0, x1, y1;
    cellIndex(x[big] - reach, y[big] - reach, x0, y0);
    cellIndex(x[big] + reach, y[big] + reach, x1, y1);
    for (std::size_t yy = y0; yy <= y1; ++yy)
      for (std::size_t xx = x0; xx <= x1; ++xx) {
        const std::size_t c = yy * nx + xx;
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
          addPair(big, cell_items_[k], x, y);
      }
  }
  for (std::size_t a = 0; a < large_.size(); ++a)
    for (std::size_t b = a + 1; b < large_.size(); ++b) addPair(large_[a], large_[b], x, y);

  if (with_incidence_) buildIncidence();
}

void NeighborList::restore(const State& state) {
  const std::size_t n = radius_.size();
  if (state.x_at_build.size() != n || state.y_at_build.size() != n ||
      state.first.size() != state.second.size())
    throw std::invalid_argument("NeighborList::restore: state of another system");
  for (std::size_t k = 0; k < state.first.size(); ++k)
    if (state.first[k] >= n || state.second[k] >= n)
      throw std::invalid_argument("NeighborList::restore: pair index out of range");
  x_at_build_ = state.x_at_build;
  y_at_build_ = state.y_at_build;
  first_ = state.first;
  second_ = state.second;
  builds_ = state.builds;
  if (with_incidence_) buildIncidence();
}

void NeighborList::buildIncidence() {
  const std::size_t n = radius_.size();
  // Incidence lists in ascending pair order.
  incidence_offset_.assign(n + 1, 0);
  for (std::size_t k = 0; k < first_.size(); ++k) {
    ++incidence_offset_[first_[k] + 1];
    ++incidence_offset_[second_[k] + 1];
  }
  for (std::size_t p = 0; p < n; ++p) incidence_offset_[p + 1] += incidence_offset_[p];
  incidence_.resize(2 * first_.size());
  std::vector<std::uint32_t>& fill = cell_of_;  // reused as scratch
  fill.assign(incidence_offset_.begin(), incidence_offset_.end() - 1);
  for (std::uint32_t k = 0; k < first_.size(); ++k) {
    incidence_[fill[first_[k]]++] = 2 * k;
    incidence_[fill[second_[k]]++] = 2 * k + 1;
  }
}

}  // namespace shakebox
