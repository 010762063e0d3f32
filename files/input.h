#pragma once
// Reading an input file so that nothing can hang or exhaust memory: only
// regular files unless asked (a FIFO or a device may never end, or never
// start), a size limit stated in the message, and the stop flag (SIGINT,
// SIGTERM) checked as it is read, so that a large file or a pipe is left
// within a fraction of a second.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace shakebox::files {

struct InputOptions {
  // Checked while reading; when it turns true, reading throws Interrupted.
  const std::atomic<bool>* stop = nullptr;
  // Also read FIFOs (named pipes, process substitution) and character
  // devices, waiting on them with the stop flag checked.
  bool allow_special = false;
};

// Throws Error naming `role` and `path` when the path is a directory, or is
// neither a regular file nor (with allow_special) a FIFO or character device.
void checkReadable(const std::string& path, const std::string& role, bool allow_special = false);

// For inputs a library reads in place (HDF5): throws Error naming `role`
// when the path exists and is not a regular file (a directory, a FIFO, a
// device). A missing path is left to the reader to report.
void requireRegularFile(const std::string& path, const std::string& role);

class InputFile {
 public:
  // Opens `path` (`role` names it in messages: "config file"). Throws Error
  // when it cannot be opened, is not a regular file (see InputOptions), or
  // is a regular file larger than `max_bytes`.
  InputFile(const std::string& path, const std::string& role, std::uint64_t max_bytes,
            const InputOptions& options);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // The next line, without its '\n'; false at the end. Throws Error when a
  // line exceeds `max_line_bytes` or the file exceeds `max_bytes`, or on a
  // read error; Interrupted when the stop flag turns true.
  bool getline(std::string& line, std::size_t max_line_bytes);
  // Everything left. Throws as getline.
  std::string readAll();

 private:
  bool fill();  // false at the end of the file
  [[noreturn]] void tooLarge() const;

  std::string path_, role_;
  std::uint64_t max_bytes_ = 0;
  InputOptions options_;
  int fd_ = -1;
  bool special_ = false;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;
  std::uint64_t read_bytes_ = 0;
};

// "16 MiB", "2 GiB": a byte count for messages.
std::string bytesText(std::uint64_t bytes);

}  // namespace shakebox::files
