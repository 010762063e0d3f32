#include "analysis/force_ring.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "analysis/error.h"
#include "analysis/stats.h"
#include "traj/layout.h"

namespace shakebox::analysis {

namespace {

struct Accumulator {
  std::size_t n = 0;
  double force = 0.0, vx = 0.0, vy = 0.0, v2 = 0.0;
  void add(double f, double ux, double uy) {
    ++n;
    force += f;
    vx += ux;
    vy += uy;
    v2 += ux * ux + uy * uy;
  }
  RingRegionSample finish() const {
    RingRegionSample s;
    s.grains = n;
    if (n == 0) return s;
    const auto m = static_cast<double>(n);
    s.mean_force_dyn = force / m;
    // <|v - v_mean|^2> = <|v|^2> - |v_mean|^2, clamped against round-off.
    const double mx = vx / m, my = vy / m;
    s.temperature_cm2_per_s2 = std::max(0.0, v2 / m - (mx * mx + my * my));
    return s;
  }
};

}  // namespace

RingSample ringSample(double time_s, std::span<const double> position_cm,
                      std::span<const double> velocity_cm_per_s, std::span<const double> force_dyn,
                      std::span<const std::int32_t> species, double centre_x_cm, double centre_y_cm,
                      const RingOptions& options) {
  const std::size_t n = species.size();
  if (position_cm.size() != 2 * n || velocity_cm_per_s.size() != 2 * n ||
      force_dyn.size() != 2 * n) {
    throw Error("force ring: positions, velocities and forces must be [" + std::to_string(n) +
                "][2]");
  }
  if (!(options.inner_cm >= 0.0) || !(options.outer_cm > options.inner_cm)) {
    throw Error("force ring: need 0 <= inner < outer, got inner " +
                std::to_string(options.inner_cm) + " cm, outer " +
                std::to_string(options.outer_cm) + " cm");
  }
  Accumulator whole, lower, upper;
  for (std::size_t i = 0; i < n; ++i) {
    if (species[i] != static_cast<std::int32_t>(traj::Species::Grain)) continue;
    const double dx = position_cm[2 * i] - centre_x_cm;
    const double dy = position_cm[2 * i + 1] - centre_y_cm;
    const double r = std::hypot(dx, dy);
    if (r < options.inner_cm || r > options.outer_cm) continue;
    const double f = std::hypot(force_dyn[2 * i], force_dyn[2 * i + 1]);
    const double ux = velocity_cm_per_s[2 * i], uy = velocity_cm_per_s[2 * i + 1];
    whole.add(f, ux, uy);
    (dy < 0.0 ? lower : upper).add(f, ux, uy);
  }
  RingSample s;
  s.time_s = time_s;
  s.whole = whole.finish();
  s.lower = lower.finish();
  s.upper = upper.finish();
  return s;
}

RingValues summariseRegion(const std::vector<RingSample>& samples,
                           RingRegionSample RingSample::*region, std::size_t blocks) {
  std::vector<double> force, temperature;
  double grains = 0.0;
  for (const RingSample& s : samples) {
    const RingRegionSample& r = s.*region;
    if (r.grains == 0) continue;
    force.push_back(r.mean_force_dyn);
    temperature.push_back(r.temperature_cm2_per_s2);
    grains += static_cast<double>(r.grains);
  }
  RingValues v;
  v.frames = force.size();
  if (v.frames == 0) return v;
  const BlockEstimate bf = blockEstimate(force, blocks);
  const BlockEstimate bt = blockEstimate(temperature, blocks);
  v.mean_force_dyn = bf.mean;
  v.mean_force_stderr_dyn = bf.standard_error;
  v.temperature_cm2_per_s2 = bt.mean;
  v.temperature_stderr_cm2_per_s2 = bt.standard_error;
  v.mean_grains = grains / static_cast<double>(v.frames);
  return v;
}

ForceRingResult summariseRing(const std::vector<RingSample>& samples, const RingOptions& options) {
  ForceRingResult out;
  out.inner_cm = options.inner_cm;
  out.outer_cm = options.outer_cm;
  out.frames = samples.size();
  out.blocks = std::min(options.blocks, samples.size());
  out.whole = summariseRegion(samples, &RingSample::whole, options.blocks);
  out.lower = summariseRegion(samples, &RingSample::lower, options.blocks);
  out.upper = summariseRegion(samples, &RingSample::upper, options.blocks);
  for (const RingSample& s : samples) {
    out.time_s.push_back(s.time_s);
    out.mean_force_dyn.push_back(s.whole.mean_force_dyn);
  }
  return out;
}

namespace {

void excessOf(double with, double with_err, double without, double without_err, double& percent,
              double& err) {
  percent = 0.0;
  err = 0.0;
  if (!(without > 0.0) || !(with > 0.0)) return;
  const double ratio = with / without;
  percent = 100.0 * (ratio - 1.0);
  err = 100.0 * ratio * std::hypot(with_err / with, without_err / without);
}

}  // namespace

RingExcess relativeExcess(const RingValues& with, const RingValues& without) {
  RingExcess e;
  excessOf(with.mean_force_dyn, with.mean_force_stderr_dyn, without.mean_force_dyn,
           without.mean_force_stderr_dyn, e.force_percent, e.force_stderr_percent);
  excessOf(with.temperature_cm2_per_s2, with.temperature_stderr_cm2_per_s2,
           without.temperature_cm2_per_s2, without.temperature_stderr_cm2_per_s2,
           e.temperature_percent, e.temperature_stderr_percent);
  return e;
}

void addPair(ForceRingResult& result, const std::vector<RingSample>& pair_samples,
             const std::string& pair_source) {
  result.has_pair = true;
  result.pair_source = pair_source;
  result.pair_whole = summariseRegion(pair_samples, &RingSample::whole, result.blocks);
  result.pair_lower = summariseRegion(pair_samples, &RingSample::lower, result.blocks);
  result.pair_upper = summariseRegion(pair_samples, &RingSample::upper, result.blocks);
  result.excess_whole = relativeExcess(result.whole, result.pair_whole);
  result.excess_lower = relativeExcess(result.lower, result.pair_lower);
  result.excess_upper = relativeExcess(result.upper, result.pair_upper);
}

}  // namespace shakebox::analysis
