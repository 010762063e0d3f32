#pragma once
// Runs a shell command for the CLI tests: exit code and everything it printed.
#include <sched.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace shakebox::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline CommandResult runCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

// How many CPUs this process may run on (its affinity mask), 0 if unknown.
inline int cpusAllowed() {
  cpu_set_t set;
  CPU_ZERO(&set);
  return sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 0;
}

inline std::string shakebox() {
  return SHAKEBOX_BINARY;
}
inline std::string outputDir() {
  return SHAKEBOX_TEST_OUTPUT_DIR;
}

}  // namespace shakebox::testing
