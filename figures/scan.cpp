// The two decisions SPEC leaves to measurement: the box width (§4) and the
// mass rule (§1), over the seeds the profile runs.
#include <algorithm>
#include <cmath>

#include "figures/claims.h"
#include "figures/ensemble.h"

namespace shakebox::figures {

namespace {

std::optional<std::pair<double, double>> peakOf(const RunResult& r) {
  if (!r.results.has_flux) return std::nullopt;
  return std::make_pair(fluxPeak(r.results.flux).phi, 0.0);
}

std::optional<std::pair<double, double>> surfaceOf(const RunResult& r) {
  if (!r.results.has_flux) return std::nullopt;
  return std::make_pair(r.results.flux.surface.mean_cm, 0.0);
}

}  // namespace

WidthScan evaluateWidthScan(const Study& s) {
  WidthScan scan;
  const std::pair<double, const char*> cases[] = {
      {40.0, "scan_w40"}, {60.0, "rise_r4.0"}, {80.0, "scan_w80"}};
  double best_median = 1e300, best_phi = 0.0;
  bool measured = false;
  for (const auto& [width, recipe] : cases) {
    WidthScan::Row row;
    row.width_cm = width;
    const RiseEnsemble rise = risesOf(s, recipe);
    row.runs = rise.n();
    row.risen = rise.km.events;
    row.reached = rise.km.reached;
    row.median_s = rise.km.median;
    row.longest_s = rise.longest_s;
    row.text = rise.text();
    row.peak_phi = over(s, recipe, peakOf).mean();
    row.surface_cm = over(s, recipe, surfaceOf).mean();
    measured = measured || row.runs > 0;
    // The paper: at 3.2 Hz R1 = 4 rises at once, carried by convection. The
    // width whose median wait is shortest, ties broken by the stronger flux.
    if (row.runs > 0 && row.reached &&
        (row.median_s < best_median || (row.median_s == best_median && row.peak_phi > best_phi))) {
      best_median = row.median_s;
      best_phi = row.peak_phi;
      scan.best_width_cm = width;
    }
    scan.rows.push_back(row);
  }
  scan.why = scan.best_width_cm > 0
                 ? "the width at which R1 = 4 rises soonest at 3.2 Hz (the Kaplan–Meier median "
                   "over the seeds; the paper: at once), ties broken by the stronger flux"
             : measured ? "at no width did R1 = 4 rise in half its runs or more, so none "
                          "reproduces the paper's prompt rise"
                        : "no width measured";
  return scan;
}

MassRuleComparison compareMassRules(const Study& s) {
  MassRuleComparison m;
  auto onset = [&](const char* recipe, bool& found, double& f, std::size_t& runs) {
    Ensemble e;
    for (const RunResult* r : s.all(recipe)) {
      if (!r->results.has_ramp || !r->results.ramp.rising.found) continue;
      e.values.push_back(r->results.ramp.rising.frequency_hz);
      e.errors.push_back(r->results.ramp.rising.resolution_hz);
      m.resolution_hz = std::max(m.resolution_hz, r->results.ramp.rising.resolution_hz);
    }
    found = !e.empty();
    f = e.mean();
    runs = e.n();
  };
  onset("ramp_none", m.paper_found, m.paper_onset_hz, m.paper_runs);
  onset("ramp_none_disk", m.disk_found, m.disk_onset_hz, m.disk_runs);
  if (!m.paper_found || !m.disk_found) {
    m.verdict = "not decided: the onset was not found with both rules";
    return m;
  }
  // Distance from the paper's interval [2.6, 2.8] Hz.
  auto distance = [](double f) { return f < 2.6 ? 2.6 - f : f > 2.8 ? f - 2.8 : 0.0; };
  const double dp = distance(m.paper_onset_hz), dd = distance(m.disk_onset_hz);
  if (std::fabs(dp - dd) <= m.resolution_hz) {
    m.verdict =
        "both rules put the onset equally near the paper's, within the ramp's resolution of " +
        num(m.resolution_hz, 2) + " Hz";
  } else {
    m.verdict = std::string("the ") + (dp < dd ? "printed rule m = 2πR²ρ" : "disk rule m = πR²ρ") +
                " puts the onset nearer the paper's (2.6–2.8 Hz)";
  }
  return m;
}

}  // namespace shakebox::figures
