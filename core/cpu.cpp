#include "core/cpu.h"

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

}  // namespace shakebox
