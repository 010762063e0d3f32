// A trajectory cut short — by a power cut before the page cache reached the
// disk, or an interrupted copy — reads back up to its last complete frame:
// every frame the file held whole when it was that long, exactly as written,
// and nothing that was cut away passes for data.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <random>

#include "tests/traj/cut_harness.h"
#include "traj/cut_file_driver.h"
#include "traj/reader.h"
#include "traj/writer.h"

namespace shakebox::traj {
namespace {

namespace fs = std::filesystem;

using namespace cut_harness;

void checkCut(const Fixture& f, std::uintmax_t length, bool closed_by_writer) {
  const std::string cut = f.path + ".cut";
  fs::copy_file(f.path, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, length);
  const std::uintmax_t full = fs::file_size(f.path);
  const std::size_t expected = framesWithin(f, length);
  SCOPED_TRACE("cut to " + std::to_string(length) + " of " + std::to_string(full) +
               " bytes; frames whole at that length: " + std::to_string(expected));
  std::unique_ptr<Reader> reader;
  try {
    reader = std::make_unique<Reader>(cut);
  } catch (const Error& e) {
    // Only a file cut before its first frame may be refused, and then with
    // a message that names it and says why (with no superblock left, HDF5
    // cannot tell a file cut short from a damaged one).
    const std::string what = e.what();
    EXPECT_EQ(expected, 0u) << what;
    EXPECT_NE(what.find(cut), std::string::npos) << what;
    EXPECT_TRUE(what.find("cut short") != std::string::npos ||
                (length < 512 && (what.find("truncated or damaged") != std::string::npos ||
                                  what.find("not an HDF5 file") != std::string::npos)))
        << what;
    return;
  }
  const FileState& state = reader->fileState();
  EXPECT_EQ(state.closed_by_writer, closed_by_writer);
  EXPECT_EQ(state.cut_short, length < full);
  EXPECT_EQ(state.file_bytes, length);
  // A killed writer's superblock may lag behind its last frames.
  if (length < full && closed_by_writer) {
    EXPECT_EQ(state.recorded_bytes, full);
  }
  const std::size_t frames = reader->frameCount();
  EXPECT_GE(frames, expected);
  EXPECT_LE(frames, expected + 1);
  ASSERT_EQ(reader->particleCount(), static_cast<std::size_t>(kParticles));
  std::vector<double> pos, vel, ang, om, force;
  if (frames > 0) {
    ASSERT_TRUE(reader->hasContacts());
  }
  Contacts contacts;
  for (std::size_t k = 0; k < frames; ++k) {
    const int frame = static_cast<int>(k);
    ASSERT_EQ(reader->frameStep()[k], 100 * (frame + 1));
    ASSERT_EQ(reader->frameTime_s()[k], 0.005 * (frame + 1));
    reader->position_cm(k, pos);
    reader->velocity_cm_per_s(k, vel);
    reader->angle_rad(k, ang);
    reader->omega_rad_per_s(k, om);
    reader->force_dyn(k, force);
    reader->contacts(k, contacts);
    const Contacts written = contactsOf(frame);
    ASSERT_EQ(contacts.pair, written.pair) << "frame " << k;
    ASSERT_EQ(contacts.normal_dyn, written.normal_dyn) << "frame " << k;
    ASSERT_EQ(contacts.shear_dyn, written.shear_dyn) << "frame " << k;
    ASSERT_EQ(contacts.branch_cm, written.branch_cm) << "frame " << k;
    ASSERT_EQ(contacts.overlap_cm, written.overlap_cm) << "frame " << k;
    for (int p = 0; p < kParticles; ++p) {
      for (int c = 0; c < 2; ++c) {
        ASSERT_EQ(pos[2 * p + c], positionOf(frame, p, c)) << "frame " << k;
        ASSERT_EQ(vel[2 * p + c], -positionOf(frame, p, c)) << "frame " << k;
        ASSERT_EQ(force[2 * p + c], 3.0 * positionOf(frame, p, c)) << "frame " << k;
      }
      ASSERT_EQ(ang[p], 0.5 * frame + p) << "frame " << k;
      ASSERT_EQ(om[p], -ang[p]) << "frame " << k;
    }
  }
  const Series offset = reader->observable(path::kBoxOffset);
  EXPECT_GE(offset.size(), frames);
  for (std::size_t k = 0; k < offset.size(); ++k) {
    ASSERT_EQ(offset.value[k], std::sin(static_cast<int>(k)));
    ASSERT_EQ(offset.step[k], 100 * (static_cast<int>(k) + 1));
  }
  // Track samples come before their frame, so each whole frame has its own.
  const Series kinetic = reader->observable(path::kKineticEnergy);
  EXPECT_GE(kinetic.size(), expected);
  for (std::size_t k = 0; k < kinetic.size(); ++k) {
    ASSERT_EQ(kinetic.value[2 * k], 2.0 * static_cast<double>(k));
    ASSERT_EQ(kinetic.step[k], 100 * (static_cast<int>(k) + 1));
  }
  fs::remove(cut);
}

TEST(CutShort, FinishedTrajectoryCutAnywhereReadsUpToItsLastWholeFrame) {
  Fixture f{out("cut_finished.h5"), {}};
  writeFrames(f.path, false, f.length_after);
  for (std::uintmax_t length : cutLengths(f)) checkCut(f, length, true);
  fs::remove(f.path);
}

TEST(CutShort, KilledRunCutAnywhereReadsUpToItsLastWholeFrame) {
  Fixture f{out("cut_killed.h5"), {}};
  writeFramesAndDie(f.path, f.length_after);
  ASSERT_FALSE(HasFatalFailure());
  for (std::uintmax_t length : cutLengths(f)) checkCut(f, length, false);
  fs::remove(f.path);
}

TEST(CutShort, RunKilledAndNotCutKeepsEveryFrame) {
  Fixture f{out("killed_whole.h5"), {}};
  writeFramesAndDie(f.path, f.length_after);
  ASSERT_FALSE(HasFatalFailure());
  const Reader reader(f.path);
  EXPECT_FALSE(reader.fileState().closed_by_writer);
  EXPECT_FALSE(reader.fileState().cut_short);
  EXPECT_EQ(reader.frameCount(), static_cast<std::size_t>(kFrames));
  fs::remove(f.path);
}

}  // namespace
}  // namespace shakebox::traj

namespace shakebox::traj {
namespace {

// objectHeaderInside parses header bytes itself: damaged ones must be
// refused without reading past what it read (the ASan suite runs this).
TEST(CutShort, DamagedObjectHeadersAreRefusedNotOverrun) {
  const std::string path = out("headers.bin");
  auto writeBytes = [&](const std::vector<unsigned char>& bytes) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
    return static_cast<std::uint64_t>(bytes.size());
  };
  SuperblockFacts facts;  // base 0, 8-byte offsets and lengths
  // Version 2, flags 0: a 1-byte chunk size of 0 — chunk 0 is only its prefix.
  std::vector<unsigned char> empty{'O', 'H', 'D', 'R', 2, 0, 0, 0, 0, 0, 0};
  empty.resize(64, 0);
  EXPECT_TRUE(objectHeaderInside(path, facts, 0, writeBytes(empty)));
  // A continuation message (type 0x10) to a 2-byte chunk: shorter than the
  // "OCHK" prefix and checksum.
  std::vector<unsigned char> continued{'O', 'H', 'D', 'R', 2, 0, 20, 0x10, 16, 0, 0};
  const std::uint64_t chunk_at = 40, chunk_bytes = 2;
  for (int k = 0; k < 8; ++k) continued.push_back((chunk_at >> (8 * k)) & 0xff);
  for (int k = 0; k < 8; ++k) continued.push_back((chunk_bytes >> (8 * k)) & 0xff);
  continued.resize(64, 0);
  EXPECT_FALSE(objectHeaderInside(path, facts, 0, writeBytes(continued)));
  // Chunk 0 claims more bytes than the file holds: cut away.
  std::vector<unsigned char> cut{'O', 'H', 'D', 'R', 2, 0, 200};
  cut.resize(64, 0);
  EXPECT_FALSE(objectHeaderInside(path, facts, 0, writeBytes(cut)));
  // Not a header at all, and an address past the end.
  std::vector<unsigned char> noise(64, 0xab);
  EXPECT_FALSE(objectHeaderInside(path, facts, 0, writeBytes(noise)));
  EXPECT_FALSE(objectHeaderInside(path, facts, 1000, writeBytes(noise)));
  fs::remove(path);
}

}  // namespace
}  // namespace shakebox::traj
