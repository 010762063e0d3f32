#include "app/host_probe.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace shakebox::app {

std::vector<int> allowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

// Counting the three streams (not the write-allocate read of c), over
// arrays far larger than any cache. On a shared machine it varies from
// minute to minute; the large sizes followed it on the Xeon VM (10^6 grains
// 1.41-1.66e7 while it read 5.9-11.5 GB/s), not on the Zen 5 one
// (3.46-3.66e7 while it read 20-34 GB/s, 2026-12-14).
double triadGBps() {
  // 64 MiB per array: the same rate as 256 MiB on the Zen 5 VM (27.3–27.6
  // against 27.4–32.1 GB/s) in a quarter of the time (0.7 against 2.6–3.2 s,
  // most of it the first touch); 32 MiB already read faster (the L3).
  const std::size_t n = std::size_t{1} << 23;
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.0);
  double best = 0.0;
  for (int pass = 0; pass < 3; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i) c[i] = a[i] + 1.5 * b[i];
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::max(best, 3.0 * 8.0 * static_cast<double>(n) / s / 1e9);
    a[pass] = c[n - 1 - static_cast<std::size_t>(pass)];  // keeps the loop
  }
  return best;
}

namespace {

bool pinThisThread(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

// One run: `trips` round trips of a counter, each thread on its own cache
// line (so that each line is written by one core and read by the other).
double roundTripNs(int cpu_a, int cpu_b, long trips) {
  struct alignas(64) Line {
    std::atomic<long> value{0};
  };
  Line ping, pong;
  std::atomic<bool> pinned_b{false}, failed{false};
  std::thread other([&] {
    if (!pinThisThread(cpu_b)) failed.store(true);
    pinned_b.store(true);
    for (long i = 1; i <= trips && !failed.load(std::memory_order_relaxed); ++i) {
      while (ping.value.load(std::memory_order_acquire) != i)
        if (failed.load(std::memory_order_relaxed)) return;
      pong.value.store(i, std::memory_order_release);
    }
  });
  // Put back afterwards: the caller's thread keeps the affinity it had.
  cpu_set_t before;
  const bool had = pthread_getaffinity_np(pthread_self(), sizeof before, &before) == 0;
  if (!pinThisThread(cpu_a)) failed.store(true);
  while (!pinned_b.load()) std::this_thread::yield();
  double ns = std::nan("");
  if (!failed.load()) {
    const auto start = std::chrono::steady_clock::now();
    for (long i = 1; i <= trips; ++i) {
      ping.value.store(i, std::memory_order_release);
      while (pong.value.load(std::memory_order_acquire) != i) {
      }
    }
    ns =
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
        static_cast<double>(trips);
  }
  other.join();
  if (had) pthread_setaffinity_np(pthread_self(), sizeof before, &before);
  return ns;
}

}  // namespace

double coreRoundTripNs(int cpu_a, int cpu_b) {
  if (cpu_a == cpu_b) return std::nan("");
  std::vector<double> runs;
  for (int run = 0; run < 5; ++run) {
    const double ns = roundTripNs(cpu_a, cpu_b, 100000);
    if (std::isnan(ns)) return ns;
    runs.push_back(ns);
  }
  std::nth_element(runs.begin(), runs.begin() + 2, runs.end());
  return runs[2];
}

}  // namespace shakebox::app
