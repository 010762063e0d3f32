#pragma once
// `shakebox compare` and the --check of `figures`: pairs the files of two
// results (two files, or two folders matched by relative path), compares
// each pair (images: render/image_compare.h; numbers: analysis/consistency.h,
// of analysis files and of study summaries, analysis/summary_table.h)
// and writes the diff images and the report. Every input is read and checked
// before anything is written.
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/consistency.h"
#include "render/image_compare.h"

namespace shakebox::app::compare {

// Bad input (a missing or unreadable path, a file of no known kind, mixed
// kinds, an output folder that is or holds an input): exit 2.
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Options {
  render::Tolerance tolerance = render::kDefaultTolerance;
  analysis::ConsistencyOptions numbers;
  // Folders (relative to either root) a folder comparison does not enter.
  std::vector<std::string> skip_folders;
};

enum class Kind { Image, Analysis, StudySummary };
const char* kindName(Kind k);  // "an image", "an analysis file", "a study summary"

struct Pair {
  std::string name;  // relative path in a folder comparison, else the expected file's name
  std::string expected_path, actual_path;
  Kind kind = Kind::Image;
};

struct Inputs {
  std::string expected_root, actual_root;
  bool folders = false;
  std::vector<Pair> pairs;
  std::vector<std::string> expected_only, actual_only;  // relative paths, of a known kind
  std::size_t skipped = 0;  // files in the folders of no kind compared here
};

// Pairs the inputs; throws BadInput for a missing path, a file against a
// folder, two files of different or unknown kinds, or an unreadable folder.
Inputs collectInputs(const std::string& expected, const std::string& actual,
                     const Options& options);

// `inner` is the path `outer` or lies below it (both resolved as far as they exist).
bool sameOrInside(const std::string& inner, const std::string& outer);

// Throws BadInput when `output_dir` is an input, holds one, or lies inside an
// input folder (diff images must never land on or among the inputs; a folder
// of options.skip_folders is not compared and may hold it), or exists and is
// not a folder.
void checkOutputFolder(const std::string& output_dir, const Inputs& inputs, const Options& options);

struct ImageResult {
  std::string name;
  int expected_width = 0, expected_height = 0, actual_width = 0, actual_height = 0;
  render::ImageDifference difference;  // diff image kept only when the pair fails
  bool passed = false;
  std::string diff_file;  // written diff image (relative to the output folder), if any
};

struct NumbersResult {
  std::string name;
  analysis::NumbersComparison comparison;
};

struct Outcome {
  Inputs inputs;
  Options options;
  std::vector<ImageResult> images;
  std::vector<NumbersResult> numbers;
  bool passed() const;
  std::size_t failures() const;  // failing pairs and one-sided files
};

// Reads and compares every pair; throws BadInput naming a file that cannot be
// read as its kind. Writes nothing.
Outcome comparePairs(const Inputs& inputs, const Options& options);

// Writes <output_dir>/<name>.diff.png for each failing image pair of equal
// size (recording the file names in `outcome`), then report.md (and
// report.json with `json`).
void writeOutputs(Outcome& outcome, const std::string& output_dir, bool json);

std::string markdownReport(const Outcome& outcome);
std::string jsonReport(const Outcome& outcome);

// The whole command: collect, check the output folder, compare, write (when
// `output_dir` is not empty), print the report (Markdown, or JSON with `json`)
// to stdout. Returns the exit code: 0 all within tolerance, 1 any not, 2 bad
// input (message on stderr, prefixed with `who`).
int run(const std::string& who, const std::string& expected, const std::string& actual,
        const std::string& output_dir, bool json, const Options& options);

// --check DIR of a command that recomputes into `output` (figures, study):
// before recomputing, DIR must be an existing folder that neither is, holds
// nor lies in `output`; false (the message on stderr, prefixed with `who`)
// when not.
bool checkFolderUsable(const std::string& who, const std::string& check_dir,
                       const std::string& output);

// After recomputing: compares `check_dir` (expected) with `output` (actual),
// skipping their cache/ and check/ folders, diff images and report.md into
// `output`/check. Returns the exit code, as run().
int runCheck(const std::string& who, const std::string& check_dir, const std::string& output,
             Options options);

}  // namespace shakebox::app::compare
