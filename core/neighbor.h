#pragma once
// Verlet pair list with a skin, built on a cell grid. A pair (i, j) is listed
// while |r_i − r_j| < R_i + R_j + skin, and the list is rebuilt as soon as the
// two largest displacements since the last build add up to the skin: a pair
// not listed then was at least R_i + R_j + skin apart and has closed by at
// most that sum, so no contact is ever missed. Cells are sized for the
// ordinary particles; the few much larger ones (an intruder of up to 12 cm
// among 1 cm grains) search the cells within their own reach instead of
// inflating every cell.
//
// Pairs come out in canonical order: first < second, sorted by first, then
// second. Each particle thus meets its touching neighbours in ascending id
// order whatever the skin, the cell grid, the moment of the last rebuild or
// the thread count, and so do the force sums that follow the list.
//
// With a period in x (periodic side boundaries, setPeriod) the positions
// given are the engine's unwrapped ones: the grid is built on them wrapped
// into [0, W), wrapping round in x, and every pair is found once, by its
// minimum image. Each listed pair then carries the multiple of W by which
// its x separation exceeds the minimum image at the build (imageShift());
// while the list lasts no pair moves by half a period, so
// x_i − x_j − imageShift()[k] is its minimum-image separation.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace shakebox {

class NeighborList {
 public:
  // What a rebuilt list depends on, for checkpoints.
  struct State {
    std::vector<double> x_at_build, y_at_build;
    std::vector<std::uint32_t> first, second;
    std::size_t builds = 0;
  };
  State state() const { return {x_at_build_, y_at_build_, first_, second_, builds_}; }
  // Takes a saved list back (after configure() with the same particles).
  void restore(const State& state);

  // The two largest squared displacements among some particles, cm².
  struct Largest {
    double first_cm2 = 0.0, second_cm2 = 0.0;
    void add(double d2) {
      second_cm2 = std::max(second_cm2, std::min(first_cm2, d2));
      first_cm2 = std::max(first_cm2, d2);
    }
    void add(const Largest& other) {
      add(other.first_cm2);
      add(other.second_cm2);
    }
  };

  // radius: all particles; fixed: particles that never interact with each
  // other (the walls, which move rigidly together).
  void configure(const std::vector<double>& radius_cm, const std::vector<std::uint8_t>& fixed,
                 double skin_cm);
  // The period of x, cm (0: none, the default; kept through configure()).
  // A pair must be listed by one image only: a period of at most twice the
  // largest reach of a pair, R_i + R_j + 2 skin (two skins: the pair may
  // close by one before the list is rebuilt), throws std::invalid_argument.
  // Drops the list.
  void setPeriod(double period_cm);
  double period_cm() const { return period_cm_; }
  // The largest R_i + R_j + 2 skin over the pairs that may be listed (not
  // both fixed): a period must exceed twice it.
  double largestPairReach_cm() const;
  // `frame_dy_cm` is a vertical shift common to all particles (the box
  // offset): distances do not depend on it, so displacements are measured
  // after removing it, and a bed that moves with the box needs no rebuild.
  bool needsRebuild(const double* x_cm, const double* y_cm, double frame_dy_cm = 0.0) const {
    if (!built()) return true;
    return needsRebuild(largestDisplacements(x_cm, y_cm, frame_dy_cm, 0, radius_.size()));
  }
  // The same test in parts: the displacements of particles [begin, end),
  // then the verdict on all parts' leaders together.
  Largest largestDisplacements(const double* x_cm, const double* y_cm, double frame_dy_cm,
                               std::size_t begin, std::size_t end) const;
  // The same with AVX2 (the default where the CPU has it) or without: the
  // same result, bit for bit (tests). AVX2 on a CPU without it throws
  // std::invalid_argument.
  Largest largestDisplacements(const double* x_cm, const double* y_cm, double frame_dy_cm,
                               std::size_t begin, std::size_t end, bool avx2) const;
  bool needsRebuild(const Largest& all) const {
    return std::sqrt(all.first_cm2) + std::sqrt(all.second_cm2) >= skin_cm_;
  }
  bool built() const { return x_at_build_.size() == radius_.size(); }
  // `threads` share the pair search; the list is the same for any count.
  void build(const double* x_cm, const double* y_cm, double frame_dy_cm = 0.0, int threads = 1);

  std::size_t pairCount() const { return first_.size(); }
  const std::vector<std::uint32_t>& first() const { return first_; }
  const std::vector<std::uint32_t>& second() const { return second_; }
  // With a period: per listed pair, W · round((x_first − x_second) / W) at
  // the build (x as given, unwrapped); empty without a period.
  const std::vector<double>& imageShift() const { return image_shift_; }
  std::size_t builds() const { return builds_; }
  // Median of (second − first) over the listed pairs whose second is below
  // `below` (the grains): how far apart in memory the pair loop's partners
  // lie. 0 for no such pair.
  long medianGap(std::size_t below) const;
  double skin_cm() const { return skin_cm_; }
  double cellSize_cm() const { return cell_cm_; }
  // The largest radius among the particles that are not "large" (below).
  double ordinaryMaxRadius_cm() const { return ordinary_max_radius_; }

 private:
  // Which of the grid's two axes wraps round (the period of x, on whichever
  // axis x lies).
  enum class Wrap : std::uint8_t { kNone, kGridX, kGridY };
  // The cell grid of one build: cells numbered along grid x, row after row
  // (grid x is the physical x or y: see build()). A wrapping axis spans
  // exactly the period, in 1 or at least 3 cells (with 2 the stencil would
  // meet the two columns twice).
  struct Grid {
    double x_lo = 0.0, y_lo = 0.0, cell_x = 0.0, cell_y = 0.0, period = 0.0;
    std::size_t nx = 1, ny = 1;
    Wrap wrap = Wrap::kNone;
  };
  // Pairs of the large particles (search of the cells in their reach), each
  // as (min, max) id, sorted.
  void findLargePairs(const double* x, const double* y, const Grid& grid);
  // The ordinary pairs and the large ones in canonical order, each two
  // neighbouring cells met once, on `threads` (build()).
  template <Wrap kWrap>
  void buildHalfStencil(const double* x, const double* y, const Grid& grid, int threads);
  // Of buildHalfStencil: the parts' candidates into first_ and second_ in
  // canonical order (a counting sort on the first id, partners sorted).
  void putInCanonicalOrder(std::size_t parts);
  // imageShift() of the list, from the unwrapped x of the build.
  void computeImageShifts(const double* x_cm, int threads);
  // From this many particles the build's per-particle passes go on the
  // threads (below, a team costs more than it saves).
  static constexpr std::size_t kThreadedFrom = 16384;
  // The ordinary particles' bounding box, cm; a NaN never enters it
  // (std::min(m, NaN) is m), and min/max are exact in any order.
  struct Bounds {
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    void add(double x, double y) {
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
    void add(const Bounds& other) {  // (an empty one adds nothing)
      xmin = std::min(xmin, other.xmin);
      xmax = std::max(xmax, other.xmax);
      ymin = std::min(ymin, other.ymin);
      ymax = std::max(ymax, other.ymax);
    }
  };
  std::vector<Bounds> bounds_of_part_;
  std::vector<double> radius_;
  std::vector<std::uint8_t> fixed_, large_flag_;
  std::vector<std::uint32_t> ordinary_, large_;
  double skin_cm_ = 0.0, cell_cm_ = 0.0, ordinary_max_radius_ = 0.0;
  double period_cm_ = 0.0;
  std::vector<double> x_at_build_, y_at_build_;  // y with the frame shift removed
  std::vector<double> wrapped_x_;                // with a period: x in [0, W) at the build
  std::vector<double> image_shift_;
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_, fill_;
  std::vector<std::uint32_t> first_, second_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> large_pairs_;
  // Of buildHalfStencil: each part's candidates (lower and higher id) and
  // how many of them it kept, then where each particle's run starts.
  std::vector<std::vector<std::uint32_t>> part_low_, part_high_;
  std::vector<std::size_t> part_kept_;
  std::vector<std::uint32_t> run_start_;
  // Of the canonical sort: each part's pairs per first id, then where they
  // go; the running sum's totals per range of ids.
  std::vector<std::vector<std::uint32_t>> part_run_;
  std::vector<std::uint32_t> range_total_;
  std::size_t builds_ = 0;
};

}  // namespace shakebox
