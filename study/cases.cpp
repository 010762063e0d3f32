#include "study/cases.h"

#include <algorithm>
#include <filesystem>
#include <map>

namespace shakebox::study {

namespace fs = std::filesystem;

namespace {

// Characters safe in a file name; others become '_'.
std::string safe(const std::string& text) {
  std::string out;
  for (char ch : text)
    out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '+' ||
            ch == '_')
               ? ch
               : '_';
  return out;
}

// How an axis is named in run names: the key without its section, unless
// two axes share it.
std::vector<std::string> shortNames(const StudySpec& spec) {
  std::vector<std::string> out;
  for (const Axis& a : spec.axes) out.push_back(a.key.substr(a.key.find('.') + 1));
  for (std::size_t i = 0; i < out.size(); ++i)
    if (std::count(out.begin(), out.end(), out[i]) > 1) out[i] = spec.axes[i].key;
  return out;
}

// name=value joined by ',' over the axes `keep` accepts.
template <typename Keep>
std::string label(const StudySpec& spec, const Case& c, Keep keep) {
  const auto names = shortNames(spec);
  std::string out;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (!keep(spec.axes[a].key)) continue;
    out += (out.empty() ? "" : ",") + names[a] + "=" + safe(spec.axes[a].values[c.value[a]].label);
  }
  return out;
}

// "box.width_cm=40 intruder.radius_cm=2.0": the settings of the axes `keep` accepts.
template <typename Keep>
std::string settings(const StudySpec& spec, const Case& c, Keep keep) {
  std::string out;
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    if (keep(spec.axes[a].key))
      out +=
          (out.empty() ? "" : " ") + spec.axes[a].key + "=" + spec.axes[a].values[c.value[a]].label;
  return out;
}

std::string join(const std::string& a, const std::string& b) {
  return a.empty() ? b : b.empty() ? a : a + "_" + b;
}

}  // namespace

std::vector<std::size_t> StudyPlan::runsOf(std::size_t case_index) const {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (runs[k].case_index == case_index && !runs[k].pair) out.push_back(k);
  return out;
}

std::string StudyPlan::differences(std::size_t case_index) const {
  std::string out;
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    out += (out.empty() ? "" : " ") + spec.axes[a].key + "=" +
           spec.axes[a].values[cases[case_index].value[a]].label;
  return out.empty() ? "(the base)" : out;
}

std::vector<Dimension> dimensions(const StudySpec& spec) {
  std::vector<Dimension> out;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (spec.axes[a].linked && !out.empty() && spec.axes[out.back().axes.front()].linked) {
      out.back().axes.push_back(a);
      continue;
    }
    out.push_back({{a}, spec.axes[a].values.size()});
  }
  return out;
}

namespace {

bool repeatsAValue(const Axis& a) {
  for (std::size_t i = 0; i < a.values.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (a.values[i].label == a.values[j].label) return true;
  return false;
}

bool variesAcrossTables(const Axis& a) {
  for (const AxisValue& v : a.values)
    if (v.label != a.values.front().label) return true;
  return false;
}

// One place per linked table, labelled with the values of its varying keys.
Axis perTableAxis(const StudySpec& spec, const Dimension& d) {
  Axis axis = spec.axes[d.axes.front()];
  std::vector<std::size_t> varying;
  for (std::size_t k : d.axes)
    if (variesAcrossTables(spec.axes[k])) varying.push_back(k);
  axis.key.clear();
  for (std::size_t k : varying) axis.key += (axis.key.empty() ? "" : " / ") + spec.axes[k].key;
  for (std::size_t i = 0; i < axis.values.size(); ++i) {
    AxisValue& v = axis.values[i];
    v.label.clear();
    for (std::size_t k : varying)
      v.label += (v.label.empty() ? "" : " / ") + spec.axes[k].values[i].label;
    v.numeric = false;
  }
  return axis;
}

}  // namespace

Axis plotAxis(const StudySpec& spec, const Dimension& d) {
  if (d.axes.size() > 1 && repeatsAValue(spec.axes[d.axes.front()])) return perTableAxis(spec, d);
  Axis axis = spec.axes[d.axes.front()];
  if (d.axes.size() > 1) {
    std::string others;
    for (std::size_t k = 1; k < d.axes.size(); ++k)
      others += (others.empty() ? "" : ", ") + spec.axes[d.axes[k]].key;
    axis.key += " (with " + others + ")";
  }
  return axis;
}

std::vector<Case> makeCases(const StudySpec& spec) {
  const std::vector<Dimension> dims = dimensions(spec);
  std::vector<Case> cases;
  std::vector<std::size_t> point(dims.size(), 0);
  for (;;) {
    Case c;
    c.point = point;
    c.value.assign(spec.axes.size(), 0);
    for (std::size_t d = 0; d < dims.size(); ++d)
      for (std::size_t a : dims[d].axes) c.value[a] = point[d];
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      const AxisValue& v = spec.axes[a].values[c.value[a]];
      c.settings.push_back(
          {spec.axes[a].key + "=" + v.toml, v.where, fs::path(spec.path).parent_path().string()});
    }
    c.name = label(spec, c, [](const std::string&) { return true; });
    if (c.name.empty()) c.name = "base";
    cases.push_back(std::move(c));
    // The last dimension varies fastest.
    std::size_t d = dims.size();
    while (d > 0) {
      --d;
      if (++point[d] < dims[d].size) break;
      point[d] = 0;
      if (d == 0) return cases;
    }
    if (dims.empty()) return cases;
  }
}

StudyPlan makeStudyPlan(const StudySpec& spec, const std::string& out_dir) {
  StudyPlan sp;
  sp.spec = spec;
  sp.out_dir = out_dir;
  sp.cases = makeCases(spec);
  const bool ring = std::count(spec.measures.begin(), spec.measures.end(), Measure::RingExcess) > 0;
  const std::string dir = fs::path(spec.path).parent_path().string();
  auto resolve = [&](const Case& c, std::uint64_t seed, bool pair) {
    std::vector<ConfigSetting> settings = spec.base;
    settings.insert(settings.end(), c.settings.begin(), c.settings.end());
    settings.push_back({"run.seed=" + std::to_string(seed), spec.path + " (seeds)", dir});
    if (pair)
      settings.push_back(
          {"intruder.radius_cm=0", spec.path + " (the run paired for ring_excess)", dir});
    return parseConfigSettings(spec.config_text, spec.config_path, settings);
  };
  std::vector<WantedRun> wanted;
  for (std::size_t ci = 0; ci < sp.cases.size(); ++ci) {
    const Case& c = sp.cases[ci];
    const Config probe = resolve(c, spec.seeds.front(), false);
    for (Measure m : spec.measures)
      if (const std::string why = whyNot(m, probe, spec.window); !why.empty())
        throw ConfigError(spec.measure_where + ": measure \"" + info(m).name + "\"" +
                          (spec.axes.empty() ? "" : " in case " + sp.differences(ci)) + ": " + why);
    const std::string packing =
        label(spec, c, [](const std::string& k) { return !actsAfterSettling(k); });
    const std::string pair_name =
        label(spec, c, [](const std::string& k) { return k != "intruder.radius_cm"; });
    const std::string pair_packing = label(spec, c, [](const std::string& k) {
      return !actsAfterSettling(k) && k != "intruder.radius_cm";
    });
    const auto before = [](const std::string& k) { return !actsAfterSettling(k); };
    const std::string packing_settings = settings(spec, c, before);
    const std::string pair_packing_settings = settings(
        spec, c, [&](const std::string& k) { return before(k) && k != "intruder.radius_cm"; });
    for (std::uint64_t seed : spec.seeds) {
      const std::string at = "@s" + std::to_string(seed);
      const std::string s = "seed " + std::to_string(seed);
      WantedRun w;
      w.name = c.name + at;
      w.group = c.name;
      w.packing_name = join("packing", packing) + at;
      w.packing_group = "packing";
      w.description = sp.differences(ci) + ", " + s;
      w.packing_description =
          "settled packing: " + (packing_settings.empty() ? s : packing_settings + ", " + s);
      w.config = resolve(c, seed, false);
      StudyRun run{ci, seed, false, -1};
      if (ring) {
        w.pair = join(pair_name, "no_intruder") + at;
        run.pair_run = static_cast<int>(wanted.size() + 1);
      }
      wanted.push_back(std::move(w));
      sp.runs.push_back(run);
      if (ring) {
        WantedRun p;
        p.name = join(pair_name, "no_intruder") + at;
        p.group = join(pair_name, "no_intruder");
        p.packing_name = join(join("packing", pair_packing), "no_intruder") + at;
        p.packing_group = "packing";
        p.description = "without the intruder, for ring_excess of " + sp.differences(ci) + ", " + s;
        p.packing_description =
            "settled packing without the intruder: " +
            (pair_packing_settings.empty() ? s : pair_packing_settings + ", " + s);
        p.config = resolve(c, seed, true);
        wanted.push_back(std::move(p));
        sp.runs.push_back({ci, seed, true, -1});
      }
    }
  }
  sp.plan = planRuns(wanted, out_dir + "/cache");
  const std::string& headline = spec.beyond.headline;
  if (headline == "onset_falling_hz" || headline == "hysteresis_hz") {
    bool back = false;
    for (const Job& j : sp.plan.jobs) back = back || j.config.box.ramp_back;
    if (!back)
      throw ConfigError(spec.beyond.where + ": beyond.headline = \"" + headline +
                        "\" needs the falling branch of the ramp, but no case sets "
                        "box.ramp_back = true: set \"box.ramp_back\" = true in [base]");
  }
  return sp;
}

double bytesToWrite(const Plan& plan) {
  double bytes = 0.0;
  for (const Job& j : plan.jobs)
    if (!fs::exists(j.trajectory)) bytes += j.trajectory_bytes;
  return bytes;
}

void checkDiskSpace(const Plan& plan, const std::string& out_dir) {
  fs::path folder = fs::absolute(out_dir);
  std::error_code ec;
  while (!fs::exists(folder, ec) && folder.has_parent_path() && folder != folder.parent_path())
    folder = folder.parent_path();
  const fs::space_info space = fs::space(folder, ec);
  if (ec) return;                                   // not knowable here; each run checks again
  const double needed = bytesToWrite(plan) * 1.05;  // HDF5's own bookkeeping
  if (needed <= static_cast<double>(space.available)) return;
  char text[320];
  std::snprintf(text, sizeof text,
                ": the study's trajectories need about %.3g GiB and the disk holding it has "
                "%.3g GiB free (fewer seeds or cases, a shorter run.duration_s, fewer "
                "output.frames_per_period, or output.forces = false)",
                needed / 1073741824.0, static_cast<double>(space.available) / 1073741824.0);
  throw ConfigError(out_dir + text);
}

}  // namespace shakebox::study
