#pragma once
// Verlet pair list with a skin, built on a cell grid. A pair (i, j) is listed
// while |r_i − r_j| < R_i + R_j + skin, and the list is rebuilt as soon as any
// particle has moved more than skin/2 since the last build, so no contact is
// ever missed. Cells are sized for the ordinary particles; the few much
// larger ones (an intruder of up to 12 cm among 1 cm grains) search the cells
// within their own reach instead of inflating every cell.
//
// Pairs come out in a fixed order that depends only on the positions, never
// on thread count: i ascending, then cell scan order, then j ascending.
#include <cstddef>
#include <cstdint>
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

  // radius: all particles; fixed: particles that never interact with each
  // other (the walls, which move rigidly together). Without `with_incidence`
  // the incidence lists below are left empty (a one-thread force loop adds
  // forces straight to the particles and needs none).
  void configure(const std::vector<double>& radius_cm, const std::vector<std::uint8_t>& fixed,
                 double skin_cm, bool with_incidence = true);
  // `frame_dy_cm` is a vertical shift common to all particles (the box
  // offset): distances do not depend on it, so displacements are measured
  // after removing it, and a bed that moves with the box needs no rebuild.
  bool needsRebuild(const double* x_cm, const double* y_cm, double frame_dy_cm = 0.0) const {
    return needsRebuild(x_cm, y_cm, frame_dy_cm, 0, radius_.size());
  }
  // The same test for the particles [begin, end) only.
  bool needsRebuild(const double* x_cm, const double* y_cm, double frame_dy_cm, std::size_t begin,
                    std::size_t end) const;
  // `threads` share the pair search; the list is the same for any count.
  void build(const double* x_cm, const double* y_cm, double frame_dy_cm = 0.0, int threads = 1);

  std::size_t pairCount() const { return first_.size(); }
  const std::vector<std::uint32_t>& first() const { return first_; }
  const std::vector<std::uint32_t>& second() const { return second_; }
  // For particle p, incidence_[offset_[p] .. offset_[p+1]) lists 2·pair + side
  // (side 0: p is first, 1: p is second) in ascending pair order, so that
  // gathering per-pair forces sums them in the same order on any thread count.
  const std::vector<std::uint32_t>& incidenceOffset() const { return incidence_offset_; }
  const std::vector<std::uint32_t>& incidence() const { return incidence_; }
  std::size_t builds() const { return builds_; }
  double skin_cm() const { return skin_cm_; }
  double cellSize_cm() const { return cell_cm_; }

 private:
  void buildIncidence();
  void addPair(std::uint32_t i, std::uint32_t j, const double* x, const double* y) {
    addPair(i, j, x, y, first_, second_);
  }
  void addPair(std::uint32_t i, std::uint32_t j, const double* x, const double* y,
               std::vector<std::uint32_t>& first, std::vector<std::uint32_t>& second) const;
  std::vector<double> radius_;
  std::vector<std::uint8_t> fixed_;
  std::vector<std::uint32_t> ordinary_, large_;
  double skin_cm_ = 0.0, cell_cm_ = 0.0, ordinary_max_radius_ = 0.0;
  std::vector<double> x_at_build_, y_at_build_;  // y with the frame shift removed
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_;
  std::vector<std::uint32_t> first_, second_;
  std::vector<std::uint32_t> incidence_offset_, incidence_;
  std::vector<std::vector<std::uint32_t>> chunk_first_, chunk_second_;  // per thread
  std::vector<std::size_t> chunk_count_;  // pairs per thread, then where each run starts
  bool with_incidence_ = true;
  std::size_t builds_ = 0;
};

}  // namespace shakebox
