#include "files/replace.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "files/error.h"

namespace shakebox::files {

std::string partialPath(const std::string& final_path) {
  return final_path + ".partial";
}

Replacement::Replacement(std::string final_path)
    : final_(std::move(final_path)), partial_(partialPath(final_)) {}

Replacement::~Replacement() {
  if (committed_) return;
  std::error_code ignored;
  std::filesystem::remove(partial_, ignored);
}

void Replacement::commit() {
  const int fd = ::open(partial_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    throw Error(final_ + ": cannot sync " + partial_ + " to disk: " + std::strerror(error));
  }
  ::close(fd);
  if (std::rename(partial_.c_str(), final_.c_str()) != 0)
    throw Error(final_ + ": cannot rename " + partial_ + " onto it: " + std::strerror(errno));
  committed_ = true;
  const std::filesystem::path folder = std::filesystem::path(final_).parent_path();
  const int dir = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace shakebox::files
