#include "analysis/summary.h"

#include <algorithm>

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "analysis/flux.h"

namespace shakebox::analysis {

std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, fmt, args);
  va_end(args);
  return out;
}

namespace {

std::string ringLine(const char* name, const RingValues& v) {
  return format("%s %.4g +- %.2g dyn (T %.4g +- %.2g cm2/s2, %.1f grains)", name, v.mean_force_dyn,
                v.mean_force_stderr_dyn, v.temperature_cm2_per_s2, v.temperature_stderr_cm2_per_s2,
                v.mean_grains);
}

std::string excessLine(const char* name, const RingExcess& e) {
  return format("%s %+.1f +- %.1f %% (T %+.1f +- %.1f %%)", name, e.force_percent,
                e.force_stderr_percent, e.temperature_percent, e.temperature_stderr_percent);
}

std::string transitionLine(const char* name, const RampTransition& t) {
  if (!t.found) return format("%s: no transition found (%zu periods)", name, t.periods);
  std::string s = format("%s %.4g Hz (+- %.2g)", name, t.frequency_hz, t.resolution_hz);
  if (t.step_fit_found) s += format(", step fit %.4g Hz", t.step_fit_hz);
  return s;
}

}  // namespace

std::vector<std::string> describe(const AnalysisResults& r) {
  std::vector<std::string> out;
  const Window& w = r.window;
  if (w.periods > 0) {
    out.push_back(
        format("window: periods %zu..%zu of %zu (%zu periods, t = %.4g..%.4g s, mean f "
               "%.4g Hz, strobe offset %zu of %d frames/period)%s",
               w.first_period, w.first_period + w.periods - 1, w.periods_available, w.periods,
               w.begin_s, w.end_s, w.mean_frequency_hz, w.strobe_offset, w.frames_per_period,
               w.shortened ? " [SHORTENED]" : ""));
  }
  if (r.has_flux) {
    const SurfaceHeight& s = r.flux.surface;
    out.push_back(s.given ? format("surface height: %.4g cm (given)", s.mean_cm)
                          : format("surface height: %.4g +- %.2g cm (std over strobe frames)",
                                   s.mean_cm, s.std_cm));
  }
  if (r.has_velocity_field) {
    const VelocityField& f = r.velocity_field;
    std::size_t unmasked = 0;
    double vmax = 0.0;
    for (std::size_t c = 0; c < f.mask.size(); ++c) {
      if (f.mask[c]) continue;
      ++unmasked;
      vmax = std::max(vmax, f.speed_cm_per_s[c]);
    }
    out.push_back(
        format("velocity field: %zu x %zu cells of %.3g cm, %zu with >= %lld samples, "
               "max |v| %.3g cm/s",
               f.nx(), f.ny(), f.cell_cm, unmasked, static_cast<long long>(f.min_count), vmax));
  }
  if (r.has_flux && !r.flux.height_cm.empty()) {
    const FluxProfile& f = r.flux;
    std::size_t k = 0;
    for (std::size_t i = 1; i < f.phi_particles_per_period.size(); ++i) {
      if (std::abs(f.phi_particles_per_period[i]) > std::abs(f.phi_particles_per_period[k])) k = i;
    }
    out.push_back(format(
        "flux: %zu lines, largest |Phi| = %.3g +- %.2g particles/period at D = "
        "%.3g cm (%s)",
        f.height_cm.size(), f.phi_particles_per_period[k], f.phi_stderr_particles_per_period[k],
        f.height_cm[k], fluxBandsDescription(f).c_str()));
  }
  if (r.has_intruder) {
    const IntruderResult& in = r.intruder;
    std::string s = format("intruder (R = %.3g cm, %zu samples from %s): start %.3g cm; ",
                           in.radius_cm, in.time_s.size(), in.source.c_str(), in.start_height_cm);
    if (!in.rose) {
      s += format("never rose more than %.3g cm", in.threshold_cm);
    } else {
      s += format("waiting time %.4g s (rise > %.3g cm)", in.waiting_time_s, in.threshold_cm);
      if (in.has_top_phase && !in.at_top) {
        s += format("; still rising at the end (%.3g cm/s over the last %.3g s)",
                    in.top_drift_cm_per_s, in.top_duration_s);
      }
      if (in.at_top) {
        s += format("; at the top from %.4g s: mean %.4g cm, std %.2g cm, amplitude %.2g cm",
                    in.arrival_time_s, in.top_mean_height_cm, in.top_std_height_cm,
                    in.top_amplitude_cm);
        if (in.has_period) {
          s += format(", period %.3g s (regularity %.2f)", in.top_period_s, in.top_regularity);
        }
      }
    }
    out.push_back(s);
  }
  if (r.has_force_ring) {
    const ForceRingResult& fr = r.force_ring;
    out.push_back(
        format("force ring %.3g..%.3g cm over %zu frames: ", fr.inner_cm, fr.outer_cm, fr.frames) +
        ringLine("whole", fr.whole) + "; " + ringLine("lower", fr.lower) + "; " +
        ringLine("upper", fr.upper));
    if (fr.has_pair) {
      out.push_back("force ring excess over " + fr.pair_source + ": " +
                    excessLine("whole", fr.excess_whole) + "; " +
                    excessLine("lower", fr.excess_lower) + "; " +
                    excessLine("upper", fr.excess_upper));
    }
  }
  if (r.has_ramp) {
    const RampResult& rp = r.ramp;
    std::string s =
        format("ramp (plane at %.3g cm, %zu periods): ", rp.plane_height_cm, rp.time_s.size()) +
        transitionLine("rising", rp.rising) + "; " + transitionLine("falling", rp.falling);
    if (rp.has_hysteresis) s += format("; hysteresis %+.3g Hz", rp.hysteresis_hz);
    out.push_back(s);
  }
  if (r.has_fields) {
    const ContinuumFields& f = r.fields;
    double peak = 0.0;
    for (double p : f.pressure_dyn_per_cm) peak = std::max(peak, p);
    std::string s = format(
        "fields (%s kernel, width %.3g cm, %zu x %zu cells of %.3g cm, %zu strobe frames): mass "
        "in the grid %.4g of %.4g g; largest pressure %.4g dyn/cm",
        f.kernel.c_str(), f.width_cm, f.nx(), f.ny(), f.cell_cm, f.frame.size(), f.mass_in_grid_g,
        f.material_mass_g, peak);
    s += f.has_contacts ? format("; %.0f contacts a frame (%.0f with walls)", f.mean_contacts,
                                 f.mean_wall_contacts)
                        : std::string("; no contacts in the file: kinetic stress only");
    out.push_back(s);
  }
  return out;
}

}  // namespace shakebox::analysis
