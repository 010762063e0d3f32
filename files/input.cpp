#include "files/input.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "files/error.h"

namespace shakebox::files {

namespace {

constexpr std::size_t kChunkBytes = 1 << 16;
// How long one wait on a pipe may last before the stop flag is looked at.
constexpr int kPollMs = 100;

const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

bool stopRequested(const InputOptions& o) {
  return o.stop != nullptr && o.stop->load(std::memory_order_relaxed);
}

}  // namespace

std::string bytesText(std::uint64_t bytes) {
  static const char* kUnits[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 4) {
    value /= 1024.0;
    ++unit;
  }
  char text[64];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.3g %s", value, kUnits[unit]);
  return text;
}

void checkReadable(const std::string& path, const std::string& role, bool allow_special) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw Error(path + ": cannot open the " + role + ": " + std::strerror(errno));
  if (S_ISREG(st.st_mode)) return;
  const bool special = S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode);
  if (special && allow_special) return;
  std::string message = path + ": is " + kindOf(st.st_mode) + ", not a " + role;
  if (special)
    message +=
        " file (it may never end, or never start; copy it into a file, or give "
        "--read-pipes to read it as it comes)";
  throw Error(message);
}

void requireRegularFile(const std::string& path, const std::string& role) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return;
  std::string message = path + ": is " + kindOf(st.st_mode) + ", not a " + role + " file";
  if (!S_ISDIR(st.st_mode))
    message += " (it is read in place, which a pipe or device cannot be: copy it into a file)";
  throw Error(message);
}

InputFile::InputFile(const std::string& path, const std::string& role, std::uint64_t max_bytes,
                     const InputOptions& options)
    : path_(path), role_(role), max_bytes_(max_bytes), options_(options) {
  checkReadable(path, role, options.allow_special);
  // Non-blocking, so that opening a FIFO no writer has opened yet returns.
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd_ < 0) throw Error(path + ": cannot open the " + role + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int error = errno;
    ::close(fd_);
    throw Error(path + ": cannot read the " + role + ": " + std::strerror(error));
  }
  special_ = !S_ISREG(st.st_mode);
  if (!special_ && static_cast<std::uint64_t>(st.st_size) > max_bytes_) {
    ::close(fd_);
    fd_ = -1;
    throw Error(path + ": the " + role + " is " +
                bytesText(static_cast<std::uint64_t>(st.st_size)) + "; a " + role +
                " may be at most " + bytesText(max_bytes_));
  }
  buffer_.resize(kChunkBytes);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

void InputFile::tooLarge() const {
  throw Error(path_ + ": the " + role_ + " goes on past " + bytesText(max_bytes_) + "; a " + role_ +
              " may be at most " + bytesText(max_bytes_));
}

bool InputFile::fill() {
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == buffer_.size()) buffer_.resize(2 * buffer_.size());
  for (;;) {
    if (stopRequested(options_)) throw Interrupted("interrupted while reading " + path_);
    if (special_) {
      struct pollfd p {
        fd_, POLLIN, 0
      };
      const int ready = ::poll(&p, 1, kPollMs);
      if (ready == 0 || (ready < 0 && errno == EINTR)) continue;
    }
    const ssize_t n = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    if (n > 0) {
      end_ += static_cast<std::size_t>(n);
      read_bytes_ += static_cast<std::uint64_t>(n);
      if (read_bytes_ > max_bytes_) tooLarge();
      return true;
    }
    if (n == 0) return false;
    if (errno == EINTR || errno == EAGAIN) continue;
    throw Error(path_ + ": cannot read the " + role_ + ": " + std::strerror(errno));
  }
}

bool InputFile::getline(std::string& line, std::size_t max_line_bytes) {
  std::size_t scanned = begin_;
  for (;;) {
    const void* found = std::memchr(buffer_.data() + scanned, '\n', end_ - scanned);
    if (found != nullptr) {
      const auto at = static_cast<std::size_t>(static_cast<const char*>(found) - buffer_.data());
      if (at - begin_ > max_line_bytes) break;
      line.assign(buffer_.data() + begin_, at - begin_);
      begin_ = at + 1;
      return true;
    }
    if (end_ - begin_ > max_line_bytes) break;
    const std::size_t kept = end_ - begin_;
    if (!fill()) {
      if (begin_ == end_) return false;
      line.assign(buffer_.data() + begin_, end_ - begin_);
      begin_ = end_;
      return true;
    }
    scanned = begin_ + kept;
  }
  throw Error(path_ + ": a line of the " + role_ + " is longer than " + bytesText(max_line_bytes) +
              " (is it a " + role_ + "?)");
}

std::string InputFile::readAll() {
  while (fill()) {
  }
  std::string text(buffer_.data() + begin_, end_ - begin_);
  begin_ = end_;
  return text;
}

}  // namespace shakebox::files
