#pragma once
// The touching pairs of one frame (output.contacts): what the writer takes
// and the reader gives back, one entry per pair, in the file's order (by
// the first id, then the second). The force on particle pair[2k] is
// F_N n + F_S t with n = branch / |branch|, t = (−n_y, n_x); the other
// particle pair[2k + 1] gets its negative (traj/layout.h).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace shakebox::traj {

struct ContactRows {
  std::span<const std::int64_t> pair;  // [M][2] particle ids, first < second
  std::span<const double> normal_dyn;  // [M] F_N
  std::span<const double> shear_dyn;   // [M] F_S
  std::span<const double> branch_cm;   // [M][2] r_first − r_second
  std::span<const double> overlap_cm;  // [M] ξ
  std::size_t size() const { return normal_dyn.size(); }
};

struct Contacts {
  std::vector<std::int64_t> pair;
  std::vector<double> normal_dyn, shear_dyn, branch_cm, overlap_cm;
  std::size_t size() const { return normal_dyn.size(); }
  ContactRows rows() const { return {pair, normal_dyn, shear_dyn, branch_cm, overlap_cm}; }
  void clear() {
    pair.clear();
    normal_dyn.clear();
    shear_dyn.clear();
    branch_cm.clear();
    overlap_cm.clear();
  }
};

}  // namespace shakebox::traj
