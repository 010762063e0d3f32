#pragma once
// The files of one run, by name and by identity (core/run.cpp): the output
// (-o), the file its frames go to while it runs (the output, or
// `<output>.partial` while an older output stays in place until the new run
// is complete), the checkpoint, the ParaView sidecar, and the inputs (config,
// initial.csv, --from). Before anything is written it refuses an output
// that is one of the inputs or another process's output, and takes the
// write lock that keeps a second writer away for the whole run.
#include <string>
#include <vector>

#include "core/run.h"
#include "files/lock.h"

namespace shakebox {

class RunFiles {
 public:
  explicit RunFiles(const RunRequest& request);

  // Refuses overlaps (files::Error) and takes the lock.
  void claim();
  // A run from the beginning writes its frames to the output where none is
  // there yet, beside it otherwise; a resumed run where its checkpoint says.
  void startFresh();
  // `complete`: the checkpoint's run reached its end, so that a trajectory
  // no longer under its name has been renamed onto the output.
  void resumeInto(const std::string& trajectory_name, bool complete);

  const std::string& output() const { return output_; }
  const std::string& checkpoint() const { return checkpoint_; }
  // Where the frames are written.
  const std::string& trajectory() const { return trajectory_; }
  std::string trajectoryName() const;
  // A resumed run's trajectory is rebuilt here, then renamed onto trajectory().
  std::string rebuilt() const { return trajectory_ + ".resume.tmp"; }
  bool replacing() const { return trajectory_ != output_; }
  // Renames the finished trajectory onto the output (when replacing).
  void publish();

 private:
  std::vector<std::string> written() const;

  const RunRequest& request_;
  std::string output_, checkpoint_, trajectory_;
  files::WriteLock lock_;
};

// For files that may or may not be there (leftovers of an earlier run).
void removeIfPresent(const std::string& path);

}  // namespace shakebox
