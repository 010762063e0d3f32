#include "core/run_files.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/checkpoint.h"
#include "files/error.h"
#include "files/identity.h"
#include "files/replace.h"
#include "traj/writer.h"

namespace shakebox {

namespace fs = std::filesystem;

void removeIfPresent(const std::string& path) {
  std::error_code ignored;
  fs::remove(path, ignored);
}

RunFiles::RunFiles(const RunRequest& request)
    : request_(request),
      output_(request.output_path),
      checkpoint_(checkpointPath(request.output_path)),
      trajectory_(request.output_path) {}

std::vector<std::string> RunFiles::written() const {
  const std::string partial = files::partialPath(output_);
  return {output_,
          partial,
          checkpoint_,
          checkpoint_ + ".tmp",
          output_ + ".resume.tmp",
          partial + ".resume.tmp",
          traj::sidecarPath(output_)};
}

void RunFiles::claim() {
  if (output_.empty()) throw files::Error("-o: the output path is empty");
  std::error_code ec;
  if (fs::is_directory(output_, ec))
    throw files::Error("-o " + output_ + " is a folder: give the trajectory file's name");
  const fs::path folder = fs::path(output_).parent_path();
  if (!folder.empty() && !fs::is_directory(folder, ec))
    throw files::Error("-o " + output_ + ": cannot write there: the folder " + folder.string() +
                       " does not exist");
  const Config& c = request_.config;
  const std::vector<files::RolePath> inputs{{"the config file", c.source_path},
                                            {"initial.csv", c.initial.csv},
                                            {"--from", request_.from_path}};
  const std::vector<std::string> paths = written();
  const std::vector<files::RolePath> outputs{
      {"-o", paths[0]},
      {"the partial trajectory", paths[1]},
      {"the checkpoint", paths[2]},
      {"the checkpoint's temporary file", paths[3]},
      {"the resumed trajectory's temporary file", paths[4]},
      {"the resumed partial trajectory's temporary file", paths[5]},
      {"the ParaView sidecar", paths[6]},
      {"the lock file", files::lockPath(output_)}};
  files::refuseOverlaps(inputs, outputs);
  lock_ = files::WriteLock::acquire(output_, paths);
}

void RunFiles::startFresh() {
  std::error_code ec;
  trajectory_ = fs::exists(output_, ec) ? files::partialPath(output_) : output_;
  // Left by an earlier run of this output: they would not match this one.
  removeIfPresent(checkpoint_);
  removeIfPresent(rebuilt());
  if (!replacing()) removeIfPresent(files::partialPath(output_));
}

void RunFiles::resumeInto(const std::string& trajectory_name, bool complete) {
  trajectory_ = (fs::path(output_).parent_path() / trajectory_name).string();
  std::error_code ec;
  if (trajectory_name == fs::path(output_).filename().string() ||
      (complete && !fs::exists(trajectory_, ec)))
    trajectory_ = output_;
}

std::string RunFiles::trajectoryName() const {
  return fs::path(trajectory_).filename().string();
}

void RunFiles::publish() {
  if (!replacing()) return;
  if (std::rename(trajectory_.c_str(), output_.c_str()) != 0)
    throw files::Error(output_ + ": cannot rename the finished run " + trajectory_ +
                       " onto it: " + std::strerror(errno));
  trajectory_ = output_;
}

}  // namespace shakebox
