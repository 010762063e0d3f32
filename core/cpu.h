#pragma once
// What the CPU running us can do, for the few loops that have a faster
// variant with the very same arithmetic.

namespace shakebox {

// True where the AVX2 instructions are there (asked once, at first use).
bool cpuHasAvx2();

}  // namespace shakebox
