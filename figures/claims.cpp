#include "figures/claims.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>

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

std::string num(double v, int digits = 3) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

std::string pm(double v, double e) {
  return num(v) + " ± " + num(e, 2);
}

// One measured value per seed of a recipe.
struct Ensemble {
  std::vector<double> values, errors;
  bool empty() const { return values.empty(); }
  double mean() const {
    double s = 0;
    for (double v : values) s += v;
    return values.empty() ? 0.0 : s / static_cast<double>(values.size());
  }
  // Within-run error of the mean, combined over seeds.
  double error() const {
    double s = 0;
    for (double e : errors) s += e * e;
    return values.empty() ? 0.0 : std::sqrt(s) / static_cast<double>(values.size());
  }
  double spread() const {
    if (values.size() < 2) return 0.0;
    return *std::max_element(values.begin(), values.end()) -
           *std::min_element(values.begin(), values.end());
  }
  std::string text() const {
    if (values.empty()) return "not measured";
    std::string t = pm(mean(), error());
    if (values.size() > 1)
      t += " (" + std::to_string(values.size()) + " seeds, spread " + num(spread(), 2) + ")";
    return t;
  }
};

using Measure = std::function<std::optional<std::pair<double, double>>(const RunResult&)>;

Ensemble over(const Study& study, const std::string& recipe, const Measure& m) {
  Ensemble e;
  for (const RunResult* r : study.all(recipe))
    if (auto v = m(*r)) {
      e.values.push_back(v->first);
      e.errors.push_back(v->second);
    }
  return e;
}

std::optional<std::pair<double, double>> peakOf(const RunResult& r) {
  if (!r.results.has_flux) return std::nullopt;
  const FluxPeak p = fluxPeak(r.results.flux);
  return std::make_pair(p.phi, p.stderr_phi);
}

std::optional<std::pair<double, double>> halfDepthOf(const RunResult& r) {
  if (!r.results.has_flux) return std::nullopt;
  const FluxPeak p = fluxPeak(r.results.flux);
  // How far below the surface the rolls reach: surface − D(half).
  return std::make_pair(p.surface_cm - p.half_depth_cm,
                        r.results.flux.height_cm.size() > 1
                            ? r.results.flux.height_cm[1] - r.results.flux.height_cm[0]
                            : 0.0);
}

// Sigma-distance of two ensembles.
double separation(const Ensemble& a, const Ensemble& b) {
  const double e = std::hypot(a.error(), b.error());
  return e > 0 ? (a.mean() - b.mean()) / e : 0.0;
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
  const double sep = separation(pi, pn);
  const bool deeper = di.mean() > dn.mean();
  if (sep > 2.0 && deeper) {
    c.verdict = Verdict::Reproduced;
    c.why = "stronger by " + num(sep, 2) + "σ and reaching deeper";
  } else if (sep < -2.0) {
    c.verdict = Verdict::NotReproduced;
    c.why = "the rolls are weaker with the intruder (" + num(sep, 2) + "σ)";
  } else {
    c.why = "difference " + num(sep, 2) + "σ" + (deeper ? ", deeper" : ", not deeper") +
            ": not significant at 2σ";
  }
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
  return c;
}

struct Rise {
  bool measured = false, rose = false;
  double waiting_s = 0.0, run_s = 0.0, regularity = 0.0;
  bool has_period = false;
};

Rise riseOf(const RunResult* r) {
  Rise x;
  if (r == nullptr || !r->results.has_intruder) return x;
  const auto& in = r->results.intruder;
  x.measured = true;
  x.rose = in.rose;
  x.waiting_s = in.rose ? in.waiting_time_s
                        : (in.time_s.empty() ? 0.0 : in.time_s.back() - in.time_s.front());
  x.run_s = in.time_s.empty() ? 0.0 : in.time_s.back() - in.time_s.front();
  x.has_period = in.has_period;
  x.regularity = in.top_regularity;
  return x;
}

std::string riseText(const Rise& r) {
  if (!r.measured) return "not measured";
  return r.rose ? "rose after " + num(r.waiting_s, 3) + " s"
                : "did not rise in " + num(r.run_s, 3) + " s";
}

Claim claim5(const Study& s) {
  Claim c;
  c.number = 5;
  c.paper =
      "f = 3.2 Hz: R1 = 4 rises at once; R1 = 2.0–3.5 wait ~30 s on the bottom, then rise quickly; "
      "the waiting time barely depends on R1.";
  const char* radii[] = {"2.0", "2.5", "3.0", "3.5", "4.0"};
  std::vector<Rise> rises;
  c.ours.clear();
  for (const char* R : radii) {
    rises.push_back(riseOf(s.first(std::string("rise_r") + R)));
    c.ours += std::string(c.ours.empty() ? "" : "; ") + "R1 = " + R + ": " + riseText(rises.back());
  }
  c.ours += ".";
  const Rise& big = rises.back();
  if (!big.measured) {
    c.why = "runs missing";
    return c;
  }
  const bool at_once = big.rose && big.waiting_s < 5.0;
  int small_rose = 0, small_measured = 0;
  double wmin = 1e300, wmax = 0;
  for (std::size_t k = 0; k + 1 < rises.size(); ++k) {
    if (!rises[k].measured) continue;
    ++small_measured;
    if (rises[k].rose) {
      ++small_rose;
      wmin = std::min(wmin, rises[k].waiting_s);
      wmax = std::max(wmax, rises[k].waiting_s);
    }
  }
  if (!at_once) {
    c.verdict = Verdict::NotReproduced;
    c.why = "R1 = 4 does not rise at once (" + riseText(big) + ")";
  } else if (small_rose == small_measured && small_measured > 0 && wmin > 5.0 &&
             wmax < 3.0 * wmin) {
    c.verdict = Verdict::Reproduced;
    c.why = "R1 = 4 at once; the smaller ones wait " + num(wmin, 2) + "–" + num(wmax, 2) + " s";
  } else if (small_rose < small_measured) {
    c.why =
        "R1 = 4 rises at once, but " + std::to_string(small_measured - small_rose) +
        " of the smaller intruders did not rise within the run (waiting times ≥ the run length; "
        "the paper profile runs longer)";
  } else {
    c.verdict = Verdict::NotReproduced;
    c.why = "waiting times " + num(wmin, 2) + "–" + num(wmax, 2) +
            " s: not ~30 s, or strongly R1-dependent";
  }
  return c;
}

Claim claim6(const Study& s) {
  Claim c;
  c.number = 6;
  c.paper =
      "At the top the intruder goes up and down (whale effect), more regularly for smaller R1.";
  const RunResult* r2 = s.first("rise_r2.0");
  const RunResult* r3 = s.first("rise_r3.0");
  auto text = [](const RunResult* r) -> std::string {
    if (r == nullptr || !r->results.has_intruder) return "not measured";
    const auto& in = r->results.intruder;
    if (!in.at_top) return "not at the top within the run";
    std::string t = "amplitude " + num(in.top_amplitude_cm, 3) + " cm";
    if (in.has_period)
      t += ", period " + num(in.top_period_s, 3) + " s, regularity " + num(in.top_regularity, 2);
    return t;
  };
  c.ours = "R1 = 2.0: " + text(r2) + "; R1 = 3.0: " + text(r3) + ".";
  if (r2 == nullptr || r3 == nullptr) {
    c.why = "runs missing";
    return c;
  }
  const auto& a = r2->results.intruder;
  const auto& b = r3->results.intruder;
  if (!(a.has_period && b.has_period)) {
    c.why = "an oscillation period needs both intruders at the top for a while; not both are";
    return c;
  }
  c.verdict = a.top_regularity > b.top_regularity ? Verdict::Reproduced : Verdict::NotReproduced;
  c.why = "regularity (autocorrelation at the period) " + num(a.top_regularity, 2) +
          " for R1 = 2 vs " + num(b.top_regularity, 2) + " for R1 = 3";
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
  c.ours = "transition rising " + up.text() + " Hz, falling " + down.text() + " Hz, hysteresis " +
           hyst.text() + " Hz (flux through the plane at " +
           num(runs.front()->results.ramp.plane_height_cm, 3) + " cm).";
  if (hyst.empty()) {
    c.why = "a transition was not found on both branches";
    return c;
  }
  // The paper's scale is 0.05 Hz: a measurement coarser than that can
  // refute a large hysteresis but not confirm its absence.
  const double sigma = hyst.error();
  if (std::fabs(hyst.mean()) > 0.05 + 2.0 * sigma) {
    c.verdict = Verdict::NotReproduced;
    c.why = "hysteresis " + num(hyst.mean(), 2) +
            " Hz exceeds 0.05 Hz by more than 2σ (σ = " + num(sigma, 2) + " Hz)";
  } else if (sigma <= 0.05) {
    c.verdict = Verdict::Reproduced;
    c.why = "|hysteresis| " + num(std::fabs(hyst.mean()), 2) +
            " Hz, within 0.05 Hz + 2σ (σ = " + num(sigma, 2) + " Hz)";
  } else {
    c.why = "hysteresis " + num(hyst.mean(), 2) + " ± " + num(sigma, 2) +
            " Hz: consistent with none, but the ramp resolves only " + num(resolution, 2) +
            " Hz (a slower ramp, as in the paper profile, resolves more)";
  }
  if (runs.size() < 2) c.why += "; run-to-run spread needs several seeds";
  return c;
}

Claim claim8(const Study& s) {
  Claim c;
  c.number = 8;
  c.paper =
      "Lowering the intruder's start by one row can suppress its rise near the onset frequency.";
  // Over every seed: how many of the usual and of the lowered starts rose.
  auto tally = [&](const char* recipe, int& rose, int& runs, std::string& text) {
    for (const RunResult* r : s.all(recipe)) {
      const Rise x = riseOf(r);
      if (!x.measured) continue;
      ++runs;
      rose += x.rose;
      text += std::string(text.empty() ? "" : ", ") + "seed " + std::to_string(r->seed) + " " +
              riseText(x);
    }
  };
  int normal_rose = 0, normal_runs = 0, low_rose = 0, low_runs = 0;
  std::string normal_text, low_text;
  tally("onset_r4.0", normal_rose, normal_runs, normal_text);
  tally("onset_r4.0_low", low_rose, low_runs, low_text);
  c.ours =
      "R1 = 4 at 2.8 Hz, usual start (on a row of grains): " +
      (normal_runs ? normal_text : std::string("not measured")) +
      "; one row lower (on the floor): " + (low_runs ? low_text : std::string("not measured")) +
      ".";
  if (normal_runs == 0 || low_runs == 0) {
    c.why = "runs missing";
    return c;
  }
  const double fn = double(normal_rose) / normal_runs, fl = double(low_rose) / low_runs;
  const std::string counts = std::to_string(normal_rose) + "/" + std::to_string(normal_runs) +
                             " usual starts rose, " + std::to_string(low_rose) + "/" +
                             std::to_string(low_runs) + " lowered ones";
  if (normal_rose == 0) {
    c.why = counts + ": 2.8 Hz is below this system's onset for this run length";
  } else if (fl < fn) {
    c.verdict = Verdict::Reproduced;
    c.why = counts;
  } else {
    c.verdict = Verdict::NotReproduced;
    c.why = counts + ": lowering does not suppress the rise";
  }
  return c;
}

}  // namespace

FluxPeak fluxPeak(const analysis::FluxProfile& flux) {
  FluxPeak p;
  p.surface_cm = flux.surface.mean_cm;
  const auto& phi = flux.phi_particles_per_period;
  if (phi.empty()) return p;
  const std::size_t k =
      static_cast<std::size_t>(std::max_element(phi.begin(), phi.end()) - phi.begin());
  p.phi = phi[k];
  p.stderr_phi = flux.has_stderr ? flux.phi_stderr_particles_per_period[k] : 0.0;
  p.height_cm = flux.height_cm[k];
  std::size_t j = k;
  while (j > 0 && phi[j - 1] >= 0.5 * p.phi) --j;
  p.half_depth_cm = flux.height_cm[j];
  return p;
}

MassRuleComparison compareMassRules(const Study& s) {
  MassRuleComparison m;
  auto onset = [&](const char* recipe, bool& found, double& f) {
    const RunResult* r = s.first(recipe);
    if (r == nullptr || !r->results.has_ramp || !r->results.ramp.rising.found) return;
    found = true;
    f = r->results.ramp.rising.frequency_hz;
    m.resolution_hz = std::max(m.resolution_hz, r->results.ramp.rising.resolution_hz);
  };
  onset("ramp_none", m.paper_found, m.paper_onset_hz);
  onset("ramp_none_disk", m.disk_found, m.disk_onset_hz);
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

std::vector<Claim> evaluateClaims(const Study& s) {
  return {claim1(s), claim2(s), claim3(s), claim4(s), claim5(s), claim6(s), claim7(s), claim8(s)};
}

WidthScan evaluateWidthScan(const Study& s) {
  WidthScan scan;
  const std::pair<double, const char*> cases[] = {
      {40.0, "scan_w40"}, {60.0, "rise_r4.0"}, {80.0, "scan_w80"}};
  double best_score = -1e300;
  for (const auto& [width, recipe] : cases) {
    WidthScan::Row row;
    row.width_cm = width;
    const RunResult* r = s.first(recipe);
    const Rise rise = riseOf(r);
    if (rise.measured) {
      row.measured = true;
      row.rose = rise.rose;
      row.waiting_s = rise.waiting_s;
      if (r->results.has_flux) {
        const FluxPeak p = fluxPeak(r->results.flux);
        row.peak_phi = p.phi;
        row.surface_cm = p.surface_cm;
      }
      // The paper: at 3.2 Hz R1 = 4 rises at once, carried by convection.
      const double score = row.rose ? 1000.0 - row.waiting_s + row.peak_phi * 1e-3 : -1.0;
      if (row.rose && score > best_score) {
        best_score = score;
        scan.best_width_cm = width;
      }
    }
    scan.rows.push_back(row);
  }
  bool measured = false;
  for (const auto& row : scan.rows) measured = measured || row.measured;
  scan.why =
      scan.best_width_cm > 0 ? "the width at which R1 = 4 rises soonest at 3.2 Hz (the paper: at "
                               "once), ties broken by the stronger flux"
      : measured
          ? "at no width did R1 = 4 rise within the run, so none reproduces the paper's prompt rise"
          : "no width measured";
  return scan;
}

}  // namespace shakebox::figures
