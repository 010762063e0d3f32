#include "figures/ensemble.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shakebox::figures {

std::string num(double v, int digits) {
  if (std::isnan(v)) return "–";
  if (std::isinf(v)) return "∞";
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

double Ensemble::mean() const {
  return values.empty() ? 0.0 : summary().mean;
}

double Ensemble::error() const {
  if (values.empty()) return 0.0;
  if (values.size() >= 2) return summary().sem;
  return errors.front();
}

std::string Ensemble::text() const {
  if (values.empty()) return "not measured";
  if (values.size() == 1)
    return num(values[0]) + " ± " + num(errors[0], 2) + " (one run; ± within it)";
  const study::Summary s = summary();
  return num(s.mean) + " ± " + num(s.sem, 2) + " (n = " + std::to_string(s.n) + ", sd " +
         num(s.sd, 2) + ", 95 % [" + num(s.ci_low) + ", " + num(s.ci_high) + "])";
}

Ensemble over(const Study& study, const std::string& recipe, const Measure& measure) {
  Ensemble e;
  for (const RunResult* r : study.all(recipe))
    if (auto v = measure(*r)) {
      e.values.push_back(v->first);
      e.errors.push_back(v->second);
      e.seeds.push_back(r->seed);
    }
  return e;
}

double separation(const Ensemble& a, const Ensemble& b) {
  const double e = std::hypot(a.error(), b.error());
  return e > 0 ? (a.mean() - b.mean()) / e : 0.0;
}

std::string RiseEnsemble::text() const {
  if (observations.empty()) return "not measured";
  if (observations.size() == 1) {
    const auto& o = observations.front();
    return (o.event ? "rose after " + num(o.time) + " s"
                    : "did not rise in " + num(o.time) + " s") +
           " (one run)";
  }
  std::string t = std::to_string(km.events) + "/" + std::to_string(km.n) + " rose";
  if (km.reached)
    t += ", Kaplan–Meier median " + num(km.median) + " s (95 % " + num(km.ci_low) + "–" +
         (std::isinf(km.ci_high) ? "> " + num(longest_s) : num(km.ci_high)) + " s)";
  else
    t += " within " + num(longest_s) + " s: median not reached";
  return t;
}

RiseEnsemble risesOf(const Study& study, const std::string& recipe) {
  RiseEnsemble e;
  for (const RunResult* r : study.all(recipe)) {
    if (!r->results.has_intruder || r->results.intruder.time_s.empty()) continue;
    const auto& in = r->results.intruder;
    const double run = in.time_s.back() - in.time_s.front();
    e.observations.push_back({in.rose ? in.waiting_time_s : run, in.rose});
    e.longest_s = std::max(e.longest_s, run);
  }
  e.km = study::summarizeSurvival(e.observations);
  return e;
}

std::string tooFew(std::size_t n, std::size_t needed) {
  return (n == 1 ? std::string("one run per case") : "n = " + std::to_string(n) + " per case") +
         ", too few realisations to decide (" + std::to_string(needed) + " needed, SPEC §6)";
}

}  // namespace shakebox::figures
