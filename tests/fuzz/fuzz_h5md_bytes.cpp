// libFuzzer target: the H5MD reader on the raw bytes of a file (the corpus:
// small valid trajectories). Reading must work or throw traj::Error with a
// message. HDF5 itself is not instrumented and is known to crash on some
// corrupted files: a crash inside libhdf5 is HDF5's, not the reader's
// (README.md in this folder); scripts/fuzz runs this target only on request.
#include <hdf5.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "read_or_refused.h"
#include "traj/error.h"
#include "traj/reader.h"

namespace {

template <class Body>
void expectReadOrRefused(const char* stage, Body body) {
  shakebox::fuzz::expectReadOrRefused<shakebox::traj::Error>("fuzz_h5md_bytes", stage, body);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* dir = std::getenv("TMPDIR");
  static const std::string path = std::string(dir != nullptr && dir[0] != '\0' ? dir : "/tmp") +
                                  "/shakebox_fuzz_bytes_" + std::to_string(getpid()) + ".h5";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) return 0;
    if (size > 0) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  expectReadOrRefused("open", [&] {
    const shakebox::traj::Reader r(path);
    std::vector<double> out;
    for (std::size_t f = 0; f < r.frameCount() && f < 4; ++f) {
      expectReadOrRefused("position", [&] { r.position_cm(f, out); });
      expectReadOrRefused("velocity", [&] { r.velocity_cm_per_s(f, out); });
    }
    expectReadOrRefused("observable", [&] { (void)r.observable("/observables/box_offset"); });
    (void)r.configToml();
    (void)r.seed();
    (void)r.framesPerPeriod();
    (void)r.dt_s();
  });
  std::remove(path.c_str());
  return 0;
}
