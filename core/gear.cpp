#include "core/gear.h"

namespace shakebox {

void gearPredict(GearState& s) {
  const std::size_t n = s.size();
  double* r0 = s.r[0].data();
  double* r1 = s.r[1].data();
  double* r2 = s.r[2].data();
  double* r3 = s.r[3].data();
  double* r4 = s.r[4].data();
  const double* r5 = s.r[5].data();
  for (std::size_t i = 0; i < n; ++i) {
    r0[i] += r1[i] + r2[i] + r3[i] + r4[i] + r5[i];
    r1[i] += 2.0 * r2[i] + 3.0 * r3[i] + 4.0 * r4[i] + 5.0 * r5[i];
    r2[i] += 3.0 * r3[i] + 6.0 * r4[i] + 10.0 * r5[i];
    r3[i] += 4.0 * r4[i] + 10.0 * r5[i];
    r4[i] += 5.0 * r5[i];
  }
}

void gearCorrect(GearState& s, const double* acceleration, double dt_s,
                 const GearCoefficients& coefficients) {
  const std::size_t n = s.size();
  const double half_dt2 = 0.5 * dt_s * dt_s;
  const auto& c = coefficients.c;
  for (std::size_t i = 0; i < n; ++i) {
    const double delta = half_dt2 * acceleration[i] - s.r[2][i];
    s.r[0][i] += c[0] * delta;
    s.r[1][i] += c[1] * delta;
    s.r[2][i] += c[2] * delta;
    s.r[3][i] += c[3] * delta;
    s.r[4][i] += c[4] * delta;
    s.r[5][i] += c[5] * delta;
  }
}

}  // namespace shakebox
