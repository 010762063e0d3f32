#include "app/compare_files.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <system_error>

#include "analysis/compare_results.h"
#include "analysis/error.h"
#include "analysis/results_io.h"
#include "analysis/summary_table.h"
#include "render/png_io.h"

namespace shakebox::app::compare {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool hasPngName(const fs::path& p) {
  return lower(p.extension().string()) == ".png";
}

bool hasCsvName(const fs::path& p) {
  return lower(p.extension().string()) == ".csv";
}

bool hasHdf5Name(const fs::path& p) {
  const std::string e = lower(p.extension().string());
  return e == ".h5" || e == ".hdf5";
}

// The kind of a file named on the command line; throws when it has none.
Kind kindOfFile(const fs::path& p) {
  if (hasPngName(p)) return Kind::Image;
  if (hasHdf5Name(p) && analysis::isAnalysisFile(p.string())) return Kind::Analysis;
  if (hasCsvName(p) && analysis::isSummaryCsv(p.string())) return Kind::StudySummary;
  if (hasCsvName(p)) {
    throw BadInput("'" + p.string() +
                   "' is not a study summary (summary.csv of 'shakebox study': a header starting "
                   "with 'case' and <quantity>_mean, <quantity>_sem columns)");
  }
  if (hasHdf5Name(p)) {
    throw BadInput("'" + p.string() +
                   "' is not an analysis file (written by 'shakebox analyze'): it cannot be read "
                   "as one, or its root lacks format = \"shakebox-analysis\"");
  }
  throw BadInput("'" + p.string() +
                 "' is neither a PNG image (.png), an analysis file (.h5 of 'shakebox analyze') "
                 "nor a study summary (summary.csv of 'shakebox study')");
}

// Files of a known kind under `root`, by relative path; counts the others.
std::map<std::string, Kind> listFolder(const fs::path& root, const Options& options,
                                       std::size_t& skipped) {
  std::map<std::string, Kind> files;
  std::error_code ec;
  fs::recursive_directory_iterator it(root, ec), end;
  if (ec) throw BadInput("cannot read folder '" + root.string() + "': " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    const fs::path rel = it->path().lexically_relative(root);
    if (it->is_directory()) {
      const std::string name = rel.generic_string();
      if (std::find(options.skip_folders.begin(), options.skip_folders.end(), name) !=
          options.skip_folders.end()) {
        it.disable_recursion_pending();
      }
      continue;
    }
    if (!it->is_regular_file()) continue;
    if (hasPngName(rel)) {
      files[rel.generic_string()] = Kind::Image;
    } else if (hasHdf5Name(rel) && analysis::isAnalysisFile(it->path().string())) {
      files[rel.generic_string()] = Kind::Analysis;
    } else if (hasCsvName(rel) && analysis::isSummaryCsv(it->path().string())) {
      files[rel.generic_string()] = Kind::StudySummary;
    } else {
      ++skipped;
    }
  }
  if (ec) throw BadInput("cannot read folder '" + root.string() + "': " + ec.message());
  return files;
}

Inputs collectFolders(const fs::path& e, const fs::path& a, const Options& options) {
  Inputs in;
  in.folders = true;
  const auto expected = listFolder(e, options, in.skipped);
  const auto actual = listFolder(a, options, in.skipped);
  for (const auto& [name, kind] : expected) {
    const auto other = actual.find(name);
    if (other == actual.end()) {
      in.expected_only.push_back(name);
    } else if (other->second != kind) {
      throw BadInput("mixed kinds: '" + name + "' is " + kindName(kind) + " in '" + e.string() +
                     "' and " + kindName(other->second) + " in '" + a.string() + "'");
    } else {
      in.pairs.push_back({name, (e / name).string(), (a / name).string(), kind});
    }
  }
  for (const auto& [name, kind] : actual) {
    if (!expected.count(name)) in.actual_only.push_back(name);
  }
  return in;
}

// `inner` is `outer` or lies below it (both made absolute and normalised).
bool within(const fs::path& inner, const fs::path& outer) {
  const fs::path rel = inner.lexically_relative(outer);
  return !rel.empty() && *rel.begin() != "..";
}

fs::path normalised(const std::string& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

// `path` lies in a folder (relative to `root`) that the comparison skips.
bool inSkippedFolder(const fs::path& path, const fs::path& root, const Options& options) {
  const fs::path rel = path.lexically_relative(root);
  for (const std::string& skipped : options.skip_folders) {
    if (within(rel, fs::path(skipped))) return true;
  }
  return false;
}

ImageResult compareImagePair(const Pair& p, const Options& options) {
  render::PngFile expected, actual;
  try {
    expected = render::readPng(p.expected_path);
    actual = render::readPng(p.actual_path);
  } catch (const std::runtime_error& e) {
    throw BadInput(e.what());
  }
  ImageResult r;
  r.name = p.name;
  r.expected_width = expected.image.width();
  r.expected_height = expected.image.height();
  r.actual_width = actual.image.width();
  r.actual_height = actual.image.height();
  r.difference = render::compareImages(actual.image, expected.image);
  r.passed = render::withinTolerance(r.difference, options.tolerance);
  if (r.passed) r.difference.diff = render::Image();  // only failing pairs get a diff image
  return r;
}

NumbersResult compareAnalysisPair(const Pair& p, const Options& options) {
  analysis::AnalysisResults expected, actual;
  try {
    expected = analysis::readAnalysis(p.expected_path);
    actual = analysis::readAnalysis(p.actual_path);
  } catch (const analysis::Error& e) {
    throw BadInput(e.what());
  }
  return {p.name, analysis::compareAnalyses(expected, actual, options.numbers)};
}

NumbersResult compareSummaryPair(const Pair& p, const Options& options) {
  analysis::SummaryTable expected, actual;
  try {
    expected = analysis::readSummaryCsv(p.expected_path);
    actual = analysis::readSummaryCsv(p.actual_path);
  } catch (const analysis::Error& e) {
    throw BadInput(e.what());
  }
  return {p.name, analysis::compareSummaries(expected, actual, options.numbers)};
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

}  // namespace

const char* kindName(Kind k) {
  switch (k) {
    case Kind::Image:
      return "an image";
    case Kind::Analysis:
      return "an analysis file";
    case Kind::StudySummary:
      return "a study summary";
  }
  return "?";
}

Inputs collectInputs(const std::string& expected, const std::string& actual,
                     const Options& options) {
  for (const std::string& p : {expected, actual}) {
    std::error_code ec;
    if (!fs::exists(p, ec)) throw BadInput("'" + p + "' does not exist");
  }
  const bool e_dir = fs::is_directory(expected), a_dir = fs::is_directory(actual);
  if (e_dir != a_dir) {
    throw BadInput("mixed kinds: '" + (e_dir ? expected : actual) + "' is a folder and '" +
                   (e_dir ? actual : expected) + "' a file; compare two files or two folders");
  }
  if (e_dir) {
    Inputs in = collectFolders(expected, actual, options);
    in.expected_root = expected;
    in.actual_root = actual;
    return in;
  }
  const Kind ek = kindOfFile(expected), ak = kindOfFile(actual);
  if (ek != ak) {
    throw BadInput("mixed kinds: '" + expected + "' is " + kindName(ek) + ", '" + actual + "' " +
                   kindName(ak));
  }
  Inputs in;
  in.expected_root = expected;
  in.actual_root = actual;
  in.pairs.push_back({fs::path(expected).filename().string(), expected, actual, ek});
  return in;
}

bool sameOrInside(const std::string& inner, const std::string& outer) {
  return within(normalised(inner), normalised(outer));
}

void checkOutputFolder(const std::string& output_dir, const Inputs& inputs,
                       const Options& options) {
  const fs::path out = normalised(output_dir);
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw BadInput("output folder '" + output_dir + "' exists and is not a folder");
  }
  for (const std::string& input : {inputs.expected_root, inputs.actual_root}) {
    const fs::path in = normalised(input);
    if (within(in, out)) {
      throw BadInput("output folder '" + output_dir + "' is or holds the input '" + input +
                     "': choose a folder apart from the inputs");
    }
    if (inputs.folders && within(out, in) && !inSkippedFolder(out, in, options)) {
      throw BadInput("output folder '" + output_dir + "' lies inside the input folder '" + input +
                     "': diff images would land among the inputs");
    }
  }
}

bool Outcome::passed() const {
  return failures() == 0;
}

std::size_t Outcome::failures() const {
  std::size_t n = inputs.expected_only.size() + inputs.actual_only.size();
  for (const auto& i : images) n += !i.passed;
  for (const auto& r : numbers) n += !r.comparison.passed();
  return n;
}

Outcome comparePairs(const Inputs& inputs, const Options& options) {
  Outcome o;
  o.inputs = inputs;
  o.options = options;
  for (const Pair& p : inputs.pairs) {
    if (p.kind == Kind::Image) {
      o.images.push_back(compareImagePair(p, options));
    } else if (p.kind == Kind::Analysis) {
      o.numbers.push_back(compareAnalysisPair(p, options));
    } else {
      o.numbers.push_back(compareSummaryPair(p, options));
    }
  }
  return o;
}

void writeOutputs(Outcome& outcome, const std::string& output_dir, bool json) {
  const fs::path out(output_dir);
  fs::create_directories(out);
  for (ImageResult& r : outcome.images) {
    if (r.passed || r.difference.diff.empty()) continue;
    fs::path file = fs::path(r.name);
    file.replace_extension(".diff.png");
    fs::create_directories((out / file).parent_path());
    render::writePng((out / file).string(), r.difference.diff,
                     {{"Title", "difference of " + r.name + ": expected faded, differences in red"},
                      {"Software", render::softwareString()}});
    r.diff_file = file.generic_string();
  }
  writeText(out / "report.md", markdownReport(outcome));
  if (json) writeText(out / "report.json", jsonReport(outcome));
}

int run(const std::string& who, const std::string& expected, const std::string& actual,
        const std::string& output_dir, bool json, const Options& options) {
  Outcome outcome;
  try {
    const Inputs inputs = collectInputs(expected, actual, options);
    if (!output_dir.empty()) checkOutputFolder(output_dir, inputs, options);
    outcome = comparePairs(inputs, options);
  } catch (const BadInput& e) {
    std::fprintf(stderr, "%s: error: %s\n", who.c_str(), e.what());
    return 2;
  }
  if (!output_dir.empty()) {
    try {
      writeOutputs(outcome, output_dir, json);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: error: %s\n", who.c_str(), e.what());
      return 2;
    }
  }
  const std::string report = json ? jsonReport(outcome) : markdownReport(outcome);
  std::fwrite(report.data(), 1, report.size(), stdout);
  std::fflush(stdout);
  return outcome.passed() ? 0 : 1;
}

bool checkFolderUsable(const std::string& who, const std::string& check_dir,
                       const std::string& output) {
  std::error_code ec;
  if (!fs::is_directory(check_dir, ec)) {
    std::fprintf(stderr, "%s: error: --check '%s' is not a folder\n", who.c_str(),
                 check_dir.c_str());
    return false;
  }
  if (sameOrInside(check_dir, output) || sameOrInside(output, check_dir)) {
    std::fprintf(stderr,
                 "%s: error: --check '%s' and the output '%s' overlap: the recomputation would "
                 "overwrite the expectations; use another -o\n",
                 who.c_str(), check_dir.c_str(), output.c_str());
    return false;
  }
  return true;
}

int runCheck(const std::string& who, const std::string& check_dir, const std::string& output,
             Options options) {
  // The trajectories, and the diff images of an earlier check.
  options.skip_folders.insert(options.skip_folders.end(), {"cache", "check"});
  return run(who, check_dir, output, (fs::path(output) / "check").string(), false, options);
}

}  // namespace shakebox::app::compare
