// Issue 43, case 4: a checkpoint whose loop counters were edited, or with
// one bit flipped in a Gear array, is refused by name (exit 2) and the
// trajectory is left as it was; a trajectory frame whose checksum fails is
// named by inspect, analyze and render, and never read as data.
#include <gtest/gtest.h>
#include <hdf5.h>

#include "tests/reliability/support.h"
#include "traj/reader.h"

namespace shakebox::reliability {
namespace {

// A finished short run, with its checkpoint, extended later by --resume.
struct Finished {
  std::string dir, config, out;
};

Finished finishedRun() {
  Finished f;
  f.dir = testDir();
  f.config = write(f.dir + "/c.toml", kSmallBox);
  f.out = f.dir + "/t.h5";
  const auto r = shakebox("run " + f.config + " -o " + f.out + " -q --set run.duration_s=1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return f;
}

// Flips one bit of the file at `offset`.
void flipBit(const std::string& path, std::uint64_t offset) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.get(c);
  c = static_cast<char>(c ^ 0x10);
  f.seekp(static_cast<std::streamoff>(offset));
  f.put(c);
}

// Where the data of a contiguous dataset start in its file.
std::uint64_t dataOffset(const std::string& path, const char* dataset) {
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t set = H5Dopen2(file, dataset, H5P_DEFAULT);
  const haddr_t at = H5Dget_offset(set);
  H5Dclose(set);
  H5Fclose(file);
  return at;
}

// Where frame `frame` of a chunked per-frame dataset lies.
std::uint64_t chunkOffset(const std::string& path, const char* dataset, hsize_t frame) {
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t set = H5Dopen2(file, dataset, H5P_DEFAULT);
  hsize_t coord[3] = {frame, 0, 0};
  unsigned mask = 0;
  haddr_t address = HADDR_UNDEF;
  hsize_t size = 0;
  H5Dget_chunk_info_by_coord(set, coord, &mask, &address, &size);
  H5Dclose(set);
  H5Fclose(file);
  return address;
}

TEST(DoctoredCheckpoint, EditedLoopCountersAreRefusedByName) {
  const Finished f = finishedRun();
  // Edited as h5py would: the values rewritten in place, nothing else.
  hid_t file = H5Fopen((f.out + ".checkpoint").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t set = H5Dopen2(file, "loop", H5P_DEFAULT);
  std::vector<std::int64_t> loop(9);
  H5Dread(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, loop.data());
  loop[2] -= 3;  // frames written
  loop[7] = 0;   // not complete
  H5Dwrite(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, loop.data());
  H5Dclose(set);
  H5Fclose(file);
  const Unchanged trajectory{f.out, f.out + ".checkpoint"};
  const auto r = shakebox("run " + f.config + " -o " + f.out + " -q --resume");
  expectRefused(r, {f.out + ".checkpoint", "entry loop fails its checksum", "damaged or edited"},
                "edited loop counters");
  trajectory.expect("edited checkpoint");
}

TEST(DoctoredCheckpoint, OneFlippedBitInAGearArrayIsRefusedByName) {
  const Finished f = finishedRun();
  const std::string checkpoint = f.out + ".checkpoint";
  flipBit(checkpoint, dataOffset(checkpoint, "gear_x2") + 8 * 17 + 3);
  const Unchanged trajectory{f.out, checkpoint};
  const auto r = shakebox("run " + f.config + " -o " + f.out + " -q --resume");
  expectRefused(r, {checkpoint, "entry gear_x2 fails its checksum"}, "flipped bit");
  trajectory.expect("flipped bit");
  // A removed entry is named too.
  hid_t file = H5Fopen(checkpoint.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(file, "gear_x2", H5P_DEFAULT);
  H5Fclose(file);
  expectRefused(shakebox("run " + f.config + " -o " + f.out + " -q --resume"),
                {checkpoint, "an entry was added or removed"}, "removed entry");
}

TEST(DamagedFrame, IsNamedByInspectAnalyzeAndRenderAndNeverRead) {
  const Finished f = finishedRun();
  const std::size_t frames = traj::Reader(f.out).frameCount();
  ASSERT_GE(frames, 4u);
  flipBit(f.out, chunkOffset(f.out, "/particles/all/velocity/value", 2) + 100);
  const std::string named = "frame 2 of /particles/all/velocity/value fails its checksum";
  const auto inspect = shakebox("inspect " + f.out);
  expectRefused(inspect, {named}, "inspect");
  EXPECT_NE(inspect.output.find("frames: " + std::to_string(frames)), std::string::npos)
      << "inspect still describes the file\n"
      << inspect.output;
  const auto json = shakebox("inspect --json " + f.out);
  EXPECT_NE(json.output.find("\"damaged_frames\":[{\"frame\":2,"), std::string::npos)
      << json.output;
  // Analyze names it among its warnings (and in its file's); its strobe
  // frames (0, 4, 8, ...) do not include it.
  const auto analyze = shakebox("analyze " + f.out + " -o " + f.dir + "/a.h5 --from-period 0 -q");
  EXPECT_EQ(analyze.exit_code, 0) << analyze.output;
  EXPECT_NE(analyze.output.find("warning: " + f.out + ": " + named), std::string::npos)
      << analyze.output;
  expectRefused(
      shakebox("render snapshot " + f.out + " --frame 2 --color speed -o " + f.dir + "/s.png"),
      {named}, "render the damaged frame");
  // The frames around it read as they are.
  EXPECT_EQ(
      shakebox("render snapshot " + f.out + " --frame 3 --color speed -o " + f.dir + "/s3.png")
          .exit_code,
      0);
  // A damaged frame the analysis needs is never read as data: the
  // measurements that need it are skipped, saying why, or (asked for with
  // --only) refused.
  flipBit(f.out, chunkOffset(f.out, "/particles/all/position/value", 4) + 200);
  const std::string needed = "frame 4 of /particles/all/position/value fails its checksum";
  const auto skipped = shakebox("analyze " + f.out + " -o " + f.dir + "/b.h5 --from-period 0 -q");
  EXPECT_NE(skipped.output.find("note: field skipped: " + f.out + ": " + needed), std::string::npos)
      << skipped.output;
  expectRefused(
      shakebox("analyze " + f.out + " -o " + f.dir + "/c.h5 --from-period 0 -q --only field"),
      {needed}, "analyze --only field");
  EXPECT_FALSE(fs::exists(f.dir + "/c.h5"));
  const traj::Reader reader(f.out);
  std::vector<double> v;
  EXPECT_THROW(reader.velocity_cm_per_s(2, v), traj::Error);
  EXPECT_NO_THROW(reader.velocity_cm_per_s(1, v));
}

}  // namespace
}  // namespace shakebox::reliability
