#include "figures/stress_ring.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "analysis/stats.h"
#include "figures/ensemble.h"

namespace shakebox::figures {

namespace {

constexpr double kInner_cm = 4.5, kOuter_cm = 8.0;
constexpr std::size_t kBlocks = 5;

std::string recipe(double f, bool with) {
  char text[64];
  std::snprintf(text, sizeof text, "window_f%.1f_%s", f, with ? "r4.0" : "none");
  return text;
}

// The intruder's box-frame centre at time t: the track sample nearest to it.
bool centreAt(const analysis::IntruderResult& in, double t, double& x, double& y) {
  if (in.time_s.empty()) return false;
  std::size_t best = 0;
  for (std::size_t k = 1; k < in.time_s.size(); ++k)
    if (std::fabs(in.time_s[k] - t) < std::fabs(in.time_s[best] - t)) best = k;
  x = in.x_cm[best];
  y = in.height_cm[best];
  return true;
}

// The strobe frames of the two runs at the same times (the grids' heights may
// differ: each follows its own bed's top).
bool sameTimes(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::fabs(a[k] - b[k]) > 1e-6) return false;
  return true;
}

// Per strobe frame: the mean contact pressure of the cells in the whole
// ring, its lower and its upper half (empty where a region has no cell).
struct Series {
  std::vector<double> part[3];
};
Series regionSeries(const analysis::ContinuumFields& f, const std::vector<double>& cx,
                    const std::vector<double>& cy) {
  Series s;
  const std::size_t cells = f.nx() * f.ny();
  for (std::size_t k = 0; k < f.frame.size(); ++k) {
    double sum[3] = {0, 0, 0};
    std::size_t n[3] = {0, 0, 0};
    const double* sigma = f.frame_contact_stress_dyn_per_cm.data() + 4 * cells * k;
    for (std::size_t j = 0; j < f.ny(); ++j)
      for (std::size_t i = 0; i < f.nx(); ++i) {
        const double d = std::hypot(f.x_cm[i] - cx[k], f.y_cm[j] - cy[k]);
        if (d < kInner_cm || d > kOuter_cm) continue;
        const std::size_t c = f.index(i, j);
        const double p = 0.5 * (sigma[4 * c] + sigma[4 * c + 3]);
        const int half = f.y_cm[j] < cy[k] ? 1 : 2;
        for (int part : {0, half}) {
          sum[part] += p;
          ++n[part];
        }
      }
    for (int part = 0; part < 3; ++part)
      if (n[part] > 0) s.part[part].push_back(sum[part] / static_cast<double>(n[part]));
  }
  return s;
}

}  // namespace

RingPressure ringPressure(const Study& study, double f_hz) {
  RingPressure out;
  double sum_with[3] = {}, sum_without[3] = {}, var_with[3] = {}, var_without[3] = {};
  double sum_excess[3] = {}, var_excess[3] = {};
  std::vector<double> seed_excess[3];
  for (const RunResult* with : study.all(recipe(f_hz, true))) {
    const RunResult* without = study.find(recipe(f_hz, false), with->seed);
    if (without == nullptr) continue;
    const analysis::AnalysisResults& a = with->results;
    const analysis::AnalysisResults& b = without->results;
    if (!a.has_fields || !b.has_fields || !a.fields.has_contacts || !b.fields.has_contacts) {
      out.why_not = "the window runs at " + num(f_hz, 2) +
                    " Hz record no contacts (their recipes need output.contacts = true)";
      continue;
    }
    if (a.fields.frame_contact_stress_dyn_per_cm.empty() ||
        b.fields.frame_contact_stress_dyn_per_cm.empty() || !a.has_intruder ||
        !sameTimes(a.fields.frame_time_s, b.fields.frame_time_s) ||
        a.fields.x_cm != b.fields.x_cm) {
      out.why_not = "the runs at " + num(f_hz, 2) + " Hz hold no comparable fields";
      continue;
    }
    std::vector<double> cx, cy;
    for (double t : a.fields.frame_time_s) {
      double x = 0, y = 0;
      centreAt(a.intruder, t, x, y);
      cx.push_back(x);
      cy.push_back(y);
    }
    const Series sa = regionSeries(a.fields, cx, cy), sb = regionSeries(b.fields, cx, cy);
    bool ok = true;
    analysis::BlockEstimate ea[3], eb[3];
    for (int p = 0; p < 3; ++p) {
      ok = ok && sa.part[p].size() == sb.part[p].size();
      ea[p] = analysis::blockEstimate(sa.part[p], kBlocks);
      eb[p] = analysis::blockEstimate(sb.part[p], kBlocks);
      ok = ok && ea[p].ok && eb[p].ok && eb[p].mean > 0.0;
    }
    if (!ok) {
      out.why_not = "too few strobe frames at " + num(f_hz, 2) + " Hz for block errors";
      continue;
    }
    for (int p = 0; p < 3; ++p) {
      sum_with[p] += ea[p].mean;
      var_with[p] += ea[p].standard_error * ea[p].standard_error;
      sum_without[p] += eb[p].mean;
      var_without[p] += eb[p].standard_error * eb[p].standard_error;
      // The ratio of the means, its error from the frames paired in time
      // (d_k = a_k - R b_k): what the two runs share frame by frame (the
      // drive's phase, the bed's flight) cancels instead of adding up.
      const double ratio = ea[p].mean / eb[p].mean;
      std::vector<double> d(sa.part[p].size());
      for (std::size_t k = 0; k < d.size(); ++k) d[k] = sa.part[p][k] - ratio * sb.part[p][k];
      const analysis::BlockEstimate ed = analysis::blockEstimate(d, kBlocks);
      sum_excess[p] += 100.0 * (ratio - 1.0);
      seed_excess[p].push_back(100.0 * (ratio - 1.0));
      var_excess[p] += std::pow(100.0 * ed.standard_error / eb[p].mean, 2);
    }
    out.frames = a.fields.frame.size();
    ++out.seeds;
  }
  if (out.seeds == 0) {
    if (out.why_not.empty()) out.why_not = "no paired window runs at " + num(f_hz, 2) + " Hz";
    return out;
  }
  const double n = static_cast<double>(out.seeds);
  for (int p = 0; p < 3; ++p) {
    out.with_dyn_per_cm[p] = sum_with[p] / n;
    out.with_err[p] = std::sqrt(var_with[p]) / n;
    out.without_dyn_per_cm[p] = sum_without[p] / n;
    out.without_err[p] = std::sqrt(var_without[p]) / n;
    out.excess_percent[p] = sum_excess[p] / n;
    out.excess_err[p] = std::sqrt(var_excess[p]) / n;
  }
  for (int p = 0; p < 3 && out.seeds > 1; ++p) {
    double ss = 0.0;
    for (double v : seed_excess[p]) ss += std::pow(v - out.excess_percent[p], 2);
    out.excess_seed_err[p] = std::sqrt(ss / (n - 1.0) / n);
  }
  out.measured = true;
  return out;
}

namespace {

// Is the value a significant excess, at 2 standard errors?
bool significant(double v, double err) {
  return v > 0.0 && v > 2.0 * err;
}

// What the measured numbers say about the paper's claim at `f_hz`, in words.
std::string reading(const RingPressure& r, double f_hz) {
  const double lower = r.excess_percent[1], upper = r.excess_percent[2];
  const double diff = lower - upper, diff_err = std::hypot(r.excessError(1), r.excessError(2));
  std::string t =
      "- " + num(f_hz, 2) + " Hz: excess " + num(r.excess_percent[0], 3) + " ± " +
      num(r.excessError(0), 2) + " % over the whole ring (" +
      (significant(r.excess_percent[0], r.excessError(0)) ? "significant" : "not significant") +
      " at 2σ); lower minus upper half " + num(diff, 3) + " ± " + num(diff_err, 2) + " % (" +
      (std::fabs(diff) <= 2.0 * diff_err ? "the halves do not differ at 2σ"
       : diff > 0                        ? "larger in the lower half"
                                         : "larger in the upper half") +
      ").";
  if (r.seeds > 1)
    t += " Errors here: the larger of the within-run error and the standard error between "
         "the " +
         std::to_string(r.seeds) + " seeds (whole ring " + num(r.excess_err[0], 2) + " and " +
         num(r.excess_seed_err[0], 2) + " %).";
  return t + "\n";
}

// The three points of the paper's picture, as the measured pressure has them.
std::string againstThePaper(const RingPressure& r26, const RingPressure& r28) {
  const bool excess = significant(r28.excess_percent[0], r28.excessError(0));
  const bool lower = significant(r28.excess_percent[1] - r28.excess_percent[2],
                                 std::hypot(r28.excessError(1), r28.excessError(2)));
  const bool larger = significant(r28.excess_percent[0] - r26.excess_percent[0],
                                  std::hypot(r28.excessError(0), r26.excessError(0)));
  const int agree = int(excess) + int(lower) + int(larger);
  auto point = [](bool yes, const char* what) { return std::string(yes ? "" : "not ") + what; };
  return std::string("Against the paper's picture, at 2σ: the excess at 2.8 Hz is ") +
         point(excess, "significant") + ", " + point(lower, "larger in the lower half") + ", and " +
         point(larger, "larger than at 2.6 Hz") + " — " +
         (agree == 3   ? "the continuum pressure agrees with the paper on all three points."
          : agree == 0 ? "the continuum pressure disagrees with the paper on all three points."
                       : "the continuum pressure agrees with the paper on " +
                             std::to_string(agree) + " of the three points.") +
         "\n";
}

}  // namespace

std::string ringPressureDiscussion(const Study& study) {
  std::string md =
      "### Claim 4 in the continuum\n\n"
      "The force ring counts |F| of the grains around the intruder; the coarse-grained contact "
      "stress (`analyze --fields`: Gaussian of 1 cm on 1 cm cells, docs/fields.md) shows where "
      "the load goes (figure `stress_field.png`). Contact pressure tr σᶜ/2 over the ring's "
      "cells (4.5–8 cm from the intruder's centre at each strobe frame, φ ≡ 0), the same cells "
      "in the run without it:\n\n";
  std::string rows, notes, readings;
  const char* names[] = {"whole", "lower half", "upper half"};
  RingPressure at[2];
  for (int k = 0; k < 2; ++k) {
    const double f = k == 0 ? 2.6 : 2.8;
    const RingPressure& r = at[k] = ringPressure(study, f);
    if (!r.measured) {
      notes += "- " + num(f, 2) + " Hz: not measured (" + r.why_not + ").\n";
      continue;
    }
    for (int p = 0; p < 3; ++p)
      rows += "| " + num(f, 2) + " | " + names[p] + " | " + num(r.with_dyn_per_cm[p]) + " ± " +
              num(r.with_err[p], 2) + " | " + num(r.without_dyn_per_cm[p]) + " ± " +
              num(r.without_err[p], 2) + " | " + num(r.excess_percent[p], 3) + " ± " +
              num(r.excess_err[p], 2) + " |\n";
    notes += "- " + num(f, 2) + " Hz: " + std::to_string(r.seeds) + " seed" +
             (r.seeds == 1 ? "" : "s") + ", " + std::to_string(r.frames) +
             " strobe frames each; errors in the table are block standard errors within runs" +
             (r.seeds == 1 ? " (one run: no spread between realisations)" : "") + ".\n";
    readings += reading(r, f);
  }
  if (!rows.empty())
    md +=
        "| f (Hz) | region | with intruder (dyn/cm) | without (dyn/cm) | excess (%) |\n"
        "|---|---|---|---|---|\n" +
        rows + "\n";
  md += notes;
  if (readings.empty()) return md + "\n";
  md +=
      "\nThe paper reports the force ring, not stresses: +15 % at 2.8 Hz, strongest in the "
      "lower half, +5 % at 2.6 Hz. The contact pressure at the strobe phase reads:\n\n" +
      readings;
  if (at[0].measured && at[1].measured) {
    md += "\n" + againstThePaper(at[0], at[1]);
    const std::size_t n = std::min(at[0].seeds, at[1].seeds);
    if (n < kMinRealisations)
      md += "With " + std::string(n == 1 ? "one run" : std::to_string(n) + " runs") +
            " per case (fewer than " + std::to_string(kMinRealisations) +
            " realisations) this is what the runs point to, not a decision.\n";
  }
  md +=
      "\nA stress at one phase of the period is not the force ring's |F| averaged over all "
      "frames, so this is set beside claim 4, not judged in its verdict.\n";
  return md + "\n";
}

}  // namespace shakebox::figures
