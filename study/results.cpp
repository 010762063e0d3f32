#include "study/results.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "analysis/results_io.h"

namespace shakebox::study {

namespace fs = std::filesystem;

namespace {

std::set<Measure> measureSet(const StudySpec& spec) {
  return {spec.measures.begin(), spec.measures.end()};
}

// What an analysis file depends on: the run, its pair, and the options.
std::string analysisKey(const Job& job, const Job* pair, const analysis::AnalysisOptions& o) {
  std::string text = job.hash + "|" + (pair ? pair->hash : "") + "|" +
                     std::to_string(o.first_period) + "," + std::to_string(o.periods) + "|";
  for (auto m : o.only) text += std::string(analysis::measurementName(m)) + ",";
  return hashText(text + "|results format " + std::to_string(analysis::kResultsFormatVersion));
}

std::string readKey(const std::string& path) {
  std::ifstream in(path);
  std::string key;
  std::getline(in, key);
  return key;
}

// Analyses (or reads back) one run; fills r.values, r.ok, r.failure.
void analyseRun(const StudyPlan& sp, const std::vector<JobOutcome>& outcomes, std::size_t k,
                const std::vector<Quantity>& quantities, const std::string& dir, RunRecord& r) {
  const Job& job = sp.plan.jobs[sp.plan.job_of_wanted[k]];
  const StudyRun& run = sp.runs[k];
  const Job* pair = nullptr;
  if (run.pair_run >= 0) {
    const int pj = sp.plan.job_of_wanted[static_cast<std::size_t>(run.pair_run)];
    if (!outcomes[static_cast<std::size_t>(pj)].ok) {
      r.failure = "its paired run without the intruder failed: " +
                  outcomes[static_cast<std::size_t>(pj)].failure;
      return;
    }
    pair = &sp.plan.jobs[static_cast<std::size_t>(pj)];
  }
  const analysis::AnalysisOptions options = analysisOptions(
      measureSet(sp.spec), job.config, sp.spec.window, pair ? pair->trajectory : std::string());
  const std::string file = dir + "/" + sp.plan.wanted[k].name + ".h5";
  const std::string key_file = file + ".key";
  const std::string key = analysisKey(job, pair, options);
  analysis::AnalysisResults results;
  try {
    bool cached = false;
    if (fs::exists(file) && readKey(key_file) == key) {
      try {
        results = analysis::readAnalysis(file);
        cached = true;
      } catch (const std::exception&) {
        cached = false;  // unreadable: analyse again
      }
    }
    if (!cached) {
      results = analysis::analyzeTrajectory(job.trajectory, options);
      analysis::writeAnalysis(file, results);
      std::ofstream(key_file) << key << "\n";
    }
  } catch (const std::exception& e) {
    r.failure = std::string("analysis failed: ") + e.what();
    return;
  }
  r.ok = true;
  r.warnings = results.warnings;
  for (const Quantity& q : quantities)
    r.values[q.name] = quantityValue(q.name, results, job.config);
}

}  // namespace

std::vector<Quantity> studyQuantities(const StudyPlan& sp) {
  bool ramp_back = false;
  for (const Job& j : sp.plan.jobs) ramp_back = ramp_back || j.config.box.ramp_back;
  std::vector<Quantity> out;
  for (Measure m : sp.spec.measures)
    for (const Quantity& q : info(m).quantities) {
      if (!ramp_back && (q.name == "onset_falling_hz" || q.name == "hysteresis_hz")) continue;
      out.push_back(q);
    }
  return out;
}

QuantitySummary summarizeQuantity(const Quantity& quantity, bool survival,
                                  const std::vector<const RunRecord*>& runs) {
  QuantitySummary qs;
  qs.quantity = quantity;
  qs.survival = survival;
  std::vector<Observation> observations;
  bool any_censored = false;
  for (const RunRecord* r : runs) {
    if (!r->ok) continue;
    const auto it = r->values.find(quantity.name);
    if (it == r->values.end() || std::isnan(it->second.value)) continue;
    qs.values.push_back(it->second.value);
    qs.censored.push_back(it->second.censored);
    qs.seeds.push_back(r->seed);
    observations.push_back({it->second.value, !it->second.censored});
    any_censored = any_censored || it->second.censored;
  }
  qs.summary = summarize(qs.values);
  if (survival) {
    qs.km = summarizeSurvival(observations);
    qs.risen_ci = wilsonInterval(qs.km.events, qs.km.n);
    if (any_censored) {
      const std::size_t n = qs.summary.n;
      qs.summary = summarize({});
      qs.summary.n = n;
    }
  }
  return qs;
}

std::vector<CaseSummary> aggregate(const StudyPlan& sp, const std::vector<Quantity>& quantities,
                                   const std::vector<RunRecord>& runs) {
  std::vector<CaseSummary> out;
  for (std::size_t c = 0; c < sp.cases.size(); ++c) {
    CaseSummary cs;
    cs.case_index = c;
    std::vector<const RunRecord*> mine;
    for (const RunRecord& r : runs)
      if (r.case_index == c) {
        mine.push_back(&r);
        ++cs.runs;
        cs.failed += !r.ok;
      }
    std::sort(mine.begin(), mine.end(),
              [](const RunRecord* a, const RunRecord* b) { return a->seed < b->seed; });
    for (const Quantity& q : quantities)
      cs.quantities.push_back(summarizeQuantity(q, q.name == "waiting_s", mine));
    out.push_back(std::move(cs));
  }
  return out;
}

StudyResults collectResults(const StudyPlan& sp, const std::vector<JobOutcome>& outcomes,
                            const std::string& dir,
                            const std::function<void(const std::string&)>& log) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyResults res;
  res.quantities = studyQuantities(sp);
  fs::create_directories(dir);
  std::vector<std::size_t> todo;
  const RecordedWallTimes earlier(sp.plan.cache_dir);
  for (std::size_t k = 0; k < sp.runs.size(); ++k) {
    if (sp.runs[k].pair) continue;
    const std::size_t j = static_cast<std::size_t>(sp.plan.job_of_wanted[k]);
    RunRecord r;
    r.run = k;
    r.case_index = sp.runs[k].case_index;
    r.seed = sp.runs[k].seed;
    r.name = sp.plan.wanted[k].name;
    r.trajectory = sp.plan.jobs[j].trajectory;
    r.cached = outcomes[j].cached;
    r.wall_s = outcomes[j].wall_s;
    r.wall_recorded = r.cached && earlier.find(r.trajectory, r.wall_s);
    if (!outcomes[j].ok) r.failure = outcomes[j].failure;
    res.runs.push_back(std::move(r));
    if (outcomes[j].ok) todo.push_back(res.runs.size() - 1);
  }
  // Analyses side by side (HDF5 is built thread-safe), one per core.
  std::mutex mutex;
  std::size_t next = 0;
  auto worker = [&] {
    for (;;) {
      std::size_t i;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (next == todo.size()) return;
        i = todo[next++];
      }
      RunRecord& r = res.runs[i];
      analyseRun(sp, outcomes, r.run, res.quantities, dir, r);
      if (!r.ok && log) {
        std::lock_guard<std::mutex> lock(mutex);
        log("  " + r.name + ": " + r.failure);
      }
    }
  };
  const unsigned threads = std::max(
      1u, std::min(std::thread::hardware_concurrency(), static_cast<unsigned>(todo.size())));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  res.cases = aggregate(sp, res.quantities, res.runs);
  res.analysis_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace shakebox::study
