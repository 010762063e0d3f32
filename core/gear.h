#pragma once
// Gear's predictor–corrector with six scaled values per degree of freedom,
// r_k = (Δt^k / k!) d^k r/dt^k, k = 0..5 (Allen & Tildesley, Computer
// Simulation of Liquids, §3.2 and appendix E). The corrector coefficients
// default to Gear's set for second-order equations whose forces depend on
// velocity, c0 = 3/16 (SPEC §3); c0 = 3/20 is the position-only set.
#include <array>
#include <cstddef>
#include <vector>

namespace shakebox {

struct GearCoefficients {
  std::array<double, 6> c;
  static GearCoefficients velocityDependent() {
    return {{3.0 / 16.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0}};
  }
  static GearCoefficients positionOnly() {
    return {{3.0 / 20.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0}};
  }
};

// The six scaled values of one coordinate for n bodies, one array per order.
struct GearState {
  std::array<std::vector<double>, 6> r;
  void resize(std::size_t n) {
    for (auto& a : r) a.assign(n, 0.0);
  }
  std::size_t size() const { return r[0].size(); }
};

// Taylor step of all six values (the Pascal-triangle matrix).
void gearPredict(GearState& s);
// r_k += c_k Δ with Δ = (Δt²/2) a − r_2 (predicted).
void gearCorrect(GearState& s, const double* acceleration, double dt_s,
                 const GearCoefficients& coefficients);

// The engine's step in one pass over memory, with the arithmetic of
// gearCorrect then gearPredict (so the same bytes): corrects with
// a = force·inv_mass − g − drag·rate (rate = r_1/Δt as predicted), copies the
// corrected value r_0 and rate r_1/Δt out (unless corrected_value is null:
// then neither), predicts the next step and copies its value (unless
// predicted_value is null) and rate r_1/Δt out.
struct GearForcing {
  const double* force;
  const double* inv_mass;
  double g = 0.0, drag = 0.0;
  double* next_rate;
  double* corrected_value;
  double* corrected_rate;
  double* predicted_value;
  // Each force is set to +0.0 once read (force must point to writable
  // memory): the next step's sums then start from zeros without a pass of
  // their own over the forces.
  bool zero_force = false;
};
// The instruction sets the pass is compiled for, chosen at run time: on the
// paper box its ~400 bytes per particle come from L2, and AVX2 moves them
// in ~0.55x the time of the SSE2 baseline. Both give the same bytes.
enum class GearIsa { kBaseline, kAvx2 };
std::vector<GearIsa> gearIsasSupported();  // by this CPU, baseline first
GearIsa gearIsaBest();                     // the widest of them
const char* gearIsaName(GearIsa isa);
void gearCorrectThenPredict(GearState& s, const GearForcing& forcing, double dt_s,
                            const GearCoefficients& coefficients, std::size_t begin,
                            std::size_t end, GearIsa isa = gearIsaBest());

}  // namespace shakebox
