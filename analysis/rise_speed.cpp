#include "analysis/rise_speed.h"

#include <vector>

namespace shakebox::analysis {

RiseSpeed riseSpeed(const IntruderResult& r) {
  RiseSpeed s;
  if (r.time_s.empty() || r.height_cm.size() != r.time_s.size()) {
    s.why_not = "no intruder track";
    return s;
  }
  if (!r.rose) {
    s.why_not = "did not leave the bottom within the run";
    return s;
  }
  if (!r.has_top_phase || !r.at_top) {
    s.why_not = "left the bottom but did not reach the top within the run";
    return s;
  }
  s.from_s = r.time_s.front() + r.waiting_time_s;
  s.to_s = r.arrival_time_s;
  // The slope about the climb's means: no cancellation from large times.
  std::vector<double> t, h;
  for (std::size_t i = 0; i < r.time_s.size(); ++i)
    if (r.time_s[i] >= s.from_s && r.time_s[i] <= s.to_s) {
      t.push_back(r.time_s[i]);
      h.push_back(r.height_cm[i]);
    }
  s.samples = t.size();
  if (t.size() < 2) {
    s.why_not = "fewer than two track samples between leaving the bottom and arriving at the top";
    return s;
  }
  double t_mean = 0.0, h_mean = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    t_mean += t[i];
    h_mean += h[i];
  }
  t_mean /= static_cast<double>(t.size());
  h_mean /= static_cast<double>(t.size());
  double stt = 0.0, sth = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    stt += (t[i] - t_mean) * (t[i] - t_mean);
    sth += (t[i] - t_mean) * (h[i] - h_mean);
  }
  s.measured = true;
  s.speed_cm_per_s = sth / stt;
  return s;
}

}  // namespace shakebox::analysis
