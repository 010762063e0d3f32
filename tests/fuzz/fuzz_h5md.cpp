// libFuzzer target: the H5MD reader (traj::Reader) and the analysis entry
// that reads a trajectory (analysis::analyzeTrajectory), on files written by
// a structured generator (h5md_generator.h) that the fuzz input steers.
//
// Every file must either be read or refused with traj::Error or
// analysis::Error carrying a message; any other exception, a crash, a hang or
// undefined behaviour is a failure.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "analysis/analyze.h"
#include "analysis/error.h"
#include "h5md_generator.h"
#include "read_or_refused.h"
#include "traj/error.h"
#include "traj/layout.h"
#include "traj/reader.h"

namespace {

std::string scratchPath() {
  const char* dir = std::getenv("TMPDIR");
  std::string base = dir != nullptr && dir[0] != '\0' ? dir : "/tmp";
  if (access("/dev/shm", W_OK) == 0 && dir == nullptr) base = "/dev/shm";
  return base + "/shakebox_fuzz_h5md_" + std::to_string(getpid()) + ".h5";
}

constexpr const char* kTarget = "fuzz_h5md";

[[noreturn]] void failure(const char* what, const std::string& detail) {
  shakebox::fuzz::failure(kTarget, what, detail);
}

template <class Body>
void expectReadOrRefused(const char* stage, Body body) {
  shakebox::fuzz::expectReadOrRefused<shakebox::traj::Error, shakebox::analysis::Error>(
      kTarget, stage, body);
}

void readEverything(const shakebox::traj::Reader& r) {
  namespace path = shakebox::traj::path;
  (void)r.path();
  (void)r.frameStep();
  (void)r.frameTime_s();
  (void)r.radius_cm();
  (void)r.mass_g();
  (void)r.id();
  (void)r.boxWidth_cm();
  (void)r.wallHeight_cm();
  (void)r.configToml();
  (void)r.seed();
  (void)r.buildFlags();
  (void)r.framesPerPeriod();
  (void)r.dt_s();
  if (r.species().size() != r.particleCount()) failure("species size", r.path());
  if (r.frameStep().size() != r.frameCount()) failure("frameStep size", r.path());
  if (r.frameTime_s().size() != r.frameCount()) failure("frameTime size", r.path());
  std::vector<double> out;
  const std::size_t frames = r.frameCount();
  for (std::size_t f : {std::size_t(0), frames / 2, frames > 0 ? frames - 1 : 0, frames}) {
    expectReadOrRefused("position", [&] {
      r.position_cm(f, out);
      if (out.size() != 2 * r.particleCount()) failure("position size", r.path());
    });
    expectReadOrRefused("velocity", [&] { r.velocity_cm_per_s(f, out); });
    expectReadOrRefused("angle", [&] { r.angle_rad(f, out); });
    expectReadOrRefused("omega", [&] { r.omega_rad_per_s(f, out); });
    expectReadOrRefused("force", [&] { r.force_dyn(f, out); });
  }
  for (const char* group :
       {path::kBoxOffset, path::kBoxVelocity, path::kDrivePhase, path::kDriveFrequency,
        path::kIntruderPosition, path::kIntruderVelocity, path::kKineticEnergy,
        path::kPotentialEnergy, path::kPosition, "/nonexistent"}) {
    expectReadOrRefused("observable", [&] {
      const shakebox::traj::Series s = r.observable(group);
      if (s.time_s.size() != s.size() || s.value.size() != s.size() * s.width)
        failure("series sizes", group);
    });
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the generator's own errors are expected
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = scratchPath();
  FuzzedDataProvider in(data, size);
  // The analysis options come first (from the end of the input: see
  // FuzzedDataProvider), so that the generator's choices stay in place.
  shakebox::analysis::AnalysisOptions options;
  options.first_period = in.ConsumeIntegralInRange<std::size_t>(0, 3);
  options.periods = in.ConsumeIntegralInRange<std::size_t>(1, 4);
  options.strobe_offset = in.ConsumeIntegralInRange<std::size_t>(0, 2);
  {
    shakebox::fuzz::H5mdGenerator generator(in);
    if (!generator.write(path)) return 0;
  }
  expectReadOrRefused("open", [&] {
    const shakebox::traj::Reader reader(path);
    readEverything(reader);
  });
  expectReadOrRefused("analyze", [&] {
    const shakebox::analysis::AnalysisResults results =
        shakebox::analysis::analyzeTrajectory(path, options);
    (void)results;
  });
  std::remove(path.c_str());
  return 0;
}
