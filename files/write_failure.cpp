#include "files/write_failure.h"

#include <sys/statvfs.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace shakebox::files {

bool diskFull(const std::string& path) {
  const std::string folder = std::filesystem::path(path).parent_path().string();
  struct statvfs fs {};
  return ::statvfs(folder.empty() ? "." : folder.c_str(), &fs) == 0 && fs.f_bavail == 0;
}

std::string failedWrite(const std::string& path, const std::string& what) {
  const int error = errno;
  if (error == ENOSPC || error == EDQUOT || diskFull(path))
    return path + ": " + what + ": the disk is full (" + std::strerror(ENOSPC) + ")";
  return path + ": " + what + (error != 0 ? std::string(" (") + std::strerror(error) + ")" : "");
}

}  // namespace shakebox::files
