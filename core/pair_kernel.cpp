#include "core/pair_kernel.h"

#include "core/cpu.h"

#include <immintrin.h>

#include <algorithm>
#include <stdexcept>

namespace shakebox {

TouchingChunk::TouchingChunk(std::size_t capacity)
    : capacity_(capacity),
      index_(3 * (capacity + kSlack), 0),
      value_(kColumns * (capacity + kSlack), 0.0) {}

namespace {

// Pairs [begin, count) one at a time: the reference. kPeriodic takes each
// pair's image shift off its x separation (x_i − x_j − 0 is x_i − x_j to
// the bit, but without a period there is no shift to load).
template <bool kPeriodic>
void touchingForcesPortable(const ContactLaw& law, const PairKernelInput& in, TouchingChunk& c,
                            std::size_t begin, std::size_t count, WorstOverlap& worst) {
  const std::uint32_t* pi = c.i();
  const std::uint32_t* pj = c.j();
  const std::uint32_t* pair = c.pair();
  for (std::size_t t = begin; t < count; ++t) {
    const std::uint32_t i = pi[t], j = pj[t];
    const ContactBody bi{in.x_cm[i],        in.y_cm[i],           in.vx_cm_per_s[i],
                         in.vy_cm_per_s[i], in.spin_rad_per_s[i], in.radius_cm[i]};
    const ContactBody bj{in.x_cm[j],        in.y_cm[j],           in.vx_cm_per_s[j],
                         in.vy_cm_per_s[j], in.spin_rad_per_s[j], in.radius_cm[j]};
    double dx = bi.x_cm - bj.x_cm;
    if constexpr (kPeriodic) dx -= in.image_shift_x_cm[pair[t]];
    const double dy = bi.y_cm - bj.y_cm;
    const ContactForce f =
        contactForceTouching(law, bi, bj, in.m_eff_of_pair_g[pair[t]], dx, dy, dx * dx + dy * dy);
    const double ratio = f.overlap_cm / std::min(bi.radius_cm, bj.radius_cm);
    if (ratio > worst.ratio) worst = {ratio, pair[t]};
    c.fx_dyn()[t] = f.fx_dyn;
    c.fy_dyn()[t] = f.fy_dyn;
    c.torque_i_dyn_cm()[t] = f.torque_i_dyn_cm;
    c.torque_j_dyn_cm()[t] = f.torque_j_dyn_cm;
    c.normal_power_erg_per_s()[t] = normalDissipation_erg_per_s(law, f);
    c.shear_power_erg_per_s()[t] = shearDissipation_erg_per_s(f);
  }
}

// base[index[0 … 3]] as one register. Four loads and three shuffles beat a
// gather instruction on the CPUs we measured (+6 % on the whole step).
__attribute__((target("avx2"))) inline __m256d load4(const double* base,
                                                     const std::uint32_t* index) {
  const __m256d a = _mm256_broadcast_sd(base + index[0]), b = _mm256_broadcast_sd(base + index[1]);
  const __m256d c = _mm256_broadcast_sd(base + index[2]), d = _mm256_broadcast_sd(base + index[3]);
  return _mm256_blend_pd(_mm256_blend_pd(a, b, 0b0010), _mm256_blend_pd(c, d, 0b1000), 0b1100);
}

// The portable loop four pairs at a time, operation for operation (no fused
// multiply-add: the compiler is told not to contract, and intrinsics are
// not contracted either). Where the scalar code branches or selects, the
// lanes blend: min_pd(a, b) is exactly `a < b ? a : b` and max_pd(a, b)
// `a > b ? a : b`; sign bits are moved with bit masks as copysign and fabs
// do. The overlap ratio is only divided out where it might exceed the
// largest so far: a multiplication tells (ratio > worst implies
// ξ > worst·min R, above the rounded test value), and the division, which
// would otherwise be a fourth of the divider's work, is done for the few
// groups that pass. Returns where the whole groups of four end.
template <bool kPeriodic>
__attribute__((target("avx2"))) std::size_t touchingForcesAvx2(const ContactLaw& law,
                                                               const PairKernelInput& in,
                                                               TouchingChunk& c, std::size_t count,
                                                               WorstOverlap& worst) {
  const __m256d stiffness = _mm256_set1_pd(law.stiffness_g_per_s2);
  const __m256d gamma_n = _mm256_set1_pd(law.gamma_n_per_s);
  const __m256d gamma_s = _mm256_set1_pd(law.gamma_s_per_s);
  const __m256d mu = _mm256_set1_pd(law.mu);
  const __m256d zero = _mm256_setzero_pd();
  const __m256d sign = _mm256_set1_pd(-0.0);
  const bool clamp = law.clamp_normal;
  const std::uint32_t* pi = c.i();
  const std::uint32_t* pj = c.j();
  constexpr double kJustBelowOne = 1.0 - 1e-12;
  __m256d worst_below = _mm256_set1_pd(worst.ratio * kJustBelowOne);
  std::size_t t = 0;
  for (; t + 4 <= count; t += 4) {
    const __m256d ri = load4(in.radius_cm, pi + t);
    const __m256d rj = load4(in.radius_cm, pj + t);
    __m256d dx = _mm256_sub_pd(load4(in.x_cm, pi + t), load4(in.x_cm, pj + t));
    if constexpr (kPeriodic) dx = _mm256_sub_pd(dx, load4(in.image_shift_x_cm, c.pair() + t));
    const __m256d dy = _mm256_sub_pd(load4(in.y_cm, pi + t), load4(in.y_cm, pj + t));
    const __m256d d2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    const __m256d m_eff = load4(in.m_eff_of_pair_g, c.pair() + t);
    const __m256d reach = _mm256_add_pd(ri, rj);
    const __m256d d = _mm256_sqrt_pd(d2);
    const __m256d nx = _mm256_div_pd(dx, d), ny = _mm256_div_pd(dy, d);
    const __m256d tx = _mm256_xor_pd(ny, sign), ty = nx;
    const __m256d xi = _mm256_sub_pd(reach, d);
    const __m256d vx = _mm256_sub_pd(load4(in.vx_cm_per_s, pi + t), load4(in.vx_cm_per_s, pj + t));
    const __m256d vy = _mm256_sub_pd(load4(in.vy_cm_per_s, pi + t), load4(in.vy_cm_per_s, pj + t));
    const __m256d vn = _mm256_add_pd(_mm256_mul_pd(vx, nx), _mm256_mul_pd(vy, ny));
    const __m256d elastic = _mm256_mul_pd(stiffness, xi);
    __m256d fn = _mm256_sub_pd(elastic, _mm256_mul_pd(_mm256_mul_pd(gamma_n, m_eff), vn));
    if (clamp) fn = _mm256_blendv_pd(fn, zero, _mm256_cmp_pd(fn, zero, _CMP_LT_OQ));
    const __m256d rolling = _mm256_add_pd(_mm256_mul_pd(ri, load4(in.spin_rad_per_s, pi + t)),
                                          _mm256_mul_pd(rj, load4(in.spin_rad_per_s, pj + t)));
    const __m256d vt =
        _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(vx, tx), _mm256_mul_pd(vy, ty)), rolling);
    const __m256d viscous =
        _mm256_mul_pd(_mm256_mul_pd(gamma_s, m_eff), _mm256_andnot_pd(sign, vt));
    const __m256d cap = _mm256_mul_pd(mu, _mm256_andnot_pd(sign, fn));
    const __m256d magnitude = _mm256_min_pd(viscous, cap);
    const __m256d fs = _mm256_xor_pd(
        _mm256_or_pd(_mm256_andnot_pd(sign, magnitude), _mm256_and_pd(sign, vt)), sign);
    // Coincident centres: all zeros, as contactForceTouching returns them
    // (the shear power −F_S·v_t of those zeros is −0).
    const __m256d apart = _mm256_cmp_pd(d2, zero, _CMP_EQ_OQ);
    const __m256d overlap = _mm256_blendv_pd(xi, zero, apart);
    const __m256d min_radius = _mm256_min_pd(rj, ri);  // std::min(ri, rj)
    const __m256d may_exceed =
        _mm256_cmp_pd(overlap, _mm256_mul_pd(worst_below, min_radius), _CMP_GE_OQ);
    if (_mm256_movemask_pd(may_exceed) != 0) [[unlikely]] {
      alignas(32) double xi_lane[4], min_radius_lane[4];
      _mm256_store_pd(xi_lane, overlap);
      _mm256_store_pd(min_radius_lane, min_radius);
      for (std::size_t l = 0; l < 4; ++l) {
        const double ratio = xi_lane[l] / min_radius_lane[l];
        if (ratio > worst.ratio) worst = {ratio, c.pair()[t + l]};
      }
      worst_below = _mm256_set1_pd(worst.ratio * kJustBelowOne);
    }
    _mm256_storeu_pd(
        c.fx_dyn() + t,
        _mm256_blendv_pd(_mm256_add_pd(_mm256_mul_pd(fn, nx), _mm256_mul_pd(fs, tx)), zero, apart));
    _mm256_storeu_pd(
        c.fy_dyn() + t,
        _mm256_blendv_pd(_mm256_add_pd(_mm256_mul_pd(fn, ny), _mm256_mul_pd(fs, ty)), zero, apart));
    _mm256_storeu_pd(c.torque_i_dyn_cm() + t,
                     _mm256_blendv_pd(_mm256_mul_pd(_mm256_xor_pd(ri, sign), fs), zero, apart));
    _mm256_storeu_pd(c.torque_j_dyn_cm() + t,
                     _mm256_blendv_pd(_mm256_mul_pd(_mm256_xor_pd(rj, sign), fs), zero, apart));
    _mm256_storeu_pd(c.normal_power_erg_per_s() + t,
                     _mm256_blendv_pd(_mm256_mul_pd(_mm256_sub_pd(elastic, fn), vn), zero, apart));
    _mm256_storeu_pd(c.shear_power_erg_per_s() + t,
                     _mm256_blendv_pd(_mm256_mul_pd(_mm256_xor_pd(fs, sign), vt), sign, apart));
  }
  return t;
}

// Pairs [begin, end) of the list one at a time: the reference.
template <bool kPeriodic>
std::size_t selectTouchingPortable(const PairKernelInput& in, const std::uint32_t* first,
                                   const std::uint32_t* second, std::size_t begin, std::size_t end,
                                   TouchingChunk& c, std::size_t m) {
  std::uint32_t* pair = c.pair();
  std::uint32_t* pi = c.i();
  std::uint32_t* pj = c.j();
  const double* x = in.x_cm;
  const double* y = in.y_cm;
  const double* radius = in.radius_cm;
  // Every pair is written, the next one over it where it does not touch:
  // no branch (a mispredicted one per pair cost more than the test).
  for (std::size_t k = begin; k < end; ++k) {
    const std::uint32_t i = first[k], j = second[k];
    double dx = x[i] - x[j];
    if constexpr (kPeriodic) dx -= in.image_shift_x_cm[k];
    const double dy = y[i] - y[j];
    const double reach = radius[i] + radius[j];
    pair[m] = static_cast<std::uint32_t>(k);
    pi[m] = i;
    pj[m] = j;
    m += dx * dx + dy * dy < reach * reach ? 1 : 0;
  }
  return m;
}

// For each 4-bit mask of touching lanes, the pshufb pattern that moves
// those lanes' 32-bit values to the front, in lane order.
struct LeftPack {
  alignas(16) std::uint8_t pattern[16][16];
  constexpr LeftPack() : pattern{} {
    for (int mask = 0; mask < 16; ++mask) {
      int out = 0;
      for (int lane = 0; lane < 4; ++lane)
        if (mask & (1 << lane)) {
          for (int b = 0; b < 4; ++b)
            pattern[mask][4 * out + b] = static_cast<std::uint8_t>(4 * lane + b);
          ++out;
        }
      for (int b = 4 * out; b < 16; ++b) pattern[mask][b] = 0x80;  // zero
    }
  }
};
constexpr LeftPack kLeftPack;

// The portable selection four pairs at a time: the same test, the touching
// lanes packed to the front and stored four at a time (the chunk's slack
// takes what is not counted). Returns where the whole groups end; *m is
// advanced by the touching pairs.
template <bool kPeriodic>
__attribute__((target("avx2"))) std::size_t selectTouchingAvx2(
    const PairKernelInput& in, const std::uint32_t* first, const std::uint32_t* second,
    std::size_t begin, std::size_t end, TouchingChunk& c, std::size_t* m_io) {
  std::uint32_t* pair = c.pair();
  std::uint32_t* pi = c.i();
  std::uint32_t* pj = c.j();
  std::size_t m = *m_io;
  const __m128i step = _mm_setr_epi32(0, 1, 2, 3);
  std::size_t k = begin;
  for (; k + 4 <= end; k += 4) {
    __m256d dx = _mm256_sub_pd(load4(in.x_cm, first + k), load4(in.x_cm, second + k));
    if constexpr (kPeriodic) dx = _mm256_sub_pd(dx, _mm256_loadu_pd(in.image_shift_x_cm + k));
    const __m256d dy = _mm256_sub_pd(load4(in.y_cm, first + k), load4(in.y_cm, second + k));
    const __m256d reach =
        _mm256_add_pd(load4(in.radius_cm, first + k), load4(in.radius_cm, second + k));
    const __m256d touch = _mm256_cmp_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                        _mm256_mul_pd(reach, reach), _CMP_LT_OQ);
    const int mask = _mm256_movemask_pd(touch);
    const __m128i pack = _mm_load_si128(reinterpret_cast<const __m128i*>(kLeftPack.pattern[mask]));
    const __m128i ks = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)), step);
    const __m128i is = _mm_loadu_si128(reinterpret_cast<const __m128i*>(first + k));
    const __m128i js = _mm_loadu_si128(reinterpret_cast<const __m128i*>(second + k));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(pair + m), _mm_shuffle_epi8(ks, pack));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(pi + m), _mm_shuffle_epi8(is, pack));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(pj + m), _mm_shuffle_epi8(js, pack));
    m += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  }
  *m_io = m;
  return k;
}

}  // namespace

std::size_t selectTouching(const PairKernelInput& in, const std::uint32_t* first,
                           const std::uint32_t* second, std::size_t begin, std::size_t end,
                           TouchingChunk& chunk) {
  return selectTouching(in, first, second, begin, end, chunk, cpuHasAvx2());
}

std::size_t selectTouching(const PairKernelInput& in, const std::uint32_t* first,
                           const std::uint32_t* second, std::size_t begin, std::size_t end,
                           TouchingChunk& chunk, bool avx2) {
  if (end - begin > chunk.capacity())
    throw std::invalid_argument("selectTouching: more pairs than the chunk holds");
  if (avx2 && !cpuHasAvx2()) throw std::invalid_argument("selectTouching: this CPU has no AVX2");
  std::size_t m = 0;
  if (in.image_shift_x_cm != nullptr) {
    const std::size_t done =
        avx2 ? selectTouchingAvx2<true>(in, first, second, begin, end, chunk, &m) : begin;
    return selectTouchingPortable<true>(in, first, second, done, end, chunk, m);
  }
  const std::size_t done =
      avx2 ? selectTouchingAvx2<false>(in, first, second, begin, end, chunk, &m) : begin;
  return selectTouchingPortable<false>(in, first, second, done, end, chunk, m);
}

void touchingForces(const ContactLaw& law, const PairKernelInput& in, TouchingChunk& chunk,
                    std::size_t count, WorstOverlap& worst) {
  touchingForces(law, in, chunk, count, worst, cpuHasAvx2());
}

void touchingForces(const ContactLaw& law, const PairKernelInput& in, TouchingChunk& chunk,
                    std::size_t count, WorstOverlap& worst, bool avx2) {
  if (count > chunk.capacity())
    throw std::invalid_argument("touchingForces: more pairs than the chunk holds");
  if (avx2 && !cpuHasAvx2()) throw std::invalid_argument("touchingForces: this CPU has no AVX2");
  if (in.image_shift_x_cm != nullptr) {
    const std::size_t done = avx2 ? touchingForcesAvx2<true>(law, in, chunk, count, worst) : 0;
    touchingForcesPortable<true>(law, in, chunk, done, count, worst);
    return;
  }
  const std::size_t done = avx2 ? touchingForcesAvx2<false>(law, in, chunk, count, worst) : 0;
  touchingForcesPortable<false>(law, in, chunk, done, count, worst);
}

}  // namespace shakebox
