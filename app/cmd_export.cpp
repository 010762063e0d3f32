// shakebox export lammps CONFIG.toml -o DIR [--set section.key=value]... [--from TRAJ]
//                        [--quiet] [--json]
// Writes the same model as a LAMMPS deck (lammps/export.h, docs/interop.md).
// Bad input (a config LAMMPS cannot express, a folder that cannot be
// written) exits 2 before anything is written.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/json.h"
#include "core/config.h"
#include "lammps/error.h"
#include "lammps/export.h"
#include "traj/error.h"

namespace shakebox::app {

namespace {

struct ExportArgs {
  std::string config_path;
  std::string out_dir;
  std::vector<std::string> overrides;
  std::string from_path;
  bool quiet = false;
  bool json = false;
};

// The deck's files must not replace an input (re-exporting from an
// exported folder's own config.toml, say).
void refuseOverwritingInputs(const ExportArgs& args) {
  namespace fs = std::filesystem;
  for (const char* name : {"in.lammps", "data.lammps", "strobe_steps.txt", "config.toml"}) {
    const fs::path out = fs::path(args.out_dir) / name;
    for (const std::string& input : {args.config_path, args.from_path}) {
      std::error_code error;
      if (!input.empty() && fs::exists(out, error) && fs::equivalent(out, input, error))
        throw lammps::Error(out.string() + " would overwrite the input " + input +
                            ": export into another folder (-o)");
    }
  }
}

void execute(const ExportArgs& args) {
  lammps::ExportRequest request;
  lammps::ExportSummary s;
  try {
    request.config = loadConfig(args.config_path, args.overrides);
    request.config_path = args.config_path;
    request.from_path = args.from_path;
    request.out_dir = args.out_dir;
    refuseOverwritingInputs(args);
    s = lammps::exportLammps(request);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "shakebox export lammps: error: %s\n", e.what());
    throw CommandExit{2};
  } catch (const lammps::Error& e) {
    std::fprintf(stderr, "shakebox export lammps: error: %s\n", e.what());
    throw CommandExit{2};
  } catch (const traj::Error& e) {
    std::fprintf(stderr, "shakebox export lammps: error: %s\n", e.what());
    throw CommandExit{2};
  }
  if (args.json) {
    Json j;
    j.begin('{').field("folder", args.out_dir).array("files", s.files);
    j.field("particles", s.particles).field("grains", s.grains).field("walls", s.walls);
    j.field("intruder", s.intruder).field("settles", s.settles);
    j.field("shake_steps", static_cast<long long>(s.shake_steps)).field("strobes", s.strobes);
    j.array("notes", s.notes).end('}');
    std::printf("%s\n", j.str().c_str());
  } else if (!args.quiet) {
    std::printf(
        "shakebox export lammps: %s -> %s/{in.lammps,data.lammps,strobe_steps.txt,config.toml}\n"
        "  %zu particles (%zu grains, %s, %zu wall); %s; %lld shaking steps, %zu strobe "
        "frames to strobe.dump\n"
        "  run it: cd %s && lmp -in in.lammps; then: shakebox analyze %s/strobe.dump -o "
        "analysis.h5\n",
        args.config_path.c_str(), args.out_dir.c_str(), s.particles, s.grains,
        s.intruder ? "1 intruder" : "no intruder", s.walls,
        s.settles ? "settles first" : "no settling", static_cast<long long>(s.shake_steps),
        s.strobes, args.out_dir.c_str(), args.out_dir.c_str());
  }
  std::fflush(stdout);
  for (const auto& n : s.notes)
    std::fprintf(stderr, "shakebox export lammps: note: %s\n", n.c_str());
}

}  // namespace

void addExportCommand(CLI::App& app) {
  auto* group = app.add_subcommand("export", "Write a run for another code (LAMMPS)");
  group->require_subcommand(1);
  auto args = std::make_shared<ExportArgs>();
  auto* cmd = group->add_subcommand(
      "lammps", "The config as a LAMMPS deck: DIR/in.lammps, data.lammps, strobe_steps.txt");
  cmd->add_option("config", args->config_path, "Config (TOML); see docs/config.md")->required();
  cmd->add_option("-o,--output", args->out_dir, "Folder of the deck (created when absent)")
      ->required();
  cmd->add_option("--set", args->overrides, "Override a key: section.key=value (repeatable)");
  cmd->add_option("--from", args->from_path,
                  "Start from the last frame of this trajectory (a settled packing): no settling");
  cmd->add_flag("-q,--quiet", args->quiet, "Print notes and errors only");
  cmd->add_flag("--json", args->json, "The summary as one JSON object on stdout");
  cmd->callback([args] { execute(*args); });
}

}  // namespace shakebox::app
