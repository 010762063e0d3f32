// files/: identity of paths, the write lock, and inputs read with limits.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "files/error.h"
#include "files/identity.h"
#include "files/input.h"
#include "files/lock.h"
#include "files/replace.h"
#include "tests/reliability/support.h"

namespace shakebox::reliability {
namespace {

TEST(FileIdentity, SeesThroughSpellingsSymlinksAndHardLinks) {
  const std::string dir = testDir();
  const std::string a = write(dir + "/a.txt", "a");
  fs::create_symlink(a, dir + "/sym.txt");
  fs::create_hard_link(a, dir + "/hard.txt");
  fs::create_directories(dir + "/sub");
  EXPECT_TRUE(files::sameFile(a, dir + "/./a.txt"));
  EXPECT_TRUE(files::sameFile(a, dir + "/sub/../a.txt"));
  EXPECT_TRUE(files::sameFile(a, dir + "/sym.txt"));
  EXPECT_TRUE(files::sameFile(a, dir + "/hard.txt"));
  EXPECT_FALSE(files::sameFile(a, dir + "/b.txt"));
  // Files not there yet: the same when their folder and name are.
  EXPECT_TRUE(files::sameFile(dir + "/new.h5", dir + "/sub/../new.h5"));
  EXPECT_FALSE(files::sameFile(dir + "/new.h5", dir + "/new.xmf"));
  // A dangling symlink names the file writing it would create.
  fs::create_symlink(dir + "/target.h5", dir + "/dangling.h5");
  EXPECT_TRUE(files::sameFile(dir + "/dangling.h5", dir + "/target.h5"));
}

TEST(FileIdentity, RefusesAnOutputThatIsAnInputOrAnotherOutput) {
  const std::string dir = testDir();
  const std::string config = write(dir + "/keep.toml", "");
  try {
    files::refuseOverlaps({{"the config file", config}}, {{"-o", dir + "/./keep.toml"}});
    ADD_FAILURE() << "accepted";
  } catch (const files::Error& e) {
    EXPECT_NE(std::string(e.what()).find("-o " + dir +
                                         "/./keep.toml is the same file as the "
                                         "config file " +
                                         config),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(files::refuseOverlaps({}, {{"-o", dir + "/t.xmf"}, {"the sidecar", dir + "/t.xmf"}}),
               files::Error);
  EXPECT_NO_THROW(files::refuseOverlaps({{"the config file", config}, {"--from", ""}},
                                        {{"-o", dir + "/t.h5"}, {"the sidecar", dir + "/t.xmf"}}));
}

TEST(WriteLock, ExcludesASecondWriterOfTheFileAndOfWhatItNamed) {
  const std::string dir = testDir();
  const std::string target = dir + "/t.h5";
  {
    files::WriteLock held = files::WriteLock::acquire(target, {target, target + ".checkpoint"});
    EXPECT_TRUE(fs::exists(target + ".lock"));
    EXPECT_EQ(files::writerOf(target), ::getpid());
    EXPECT_EQ(files::writerOf(target + ".checkpoint"), ::getpid());
    EXPECT_EQ(files::writerOf(dir + "/other.h5"), 0);
    try {
      files::WriteLock::acquire(target, {target});
      ADD_FAILURE() << "a second lock was given";
    } catch (const files::Error& e) {
      EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(::getpid())), std::string::npos)
          << e.what();
    }
    // Another target that would write the first one's checkpoint.
    EXPECT_THROW(files::WriteLock::acquire(dir + "/u.h5", {dir + "/u.h5", target + ".checkpoint"}),
                 files::Error);
  }
  EXPECT_FALSE(fs::exists(target + ".lock"));
  EXPECT_EQ(files::writerOf(target), 0);
  // A lock file nobody holds (a killed writer's) is taken over.
  write(target + ".lock", "12345\n" + target + "\n");
  EXPECT_EQ(files::writerOf(target), 0);
  EXPECT_NO_THROW(files::WriteLock::acquire(target, {target}));
}

TEST(InputFile, ReadsLinesAndRefusesWhatIsTooLarge) {
  const std::string dir = testDir();
  const std::string text = write(dir + "/t.txt", "one\ntwo\r\n\nlast");
  files::InputFile in(text, "test file", 1000, {});
  std::string line;
  std::vector<std::string> lines;
  while (in.getline(line, 100)) lines.push_back(line);
  EXPECT_EQ(lines, (std::vector<std::string>{"one", "two\r", "", "last"}));
  EXPECT_THROW(files::InputFile(text, "test file", 5, {}), files::Error);
  const std::string longline = write(dir + "/l.txt", std::string(300, 'x') + "\n");
  files::InputFile l(longline, "test file", 1000, {});
  EXPECT_THROW(l.getline(line, 100), files::Error);
  // The stop flag ends the reading.
  std::atomic<bool> stop{true};
  files::InputFile stopped(text, "test file", 1000, {&stop, false});
  EXPECT_THROW(stopped.readAll(), files::Interrupted);
}

TEST(InputFile, RefusesFifosAndDevicesUnlessAsked) {
  const std::string dir = testDir();
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(files::InputFile(fifo, "config file", 1000, {}), files::Error);
  EXPECT_THROW(files::InputFile("/dev/zero", "config file", 1000, {}), files::Error);
  EXPECT_THROW(files::requireRegularFile(fifo, "trajectory"), files::Error);
  EXPECT_NO_THROW(files::requireRegularFile(dir + "/missing.h5", "trajectory"));
  // Asked for, /dev/zero stops at the size limit.
  files::InputFile zero("/dev/zero", "config file", 1 << 20, {nullptr, true});
  EXPECT_THROW(zero.readAll(), files::Error);
}

TEST(Replacement, ReplacesTheFileOnlyWhenCommitted) {
  const std::string dir = testDir();
  const std::string target = write(dir + "/r.txt", "old");
  {
    files::Replacement r(target);
    write(r.path(), "new, unfinished");
  }
  EXPECT_EQ(readAll(target), "old");
  EXPECT_FALSE(fs::exists(target + ".partial"));
  files::Replacement r(target);
  write(r.path(), "new");
  r.commit();
  EXPECT_EQ(readAll(target), "new");
}

}  // namespace
}  // namespace shakebox::reliability
