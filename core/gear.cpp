#include "core/gear.h"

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

}  // namespace

void gearPredict(GearState& s, std::size_t begin, std::size_t end) {
  if (end <= begin) return;
  predict(s.r[0].data() + begin, s.r[1].data() + begin, s.r[2].data() + begin,
          s.r[3].data() + begin, s.r[4].data() + begin, s.r[5].data() + begin, end - begin);
}

void gearCorrect(GearState& s, const double* acceleration, double dt_s,
                 const GearCoefficients& coefficients, std::size_t begin, std::size_t end) {
  if (end <= begin) return;
  correct(s.r[0].data() + begin, s.r[1].data() + begin, s.r[2].data() + begin,
          s.r[3].data() + begin, s.r[4].data() + begin, s.r[5].data() + begin,
          acceleration + begin, 0.5 * dt_s * dt_s, coefficients.c.data(), end - begin);
}

}  // namespace shakebox
