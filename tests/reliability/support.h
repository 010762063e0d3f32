#pragma once
// What the reliability suite shares: a folder per test, the executable run
// with its exit code and output, processes spawned and signalled, a record
// of every input's bytes (to show none changed), and an h5diff-like
// comparison of two trajectories' /particles and /observables.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "tests/common/command.h"
#include "tests/common/test_output.h"

extern char** environ;

namespace shakebox::reliability {

namespace fs = std::filesystem;
using testing::CommandResult;

// A fresh folder for the running test under the build's test-output folder.
inline std::string testDir() {
  const std::string marker = testing::perTestOutputPath("reliability", ".keep");
  const std::string dir = fs::path(marker).parent_path().string();
  for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
  return dir;
}

inline std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// One argument for sh -c.
inline std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline CommandResult shakebox(const std::string& args) {
  return testing::runCommand(testing::shakebox() + " " + args);
}

// Every byte of the given files, to show afterwards that none changed.
class Unchanged {
 public:
  Unchanged(std::initializer_list<std::string> paths) {
    for (const std::string& p : paths) bytes_[p] = readAll(p);
  }
  void expect(const std::string& what) const {
    for (const auto& [path, bytes] : bytes_) {
      EXPECT_TRUE(fs::exists(path)) << what << ": " << path << " is gone";
      EXPECT_TRUE(readAll(path) == bytes) << what << ": " << path << " changed";
    }
  }

 private:
  std::map<std::string, std::string> bytes_;
};

// Exit code 2, every `mentions` in the output, no crash.
inline void expectRefused(const CommandResult& r, std::initializer_list<std::string> mentions,
                          const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << what << "\n" << r.output;
  for (const std::string& m : mentions)
    EXPECT_NE(r.output.find(m), std::string::npos)
        << what << ": the message does not name '" << m << "':\n"
        << r.output;
  for (const char* crash : {"terminate called", "Segmentation", "AddressSanitizer", "HDF5-DIAG"})
    EXPECT_EQ(r.output.find(crash), std::string::npos) << what << "\n" << r.output;
}

// A child process running the executable, its output in a file.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& log) {
    std::vector<std::string> all{testing::shakebox()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, all[0].c_str(), &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    log_ = log;
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  pid_t pid() const { return pid_; }
  // Waits for the end; the raw status.
  int wait() {
    if (!waited_ && pid_ > 0) ::waitpid(pid_, &status_, 0);
    waited_ = true;
    return status_;
  }
  // Waits at most `seconds`; false when it is still running.
  bool waitFor(double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      if (::waitpid(pid_, &status_, WNOHANG) == pid_) {
        waited_ = true;
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  bool exited(int code) const {
    return waited_ && WIFEXITED(status_) && WEXITSTATUS(status_) == code;
  }
  bool killed() const { return waited_ && WIFSIGNALED(status_); }
  std::string output() const { return readAll(log_); }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool waited_ = false;
  std::string log_;
};

// Waits until `ready` holds, at most `seconds`.
template <typename F>
bool waitUntil(F&& ready, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return ready();
}

// h5diff of /particles and /observables: "" when every dataset under them is
// in both files with the same shape, type and bytes; else the first
// difference.
std::string compareTrajectories(const std::string& a, const std::string& b);

// A small box that settles and shakes in about a second.
inline const char* kSmallBox =
    "[box]\nwidth_cm = 16.0\nfrequency_hz = 3.0\n"
    "[grains]\ncount = 60\n"
    "[intruder]\nradius_cm = 2.0\n"
    "[run]\nsettle_s = 0.5\nduration_s = 2.0\nseed = 7\n"
    "[output]\nframes_per_period = 4\nforces = true\ncheckpoint_interval_s = 0.02\n";

}  // namespace shakebox::reliability
