// The XDMF sidecar: what each frame's grid holds, in the form ParaView's
// default reader reads (scripts/check-paraview opens it in ParaView), and
// that it never describes another run's frames: written when the file is
// created, at each flush and at close.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/traj/sample_setup.h"
#include "traj/writer.h"

namespace shakebox::traj {
namespace {

namespace fs = std::filesystem;

std::string out(const std::string& name) {
  return std::string(SHAKEBOX_TEST_OUTPUT_DIR) + "/" + name;
}

std::string text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = haystack.find(needle); at != std::string::npos;
       at = haystack.find(needle, at + 1))
    ++n;
  return n;
}

void append(Writer& w, int k, bool forces) {
  const std::vector<double> two(6, 0.5 * k), one(3, 0.25 * k);
  Frame f;
  f.step = 100 * (k + 1);
  f.time_s = 0.125 * (k + 1);
  f.position_cm = two;
  f.velocity_cm_per_s = two;
  f.angle_rad = one;
  f.omega_rad_per_s = one;
  if (forces) f.force_dyn = two;
  f.box_offset_cm = 0.5 * k;
  f.box_velocity_cm_per_s = -2.0 * k;
  w.appendFrame(f);
}

WriterSetup setup(bool forces) {
  static const std::vector<double> radius{1.0, 4.0, 1.0}, mass{6.28, 100.5, 6.28};
  static const std::vector<std::int32_t> species{0, 1, 2};
  return testing::sampleSetup(radius, mass, species, forces);
}

TEST(Xdmf, EachFrameIsASlabOfItsFrameWithVelocityOmegaAndTheBox) {
  const std::string path = out("xdmf_frames.h5");
  {
    Writer w(path, setup(true));
    for (int k = 0; k < 3; ++k) append(w, k, true);
    w.close();
  }
  const std::string x = text(sidecarPath(path));
  EXPECT_EQ(sidecarPath(path), out("xdmf_frames.xmf"));
  EXPECT_EQ(count(x, "<Grid Name=\"frame"), 3u);
  EXPECT_EQ(x.find("HyperSlab"), std::string::npos)
      << "ParaView 5.11's XDMF 3 reader crashes on it";
  // Frame 2 of [3][3][2]: start, stride, count and the dataset's shape.
  EXPECT_NE(x.find("xdmf_frames.h5:/particles/all/position/value|2 0 0:1 1 1:1 3 2:3 3 2<"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("xdmf_frames.h5:/particles/all/omega/value|1 0:1 1:1 3:3 3<"),
            std::string::npos);
  for (const char* name : {"velocity_cm_per_s", "omega_rad_per_s", "angle_rad", "force_dyn",
                           "radius_cm", "species", "box_offset_cm", "box_velocity_cm_per_s"})
    EXPECT_EQ(count(x, std::string("<Attribute Name=\"") + name + "\""), 3u) << name;
  EXPECT_NE(x.find("<Time Value=\"0.375\"/>"), std::string::npos);
  EXPECT_NE(x.find("Format=\"XML\">-4</DataItem>"), std::string::npos);  // box velocity, frame 2
  fs::remove(path);
  fs::remove(sidecarPath(path));
}

TEST(Xdmf, WrittenAtTheStartAndAtEachFlushSoNeverAnotherRunsFrames) {
  const std::string path = out("xdmf_rerun.h5");
  {
    Writer w(path, setup(false));
    for (int k = 0; k < 5; ++k) append(w, k, false);
    w.close();
  }
  ASSERT_EQ(count(text(sidecarPath(path)), "<Grid Name=\"frame"), 5u);
  // A second run into the same file, killed before it closes: the sidecar
  // describes its frames, never the first run's five.
  auto w = std::make_unique<Writer>(path, setup(false));
  std::string x = text(sidecarPath(path));
  EXPECT_EQ(count(x, "<Grid Name=\"frame"), 0u);
  EXPECT_EQ(x.find("force_dyn"), std::string::npos);  // none written
  append(*w, 0, false);
  append(*w, 1, false);
  w->flush();
  x = text(sidecarPath(path));
  EXPECT_EQ(count(x, "<Grid Name=\"frame"), 2u);
  EXPECT_NE(x.find("|1 0 0:1 1 1:1 3 2:2 3 2<"), std::string::npos) << x;
  append(*w, 2, false);
  w->close();
  EXPECT_EQ(count(text(sidecarPath(path)), "<Grid Name=\"frame"), 3u);
  fs::remove(path);
  fs::remove(sidecarPath(path));
}

TEST(Xdmf, ARenamedFileTakesItsSidecarAlong) {
  const std::string aside = out("xdmf_renamed.h5.resume.tmp"), path = out("xdmf_renamed.h5");
  Writer w(aside, setup(false));
  append(w, 0, false);
  EXPECT_TRUE(fs::exists(sidecarPath(aside)));
  fs::rename(aside, path);
  w.renamedTo(path);
  EXPECT_FALSE(fs::exists(sidecarPath(aside)));
  append(w, 1, false);
  w.close();
  const std::string x = text(sidecarPath(path));
  EXPECT_EQ(count(x, "<Grid Name=\"frame"), 2u);
  EXPECT_EQ(x.find(".resume.tmp"), std::string::npos);
  EXPECT_NE(x.find(">xdmf_renamed.h5:/particles/all/position/value|"), std::string::npos);
  fs::remove(path);
  fs::remove(sidecarPath(path));
}

TEST(Xdmf, FileNamesAreEscapedAsXml) {
  const std::string path = out("xdmf_a&b<c>.h5");
  {
    Writer w(path, setup(false));
    append(w, 0, false);
    w.close();
  }
  const std::string x = text(sidecarPath(path));
  EXPECT_NE(x.find(">xdmf_a&amp;b&lt;c&gt;.h5:/particles/all/position/value|"), std::string::npos)
      << x;
  fs::remove(path);
  fs::remove(sidecarPath(path));
}

}  // namespace
}  // namespace shakebox::traj
