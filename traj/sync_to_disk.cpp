#include "traj/sync_to_disk.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>

#include "files/write_failure.h"

#include "traj/error.h"

namespace shakebox::traj {

void syncFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw Error(path + ": cannot reopen to sync it");
  const int status = ::fsync(fd);
  ::close(fd);
  if (status != 0) throw Error(path + ": cannot sync to disk");
}

void syncDescriptor(int fd, const std::string& path) {
  if (::fsync(fd) != 0) throw Error(path + ": cannot sync to disk");
}

void syncFolderOf(const std::string& path) {
  const std::string folder = std::filesystem::path(path).parent_path().string();
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

void throwFailedWrite(const std::string& path, const std::string& what) {
  throw WriteError(files::failedWrite(path, what));
}

}  // namespace shakebox::traj
