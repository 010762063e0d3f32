#pragma once
// An advisory lock (fcntl) held while a command writes a file: a second
// shakebox process that would write the same file, or one derived from it
// (a run's checkpoint, its partial trajectory, a sidecar), is refused and
// told the holder's pid. The lock is the file `<target>.lock` beside the
// target; it holds the writer's pid and every path it may write, and is
// removed when the lock is released. One left behind by a killed process
// holds no lock and is taken over.
#include <string>
#include <vector>

namespace shakebox::files {

class WriteLock {
 public:
  WriteLock() = default;
  // Takes the lock of `target` for the files in `written` (target among
  // them). Throws Error naming the holder's pid when another process holds
  // it or writes one of `written`; Error when the lock file cannot be made.
  static WriteLock acquire(const std::string& target, std::vector<std::string> written);
  ~WriteLock();
  WriteLock(WriteLock&& other) noexcept;
  WriteLock& operator=(WriteLock&& other) noexcept;
  WriteLock(const WriteLock&) = delete;
  WriteLock& operator=(const WriteLock&) = delete;

  bool held() const { return fd_ >= 0; }
  // Releases the lock and removes its file.
  void release();

 private:
  int fd_ = -1;
  std::string path_;
};

std::string lockPath(const std::string& target);

// The pid of the shakebox process writing `path` (as its target or one of
// the files it named), or 0 when none is.
long writerOf(const std::string& path);

// Throws Error when another shakebox process is writing `path`.
void refuseIfBeingWritten(const std::string& path, const std::string& role);

}  // namespace shakebox::files
