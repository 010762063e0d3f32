// shakebox repair FILE (-o OUT | --in-place) [--json]
// A trajectory killed or cut short becomes a plain, closed H5MD file with
// every complete frame (traj/repair.h). Never overwrites its input unless
// --in-place asks it to.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/json.h"
#include "files/error.h"
#include "files/identity.h"
#include "files/lock.h"
#include "traj/error.h"
#include "traj/repair.h"
#include "traj/writer.h"

namespace shakebox::app {

namespace {

struct RepairArgs {
  std::string input, output;
  bool in_place = false;
  bool json = false;
};

[[noreturn]] void badInput(const std::string& what) {
  std::fprintf(stderr, "shakebox repair: error: %s\n", what.c_str());
  throw CommandExit{2};
}

void execute(const RepairArgs& args) {
  if (args.output.empty() && !args.in_place)
    badInput(args.input + ": give -o OUT for the repaired file, or --in-place to replace it");
  if (!args.output.empty() && args.in_place) badInput("-o and --in-place exclude each other");
  std::error_code error;
  if (!args.output.empty() && std::filesystem::exists(args.output, error) &&
      std::filesystem::equivalent(args.input, args.output, error))
    badInput(args.output + " is the input: repair never overwrites it unless --in-place says so");
  const std::string& written = args.in_place ? args.input : args.output;
  files::WriteLock lock;
  try {
    // A trajectory a run still writes is not cut short: it is growing.
    files::refuseIfBeingWritten(args.input, "the trajectory");
    if (!args.in_place)
      files::refuseOverlaps(
          {{"the trajectory", args.input}},
          {{"-o", written}, {"the ParaView sidecar", traj::sidecarPath(written)}});
    lock = files::WriteLock::acquire(written, {written});
  } catch (const files::Error& e) {
    badInput(e.what());
  }
  traj::RepairSummary s;
  try {
    s = args.in_place ? traj::repairInPlace(args.input)
                      : traj::repairTrajectory(args.input, args.output);
  } catch (const traj::Error& e) {
    badInput(e.what());
  }
  const std::string state = s.input.cut_short          ? traj::cutShortText(s.input)
                            : s.input.closed_by_writer ? std::string("closed by its writer")
                                                       : std::string("never closed (killed?)");
  if (args.json) {
    Json j;
    j.begin('{').field("input", args.input).field("output", written);
    j.field("closed_by_writer", s.input.closed_by_writer).field("cut_short", s.input.cut_short);
    j.field("frames", s.frames).field("frames_recorded", s.input.frames_recorded);
    j.field("track_samples", s.track_samples).end('}');
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "shakebox repair: %s (%s) -> %s: %zu complete frames of %zu recorded, %zu track "
        "samples\n",
        args.input.c_str(), state.c_str(), written.c_str(), s.frames, s.input.frames_recorded,
        s.track_samples);
  }
  std::fflush(stdout);
}

}  // namespace

void addRepairCommand(CLI::App& app) {
  auto args = std::make_shared<RepairArgs>();
  auto* cmd = app.add_subcommand(
      "repair",
      "Make a killed or cut-short trajectory a plain, closed file of its complete frames");
  cmd->add_option("trajectory", args->input,
                  "Trajectory (H5MD) to repair; never written unless "
                  "--in-place")
      ->required();
  cmd->add_option("-o,--output", args->output, "The repaired trajectory to write");
  cmd->add_flag("--in-place", args->in_place,
                "Replace the trajectory by its repaired copy (written aside, then renamed)");
  cmd->add_flag("--json", args->json, "The summary as one JSON object on stdout");
  cmd->callback([args] { execute(*args); });
}

}  // namespace shakebox::app
