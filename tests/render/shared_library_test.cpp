#include "render/shared_library.h"

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "tests/common/command.h"

namespace shakebox::render {
namespace {

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SharedLibrary, AMissingLibraryIsNamedWithItsPackage) {
  const std::string m = messageOf([] { SharedLibrary("libshakebox-absent.so.7", "absent-pkg"); });
  EXPECT_NE(m.find("libshakebox-absent.so.7"), std::string::npos) << m;
  EXPECT_NE(m.find("absent-pkg"), std::string::npos) << m;
}

TEST(SharedLibrary, AMissingSymbolIsNamed) {
  const SharedLibrary libm("libm.so.6", "libc6");
  double (*cosine)(double) = nullptr;
  libm.bind(cosine, "cos");
  EXPECT_DOUBLE_EQ(cosine(0.0), 1.0);
  const std::string m = messageOf([&] { libm.symbol("shakebox_no_such_function"); });
  EXPECT_NE(m.find("libm.so.6"), std::string::npos) << m;
  EXPECT_NE(m.find("shakebox_no_such_function"), std::string::npos) << m;
}

// What the lazy loading is for: a start of shakebox that draws nothing maps
// neither FFmpeg nor OSMesa (glibc's loader lists every file it opens).
TEST(SharedLibrary, StartingShakeboxOpensNeitherFfmpegNorOsmesa) {
  const auto r = testing::runCommand("LD_DEBUG=files " + testing::shakebox() + " --version");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("libhdf5"), std::string::npos) << "the loader listed no files:\n"
                                                         << r.output;
  EXPECT_EQ(r.output.find("libavcodec"), std::string::npos);
  EXPECT_EQ(r.output.find("libavformat"), std::string::npos);
  EXPECT_EQ(r.output.find("libOSMesa"), std::string::npos);
}

}  // namespace
}  // namespace shakebox::render
