#pragma once
// What the CPU running us can do, for the few loops that have a faster
// variant with the very same arithmetic, and where it lets us run.
#include <vector>

namespace shakebox {

// True where the AVX2 instructions are there (asked once, at first use).
bool cpuHasAvx2();

// The CPUs this process may run on (its affinity mask), as the kernel
// numbers them; empty where the kernel does not say.
std::vector<int> allowedCpus();

}  // namespace shakebox
