#include "bench/memory.h"

#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace shakebox::bench {

double residentBytes() {
  std::ifstream rollup("/proc/self/smaps_rollup");
  double pss_kb = -1, anon_kb = -1, shmem_kb = -1;  // each set only by its own line
  for (std::string line; std::getline(rollup, line);) {
    std::sscanf(line.c_str(), "Pss: %lf", &pss_kb);
    std::sscanf(line.c_str(), "Pss_Anon: %lf", &anon_kb);
    std::sscanf(line.c_str(), "Pss_Shmem: %lf", &shmem_kb);
  }
  if (anon_kb >= 0 && shmem_kb >= 0) return 1024.0 * (anon_kb + shmem_kb);
  if (pss_kb >= 0) return 1024.0 * pss_kb;
  std::ifstream statm("/proc/self/statm");
  double pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

void releaseFreeHeap() {
  malloc_trim(0);
}

}  // namespace shakebox::bench
