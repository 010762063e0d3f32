#include "study/measure.h"

#include <cmath>
#include <limits>

#include "analysis/error.h"
#include "analysis/flux.h"
#include "analysis/rise_speed.h"
#include "core/drive.h"
#include "core/run.h"

namespace shakebox::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

bool strobeBased(Measure m) {
  return m == Measure::PeakFlux || m == Measure::FluxDepth || m == Measure::Surface ||
         m == Measure::RingExcess || m == Measure::Rolls;
}

bool isPeriodic(const Config& c) {
  return c.box.sides == Sides::Periodic;
}

}  // namespace

const std::vector<MeasureInfo>& measures() {
  static const std::vector<MeasureInfo> all = {
      {Measure::PeakFlux,
       "peak_flux",
       {{"peak_flux", "particles/period",
         "largest convective flux Phi(D) over the 80 height lines, strobe window (SPEC 5.2)"}}},
      {Measure::FluxDepth,
       "flux_depth_cm",
       {{"flux_depth_cm", "cm",
         "depth below the surface down to which Phi(D) stays above half its peak (SPEC 5.2)"}}},
      {Measure::Surface,
       "surface_cm",
       {{"surface_cm", "cm",
         "surface height: mean over the window's strobe frames of the mean top of the highest "
         "grain per 2 cm column (SPEC 5.2)"}}},
      {Measure::Waiting,
       "waiting_s",
       {{"waiting_s", "s",
         "intruder's waiting time at the bottom: first time its centre is two mean grain "
         "diameters above its start (SPEC 5.3); censored at the run's length when it never is"}},
       true},
      {Measure::RiseSpeed,
       "rise_speed_cm_per_s",
       {{"rise_speed_cm_per_s", "cm/s",
         "intruder's rise speed: least-squares slope of its height between leaving the bottom "
         "(the waiting time) and arriving at the top (90 % of the way to its top level, no "
         "drift after); a run in which it did not get there is left out and counted"}}},
      {Measure::Onset,
       "onset_hz",
       {{"onset_hz", "Hz",
         "convection onset on the rising branch of the frequency ramp: flux through the plane "
         "at half the surface height above the fluctuation level (SPEC 5.5)"},
        {"onset_falling_hz", "Hz", "the same transition on the falling branch (SPEC 5.5)"},
        {"hysteresis_hz", "Hz", "onset_hz - onset_falling_hz (SPEC 5.5)"}}},
      {Measure::RingExcess,
       "ring_excess",
       {{"ring_excess", "%",
         "excess of the mean |F| of grains 4.5-8 cm around the intruder over the same ring in "
         "the paired run without it (SPEC 5.4)"},
        {"ring_excess_lower", "%", "the same for the ring's lower half (y < y_intruder)"},
        {"ring_excess_upper", "%", "the same for the ring's upper half"},
        {"ring_temperature_excess", "%",
         "excess of the granular temperature <|v - v_mean|^2> in the whole ring (SPEC 5.4)"}}},
      {Measure::WhalePeriod,
       "whale_period_s",
       {{"whale_period_s", "s",
         "dominant period of the intruder's up and down at the top (whale effect): the lag of "
         "the highest autocorrelation maximum after its first zero (SPEC 5.3)"},
        {"whale_regularity", "1",
         "the autocorrelation at that lag: 1 strictly periodic, near 0 irregular"}}},
      {Measure::Rolls,
       "roll_count",
       {{"roll_count", "1",
         "convection rolls: sign changes of the period-averaged vertical velocity along the "
         "middle fifth of the packing's height, between lobes beyond the noise threshold "
         "(analysis/README.md)"},
        {"roll_width_cm", "cm",
         "mean width of those rolls, W / roll_count (they tile the line; empty without rolls)"},
        {"roll_width_max_cm", "cm",
         "the widest roll: distance between the |vy|-weighted centres of the up- and downflow "
         "beside it (a wall stands for the flow along it)"},
        {"roll_mode", "1",
         "rolls of the line's dominant Fourier mode: k of cos(k pi x/W) with walls, 2m of "
         "exp(2 pi i m x/W) periodic; empty without rolls"}}},
  };
  return all;
}

const MeasureInfo* findMeasure(const std::string& name) {
  for (const MeasureInfo& m : measures())
    if (m.name == name) return &m;
  return nullptr;
}

const MeasureInfo& info(Measure m) {
  for (const MeasureInfo& i : measures())
    if (i.measure == m) return i;
  return measures().front();
}

std::vector<std::string> measureNames() {
  std::vector<std::string> out;
  for (const MeasureInfo& m : measures()) out.push_back(m.name);
  return out;
}

double periodsInRun(const Config& c) {
  if (!(c.box.amplitude_cm > 0.0)) return 0.0;
  return Drive(driveSpec(c)).phase_rad(c.run.duration_s) / (2.0 * M_PI);
}

std::size_t strobePeriods(const Config& c) {
  // A strobe frame exactly at the end of the run may not be written.
  return static_cast<std::size_t>(std::max(0.0, std::floor(periodsInRun(c) - 1e-6)));
}

std::string whyNot(Measure m, const Config& c, const WindowSpec& window) {
  const std::string name = info(m).name;
  const bool intruder = c.intruder.radius_cm > 0.0;
  if ((m == Measure::Waiting || m == Measure::RiseSpeed || m == Measure::RingExcess ||
       m == Measure::WhalePeriod) &&
      !intruder)
    return name + " needs an intruder, but intruder.radius_cm = " + number(c.intruder.radius_cm) +
           ": set \"intruder.radius_cm\" in [base] or [axes]";
  if (m == Measure::Onset && !(c.box.ramp_s > 0.0))
    return "onset_hz needs a frequency ramp, but box.ramp_s = " + number(c.box.ramp_s) +
           ": set \"box.ramp_s\" and \"box.ramp_to_hz\" (and box.ramp_back = true for the "
           "falling branch) in [base]";
  if (m == Measure::RingExcess && !c.output.forces)
    return "ring_excess needs the contact forces in the trajectory, but output.forces = false: "
           "set \"output.forces\" = true in [base]";
  if (strobeBased(m) || m == Measure::Onset || m == Measure::WhalePeriod) {
    if (!(c.box.amplitude_cm > 0.0))
      return name + " needs a shaken box (strobe frames once per period), but box.amplitude_cm = " +
             number(c.box.amplitude_cm);
  }
  if (strobeBased(m)) {
    const std::size_t periods = strobePeriods(c);
    const auto needed = static_cast<std::size_t>(window.skip_periods) +
                        static_cast<std::size_t>(std::max(window.average_periods, 1));
    if (periods < needed)
      return name + " averages over strobe periods " + std::to_string(window.skip_periods) +
             " to " + std::to_string(window.skip_periods + std::max(window.average_periods, 1)) +
             " ([window] skip_periods = " + std::to_string(window.skip_periods) +
             (window.average_periods > 0
                  ? ", average_periods = " + std::to_string(window.average_periods)
                  : std::string()) +
             "), but run.duration_s = " + number(c.run.duration_s) + " gives " +
             std::to_string(periods) +
             " complete periods at box.frequency_hz = " + number(c.box.frequency_hz) +
             ": lengthen run.duration_s or shorten the window";
  }
  return "";
}

analysis::AnalysisOptions analysisOptions(const std::set<Measure>& wanted, const Config& c,
                                          const WindowSpec& window, const std::string& pair_path) {
  analysis::AnalysisOptions o;
  o.first_period = static_cast<std::size_t>(window.skip_periods);
  const std::size_t available = strobePeriods(c);
  o.periods = window.average_periods > 0
                  ? static_cast<std::size_t>(window.average_periods)
                  : (available > o.first_period ? available - o.first_period : 1);
  for (Measure m : wanted) {
    switch (m) {
      case Measure::PeakFlux:
      case Measure::FluxDepth:
      case Measure::Surface:
        o.only.insert(analysis::Measurement::Flux);
        break;
      case Measure::Rolls:
        o.only.insert(analysis::Measurement::Flux);
        o.only.insert(analysis::Measurement::Field);
        break;
      case Measure::Waiting:
      case Measure::RiseSpeed:
      case Measure::WhalePeriod:
        o.only.insert(analysis::Measurement::Intruder);
        break;
      case Measure::Onset:
        o.only.insert(analysis::Measurement::Ramp);
        break;
      case Measure::RingExcess:
        o.only.insert(analysis::Measurement::Ring);
        o.pair_path = pair_path;
        break;
    }
  }
  return o;
}

analysis::Rolls runRolls(const analysis::AnalysisResults& r, const Config& config) {
  if (!r.has_flux || !r.has_velocity_field)
    throw analysis::Error("rolls need the run's velocity field and surface height");
  const double surface_cm = analysis::fluxPeak(r.flux).surface_cm;
  analysis::RollOptions o;
  o.line_y_cm = 0.5 * surface_cm;
  o.band_cm = 0.2 * surface_cm;
  o.periodic = isPeriodic(config);
  return analysis::measureRolls(r.velocity_field, o);
}

Value quantityValue(const std::string& q, const analysis::AnalysisResults& r,
                    const Config& config) {
  Value v{kNaN, false};
  if (q == "roll_count" || q == "roll_width_cm" || q == "roll_width_max_cm" || q == "roll_mode") {
    try {
      const analysis::Rolls rolls = runRolls(r, config);
      if (q == "roll_count") v.value = static_cast<double>(rolls.count);
      if (q == "roll_width_cm" && rolls.count > 0) v.value = rolls.mean_width_cm;
      if (q == "roll_width_max_cm" && rolls.count > 0) v.value = rolls.max_width_cm;
      // Without rolls the line's strongest mode is its noise's.
      if (q == "roll_mode" && rolls.count > 0) v.value = static_cast<double>(rolls.mode_rolls);
    } catch (const analysis::Error&) {
      // No field on the line (every cell masked): not measured.
    }
    return v;
  }
  if (q == "peak_flux" || q == "flux_depth_cm" || q == "surface_cm") {
    if (!r.has_flux) return v;
    const analysis::FluxPeak p = analysis::fluxPeak(r.flux);
    v.value = q == "peak_flux"    ? p.phi
              : q == "surface_cm" ? p.surface_cm
                                  : p.surface_cm - p.half_depth_cm;
  } else if (q == "waiting_s") {
    if (!r.has_intruder || r.intruder.time_s.empty()) return v;
    const auto& in = r.intruder;
    v.censored = !in.rose;
    v.value = in.rose ? in.waiting_time_s : in.time_s.back() - in.time_s.front();
  } else if (q == "rise_speed_cm_per_s") {
    if (!r.has_intruder) return v;
    const analysis::RiseSpeed s = analysis::riseSpeed(r.intruder);
    if (s.measured) v.value = s.speed_cm_per_s;
  } else if (q == "onset_hz" || q == "onset_falling_hz" || q == "hysteresis_hz") {
    if (!r.has_ramp) return v;
    const auto& ramp = r.ramp;
    if (q == "onset_hz" && ramp.rising.found) v.value = ramp.rising.frequency_hz;
    if (q == "onset_falling_hz" && ramp.falling.found) v.value = ramp.falling.frequency_hz;
    if (q == "hysteresis_hz" && ramp.has_hysteresis) v.value = ramp.hysteresis_hz;
  } else if (q.rfind("ring_", 0) == 0) {
    if (!r.has_force_ring || !r.force_ring.has_pair) return v;
    const auto& fr = r.force_ring;
    if (q == "ring_excess") v.value = fr.excess_whole.force_percent;
    if (q == "ring_excess_lower") v.value = fr.excess_lower.force_percent;
    if (q == "ring_excess_upper") v.value = fr.excess_upper.force_percent;
    if (q == "ring_temperature_excess") v.value = fr.excess_whole.temperature_percent;
  } else if (q == "whale_period_s" || q == "whale_regularity") {
    if (!r.has_intruder || !r.intruder.has_period) return v;
    v.value = q == "whale_period_s" ? r.intruder.top_period_s : r.intruder.top_regularity;
  }
  return v;
}

}  // namespace shakebox::study
