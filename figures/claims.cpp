#include "figures/claims.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>

#include "figures/ensemble.h"

namespace shakebox::figures {

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Reproduced:
      return "reproduced";
    case Verdict::NotReproduced:
      return "not reproduced";
    default:
      return "inconclusive";
  }
}

namespace {

// A verdict reached on fewer realisations than an ensemble needs is not
// given: the claim is inconclusive, and says what the runs alone point to.
void needEnsembles(Claim& c, std::size_t n, std::size_t needed) {
  if (n >= needed || c.why == "runs missing") return;
  if (c.verdict != Verdict::Inconclusive)
    c.why =
        tooFew(n, needed) + "; the runs alone point to '" + verdictName(c.verdict) + "': " + c.why;
  else
    c.why = tooFew(n, needed) + "; " + c.why;
  c.verdict = Verdict::Inconclusive;
}

std::size_t smallest(std::initializer_list<std::size_t> ns) {
  return *std::min_element(ns.begin(), ns.end());
}

std::optional<std::pair<double, double>> peakOf(const RunResult& r) {
  if (!r.results.has_flux) return std::nullopt;
  const FluxPeak p = fluxPeak(r.results.flux);
  return std::make_pair(p.phi, p.stderr_phi);
}

std::optional<std::pair<double, double>> halfDepthOf(const RunResult& r) {
  if (!r.results.has_flux) return std::nullopt;
  const FluxPeak p = fluxPeak(r.results.flux);
  // How far below the surface the rolls reach: surface − D(half), to a line's spacing.
  return std::make_pair(p.surface_cm - p.half_depth_cm,
                        r.results.flux.height_cm.size() > 1
                            ? r.results.flux.height_cm[1] - r.results.flux.height_cm[0]
                            : 0.0);
}

Claim claim1(const Study& s) {
  Claim c;
  c.number = 1;
  c.paper = "f = 2.6 Hz: almost no directed flow, only fluctuations, in both systems.";
  const Ensemble n26 = over(s, "window_f2.6_none", peakOf),
                 i26 = over(s, "window_f2.6_r4.0", peakOf);
  const Ensemble n30 = over(s, "window_f3.0_none", peakOf),
                 i30 = over(s, "window_f3.0_r4.0", peakOf);
  c.ours = "peak Φ (particles/period) at 2.6 Hz: without " + n26.text() + ", with " + i26.text() +
           "; at 3.0 Hz: without " + n30.text() + ", with " + i30.text() + ".";
  if (n26.empty() || i26.empty() || n30.empty() || i30.empty()) {
    c.why = "runs missing";
    return c;
  }
  // "Almost no directed flow": the peak at 2.6 Hz is below a quarter of the
  // 3.0 Hz peak, or not significant (< 3 σ).
  auto quiet = [](const Ensemble& low, const Ensemble& high) {
    return low.mean() < 0.25 * std::max(high.mean(), 0.0) || low.mean() < 3.0 * low.error();
  };
  const bool both = quiet(n26, n30) && quiet(i26, i30);
  c.verdict = both ? Verdict::Reproduced : Verdict::NotReproduced;
  c.why =
      both ? "in both systems the 2.6 Hz peak is below 1/4 of the 3.0 Hz peak or within 3σ of zero"
           : "a directed flow at 2.6 Hz is as large as a quarter of the 3.0 Hz flow or more";
  needEnsembles(c, smallest({n26.n(), i26.n(), n30.n(), i30.n()}), kMinRealisations);
  return c;
}

Claim claim2(const Study& s) {
  Claim c;
  c.number = 2;
  c.paper = "f = 2.8 Hz: with the intruder the rolls are stronger and reach deeper.";
  const Ensemble pn = over(s, "window_f2.8_none", peakOf), pi = over(s, "window_f2.8_r4.0", peakOf);
  const Ensemble dn = over(s, "window_f2.8_none", halfDepthOf),
                 di = over(s, "window_f2.8_r4.0", halfDepthOf);
  c.ours = "peak Φ without " + pn.text() + ", with " + pi.text() +
           "; depth below the surface where Φ falls to half its peak: without " + dn.text() +
           " cm, with " + di.text() + " cm.";
  if (pn.empty() || pi.empty()) {
    c.why = "runs missing";
    return c;
  }
  const double sep = separation(pi, pn), deeper = separation(di, dn);
  if (sep > 2.0 && deeper > 2.0) {
    c.verdict = Verdict::Reproduced;
    c.why = "stronger by " + num(sep, 2) + "σ and deeper by " + num(deeper, 2) + "σ";
  } else if (sep < -2.0) {
    c.verdict = Verdict::NotReproduced;
    c.why = "the rolls are weaker with the intruder (" + num(sep, 2) + "σ)";
  } else {
    c.why = "peak difference " + num(sep, 2) + "σ, depth difference " + num(deeper, 2) +
            "σ: not both significant at 2σ";
  }
  needEnsembles(c, std::min(pn.n(), pi.n()), kMinRealisations);
  return c;
}

Claim claim3(const Study& s) {
  Claim c;
  c.number = 3;
  c.paper = "f = 3.0 Hz: both systems alike.";
  const Ensemble pn = over(s, "window_f3.0_none", peakOf), pi = over(s, "window_f3.0_r4.0", peakOf);
  c.ours = "peak Φ without " + pn.text() + ", with " + pi.text() + ".";
  if (pn.empty() || pi.empty()) {
    c.why = "runs missing";
    return c;
  }
  const double sep = separation(pi, pn);
  const double rel =
      std::fabs(pi.mean() - pn.mean()) / std::max(1e-12, std::max(pi.mean(), pn.mean()));
  const bool alike = std::fabs(sep) < 2.0 || rel < 0.25;
  c.verdict = alike ? Verdict::Reproduced : Verdict::NotReproduced;
  c.why = "peaks differ by " + num(100 * rel, 2) + "% (" + num(sep, 2) + "σ)";
  needEnsembles(c, std::min(pn.n(), pi.n()), kMinRealisations);
  return c;
}

std::optional<std::pair<double, double>> ringExcess(const RunResult& r, int part,
                                                    bool temperature) {
  if (!r.results.has_force_ring || !r.results.force_ring.has_pair) return std::nullopt;
  const auto& fr = r.results.force_ring;
  const analysis::RingExcess& e = part == 0   ? fr.excess_whole
                                  : part == 1 ? fr.excess_lower
                                              : fr.excess_upper;
  return temperature ? std::make_pair(e.temperature_percent, e.temperature_stderr_percent)
                     : std::make_pair(e.force_percent, e.force_stderr_percent);
}

Claim claim4(const Study& s) {
  Claim c;
  c.number = 4;
  c.paper =
      "Force ring: +15 % at 2.8 Hz (strongest in the lower half), +5 % at 2.6 Hz; granular "
      "temperature in the ring about equal in both systems.";
  auto ex = [&](const char* recipe, int part, bool t) {
    return over(s, recipe, [=](const RunResult& r) { return ringExcess(r, part, t); });
  };
  const Ensemble w28 = ex("window_f2.8_r4.0", 0, false), l28 = ex("window_f2.8_r4.0", 1, false),
                 u28 = ex("window_f2.8_r4.0", 2, false), w26 = ex("window_f2.6_r4.0", 0, false),
                 t28 = ex("window_f2.8_r4.0", 0, true), t26 = ex("window_f2.6_r4.0", 0, true);
  c.ours = "excess of mean |F| in the ring (%): 2.8 Hz whole " + w28.text() + ", lower " +
           l28.text() + ", upper " + u28.text() + "; 2.6 Hz whole " + w26.text() +
           "; granular temperature excess: 2.8 Hz " + t28.text() + ", 2.6 Hz " + t26.text() + ".";
  if (w28.empty() || w26.empty()) {
    c.why = "runs missing";
    return c;
  }
  const bool positive = w28.mean() > 2.0 * w28.error() && w28.mean() > 0;
  const bool ordered = w28.mean() > w26.mean();
  const bool lower = l28.mean() > u28.mean();
  const bool magnitude = w28.mean() > 7.5 && w28.mean() < 30.0;
  const bool temp_equal = !t28.empty() && std::fabs(t28.mean()) < std::max(10.0, 2.0 * t28.error());
  if (positive && ordered && lower && magnitude && temp_equal) {
    c.verdict = Verdict::Reproduced;
    c.why = "positive excess, larger at 2.8 than 2.6 Hz, strongest below, temperature equal";
  } else if (!positive || !ordered) {
    c.verdict = Verdict::NotReproduced;
    c.why = std::string(!positive ? "no significant excess at 2.8 Hz"
                                  : "the excess is not larger at 2.8 Hz") +
            (lower ? "" : "; not strongest in the lower half");
  } else {
    c.why = std::string("sign and order as in the paper, but ") +
            (!magnitude ? "the 2.8 Hz excess is far from 15 %"
             : !lower   ? "not strongest below"
                        : "the temperature differs");
  }
  needEnsembles(c, std::min(w28.n(), w26.n()), kMinRealisations);
  return c;
}

Claim claim5(const Study& s) {
  Claim c;
  c.number = 5;
  c.paper =
      "f = 3.2 Hz: R1 = 4 rises at once; R1 = 2.0–3.5 wait ~30 s on the bottom, then rise quickly; "
      "the waiting time barely depends on R1.";
  const char* radii[] = {"2.0", "2.5", "3.0", "3.5", "4.0"};
  std::vector<RiseEnsemble> rises;
  std::size_t fewest = SIZE_MAX;
  for (const char* R : radii) {
    rises.push_back(risesOf(s, std::string("rise_r") + R));
    c.ours += std::string(c.ours.empty() ? "" : "; ") + "R1 = " + R + ": " + rises.back().text();
    fewest = std::min(fewest, rises.back().n());
  }
  c.ours += ".";
  const RiseEnsemble& big = rises.back();
  if (big.n() == 0) {
    c.why = "runs missing";
    return c;
  }
  // "At once": the median waiting time of R1 = 4 within 5 s. Clearly not:
  // even the interval's lower end lies beyond 5 s, or most never rose.
  const bool at_once = big.km.reached && big.km.median < 5.0;
  const bool clearly_not = !big.km.reached || big.km.ci_low > 5.0;
  std::size_t small_reached = 0, small_measured = 0;
  double wmin = 1e300, wmax = 0;
  for (std::size_t k = 0; k + 1 < rises.size(); ++k) {
    if (rises[k].n() == 0) continue;
    ++small_measured;
    if (!rises[k].km.reached) continue;
    ++small_reached;
    wmin = std::min(wmin, rises[k].km.median);
    wmax = std::max(wmax, rises[k].km.median);
  }
  if (at_once && small_measured > 0 && small_reached == small_measured && wmin > 5.0 &&
      wmax < 3.0 * wmin) {
    c.verdict = Verdict::Reproduced;
    c.why = "R1 = 4 rises at once (median " + num(big.km.median, 2) +
            " s); the smaller ones' medians lie within " + num(wmin, 2) + "–" + num(wmax, 2) + " s";
  } else if (clearly_not && !at_once) {
    c.verdict = Verdict::NotReproduced;
    c.why = "R1 = 4 does not rise at once (" + big.text() + ")";
  } else if (small_reached < small_measured) {
    c.why = std::to_string(small_measured - small_reached) +
            " of the smaller radii did not rise in half their runs or more within the run "
            "(medians longer than the run)";
  } else if (!at_once) {
    c.why = "R1 = 4's median " + num(big.km.median, 2) + " s: at once or not cannot be told (" +
            big.text() + ")";
  } else {
    c.verdict = Verdict::NotReproduced;
    c.why = "the smaller radii's medians " + num(wmin, 2) + "–" + num(wmax, 2) +
            " s: not ~30 s, or strongly R1-dependent";
  }
  needEnsembles(c, fewest, kMinRealisations);
  return c;
}

// The whale motion's period and regularity over the runs at the top with one.
Ensemble whale(const Study& s, const char* recipe, bool regularity) {
  return over(s, recipe, [=](const RunResult& r) -> std::optional<std::pair<double, double>> {
    if (!r.results.has_intruder || !r.results.intruder.has_period) return std::nullopt;
    const auto& in = r.results.intruder;
    return std::make_pair(regularity ? in.top_regularity : in.top_period_s, 0.0);
  });
}

Claim claim6(const Study& s) {
  Claim c;
  c.number = 6;
  c.paper =
      "At the top the intruder goes up and down (whale effect), more regularly for smaller R1.";
  auto text = [&](const char* recipe) -> std::string {
    const std::size_t runs = s.all(recipe).size();
    const Ensemble period = whale(s, recipe, false), reg = whale(s, recipe, true);
    if (runs == 0) return "not measured";
    if (period.empty())
      return "not at the top with an oscillation in any of " + std::to_string(runs) + " run(s)";
    return std::to_string(period.n()) + " of " + std::to_string(runs) +
           " run(s) at the top with an oscillation: period " + period.text() + " s, regularity " +
           reg.text();
  };
  c.ours = "R1 = 2.0: " + text("rise_r2.0") + "; R1 = 3.0: " + text("rise_r3.0") + ".";
  if (s.all("rise_r2.0").empty() || s.all("rise_r3.0").empty()) {
    c.why = "runs missing";
    return c;
  }
  const Ensemble a = whale(s, "rise_r2.0", true), b = whale(s, "rise_r3.0", true);
  if (a.empty() || b.empty()) {
    c.why = "an oscillation period needs intruders at the top for a while: none for R1 = " +
            std::string(a.empty() ? "2.0" : "3.0");
    return c;
  }
  const double sep = separation(a, b);
  const bool ordered = a.mean() > b.mean();
  if (a.n() >= 2 && b.n() >= 2) {
    c.verdict = sep > 2.0    ? Verdict::Reproduced
                : sep < -2.0 ? Verdict::NotReproduced
                             : Verdict::Inconclusive;
    c.why = "mean regularity " + num(a.mean(), 2) + " for R1 = 2 vs " + num(b.mean(), 2) +
            " for R1 = 3 (" + num(sep, 2) + "σ)";
  } else {
    c.verdict = ordered ? Verdict::Reproduced : Verdict::NotReproduced;
    c.why = "regularity (autocorrelation at the period) " + num(a.mean(), 2) + " for R1 = 2 vs " +
            num(b.mean(), 2) + " for R1 = 3";
  }
  needEnsembles(c, std::min(a.n(), b.n()), kMinRealisations);
  return c;
}

Claim claim7(const Study& s) {
  Claim c;
  c.number = 7;
  c.paper =
      "The convection onset is sharp (run to run within 0.05 Hz) and shows no hysteresis between "
      "rising and falling f.";
  const auto runs = s.all("ramp_none");
  if (runs.empty() || !runs.front()->results.has_ramp) {
    c.ours = "not measured.";
    c.why = "runs missing";
    return c;
  }
  Ensemble up, down, hyst;
  double resolution = 0.0;
  for (const RunResult* r : runs) {
    const auto& ramp = r->results.ramp;
    if (ramp.rising.found)
      up.values.push_back(ramp.rising.frequency_hz), up.errors.push_back(ramp.rising.resolution_hz);
    if (ramp.falling.found)
      down.values.push_back(ramp.falling.frequency_hz),
          down.errors.push_back(ramp.falling.resolution_hz);
    if (ramp.has_hysteresis)
      hyst.values.push_back(ramp.hysteresis_hz),
          hyst.errors.push_back(std::hypot(ramp.rising.resolution_hz, ramp.falling.resolution_hz));
    resolution = std::max({resolution, ramp.rising.resolution_hz, ramp.falling.resolution_hz});
  }
  const double range = up.n() > 1 ? *std::max_element(up.values.begin(), up.values.end()) -
                                        *std::min_element(up.values.begin(), up.values.end())
                                  : 0.0;
  c.ours = "transition rising " + up.text() + " Hz, falling " + down.text() + " Hz, hysteresis " +
           hyst.text() + " Hz" +
           (up.n() > 1 ? "; rising transitions span " + num(range, 2) + " Hz run to run" : "") +
           " (flux through the plane at " + num(runs.front()->results.ramp.plane_height_cm, 3) +
           " cm; the ramp resolves " + num(resolution, 2) + " Hz).";
  if (hyst.empty()) {
    c.why = "a transition was not found on both branches";
    return c;
  }
  // The paper's scale is 0.05 Hz: a measurement coarser than that can
  // refute a large hysteresis or spread but not confirm their absence.
  const double sigma = hyst.error();
  const bool hysteresis = std::fabs(hyst.mean()) > 0.05 + 2.0 * sigma;
  const bool spread = up.n() > 1 && range > 0.05 + 2.0 * resolution;
  const bool sharp = up.n() > 1 && range <= 0.05;
  if (hysteresis || spread) {
    c.verdict = Verdict::NotReproduced;
    c.why = hysteresis ? "hysteresis " + num(hyst.mean(), 2) +
                             " Hz exceeds 0.05 Hz by more than 2σ (σ = " + num(sigma, 2) + " Hz)"
                       : "the rising transition spans " + num(range, 2) +
                             " Hz run to run, beyond 0.05 Hz and the ramp's resolution";
  } else if (sigma <= 0.05 && sharp) {
    c.verdict = Verdict::Reproduced;
    c.why = "|hysteresis| " + num(std::fabs(hyst.mean()), 2) +
            " Hz within 0.05 Hz + 2σ (σ = " + num(sigma, 2) +
            " Hz); the rising transitions within " + num(range, 2) + " Hz";
  } else {
    c.why = "hysteresis " + num(hyst.mean(), 2) + " ± " + num(sigma, 2) +
            " Hz: consistent with none" +
            (up.n() > 1 ? ", rising transitions within " + num(range, 2) + " Hz" : "") +
            ", but the ramp resolves only " + num(resolution, 2) +
            " Hz (a slower ramp, as in the paper profile, resolves more)";
  }
  needEnsembles(c, hyst.n(), kMinRealisations);
  return c;
}

Claim claim8(const Study& s) {
  Claim c;
  c.number = 8;
  c.paper =
      "Lowering the intruder's start by one row can suppress its rise near the onset frequency.";
  const RiseEnsemble normal = risesOf(s, "onset_r4.0"), low = risesOf(s, "onset_r4.0_low");
  c.ours = "R1 = 4 at 2.8 Hz, usual start (on a row of grains): " + normal.text() +
           "; one row lower (on the floor): " + low.text() + ".";
  if (normal.n() == 0 || low.n() == 0) {
    c.why = "runs missing";
    return c;
  }
  const std::size_t nr = normal.km.events, nn = normal.n(), lr = low.km.events, ln = low.n();
  const std::string counts = std::to_string(nr) + "/" + std::to_string(nn) +
                             " usual starts rose, " + std::to_string(lr) + "/" +
                             std::to_string(ln) + " lowered ones";
  // One-sided Fisher exact test: are the lowered starts' rises fewer than
  // chance would make them, with the totals fixed?
  const double p = study::fisherFewerEvents(lr, ln, nr, nn);
  const double fn = double(nr) / double(nn), fl = double(lr) / double(ln);
  if (nr == 0) {
    c.why = counts + ": 2.8 Hz is below this system's onset for this run length";
  } else if (p < 0.05) {
    c.verdict = Verdict::Reproduced;
    c.why = counts + " (one-sided Fisher p = " + num(p, 2) + ")";
  } else if (fl >= fn) {
    c.verdict = Verdict::NotReproduced;
    c.why = counts + ": lowering does not suppress the rise";
  } else {
    c.why = counts + ": fewer, but not significantly (one-sided Fisher p = " + num(p, 2) + ")";
  }
  needEnsembles(c, std::min(nn, ln), kMinRealisations);
  return c;
}

}  // namespace

std::vector<Claim> evaluateClaims(const Study& s) {
  return {claim1(s), claim2(s), claim3(s), claim4(s), claim5(s), claim6(s), claim7(s), claim8(s)};
}

}  // namespace shakebox::figures
