#include "study/plan.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "core/packing.h"
#include "core/run.h"

namespace shakebox::study {

namespace {

// The config without comment lines: toToml notes where the file was read
// from, which must not change the cache key of a checkout moved elsewhere.
std::string hashableConfig(const std::string& toml) {
  std::string out, line;
  std::istringstream in(toml);
  while (std::getline(in, line))
    if (line.rfind("#", 0) != 0) out += line + "\n";
  return out;
}

std::string packingHash(const std::string& config_toml) {
  return hashText(std::to_string(kEngineRevision) + "\n" + hashableConfig(config_toml));
}

std::string runHash(const std::string& config_toml, const std::string& packing_hash) {
  return hashText(std::to_string(kEngineRevision) + "\n" + hashableConfig(config_toml) + "\nfrom " +
                  packing_hash);
}

// The first line where two resolved configs differ, for messages.
std::string firstDifference(const std::string& a, const std::string& b) {
  std::istringstream ia(a), ib(b);
  std::string la, lb, section;
  while (std::getline(ia, la) && std::getline(ib, lb)) {
    if (la.rfind("[", 0) == 0) section = la.substr(1, la.size() - 2);
    if (la != lb) return section + "." + la + " against " + lb;
  }
  return "(no line differs)";
}

}  // namespace

bool actsAfterSettling(std::string_view key) {
  static const std::string_view after[] = {"box.amplitude_cm", "box.frequency_hz",
                                           "box.ramp_to_hz",   "box.ramp_s",
                                           "box.ramp_back",    "run.duration_s"};
  if (key.rfind("output.", 0) == 0) return true;
  return std::find(std::begin(after), std::end(after), key) != std::end(after);
}

Config packingConfigOf(const Config& run) {
  const Config defaults;
  Config c = run;
  c.box.amplitude_cm = defaults.box.amplitude_cm;
  c.box.frequency_hz = defaults.box.frequency_hz;
  c.box.ramp_to_hz = defaults.box.ramp_to_hz;
  c.box.ramp_s = defaults.box.ramp_s;
  c.box.ramp_back = defaults.box.ramp_back;
  c.output = defaults.output;
  c.run.duration_s = 0.0;
  return c;
}

std::string hashText(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

double estimateCost(const Config& c, bool packing, std::size_t particles) {
  const double seconds = packing ? c.run.settle_s / 3.0 : c.run.duration_s;
  return seconds / c.run.dt_s * static_cast<double>(particles);
}

std::vector<const Job*> Plan::jobsOf(const std::string& group) const {
  std::vector<const Job*> out;
  for (const Job& j : jobs)
    if (j.group == group) out.push_back(&j);
  return out;
}

int Plan::find(const std::string& name) const {
  for (std::size_t k = 0; k < jobs.size(); ++k)
    if (jobs[k].name == name) return static_cast<int>(k);
  return -1;
}

int Plan::findWanted(const std::string& name) const {
  for (std::size_t k = 0; k < wanted.size(); ++k)
    if (wanted[k].name == name) return static_cast<int>(k);
  return -1;
}

Plan planRuns(const std::vector<WantedRun>& wanted, const std::string& cache_dir) {
  Plan plan;
  plan.cache_dir = cache_dir;
  plan.wanted = wanted;
  std::map<std::string, int> packing_by_hash, packing_by_name, run_by_hash, wanted_by_name;
  std::map<int, std::string> first_user;  // packing job -> the first run that needs it
  std::vector<Job> runs;
  // Packings first, in the order the runs need them; then the runs.
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    const WantedRun& w = wanted[k];
    Job p;
    p.kind = Job::Kind::Packing;
    p.name = w.packing_name;
    p.group = w.packing_group;
    p.seed = w.config.run.seed;
    p.description =
        w.packing_description.empty() ? "settled packing for " + w.group : w.packing_description;
    p.config = packingConfigOf(w.config);
    p.config_toml = toToml(p.config);
    p.hash = packingHash(p.config_toml);
    int packing = -1;
    if (auto it = packing_by_hash.find(p.hash); it != packing_by_hash.end()) {
      packing = it->second;
    } else {
      if (auto named = packing_by_name.find(p.name); named != packing_by_name.end())
        throw ConfigError("runs '" + first_user[named->second] + "' and '" + w.name +
                          "' both start from '" + p.name + "' but need different packings (" +
                          firstDifference(plan.jobs[named->second].config_toml, p.config_toml) +
                          "): a key that acts before settling belongs to the packing");
      p.particles = buildSystem(p.config).size();
      p.cost_particle_steps = estimateCost(p.config, true, p.particles);
      p.trajectory_bytes = estimatedTrajectoryBytes(p.config, p.particles);
      p.trajectory = cache_dir + "/" + p.name + "-" + p.hash + ".h5";
      plan.jobs.push_back(std::move(p));
      packing = static_cast<int>(plan.jobs.size() - 1);
      packing_by_hash[plan.jobs.back().hash] = packing;
      packing_by_name[plan.jobs.back().name] = packing;
      first_user[packing] = w.name;
    }
    Job r;
    r.kind = Job::Kind::Run;
    r.name = w.name;
    r.group = w.group;
    r.seed = w.config.run.seed;
    r.description = w.description;
    r.config = w.config;
    r.config_toml = toToml(r.config);
    r.packing_job = packing;
    r.hash = runHash(r.config_toml, plan.jobs[packing].hash);
    r.particles = plan.jobs[packing].particles;
    r.cost_particle_steps = estimateCost(r.config, false, r.particles);
    r.trajectory_bytes = estimatedTrajectoryBytes(r.config, r.particles);
    r.trajectory = cache_dir + "/" + r.name + "-" + r.hash + ".h5";
    if (auto same = wanted_by_name.find(w.name); same != wanted_by_name.end()) {
      if (runs[same->second].hash != r.hash)
        throw ConfigError("two runs are named '" + w.name + "' but differ: " +
                          firstDifference(runs[same->second].config_toml, r.config_toml));
      plan.job_of_wanted.push_back(same->second);
      continue;
    }
    if (auto same = run_by_hash.find(r.hash); same != run_by_hash.end()) {
      plan.job_of_wanted.push_back(same->second);  // the same run wanted twice
      wanted_by_name[w.name] = same->second;
      continue;
    }
    runs.push_back(std::move(r));
    const int index = static_cast<int>(runs.size() - 1);
    run_by_hash[runs.back().hash] = index;
    wanted_by_name[w.name] = index;
    plan.job_of_wanted.push_back(index);
  }
  // Run indices become job indices behind the packings.
  const int offset = static_cast<int>(plan.jobs.size());
  for (int& j : plan.job_of_wanted) j += offset;
  for (Job& r : runs) plan.jobs.push_back(std::move(r));
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    if (wanted[k].pair.empty()) continue;
    const auto it = wanted_by_name.find(wanted[k].pair);
    if (it == wanted_by_name.end())
      throw ConfigError("run '" + wanted[k].name + "' is paired with '" + wanted[k].pair +
                        "', which is not planned");
    plan.jobs[plan.job_of_wanted[k]].pair_job = it->second + offset;
  }
  return plan;
}

}  // namespace shakebox::study
