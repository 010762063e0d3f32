#include "files/lock.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "files/error.h"
#include "files/identity.h"

namespace shakebox::files {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSuffix = ".lock";

// What a held lock file says: its writer's pid and the paths it writes.
struct Holder {
  long pid = 0;
  std::vector<std::string> paths;
};

Holder readHolder(int fd) {
  Holder h;
  std::string text;
  char buffer[4096];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, at);
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    at += n;
    if (text.size() > (1u << 20)) break;
  }
  std::istringstream in(text);
  std::string line;
  if (std::getline(in, line)) h.pid = std::strtol(line.c_str(), nullptr, 10);
  while (std::getline(in, line))
    if (!line.empty()) h.paths.push_back(line);
  return h;
}

// Open-file-description locks (fcntl F_OFD_*): held per open file, so two
// threads of one process (figures' jobs) exclude each other as two
// processes do; closing another descriptor of the file does not drop them;
// and F_OFD_GETLK tests for a holder without taking the lock. They do not
// meet the flock() locks HDF5 takes on the files themselves.
struct flock wholeFile(short type) {
  struct flock range {};
  range.l_type = type;
  range.l_whence = SEEK_SET;
  range.l_start = 0;
  range.l_len = 0;
  return range;
}

bool lockedElsewhere(int fd) {
  struct flock probe = wholeFile(F_RDLCK);
  return ::fcntl(fd, F_OFD_GETLK, &probe) == 0 && probe.l_type != F_UNLCK;
}

// The holder of the lock file at `path` when a process holds it; pid 0 when
// no process does (no file, or one a killed process left).
Holder heldBy(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return {};
  struct stat st {};
  Holder h;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && lockedElsewhere(fd)) {
    h = readHolder(fd);
    if (h.pid == 0) h.pid = -1;  // held, but not yet written: pid unknown
  }
  ::close(fd);
  return h;
}

std::string pidText(long pid) {
  return pid > 0 ? "pid " + std::to_string(pid) : std::string("a process that is starting");
}

}  // namespace

std::string lockPath(const std::string& target) {
  return target + kSuffix;
}

long writerOf(const std::string& path) {
  const fs::path folder =
      fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= std::strlen(kSuffix) ||
        name.compare(name.size() - std::strlen(kSuffix), std::string::npos, kSuffix) != 0)
      continue;
    const Holder h = heldBy(entry.path().string());
    if (h.pid == 0) continue;
    for (const std::string& written : h.paths)
      if (samePlace(written, path)) return h.pid;
  }
  return 0;
}

void refuseIfBeingWritten(const std::string& path, const std::string& role) {
  if (const long pid = writerOf(path); pid != 0)
    throw Error(role + " " + path + " is being written by another shakebox process (" +
                pidText(pid) + "); wait for it to finish or stop it, or choose another output");
}

WriteLock WriteLock::acquire(const std::string& target, std::vector<std::string> written) {
  for (const std::string& p : written) refuseIfBeingWritten(p, p == target ? "-o" : "the file");
  WriteLock lock;
  lock.path_ = lockPath(target);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock.path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw Error(target + ": cannot create its lock file " + lock.path_ + ": " +
                  std::strerror(errno));
    struct flock exclusive = wholeFile(F_WRLCK);
    if (::fcntl(fd, F_OFD_SETLK, &exclusive) != 0) {
      const Holder h = readHolder(fd);
      ::close(fd);
      throw Error("-o " + target + " is being written by another shakebox process (" +
                  pidText(h.pid) + ", lock " + lock.path_ +
                  "); wait for it to finish or stop it, or choose another output");
    }
    // A holder that released the lock removes the file: ours must still be
    // the one under the name.
    struct stat mine {
    }, named{};
    if (::fstat(fd, &mine) != 0 || ::stat(lock.path_.c_str(), &named) != 0 ||
        mine.st_ino != named.st_ino || mine.st_dev != named.st_dev) {
      ::close(fd);
      continue;
    }
    std::string text = std::to_string(static_cast<long>(::getpid())) + "\n";
    std::error_code ec;
    for (const std::string& p : written) text += fs::absolute(p, ec).string() + "\n";
    if (::ftruncate(fd, 0) != 0 ||
        ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
      const int error = errno;
      ::unlink(lock.path_.c_str());
      ::close(fd);
      throw Error(target + ": cannot write its lock file " + lock.path_ + ": " +
                  std::strerror(error));
    }
    lock.fd_ = fd;
    return lock;
  }
  throw Error(target + ": its lock file " + lock.path_ + " keeps being replaced");
}

WriteLock::~WriteLock() {
  release();
}

WriteLock::WriteLock(WriteLock&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

WriteLock& WriteLock::operator=(WriteLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

void WriteLock::release() {
  if (fd_ < 0) return;
  // Removed while still held, so that no other process takes a lock on a
  // file that is about to vanish.
  ::unlink(path_.c_str());
  ::close(fd_);
  fd_ = -1;
}

}  // namespace shakebox::files
