#include "core/gear.h"

#include <stdexcept>

namespace shakebox {

namespace {

// Straight loops over restrict-qualified parameters so that the compiler
// vectorises them; the arithmetic per element is unchanged, so results do
// not depend on the vector width.
void predict(double* __restrict r0, double* __restrict r1, double* __restrict r2,
             double* __restrict r3, double* __restrict r4, const double* __restrict r5,
             std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    r0[i] += r1[i] + r2[i] + r3[i] + r4[i] + r5[i];
    r1[i] += 2.0 * r2[i] + 3.0 * r3[i] + 4.0 * r4[i] + 5.0 * r5[i];
    r2[i] += 3.0 * r3[i] + 6.0 * r4[i] + 10.0 * r5[i];
    r3[i] += 4.0 * r4[i] + 10.0 * r5[i];
    r4[i] += 5.0 * r5[i];
  }
}

void correct(double* __restrict r0, double* __restrict r1, double* __restrict r2,
             double* __restrict r3, double* __restrict r4, double* __restrict r5,
             const double* __restrict a, double half_dt2, const double* c, std::size_t n) {
  const double c0 = c[0], c1 = c[1], c2 = c[2], c3 = c[3], c4 = c[4], c5 = c[5];
  for (std::size_t i = 0; i < n; ++i) {
    const double delta = half_dt2 * a[i] - r2[i];
    r0[i] += c0 * delta;
    r1[i] += c1 * delta;
    r2[i] += c2 * delta;
    r3[i] += c3 * delta;
    r4[i] += c4 * delta;
    r5[i] += c5 * delta;
  }
}

// The corrector of one step from the forces, then the predictor of the next,
// in one pass over memory, with the arithmetic of correct() and predict().
// `next_rate` receives the next step's predicted rate.
template <bool kValue, bool kDrag, bool kCorrected, bool kZero>
[[gnu::always_inline]] inline void correctThenPredict(
    double* __restrict r0, double* __restrict r1, double* __restrict r2, double* __restrict r3,
    double* __restrict r4, double* __restrict r5, double* __restrict force,
    const double* __restrict inv_mass, double g, double drag, double half_dt2, const double* c,
    double inv_dt, double* __restrict next_rate, double* __restrict corrected_value,
    double* __restrict corrected_rate, double* __restrict predicted_value, std::size_t n) {
  const double c0 = c[0], c1 = c[1], c2 = c[2], c3 = c[3], c4 = c[4], c5 = c[5];
  for (std::size_t i = 0; i < n; ++i) {
    // Without drag (every measured run) the predicted rate is not needed: for
    // a finite rate drag·rate = ±0 changes no acceleration (the force sum is
    // never −0, so neither is the acceleration). The rate is the one the
    // force evaluation read: r_1·(1/Δt), as the last pass wrote it.
    double a = force[i] * inv_mass[i] - g;
    if constexpr (kZero) force[i] = 0.0;
    if constexpr (kDrag) a -= drag * (r1[i] * inv_dt);
    const double delta = half_dt2 * a - r2[i];
    const double x0 = r0[i] + c0 * delta, x1 = r1[i] + c1 * delta, x2 = r2[i] + c2 * delta,
                 x3 = r3[i] + c3 * delta, x4 = r4[i] + c4 * delta, x5 = r5[i] + c5 * delta;
    if constexpr (kCorrected) {
      corrected_value[i] = x0;
      corrected_rate[i] = x1 * inv_dt;
    }
    const double p0 = x0 + (x1 + x2 + x3 + x4 + x5);
    const double p1 = x1 + (2.0 * x2 + 3.0 * x3 + 4.0 * x4 + 5.0 * x5);
    r0[i] = p0;
    r1[i] = p1;
    r2[i] = x2 + (3.0 * x3 + 6.0 * x4 + 10.0 * x5);
    r3[i] = x3 + (4.0 * x4 + 10.0 * x5);
    r4[i] = x4 + 5.0 * x5;
    r5[i] = x5;
    if constexpr (kValue) predicted_value[i] = p0;
    next_rate[i] = p1 * inv_dt;
  }
}

// One range of gearCorrectThenPredict, its outputs chosen (null: not written).
struct PassArgs {
  double* r[6];
  double* force;  // written only where zero_force
  const double* inv_mass;
  double g, drag, half_dt2;
  const double* c;
  double inv_dt;
  double* next_rate;
  double* corrected_value;
  double* corrected_rate;
  double* predicted_value;
  bool zero_force;
  std::size_t n;
};

// Unpacked into restrict-qualified parameters: GCC honours restrict there,
// not on local pointers (taking PassArgs directly lost the vectorisation:
// 13 instead of 4 us per BM_GearPass on the paper box).
template <bool kValue, bool kDrag, bool kCorrected, bool kZero>
[[gnu::always_inline]] inline void run(const PassArgs& a) {
  correctThenPredict<kValue, kDrag, kCorrected, kZero>(
      a.r[0], a.r[1], a.r[2], a.r[3], a.r[4], a.r[5], a.force, a.inv_mass, a.g, a.drag, a.half_dt2,
      a.c, a.inv_dt, a.next_rate, a.corrected_value, a.corrected_rate, a.predicted_value, a.n);
}

// The loop for this combination of outputs, drag and zeroing: each run-time
// flag in turn becomes a template argument. Templates rather than lambdas:
// they are inlined into each ISA's entry below, and a lambda would be
// compiled for the baseline ISA only.
template <bool... kChosen>
[[gnu::always_inline]] inline void runChosen(const PassArgs& a) {
  run<kChosen...>(a);
}
template <bool... kChosen, typename... Flags>
[[gnu::always_inline]] inline void runChosen(const PassArgs& a, bool flag, Flags... rest) {
  if (flag)
    runChosen<kChosen..., true>(a, rest...);
  else
    runChosen<kChosen..., false>(a, rest...);
}
[[gnu::always_inline]] inline void dispatch(const PassArgs& a) {
  runChosen<>(a, a.predicted_value != nullptr, a.drag != 0.0, a.corrected_value != nullptr,
              a.zero_force);
}

// The same loops compiled for 4 doubles per instruction. Every operation is
// one IEEE multiply or add per element (no fused multiply-add:
// -ffp-contract=off), so both give the same bytes. (AVX-512 measured slower
// than AVX2 on the paper box: 5-7 vs 4 us per pass, bench/micro BM_GearPass.)
void passBaseline(const PassArgs& a) {
  dispatch(a);
}
__attribute__((target("avx2"))) void passAvx2(const PassArgs& a) {
  dispatch(a);
}

}  // namespace

std::vector<GearIsa> gearIsasSupported() {
  std::vector<GearIsa> isas{GearIsa::kBaseline};
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) isas.push_back(GearIsa::kAvx2);
  return isas;
}

GearIsa gearIsaBest() {
  static const GearIsa best = gearIsasSupported().back();
  return best;
}

const char* gearIsaName(GearIsa isa) {
  switch (isa) {
    case GearIsa::kAvx2:
      return "avx2";
    default:
      return "baseline";
  }
}

void gearCorrectThenPredict(GearState& s, const GearForcing& in, double dt_s,
                            const GearCoefficients& coefficients, std::size_t begin,
                            std::size_t end, GearIsa isa) {
  if (end <= begin) return;
  const bool corrected = in.corrected_value != nullptr, value = in.predicted_value != nullptr;
  // Written only where the caller asked for zeroing (and gave writable forces).
  double* force = const_cast<double*>(in.force);
  const PassArgs a{{s.r[0].data() + begin, s.r[1].data() + begin, s.r[2].data() + begin,
                    s.r[3].data() + begin, s.r[4].data() + begin, s.r[5].data() + begin},
                   force + begin,
                   in.inv_mass + begin,
                   in.g,
                   in.drag,
                   0.5 * dt_s * dt_s,
                   coefficients.c.data(),
                   1.0 / dt_s,
                   in.next_rate + begin,
                   corrected ? in.corrected_value + begin : nullptr,
                   corrected ? in.corrected_rate + begin : nullptr,
                   value ? in.predicted_value + begin : nullptr,
                   in.zero_force,
                   end - begin};
  switch (isa) {
    case GearIsa::kAvx2:
      // An instruction this CPU lacks would kill the process without a word.
      if (gearIsaBest() != GearIsa::kAvx2)
        throw std::invalid_argument("gearCorrectThenPredict: this CPU has no AVX2");
      passAvx2(a);
      break;
    default:
      passBaseline(a);
  }
}

void gearPredict(GearState& s) {
  predict(s.r[0].data(), s.r[1].data(), s.r[2].data(), s.r[3].data(), s.r[4].data(), s.r[5].data(),
          s.size());
}

void gearCorrect(GearState& s, const double* acceleration, double dt_s,
                 const GearCoefficients& coefficients) {
  correct(s.r[0].data(), s.r[1].data(), s.r[2].data(), s.r[3].data(), s.r[4].data(), s.r[5].data(),
          acceleration, 0.5 * dt_s * dt_s, coefficients.c.data(), s.size());
}

}  // namespace shakebox
