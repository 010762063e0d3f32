#include "traj/repair.h"

#include <cstdio>
#include <filesystem>

#include "shakebox/version.h"
#include "traj/copy.h"
#include "traj/hdf5_util.h"
#include "traj/layout.h"
#include "traj/sync_to_disk.h"
#include "traj/writer.h"

namespace shakebox::traj {

namespace {

std::string stateText(const Reader& in) {
  const FileState& s = in.fileState();
  std::string text = s.cut_short ? cutShortText(s) : std::string("complete");
  if (!s.closed_by_writer) text += ", never closed by its writer (killed?)";
  return text + "; " + std::to_string(in.frameCount()) + " complete frames of " +
         std::to_string(s.frames_recorded) + " recorded";
}

// /parameters/repaired_from: the input's name, state and build, so that a
// repaired file says what it is.
void recordOrigin(const std::string& out, const std::string& in_path, const std::string& state,
                  const std::string& in_build) {
  h5::QuietErrors quiet;
  h5::Handle file(H5Fopen(out.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  if (!file.valid()) throw Error(out + ": cannot reopen the repaired file");
  h5::Handle params(H5Gopen2(file.get(), path::kParameters, H5P_DEFAULT));
  if (!params.valid()) throw Error(out + ": no " + std::string(path::kParameters));
  h5::writeScalarString(params.get(), "repaired_from",
                        std::filesystem::path(in_path).filename().string() + " (" + state +
                            "; written by " + (in_build.empty() ? "?" : in_build) +
                            "), repaired by shakebox " + kVersion + " (" + kGitVersion + ")");
  if (H5Fclose(file.release()) < 0) throw Error(out + ": cannot close the repaired file");
  syncFile(out);
}

}  // namespace

RepairSummary repairTrajectory(const std::string& in_path, const std::string& out) {
  std::error_code error;
  if (std::filesystem::exists(out, error) && std::filesystem::equivalent(in_path, out, error))
    throw Error(out + ": is the input; repair writes another file (or --in-place)");
  const Reader in(in_path);
  RepairSummary summary;
  summary.input = in.fileState();
  summary.frames = in.frameCount();
  summary.track_samples = trackSamples(in);
  const std::string state = stateText(in);
  const std::string build = in.creator();
  {
    const WriterSetup setup = setupLike(in);
    Writer writer(out, setup);
    copyFrames(in, writer, setup, summary.frames, summary.track_samples);
    writer.close();
  }
  recordOrigin(out, in_path, state, build);
  return summary;
}

RepairSummary repairInPlace(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string temporary = path + ".repair.tmp";
  fs::path temporary_xmf(temporary);
  temporary_xmf.replace_extension(".xmf");
  RepairSummary summary;
  try {
    summary = repairTrajectory(path, temporary);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    fs::remove(temporary_xmf, ignored);
    throw;
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw Error(path + ": cannot replace it with the repaired " + temporary);
  syncFolderOf(path);
  std::error_code ignored;
  fs::remove(temporary_xmf, ignored);
  // The sidecar names the file it describes: written again for its name.
  writeXdmfSidecarOf(path);
  return summary;
}

}  // namespace shakebox::traj
