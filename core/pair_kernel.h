#pragma once
// The contact law over a chunk of touching pairs, apart from the sums the
// forces go into (computeForces adds them to the particles in pair order, as
// the bytes require). The law itself has no order, so it runs four pairs at a
// time where the CPU has AVX2, with the very same operations, in the same
// order, as the pair loop's separation and contactForceTouching: the same
// bits either way (tests).
#include "core/contact.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace shakebox {

// What the law reads, by place (particles) and by index in the pair list.
struct PairKernelInput {
  const double* x_cm;
  const double* y_cm;
  const double* vx_cm_per_s;
  const double* vy_cm_per_s;
  const double* spin_rad_per_s;
  const double* radius_cm;
  const double* m_eff_of_pair_g;  // m_i m_j / (m_i + m_j)
  // Periodic sides: by index in the pair list, the multiple of the period to
  // take off x_i − x_j for the minimum image (NeighborList::imageShift());
  // null without a period.
  const double* image_shift_x_cm = nullptr;
};

// Up to capacity() touching pairs as structure of arrays: what the caller
// fills in, then what touchingForces computes.
class TouchingChunk {
 public:
  explicit TouchingChunk(std::size_t capacity = 0);
  std::size_t capacity() const { return capacity_; }

  // In: the pair's index in the list and the places of its two particles,
  // which touch (|r_i − r_j| < R_i + R_j).
  std::uint32_t* pair() { return index_.data(); }
  std::uint32_t* i() { return index_.data() + stride(); }
  std::uint32_t* j() { return index_.data() + 2 * stride(); }
  // Out: the force on i (j gets its negative), both torques, and the normal
  // and shear dissipation of normalDissipation_erg_per_s and
  // shearDissipation_erg_per_s.
  double* fx_dyn() { return column(0); }
  double* fy_dyn() { return column(1); }
  double* torque_i_dyn_cm() { return column(2); }
  double* torque_j_dyn_cm() { return column(3); }
  double* normal_power_erg_per_s() { return column(4); }
  double* shear_power_erg_per_s() { return column(5); }

 private:
  static constexpr std::size_t kColumns = 6;
  // Each column has room for kSlack more, which selectTouching may write
  // (and then not count) when it stores four at a time.
  static constexpr std::size_t kSlack = 4;
  std::size_t stride() const { return capacity_ + kSlack; }
  double* column(std::size_t c) { return value_.data() + c * stride(); }
  std::size_t capacity_ = 0;
  std::vector<std::uint32_t> index_;
  std::vector<double> value_;
};

// The pair list's pairs [begin, end) (first[k] < second[k], places) that
// touch, |r_i − r_j|² < (R_i + R_j)², into the inputs of `chunk`, in list
// order; returns how many. At most capacity() pairs (std::invalid_argument
// otherwise). avx2 as below: the same pairs either way.
std::size_t selectTouching(const PairKernelInput& in, const std::uint32_t* first,
                           const std::uint32_t* second, std::size_t begin, std::size_t end,
                           TouchingChunk& chunk);
std::size_t selectTouching(const PairKernelInput& in, const std::uint32_t* first,
                           const std::uint32_t* second, std::size_t begin, std::size_t end,
                           TouchingChunk& chunk, bool avx2);

// The largest overlap ratio ξ / min(R_i, R_j) met so far and the first
// pair (index in the list) at it; pairs are met in list order.
struct WorstOverlap {
  double ratio = 0.0;
  std::uint32_t pair = 0;
  // Keeps `other`'s if larger, or as large and earlier (parts of the list
  // taken apart, then combined in any order).
  void add(const WorstOverlap& other) {
    if (other.ratio > ratio || (other.ratio == ratio && other.pair < pair)) *this = other;
  }
};

// Fills the outputs of the first `count` pairs of `chunk` and meets them in
// `worst` (a NaN ratio is never the largest). avx2 picks the four-wide
// variant (the default where the CPU has it; std::invalid_argument where it
// has not); both give the same bits.
void touchingForces(const ContactLaw& law, const PairKernelInput& in, TouchingChunk& chunk,
                    std::size_t count, WorstOverlap& worst);
void touchingForces(const ContactLaw& law, const PairKernelInput& in, TouchingChunk& chunk,
                    std::size_t count, WorstOverlap& worst, bool avx2);

}  // namespace shakebox
