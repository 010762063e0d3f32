// shakebox analyze TRAJ.h5 -o ANALYSIS.h5 [--pair OTHER.h5] [--from-period N] [--periods M]
//                  [--csv DIR] [--cell-cm C] [--min-count N] [--only field,flux,...]
//                  [--fields [--kernel gauss|lucy] [--width-cm W]] ...
// Runs the measurements of SPEC §5 (analysis/analyze.h) and writes the
// analysis file (analysis/results_io.h). Notes and warnings go to stderr.
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/analyze.h"
#include "analysis/error.h"
#include "analysis/results_io.h"
#include "analysis/summary.h"
#include "app/commands.h"
#include "app/json.h"
#include "app/validators.h"
#include "core/config.h"
#include "files/error.h"
#include "files/identity.h"
#include "files/input.h"
#include "files/lock.h"
#include "files/replace.h"
#include "files/write_failure.h"
#include "lammps/dump.h"
#include "lammps/error.h"
#include "lammps/import.h"
#include "traj/error.h"
#include "traj/reader.h"

namespace shakebox::app {

namespace {

struct AnalyzeArgs {
  std::string input;
  std::string output;
  std::string csv_dir;
  std::string only;
  std::string kernel = "gauss";
  bool quiet = false;
  bool json = false;
  // LAMMPS dumps: the run's config, the data file (dump h5md), the group.
  std::string config_path, lammps_data, lammps_group;
  analysis::AnalysisOptions options;
};

// A LAMMPS dump, analysed through a shakebox trajectory made from it in the
// temporary folder and removed afterwards.
class ImportedDump {
 public:
  explicit ImportedDump(const AnalyzeArgs& args) {
    namespace fs = std::filesystem;
    const fs::path folder = fs::path(args.input).parent_path();
    lammps::ImportRequest request;
    request.dump_path = args.input;
    request.config_path =
        args.config_path.empty() ? (folder / "config.toml").string() : args.config_path;
    if (args.config_path.empty() && !fs::exists(request.config_path))
      throw lammps::Error(args.input +
                          " is a LAMMPS dump: give the run's shakebox config with --config (a "
                          "dump does not say how the box moved; `shakebox export lammps` writes "
                          "config.toml beside the deck)");
    try {
      request.config = loadConfig(request.config_path);
    } catch (const ConfigError& e) {
      throw lammps::Error(std::string("--config: ") + e.what());
    }
    request.data_path = args.lammps_data;
    if (request.data_path.empty() && fs::exists(folder / "data.lammps"))
      request.data_path = (folder / "data.lammps").string();
    request.group = args.lammps_group;
    std::string name = (fs::temp_directory_path() / "shakebox-lammps-XXXXXX.h5").string();
    const int fd = ::mkstemps(name.data(), 3);
    if (fd < 0) throw lammps::Error("cannot create a temporary file in " + name);
    ::close(fd);
    path_ = name;
    request.output_path = path_;
    summary_ = lammps::importLammps(request);
  }
  ~ImportedDump() {
    std::error_code ignored;
    if (!path_.empty()) std::filesystem::remove(path_, ignored);
    std::filesystem::path xmf(path_);
    xmf.replace_extension(".xmf");
    std::filesystem::remove(xmf, ignored);
  }
  ImportedDump(const ImportedDump&) = delete;
  ImportedDump& operator=(const ImportedDump&) = delete;
  const std::string& path() const { return path_; }
  const lammps::ImportSummary& summary() const { return summary_; }

 private:
  std::string path_;
  lammps::ImportSummary summary_;
};

// Messages about the temporary trajectory name the dump instead.
void renameSource(std::vector<std::string>& lines, const std::string& from, const std::string& to) {
  for (std::string& line : lines)
    for (std::size_t at = line.find(from); at != std::string::npos; at = line.find(from, at))
      line.replace(at, from.size(), to), at += to.size();
}

analysis::AnalysisResults analyzeInput(const AnalyzeArgs& args) {
  if (lammps::detectFormat(args.input) == lammps::Format::NotLammps) {
    if (!args.config_path.empty() || !args.lammps_data.empty() || !args.lammps_group.empty())
      throw analysis::Error(args.input +
                            " is not a LAMMPS dump: --config, --lammps-data and --lammps-group "
                            "are for LAMMPS dumps");
    return analysis::analyzeTrajectory(args.input, args.options);
  }
  const ImportedDump dump(args);
  analysis::AnalysisResults r = analysis::analyzeTrajectory(dump.path(), args.options);
  r.source = args.input;
  renameSource(r.notes, dump.path(), args.input);
  renameSource(r.warnings, dump.path(), args.input);
  const lammps::ImportSummary& s = dump.summary();
  r.notes.insert(
      r.notes.begin(),
      "LAMMPS " + std::string(s.format == lammps::Format::H5md ? "dump h5md" : "text dump") + ": " +
          std::to_string(s.frames) + " frames of " + std::to_string(s.particles) + " atoms, " +
          (s.frames_per_period > 0 ? std::to_string(s.frames_per_period) + " a period"
                                   : std::string("not phase-locked")));
  for (const auto& n : s.notes) r.notes.push_back(n);
  for (const auto& w : s.warnings) r.warnings.push_back(w);
  return r;
}

std::set<analysis::Measurement> parseOnly(const std::string& list) {
  std::set<analysis::Measurement> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.insert(analysis::parseMeasurement(item));
  }
  return out;
}

// Before any work: no output may be an input, or another process's output.
// The analysis file is written beside its name and renamed onto it when
// complete (an older one is replaced only then); CSV files are replaced in
// place.
files::WriteLock claimOutputs(const AnalyzeArgs& args) {
  // Read in place (HDF5, or sniffed for a LAMMPS dump): a FIFO would block.
  for (const std::string& path : {args.input, args.options.pair_path})
    if (!path.empty()) files::requireRegularFile(path, "trajectory");
  const std::vector<files::RolePath> inputs{{"the trajectory", args.input},
                                            {"--pair", args.options.pair_path},
                                            {"--config", args.config_path},
                                            {"--lammps-data", args.lammps_data}};
  files::refuseOverlaps(inputs, {{"-o", args.output},
                                 {"the partial analysis file", files::partialPath(args.output)},
                                 {"--csv", args.csv_dir}});
  return files::WriteLock::acquire(args.output, {args.output, files::partialPath(args.output)});
}

// Frames of the inputs whose checksum fails, said as warnings (and kept in
// the analysis file's warnings): the analysis reads none of them as data,
// and stops with exit 2 where it needs one.
std::vector<std::string> damagedFrames(const AnalyzeArgs& args) {
  std::vector<std::string> found;
  for (const std::string& path : {args.input, args.options.pair_path}) {
    if (path.empty() || lammps::detectFormat(path) != lammps::Format::NotLammps) continue;
    for (const traj::DamagedFrame& d : traj::Reader(path).damagedFrames())
      found.push_back(traj::damagedFrameText(path, d));
  }
  return found;
}

void execute(AnalyzeArgs& args) {
  analysis::AnalysisResults r;
  std::vector<std::string> csv;
  // Bad input (an unreadable or foreign trajectory, a bad option, an output
  // that cannot be written) exits with 2, as `shakebox run` does.
  try {
    args.options.only = parseOnly(args.only);
    args.options.fields_options.kernel = analysis::parseKernelShape(args.kernel);
    const files::WriteLock lock = claimOutputs(args);
    const std::vector<std::string> damaged = damagedFrames(args);
    r = analyzeInput(args);
    r.warnings.insert(r.warnings.end(), damaged.begin(), damaged.end());
    files::Replacement output(args.output);
    try {
      analysis::writeAnalysis(output.path(), r);
    } catch (const std::exception& e) {
      if (!files::diskFull(output.path())) throw;
      std::fprintf(stderr, "shakebox analyze: error: %s: the disk is full (%s)\n",
                   args.output.c_str(), e.what());
      std::filesystem::remove(output.path());
      exitAfterFailedWrite(2);
    }
    output.commit();
    if (!args.csv_dir.empty()) csv = analysis::writeCsv(args.csv_dir, r);
  } catch (const analysis::Error& e) {
    std::fprintf(stderr, "shakebox analyze: error: %s\n", e.what());
    throw CommandExit{2};
  } catch (const traj::Error& e) {
    std::fprintf(stderr, "shakebox analyze: error: %s\n", e.what());
    throw CommandExit{2};
  } catch (const lammps::Error& e) {
    std::fprintf(stderr, "shakebox analyze: error: %s\n", e.what());
    throw CommandExit{2};
  } catch (const files::Error& e) {
    std::fprintf(stderr, "shakebox analyze: error: %s\n", e.what());
    throw CommandExit{2};
  }
  if (args.json) {
    Json j;
    j.begin('{').field("input", args.input).field("output", args.output);
    j.field("periods", r.window.periods).field("first_period", r.window.first_period);
    j.field("frequency_hz", r.window.mean_frequency_hz);
    j.field("velocity_field", r.has_velocity_field).field("flux", r.has_flux);
    j.field("intruder", r.has_intruder).field("force_ring", r.has_force_ring);
    j.field("ramp", r.has_ramp);
    j.array("summary", analysis::describe(r)).array("csv", csv);
    j.array("notes", r.notes).array("warnings", r.warnings).end('}');
    std::printf("%s\n", j.str().c_str());
    std::fflush(stdout);
  } else if (!args.quiet) {
    std::printf("shakebox analyze: %s -> %s\n", args.input.c_str(), args.output.c_str());
    for (const auto& line : analysis::describe(r)) std::printf("  %s\n", line.c_str());
    if (!csv.empty()) std::printf("  csv: %zu files in %s\n", csv.size(), args.csv_dir.c_str());
    std::fflush(stdout);
  }
  for (const auto& n : r.notes) std::fprintf(stderr, "shakebox analyze: note: %s\n", n.c_str());
  for (const auto& w : r.warnings) {
    std::fprintf(stderr, "shakebox analyze: warning: %s\n", w.c_str());
  }
}

}  // namespace

void addAnalyzeCommand(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  analysis::AnalysisOptions& o = args->options;
  auto* cmd = app.add_subcommand(
      "analyze", "Measure velocity field, flux profile, intruder rise, force ring and ramp");
  // No CLI::ExistingFile: the reader names a missing file and exits with 2.
  cmd->add_option("trajectory", args->input,
                  "Trajectory (H5MD) written by 'shakebox run', or a LAMMPS dump (text custom, "
                  "gzip too, or dump h5md)")
      ->required();
  cmd->add_option("-o,--output", args->output, "Analysis file to write (HDF5)")->required();
  cmd->add_option("--pair", o.pair_path,
                  "Run without the intruder: force ring at the same positions, and the excess");
  cmd->add_option("--from-period", o.first_period, "Periods skipped as transient")
      ->capture_default_str()
      ->check(wholeNumber(0));
  cmd->add_option("--periods", o.periods, "Periods averaged")
      ->capture_default_str()
      ->check(wholeNumber(1));
  cmd->add_option("--strobe-offset", o.strobe_offset,
                  "Strobe phase as a frame offset within the period (< frames per period)")
      ->capture_default_str()
      ->check(wholeNumber(0));
  cmd->add_option("--csv", args->csv_dir, "Also write CSV files (header line, units) here");
  cmd->add_option("--only", args->only,
                  "Comma-separated measurements that must be made (field,flux,intruder,ring,ramp,"
                  "fields); default: every one the file allows (fields only with --fields)");
  cmd->add_flag("--include-intruder", o.include_intruder,
                "Count the intruder in the velocity field and the flux (default: grains only)");
  CLI::Option* cell = cmd->add_option("--cell-cm", o.field.cell_cm,
                                      "Cell size of the velocity field (default 2) and, when "
                                      "given, of the --fields grid (default 1)");
  cmd->add_option("--min-count", o.field.min_count, "Cells with fewer samples are masked")
      ->capture_default_str()
      ->check(wholeNumber(0));
  CLI::Option* grid_height = cmd->add_option(
      "--grid-height-cm", o.field.height_cm,
      "Top of the grids (default: the surface, for --fields the highest grain's top, rounded "
      "up to a cell)");
  cmd->add_flag("--fields", o.fields,
                "Coarse-grained continuum fields: density, velocity, temperature, stresses, "
                "fabric (docs/fields.md; contact stress needs output.contacts = true)");
  cmd->add_option("--kernel", args->kernel, "Coarse-graining kernel of --fields: gauss or lucy")
      ->capture_default_str();
  cmd->add_option("--width-cm", o.fields_options.width_cm,
                  "Kernel width of --fields (its standard deviation per axis)")
      ->capture_default_str();
  cmd->add_option("--fields-min-density", o.fields_options.min_density_fraction,
                  "--fields: velocity and temperature masked where the density is below this "
                  "fraction of the densest cell's")
      ->capture_default_str();
  cmd->add_option("--surface-cm", o.surface_cm, "Fix the surface height instead of measuring it");
  cmd->add_option("--surface-column-cm", o.surface.column_cm, "Column width for the surface height")
      ->capture_default_str();
  cmd->add_option("--lines", o.flux.lines, "Height lines of the flux profile")
      ->capture_default_str()
      ->check(wholeNumber(1));
  cmd->add_option("--band-cm", o.flux.centre_half_width_cm,
                  "Half width of the central band (default W/4)");
  cmd->add_option("--blocks", o.flux.blocks, "Blocks for standard errors")
      ->capture_default_str()
      ->check(wholeNumber(1));
  cmd->add_option("--rise-threshold-cm", o.intruder.threshold_cm,
                  "Rise that ends the waiting time (default: two mean grain diameters)");
  cmd->add_option("--top-fraction", o.intruder.top_fraction,
                  "Fraction of the rise at which the top phase starts")
      ->capture_default_str();
  cmd->add_option("--ring-inner-cm", o.ring.inner_cm, "Inner radius of the force ring")
      ->capture_default_str();
  cmd->add_option("--ring-outer-cm", o.ring.outer_cm, "Outer radius of the force ring")
      ->capture_default_str();
  cmd->add_option("--ramp-plane-cm", o.ramp.plane_cm,
                  "Height of the ramp's flux plane (default: --ramp-plane-fraction x surface)");
  cmd->add_option("--ramp-plane-fraction", o.ramp_plane_fraction,
                  "Ramp plane as a fraction of the surface height over the whole run")
      ->capture_default_str();
  cmd->add_option("--ramp-window", o.ramp.running_mean_periods,
                  "Running mean over M periods for the ramp transition")
      ->capture_default_str()
      ->check(wholeNumber(1));
  cmd->add_option("--ramp-sigmas", o.ramp.threshold_sigmas,
                  "Threshold k: mean + k sigma / sqrt(M) of the low-f reference")
      ->capture_default_str();
  cmd->add_option("--ramp-reference", o.ramp.reference_fraction,
                  "Lowest-f fraction of a branch that sets the fluctuation level")
      ->capture_default_str();
  cmd->add_option("--config", args->config_path,
                  "LAMMPS dumps: the run's shakebox config (default: config.toml beside the dump, "
                  "as 'shakebox export lammps' writes it)");
  cmd->add_option("--lammps-data", args->lammps_data,
                  "dump h5md: the data file with radii and masses (default: data.lammps beside "
                  "the dump)");
  cmd->add_option("--lammps-group", args->lammps_group,
                  "dump h5md: the particles group (default: the only one)");
  cmd->add_flag("-q,--quiet", args->quiet, "Print notes and warnings only");
  cmd->add_flag("--json", args->json,
                "The summary as one JSON object on stdout (notes and warnings in it too)");
  cmd->callback([args, cell, grid_height] {
    args->options.ring.blocks = args->options.flux.blocks;
    // The grid options apply to the fields' grid too where given.
    if (cell->count() > 0) args->options.fields_options.cell_cm = args->options.field.cell_cm;
    if (grid_height->count() > 0)
      args->options.fields_options.height_cm = args->options.field.height_cm;
    execute(*args);
  });
}

}  // namespace shakebox::app
