// Issue 43, case 6, and the XML of the sidecar: after a run is stopped and
// resumed (SIGTERM or SIGKILL), traj.xmf describes every frame of traj.h5
// and names no temporary file; any file name gives valid XML.
#include <gtest/gtest.h>

#include "tests/reliability/support.h"
#include "traj/reader.h"

namespace shakebox::reliability {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

void expectSidecarOf(const std::string& dir, const std::string& name) {
  const std::string xmf = readAll(dir + "/" + name + ".xmf");
  const std::size_t frames = traj::Reader(dir + "/" + name + ".h5").frameCount();
  EXPECT_EQ(count(xmf, "<Grid Name=\"frame"), frames) << xmf.substr(0, 400);
  EXPECT_EQ(count(xmf, ">" + name + ".h5:/particles/all/position/value|"), frames);
  EXPECT_EQ(xmf.find("resume"), std::string::npos);
  EXPECT_EQ(xmf.find(".tmp"), std::string::npos);
  EXPECT_EQ(xmf.find(".partial"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    EXPECT_EQ(file.find("resume"), std::string::npos) << file;
  }
}

TEST(Sidecar, DescribesEveryFrameAfterAResume) {
  const std::string dir = testDir();
  const std::string config = write(dir + "/c.toml", kSmallBox);
  for (const int signal : {SIGTERM, SIGKILL}) {
    const std::string name = signal == SIGTERM ? "term" : "kill";
    const std::string out = dir + "/" + name + ".h5";
    {
      Child run({"run", config, "-o", out, "-q"}, dir + "/" + name + ".log");
      ASSERT_TRUE(waitUntil([&] { return fs::exists(out + ".checkpoint"); }, 60)) << run.output();
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      ::kill(run.pid(), signal);
      run.wait();
      if (run.exited(0)) GTEST_SKIP() << "the run ended before the signal";
    }
    const auto resumed = shakebox("run " + config + " -o " + out + " -q --resume");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    expectSidecarOf(dir, name);
  }
}

TEST(Sidecar, IsValidXmlForAnyFileName) {
  const std::string dir = testDir();
  const std::string config = write(dir + "/c.toml", kSmallBox);
  const std::string name = "a&b<c>\"d'e";
  const auto r = shakebox("run " + config + " -o " + quote(dir + "/" + name + ".h5") +
                          " -q --set run.duration_s=0.3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string xmf = readAll(dir + "/" + name + ".xmf");
  EXPECT_NE(xmf.find(">a&amp;b&lt;c&gt;&quot;d&apos;e.h5:/particles/all/position/value|"),
            std::string::npos);
  EXPECT_EQ(xmf.find("<c>"), std::string::npos);
  // Every '&' starts an entity, every '<' a tag.
  for (std::size_t at = xmf.find('&'); at != std::string::npos; at = xmf.find('&', at + 1))
    EXPECT_TRUE(xmf.compare(at, 5, "&amp;") == 0 || xmf.compare(at, 4, "&lt;") == 0 ||
                xmf.compare(at, 4, "&gt;") == 0 || xmf.compare(at, 6, "&quot;") == 0 ||
                xmf.compare(at, 6, "&apos;") == 0)
        << xmf.substr(at, 10);
  // Parsed by an XML parser where one is at hand.
  if (fs::exists("/usr/bin/python3")) {
    const auto parsed = testing::runCommand(
        "/usr/bin/python3 -c 'import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])' " +
        quote(dir + "/" + name + ".xmf"));
    EXPECT_EQ(parsed.exit_code, 0) << parsed.output;
  }
}

}  // namespace
}  // namespace shakebox::reliability
