#include "figures/study.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "analysis/analyze.h"
#include "analysis/results_io.h"

namespace shakebox::figures {

namespace fs = std::filesystem;

const RunResult* Study::find(const std::string& recipe, std::uint64_t seed) const {
  for (const RunResult& r : runs)
    if (r.recipe == recipe && r.seed == seed && r.ok) return &r;
  return nullptr;
}

std::vector<const RunResult*> Study::all(const std::string& recipe) const {
  std::vector<const RunResult*> out;
  for (const RunResult& r : runs)
    if (r.recipe == recipe && r.ok) out.push_back(&r);
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->seed < b->seed; });
  return out;
}

const RunResult* Study::first(const std::string& recipe) const {
  const auto list = all(recipe);
  return list.empty() ? nullptr : list.front();
}

namespace {

void describeRun(RunResult& r, const Config& c) {
  r.frequency_hz = c.box.frequency_hz;
  r.intruder_radius_cm = c.intruder.radius_cm;
  r.width_cm = c.box.width_cm;
}

}  // namespace

Study analysePlan(const Plan& plan, const std::vector<study::JobOutcome>& outcomes,
                  const std::string& analysis_dir,
                  const std::function<void(const std::string&)>& log) {
  Study study;
  study.profile = plan.profile;
  fs::create_directories(analysis_dir);
  const study::RecordedWallTimes earlier(plan.cache_dir);
  // Per wanted run, not per job: two recipes that come out the same (the
  // width scan in a profile that fixes the width) share one simulation.
  for (std::size_t w = 0; w < plan.wanted.size(); ++w) {
    const study::WantedRun& wanted = plan.wanted[w];
    const std::size_t k = static_cast<std::size_t>(plan.job_of_wanted[w]);
    const Job& job = plan.jobs[k];
    const Recipe& recipe = plan.recipes.at(wanted.group);
    RunResult r;
    r.recipe = recipe.name;
    r.comment = recipe.comment;
    r.seed = job.seed;
    r.trajectory = job.trajectory;
    r.packing = plan.jobs[job.packing_job].trajectory;
    r.wall_s = outcomes[k].wall_s;
    r.cached = outcomes[k].cached;
    r.wall_recorded = r.cached && earlier.find(r.trajectory, r.wall_s);
    r.max_overlap_ratio = outcomes[k].max_overlap_ratio;
    describeRun(r, job.config);
    if (!outcomes[k].ok) {
      r.failure = outcomes[k].failure;
      study.runs.push_back(std::move(r));
      continue;
    }
    analysis::AnalysisOptions options;
    const double periods_in_run = job.config.run.duration_s * job.config.box.frequency_hz;
    if (recipe.length == "window") {
      options.first_period = static_cast<std::size_t>(plan.profile.skip_periods);
      options.periods = static_cast<std::size_t>(plan.profile.average_periods);
    } else {
      // Rise and ramp runs: the whole run is the measurement.
      options.first_period = 0;
      options.periods = static_cast<std::size_t>(std::floor(periods_in_run));
    }
    if (const int pair = plan.findWanted(wanted.pair); pair >= 0) {
      const std::size_t pj = static_cast<std::size_t>(plan.job_of_wanted[pair]);
      if (outcomes[pj].ok) options.pair_path = plan.jobs[pj].trajectory;
    }
    // The stress field around the intruder (claim 4): runs that record contacts.
    options.fields = job.config.output.contacts;
    try {
      r.results = analysis::analyzeTrajectory(job.trajectory, options);
      analysis::writeAnalysis(analysis_dir + "/" + wanted.name + ".h5", r.results);
      r.ok = true;
    } catch (const std::exception& e) {
      r.failure = std::string("analysis failed: ") + e.what();
      if (log) log("analysis of " + wanted.name + " failed: " + e.what());
    }
    study.runs.push_back(std::move(r));
  }
  return study;
}

Study loadStudy(const std::string& analysis_dir, const Profile& profile) {
  Study study;
  study.profile = profile;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(analysis_dir))
    if (e.path().extension() == ".h5" && e.path().stem().extension() != ".packing")
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string stem = f.stem().string();
    const auto at = stem.rfind("@s");
    if (at == std::string::npos) continue;
    RunResult r;
    r.recipe = stem.substr(0, at);
    r.seed = std::stoull(stem.substr(at + 2));
    r.results = analysis::readAnalysis(f.string());
    r.trajectory = r.results.source;
    // A packing saved beside the analysis (the figure fixtures do this).
    const fs::path packing = f.parent_path() / (stem + ".packing.h5");
    if (fs::exists(packing)) r.packing = packing.string();
    try {
      const Config c = parseConfig(r.results.source_config_toml, f.string());
      describeRun(r, c);
    } catch (const ConfigError&) {
      // Not ours: describe from the results alone.
      r.width_cm = r.results.box_width_cm;
    }
    r.ok = true;
    study.runs.push_back(std::move(r));
  }
  return study;
}

}  // namespace shakebox::figures
