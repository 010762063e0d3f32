#include "core/cpu.h"

#include <sched.h>

namespace shakebox {

bool cpuHasAvx2() {
  // Asked at first use: a static initialiser may run before the CPU model
  // that __builtin_cpu_supports reads is set up.
  static const bool have = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return have;
}

std::vector<int> allowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

}  // namespace shakebox
