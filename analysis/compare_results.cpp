#include "analysis/compare_results.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "analysis/summary.h"

namespace shakebox::analysis {

namespace {

Measured withSigma(double value, double sigma, bool has_sigma) {
  return Measured{value, has_sigma ? sigma : 0.0, has_sigma};
}

Measured valueOnly(double value) {
  return Measured{value, 0.0, false};
}

// A measurement present in one file only: one entry naming it.
void addOneSided(NumbersComparison& out, const std::string& name, bool in_expected) {
  out.quantities.push_back(oneSided(name, "", in_expected, {}));
}

ProfileData phiProfile(const FluxProfile& f) {
  return {f.height_cm, f.phi_particles_per_period, f.phi_stderr_particles_per_period,
          f.has_stderr && f.blocks >= 2};
}

void compareFlux(const FluxProfile& e, const FluxProfile& a, const ConsistencyOptions& options,
                 NumbersComparison& out) {
  ProfileComparison phi = compareProfile("flux.phi", "particles per period", "D (cm)",
                                         phiProfile(e), phiProfile(a), options);
  if (phi.agreement != Agreement::NotJudged && phi.note.empty()) {
    phi.note = format(
        "block standard errors over %zu and %zu blocks; line k at the same "
        "fraction of each file's surface height",
        e.blocks, a.blocks);
  }
  out.profiles.push_back(std::move(phi));
  QuantityComparison surface =
      compareQuantity("flux.surface_height_cm", "cm", valueOnly(e.surface.mean_cm),
                      valueOnly(a.surface.mean_cm), options);
  surface.note = format(
      "no uncertainty of the mean in the files (their spread over frames: %.3g "
      "and %.3g cm)",
      e.surface.std_cm, a.surface.std_cm);
  out.quantities.push_back(std::move(surface));
}

void compareField(const VelocityField& e, const VelocityField& a, NumbersComparison& out) {
  ProfileComparison p;
  p.name = "velocity_field";
  p.unit = "cm s-1";
  p.coordinate = "cell";
  p.agreement = Agreement::NotJudged;
  if (e.nx() != a.nx() || e.ny() != a.ny()) {
    p.note = format(
        "grids differ (%zux%zu and %zux%zu cells); no per-cell uncertainty in the "
        "files",
        e.nx(), e.ny(), a.nx(), a.ny());
    out.profiles.push_back(std::move(p));
    return;
  }
  double largest = 0.0, sum_squares = 0.0;
  std::size_t cells = 0;
  for (std::size_t k = 0; k < e.vx_cm_per_s.size() && k < a.vx_cm_per_s.size(); ++k) {
    if (e.mask[k] || a.mask[k]) continue;
    const double d =
        std::hypot(a.vx_cm_per_s[k] - e.vx_cm_per_s[k], a.vy_cm_per_s[k] - e.vy_cm_per_s[k]);
    largest = std::max(largest, d);
    sum_squares += d * d;
    ++cells;
  }
  p.lines = cells;
  p.note = format(
      "no per-cell uncertainty in the files: not judged; over %zu cells unmasked on "
      "both sides the mean velocities differ by %.3g cm/s RMS, %.3g at most",
      cells, cells ? std::sqrt(sum_squares / double(cells)) : 0.0, largest);
  out.profiles.push_back(std::move(p));
}

// RMS and largest difference of a per-cell quantity over cells unmasked on
// both sides (masks of the same grid).
struct CellDifference {
  std::size_t cells = 0;
  double rms = 0.0, largest = 0.0;
};
CellDifference cellDifference(const std::vector<double>& e, const std::vector<double>& a,
                              const std::vector<std::uint8_t>& mask_e,
                              const std::vector<std::uint8_t>& mask_a) {
  CellDifference d;
  double sum_squares = 0.0;
  for (std::size_t k = 0; k < e.size() && k < a.size(); ++k) {
    if ((k < mask_e.size() && mask_e[k]) || (k < mask_a.size() && mask_a[k])) continue;
    const double delta = std::fabs(a[k] - e[k]);
    d.largest = std::max(d.largest, delta);
    sum_squares += delta * delta;
    ++d.cells;
  }
  d.rms = d.cells ? std::sqrt(sum_squares / double(d.cells)) : 0.0;
  return d;
}

void compareContinuum(const ContinuumFields& e, const ContinuumFields& a, NumbersComparison& out) {
  ProfileComparison p;
  p.name = "fields";
  p.coordinate = "cell";
  p.agreement = Agreement::NotJudged;
  if (e.nx() != a.nx() || e.ny() != a.ny()) {
    p.note = format(
        "grids differ (%zux%zu and %zux%zu cells); no per-cell uncertainty in the "
        "files",
        e.nx(), e.ny(), a.nx(), a.ny());
    out.profiles.push_back(std::move(p));
    return;
  }
  const CellDifference rho =
      cellDifference(e.density_g_per_cm2, a.density_g_per_cm2, e.mask, a.mask);
  const CellDifference pressure =
      cellDifference(e.pressure_dyn_per_cm, a.pressure_dyn_per_cm, e.mask, a.mask);
  p.lines = rho.cells;
  p.note = format(
      "no per-cell uncertainty in the files: not judged; over %zu cells unmasked on "
      "both sides the density differs by %.3g g/cm2 RMS (%.3g at most), the pressure "
      "by %.3g dyn/cm RMS (%.3g at most)",
      rho.cells, rho.rms, rho.largest, pressure.rms, pressure.largest);
  out.profiles.push_back(std::move(p));
}

void compareIntruder(const IntruderResult& e, const IntruderResult& a,
                     const ConsistencyOptions& options, NumbersComparison& out) {
  QuantityComparison w =
      compareQuantity("intruder.waiting_time_s", "s", valueOnly(e.waiting_time_s),
                      valueOnly(a.waiting_time_s), options);
  if (e.rose != a.rose) {
    w.note = std::string("one run each, no uncertainty; the intruder rose in the ") +
             (e.rose ? "expected" : "actual") + " run only (the other is censored at its length)";
  } else if (!e.rose) {
    w.note = "one run each, no uncertainty; the intruder rose in neither run (both censored)";
  } else {
    w.note = "one run each: no uncertainty in the files";
  }
  out.quantities.push_back(std::move(w));
  if (e.has_period && a.has_period) {
    QuantityComparison t = compareQuantity("intruder.top_period_s", "s", valueOnly(e.top_period_s),
                                           valueOnly(a.top_period_s), options);
    t.note = "one run each: no uncertainty in the files";
    out.quantities.push_back(std::move(t));
  } else if (e.has_period != a.has_period) {
    addOneSided(out, "intruder.top_period_s", e.has_period);
  }
}

void compareRingValues(const std::string& prefix, const RingValues& e, const RingValues& a,
                       bool has_sigma, const ConsistencyOptions& options, NumbersComparison& out) {
  out.quantities.push_back(
      compareQuantity(prefix + ".mean_force_dyn", "dyn",
                      withSigma(e.mean_force_dyn, e.mean_force_stderr_dyn, has_sigma),
                      withSigma(a.mean_force_dyn, a.mean_force_stderr_dyn, has_sigma), options));
  out.quantities.push_back(compareQuantity(
      prefix + ".temperature_cm2_per_s2", "cm2 s-2",
      withSigma(e.temperature_cm2_per_s2, e.temperature_stderr_cm2_per_s2, has_sigma),
      withSigma(a.temperature_cm2_per_s2, a.temperature_stderr_cm2_per_s2, has_sigma), options));
}

void compareExcess(const std::string& prefix, const RingExcess& e, const RingExcess& a,
                   bool has_sigma, const ConsistencyOptions& options, NumbersComparison& out) {
  out.quantities.push_back(compareQuantity(
      prefix + ".force_percent", "%", withSigma(e.force_percent, e.force_stderr_percent, has_sigma),
      withSigma(a.force_percent, a.force_stderr_percent, has_sigma), options));
  out.quantities.push_back(compareQuantity(
      prefix + ".temperature_percent", "%",
      withSigma(e.temperature_percent, e.temperature_stderr_percent, has_sigma),
      withSigma(a.temperature_percent, a.temperature_stderr_percent, has_sigma), options));
}

void compareRing(const ForceRingResult& e, const ForceRingResult& a,
                 const ConsistencyOptions& options, NumbersComparison& out) {
  // Block standard errors exist from two blocks on.
  const bool sigma = e.blocks >= 2 && a.blocks >= 2;
  compareRingValues("force_ring.whole", e.whole, a.whole, sigma, options, out);
  compareRingValues("force_ring.lower", e.lower, a.lower, sigma, options, out);
  compareRingValues("force_ring.upper", e.upper, a.upper, sigma, options, out);
  if (e.has_pair != a.has_pair) {
    addOneSided(out, "force_ring.pair", e.has_pair);
    return;
  }
  if (!e.has_pair) return;
  compareRingValues("force_ring.pair.whole", e.pair_whole, a.pair_whole, sigma, options, out);
  compareRingValues("force_ring.pair.lower", e.pair_lower, a.pair_lower, sigma, options, out);
  compareRingValues("force_ring.pair.upper", e.pair_upper, a.pair_upper, sigma, options, out);
  compareExcess("force_ring.excess.whole", e.excess_whole, a.excess_whole, sigma, options, out);
  compareExcess("force_ring.excess.lower", e.excess_lower, a.excess_lower, sigma, options, out);
  compareExcess("force_ring.excess.upper", e.excess_upper, a.excess_upper, sigma, options, out);
}

void compareTransition(const std::string& name, const RampTransition& e, const RampTransition& a,
                       const ConsistencyOptions& options, NumbersComparison& out) {
  if (e.found != a.found) {
    addOneSided(out, name, e.found);
    return;
  }
  if (!e.found) return;
  QuantityComparison q =
      compareQuantity(name, "Hz", valueOnly(e.frequency_hz), valueOnly(a.frequency_hz), options);
  q.note = format(
      "one ramp each: no uncertainty in the files (resolution %.3g and %.3g Hz, half "
      "the running-mean window, is not a standard error)",
      e.resolution_hz, a.resolution_hz);
  out.quantities.push_back(std::move(q));
}

void compareWindows(const Window& e, const Window& a, NumbersComparison& out) {
  if (e.periods != a.periods || e.first_period != a.first_period) {
    out.notes.push_back(format("the windows differ: periods %zu-%zu expected, %zu-%zu actual",
                               e.first_period, e.first_period + e.periods, a.first_period,
                               a.first_period + a.periods));
  }
}

}  // namespace

NumbersComparison compareAnalyses(const AnalysisResults& expected, const AnalysisResults& actual,
                                  const ConsistencyOptions& options) {
  NumbersComparison out;
  compareWindows(expected.window, actual.window, out);
  if (expected.grains != actual.grains || expected.box_width_cm != actual.box_width_cm) {
    out.notes.push_back(
        format("different systems: %zu grains in %.4g cm expected, %zu in %.4g cm "
               "actual",
               expected.grains, expected.box_width_cm, actual.grains, actual.box_width_cm));
  }
  if (expected.has_flux && actual.has_flux) {
    compareFlux(expected.flux, actual.flux, options, out);
  } else if (expected.has_flux != actual.has_flux) {
    addOneSided(out, "flux", expected.has_flux);
  }
  if (expected.has_velocity_field && actual.has_velocity_field) {
    compareField(expected.velocity_field, actual.velocity_field, out);
  } else if (expected.has_velocity_field != actual.has_velocity_field) {
    addOneSided(out, "velocity_field", expected.has_velocity_field);
  }
  if (expected.has_fields && actual.has_fields) {
    compareContinuum(expected.fields, actual.fields, out);
  } else if (expected.has_fields != actual.has_fields) {
    addOneSided(out, "fields", expected.has_fields);
  }
  if (expected.has_intruder && actual.has_intruder) {
    compareIntruder(expected.intruder, actual.intruder, options, out);
  } else if (expected.has_intruder != actual.has_intruder) {
    addOneSided(out, "intruder", expected.has_intruder);
  }
  if (expected.has_force_ring && actual.has_force_ring) {
    compareRing(expected.force_ring, actual.force_ring, options, out);
  } else if (expected.has_force_ring != actual.has_force_ring) {
    addOneSided(out, "force_ring", expected.has_force_ring);
  }
  if (expected.has_ramp && actual.has_ramp) {
    compareTransition("ramp.rising_hz", expected.ramp.rising, actual.ramp.rising, options, out);
    compareTransition("ramp.falling_hz", expected.ramp.falling, actual.ramp.falling, options, out);
  } else if (expected.has_ramp != actual.has_ramp) {
    addOneSided(out, "ramp", expected.has_ramp);
  }
  return out;
}

}  // namespace shakebox::analysis
