#include "analysis/rolls.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "analysis/error.h"

namespace shakebox::analysis {

namespace {

std::string fmt(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// The rows of the band: those whose centre lies within the band, or the row
// holding the line when none does.
std::pair<std::size_t, std::size_t> bandRows(const VelocityField& f, const RollOptions& o) {
  const auto& y = f.y_edges_cm;
  std::size_t lo = f.ny(), hi = 0;
  for (std::size_t j = 0; j < f.ny(); ++j) {
    const double centre = 0.5 * (y[j] + y[j + 1]);
    if (std::abs(centre - o.line_y_cm) <= 0.5 * o.band_cm) {
      lo = std::min(lo, j);
      hi = j + 1;
    }
  }
  if (hi > lo) return {lo, hi};
  for (std::size_t j = 0; j < f.ny(); ++j)
    if (o.line_y_cm >= y[j] && o.line_y_cm <= y[j + 1]) return {j, j + 1};
  throw Error("rolls: the line at y = " + fmt(o.line_y_cm) + " cm lies outside the field (0 to " +
              fmt(y.back()) + " cm)");
}

// The line's profile and the pooled standard error of its columns' means
// from the spread between the band's rows.
void profile(const VelocityField& f, std::size_t lo, std::size_t hi, Rolls& r) {
  double squares = 0.0;  // sum over columns of the rows' squared deviations
  double dof = 0.0;      // sum over columns of (cells - 1)
  double inverse_cells = 0.0;
  for (std::size_t i = 0; i < f.nx(); ++i) {
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (std::size_t j = lo; j < hi; ++j) {
      const std::size_t c = f.index(i, j);
      if (f.mask[c]) continue;
      sum += f.vy_cm_per_s[c];
      sum2 += f.vy_cm_per_s[c] * f.vy_cm_per_s[c];
      ++n;
    }
    if (n == 0) continue;
    const double mean = sum / n;
    r.x_cm.push_back(0.5 * (f.x_edges_cm[i] + f.x_edges_cm[i + 1]));
    r.vy_cm_per_s.push_back(mean);
    r.cells.push_back(n);
    squares += std::max(0.0, sum2 - n * mean * mean);
    dof += n - 1;
    inverse_cells += 1.0 / n;
  }
  if (r.x_cm.empty())
    throw Error("rolls: no cell of the band y = " + fmt(r.band_low_cm) + " to " +
                fmt(r.band_high_cm) + " cm has " + std::to_string(f.min_count) +
                " samples or more (every cell masked)");
  // The variance of one cell's value about its column's mean, over the
  // line; a column's mean of n cells has variance sigma^2 / n.
  if (dof > 0) {
    const double cell_variance = squares / dof;
    r.stderr_cm_per_s = std::sqrt(cell_variance * inverse_cells / double(r.x_cm.size()));
  }
}

struct Lobe {
  int sign = 0;
  std::size_t first = 0, last = 0;  // profile indices of its points beyond the threshold
};

// Maximal runs of one sign among the points beyond the threshold.
std::vector<Lobe> lobes(const Rolls& r) {
  std::vector<Lobe> out;
  for (std::size_t k = 0; k < r.vy_cm_per_s.size(); ++k) {
    const double v = r.vy_cm_per_s[k];
    if (std::abs(v) <= r.threshold_cm_per_s) continue;
    const int sign = v > 0 ? 1 : -1;
    if (out.empty() || out.back().sign != sign)
      out.push_back({sign, k, k});
    else
      out.back().last = k;
  }
  return out;
}

// Where the profile last changes sign between the end of one lobe and the
// start of the next (linear interpolation between columns).
double crossing(const Rolls& r, std::size_t from, std::size_t to, double width_cm) {
  const std::size_t n = r.x_cm.size();
  double x = 0.0;
  for (std::size_t k = from; k != to; k = (k + 1) % n) {
    const std::size_t next = (k + 1) % n;
    const double a = r.vy_cm_per_s[k], b = r.vy_cm_per_s[next];
    double xa = r.x_cm[k], xb = r.x_cm[next];
    if (next < k) xb += width_cm;  // across the seam
    if (a == 0.0 || (a > 0) != (b > 0)) x = a == b ? xa : xa + (xb - xa) * a / (a - b);
  }
  return std::fmod(x, width_cm);
}

// The |vy|-weighted centre of the lobe's columns from `first` to `last`
// (cyclic): where its up- or downflow is centred. Robust to noise, unlike
// the flow's peak, which a broad lobe does not pin down.
double lobeCentre(const Rolls& r, std::size_t first, std::size_t last, double width_cm) {
  const std::size_t n = r.x_cm.size();
  double weight = 0.0, moment = 0.0;
  for (std::size_t k = first;; k = (k + 1) % n) {
    const double x = r.x_cm[k] + (k < first ? width_cm : 0.0);
    weight += std::abs(r.vy_cm_per_s[k]);
    moment += std::abs(r.vy_cm_per_s[k]) * x;
    if (k == last) break;
  }
  return std::fmod(moment / weight, width_cm);
}

void countRolls(Rolls& r, double width_cm, bool periodic) {
  std::vector<Lobe> l = lobes(r);
  if (periodic && l.size() > 1 && l.front().sign == l.back().sign) {
    // One lobe across the seam.
    l.front().first = l.back().first;
    l.pop_back();
  }
  if (l.size() < 2) return;  // no flow, or one sign all along: no roll
  const std::size_t joins = periodic ? l.size() : l.size() - 1;
  for (std::size_t k = 0; k < joins; ++k)
    r.centres_cm.push_back(crossing(r, l[k].last, l[(k + 1) % l.size()].first, width_cm));
  r.count = joins;
  std::vector<double> bounds;
  for (std::size_t k = 0; k < l.size(); ++k) {
    const bool end = !periodic && (k == 0 || k + 1 == l.size());
    bounds.push_back(end ? (k == 0 ? 0.0 : width_cm)
                         : lobeCentre(r, l[k].first, l[k].last, width_cm));
  }
  for (std::size_t k = 0; k < joins; ++k) {
    double w = bounds[(k + 1) % bounds.size()] - bounds[k];
    if (periodic && w <= 0.0) w += width_cm;
    r.widths_cm.push_back(w);
  }
  double sum = 0.0;
  for (double w : r.widths_cm) sum += w;
  r.mean_width_cm = sum / static_cast<double>(r.widths_cm.size());
  r.max_width_cm = *std::max_element(r.widths_cm.begin(), r.widths_cm.end());
}

// The mode with the most power: cos(k pi x / W) (k rolls) with walls,
// exp(2 pi i m x / W) (2m rolls) periodic, up to the line's resolution.
void dominantMode(Rolls& r, double width_cm, bool periodic) {
  const std::size_t n = r.x_cm.size();
  const std::size_t highest = std::max<std::size_t>(1, n / 2);
  double total = 0.0, best = 0.0;
  for (std::size_t k = 1; k <= highest; ++k) {
    const double wavenumber = periodic ? 2.0 * std::numbers::pi * static_cast<double>(k) / width_cm
                                       : std::numbers::pi * static_cast<double>(k) / width_cm;
    std::complex<double> sum = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      sum += r.vy_cm_per_s[i] * (periodic ? std::polar(1.0, -wavenumber * r.x_cm[i])
                                          : std::complex<double>(std::cos(wavenumber * r.x_cm[i])));
    const double amplitude = 2.0 * std::abs(sum) / static_cast<double>(n);
    const double power = amplitude * amplitude;
    total += power;
    if (power > best) {
      best = power;
      r.mode_rolls = periodic ? 2 * k : k;
      r.mode_amplitude_cm_per_s = amplitude;
    }
  }
  r.mode_power_fraction = total > 0.0 ? best / total : 0.0;
}

}  // namespace

Rolls measureRolls(const VelocityField& field, const RollOptions& options) {
  if (field.nx() == 0 || field.ny() == 0) throw Error("rolls: the velocity field is empty");
  if (!(options.line_y_cm > 0.0))
    throw Error("rolls: the line's height must be > 0 cm, not " + fmt(options.line_y_cm));
  if (!(options.band_cm >= 0.0) || !(options.noise_sigmas >= 0.0) ||
      !(options.relative_floor >= 0.0 && options.relative_floor < 1.0))
    throw Error("rolls: band_cm and noise_sigmas must be >= 0, relative_floor in [0, 1)");
  Rolls r;
  r.line_y_cm = options.line_y_cm;
  const auto [lo, hi] = bandRows(field, options);
  r.band_low_cm = field.y_edges_cm[lo];
  r.band_high_cm = field.y_edges_cm[hi];
  profile(field, lo, hi, r);
  double largest = 0.0;
  for (double v : r.vy_cm_per_s) largest = std::max(largest, std::abs(v));
  r.threshold_cm_per_s =
      std::max(options.noise_sigmas * r.stderr_cm_per_s, options.relative_floor * largest);
  const double width_cm = field.x_edges_cm.back();
  countRolls(r, width_cm, options.periodic);
  dominantMode(r, width_cm, options.periodic);
  return r;
}

}  // namespace shakebox::analysis
