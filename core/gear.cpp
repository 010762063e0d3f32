#include "core/gear.h"

namespace shakebox {

// Straight loops over restrict-qualified arrays so that the compiler
// vectorises them; the arithmetic per element is unchanged, so results do not
// depend on the vector width.
void gearPredict(GearState& s, std::size_t begin, std::size_t end) {
  double* __restrict r0 = s.r[0].data();
  double* __restrict r1 = s.r[1].data();
  double* __restrict r2 = s.r[2].data();
  double* __restrict r3 = s.r[3].data();
  double* __restrict r4 = s.r[4].data();
  const double* __restrict r5 = s.r[5].data();
  for (std::size_t i = begin; i < end; ++i) {
    r0[i] += r1[i] + r2[i] + r3[i] + r4[i] + r5[i];
    r1[i] += 2.0 * r2[i] + 3.0 * r3[i] + 4.0 * r4[i] + 5.0 * r5[i];
    r2[i] += 3.0 * r3[i] + 6.0 * r4[i] + 10.0 * r5[i];
    r3[i] += 4.0 * r4[i] + 10.0 * r5[i];
    r4[i] += 5.0 * r5[i];
  }
}

void gearCorrect(GearState& s, const double* acceleration, double dt_s,
                 const GearCoefficients& coefficients, std::size_t begin, std::size_t end) {
  const double half_dt2 = 0.5 * dt_s * dt_s;
  const double c0 = coefficients.c[0], c1 = coefficients.c[1], c2 = coefficients.c[2],
               c3 = coefficients.c[3], c4 = coefficients.c[4], c5 = coefficients.c[5];
  double* __restrict r0 = s.r[0].data();
  double* __restrict r1 = s.r[1].data();
  double* __restrict r2 = s.r[2].data();
  double* __restrict r3 = s.r[3].data();
  double* __restrict r4 = s.r[4].data();
  double* __restrict r5 = s.r[5].data();
  const double* __restrict a = acceleration;
  for (std::size_t i = begin; i < end; ++i) {
    const double delta = half_dt2 * a[i] - r2[i];
    r0[i] += c0 * delta;
    r1[i] += c1 * delta;
    r2[i] += c2 * delta;
    r3[i] += c3 * delta;
    r4[i] += c4 * delta;
    r5[i] += c5 * delta;
  }
}

}  // namespace shakebox
