// shakebox compare EXPECTED ACTUAL [-o DIFFDIR] [--max-rms L] [--max-channel L]
//                  [--sigmas K] [--min-consistent-fraction F] [--json]
// Regression check of figures and numbers for a researcher's CI
// (app/compare_files.h; docs/compare.md).
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/compare_files.h"

namespace shakebox::app {

namespace {

struct CompareArgs {
  std::string expected;
  std::string actual;
  std::string output;
  bool json = false;
  compare::Options options;
};

}  // namespace

void addCompareOptions(CLI::App& cmd, compare::Options& o) {
  cmd.add_option("--max-rms", o.tolerance.max_rms,
                 "Images: largest RMS difference over all channels, 8-bit levels")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 255.0));
  cmd.add_option("--max-channel", o.tolerance.max_channel,
                 "Images: largest difference of any one channel, 8-bit levels")
      ->capture_default_str()
      ->check(CLI::Range(0, 255));
  cmd.add_option("--sigmas", o.numbers.sigmas,
                 "Numbers: consistent when |a - b| <= K sqrt(sa^2 + sb^2)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--min-consistent-fraction", o.numbers.min_consistent_fraction,
                 "Profiles (flux): fraction of lines that must be consistent")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
}

void addCheckOptions(CLI::App& cmd, std::string& check_dir, compare::Options& o) {
  cmd.add_option("--check", check_dir,
                 "Then compare the results with this folder's, as 'shakebox compare' (diff "
                 "images and report.md in OUTPUT/check; exit 1 when something moved)");
  addCompareOptions(cmd, o);
}

void addCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand(
      "compare", "Compare images (PNG) or numbers (analysis files) against expectations");
  cmd->add_option("expected", args->expected, "Expected: a PNG, an analysis file or a folder")
      ->required();
  cmd->add_option("actual", args->actual, "Actual: the same kind as EXPECTED")->required();
  cmd->add_option("-o,--output", args->output,
                  "Folder for diff images and report.md (never an input or inside one)");
  cmd->add_flag("--json", args->json, "Print the report as JSON (and write report.json)");
  addCompareOptions(*cmd, args->options);
  cmd->callback([args] {
    const int code = compare::run("shakebox compare", args->expected, args->actual, args->output,
                                  args->json, args->options);
    if (code != 0) throw CommandExit{code};
  });
}

}  // namespace shakebox::app
