#pragma once
// What the host gives a benchmark, measured where it runs: one core's memory
// bandwidth, and how long two cores take to hand a cache line to each other.
// The steps in flight on two threads hand every grain's data from one core
// to the other once per sweep, so the second bounds what two threads gain
// where one thread's state no longer fits in the caches.
#include <vector>

namespace shakebox::app {

// The CPUs this process may run on, as the kernel numbers them.
std::vector<int> allowedCpus();
// One core's memory bandwidth now, GB/s (triad, best of three passes).
double triadGBps();
// The round trip of one cache line between a thread on cpu_a and one on
// cpu_b (each writes, the other waits to see it), ns, median of five runs;
// NaN where the threads cannot be put on those CPUs.
double coreRoundTripNs(int cpu_a, int cpu_b);

}  // namespace shakebox::app
