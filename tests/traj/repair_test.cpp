// `shakebox repair`: files killed or cut short (the cut-short harness)
// become plain closed files with exactly the frames traj::Reader reads from
// them; the input is never written.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "tests/common/command.h"
#include "tests/traj/cut_harness.h"
#include "traj/copy.h"
#include "traj/reader.h"
#include "traj/repair.h"

namespace shakebox::traj {
namespace {

namespace fs = std::filesystem;
using cut_harness::cutLengths;
using cut_harness::Fixture;
using cut_harness::out;

// Everything a reader reads from `a` is in `b`, bit for bit.
void expectSameFrames(const Reader& a, const Reader& b) {
  ASSERT_EQ(b.frameCount(), a.frameCount());
  ASSERT_EQ(b.particleCount(), a.particleCount());
  EXPECT_EQ(b.frameStep(), a.frameStep());
  EXPECT_EQ(b.frameTime_s(), a.frameTime_s());
  EXPECT_EQ(b.radius_cm(), a.radius_cm());
  EXPECT_EQ(b.mass_g(), a.mass_g());
  EXPECT_EQ(b.species(), a.species());
  EXPECT_EQ(b.boxWidth_cm(), a.boxWidth_cm());
  EXPECT_EQ(b.configToml(), a.configToml());
  EXPECT_EQ(b.seed(), a.seed());
  EXPECT_EQ(b.framesPerPeriod(), a.framesPerPeriod());
  EXPECT_EQ(b.dt_s(), a.dt_s());
  EXPECT_EQ(b.hasContacts(), a.hasContacts());
  std::vector<double> x, y;
  Contacts ca, cb;
  for (std::size_t f = 0; f < a.frameCount(); ++f) {
    a.position_cm(f, x), b.position_cm(f, y);
    ASSERT_EQ(x, y) << f;
    a.velocity_cm_per_s(f, x), b.velocity_cm_per_s(f, y);
    ASSERT_EQ(x, y) << f;
    a.angle_rad(f, x), b.angle_rad(f, y);
    ASSERT_EQ(x, y) << f;
    a.omega_rad_per_s(f, x), b.omega_rad_per_s(f, y);
    ASSERT_EQ(x, y) << f;
    a.force_dyn(f, x), b.force_dyn(f, y);
    ASSERT_EQ(x, y) << f;
    if (a.hasContacts()) {
      a.contacts(f, ca), b.contacts(f, cb);
      ASSERT_EQ(ca.pair, cb.pair) << f;
      ASSERT_EQ(ca.normal_dyn, cb.normal_dyn) << f;
      ASSERT_EQ(ca.shear_dyn, cb.shear_dyn) << f;
      ASSERT_EQ(ca.branch_cm, cb.branch_cm) << f;
      ASSERT_EQ(ca.overlap_cm, cb.overlap_cm) << f;
    }
  }
  for (const char* g :
       {path::kBoxOffset, path::kBoxVelocity, path::kDrivePhase, path::kDriveFrequency}) {
    const Series sa = a.observable(g), sb = b.observable(g);
    ASSERT_GE(sa.size(), a.frameCount()) << g;
    ASSERT_EQ(sb.size(), a.frameCount()) << g;
    for (std::size_t k = 0; k < sb.size(); ++k) {
      ASSERT_EQ(sb.value[k], sa.value[k]) << g << " " << k;
      ASSERT_EQ(sb.step[k], sa.step[k]) << g << " " << k;
      ASSERT_EQ(sb.time_s[k], sa.time_s[k]) << g << " " << k;
    }
  }
  const std::size_t samples = trackSamples(a);
  ASSERT_EQ(trackSamples(b), samples);
  for (const char* g : {path::kKineticEnergy, path::kPotentialEnergy, path::kEnergyAudit,
                        path::kIntruderPosition, path::kIntruderVelocity}) {
    const Series sa = a.observable(g), sb = b.observable(g);
    ASSERT_EQ(sb.size(), samples) << g;
    ASSERT_EQ(sb.width, sa.width) << g;
    for (std::size_t k = 0; k < samples * sa.width; ++k) ASSERT_EQ(sb.value[k], sa.value[k]) << g;
    for (std::size_t k = 0; k < samples; ++k) ASSERT_EQ(sb.step[k], sa.step[k]) << g;
  }
}

// Opens with the default driver and no SWMR flag, as h5py and ParaView do.
bool opensPlainly(const std::string& path) {
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &func, &data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, func, data);
  if (file < 0) return false;
  H5Fclose(file);
  return true;
}

std::string bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void repairEveryCut(const Fixture& f) {
  const std::string cut = f.path + ".cut", repaired = f.path + ".repaired.h5";
  // Every third of the harness's cut lengths: the reader is tested at all
  // of them (cut_short_test.cpp); repair copies what it reads.
  const std::vector<std::uintmax_t> all = cutLengths(f);
  for (std::size_t k = 0; k < all.size(); k += 3) {
    const std::uintmax_t length = all[k];
    SCOPED_TRACE("cut to " + std::to_string(length) + " bytes");
    fs::copy_file(f.path, cut, fs::copy_options::overwrite_existing);
    fs::resize_file(cut, length);
    std::unique_ptr<Reader> reader;
    try {
      reader = std::make_unique<Reader>(cut);
    } catch (const Error&) {
      // What the reader refuses, repair refuses too, and writes nothing.
      fs::remove(repaired);
      EXPECT_THROW(repairTrajectory(cut, repaired), Error);
      EXPECT_FALSE(fs::exists(repaired));
      continue;
    }
    const std::string before = bytesOf(cut);
    const RepairSummary s = repairTrajectory(cut, repaired);
    EXPECT_EQ(bytesOf(cut), before);
    EXPECT_EQ(s.frames, reader->frameCount());
    EXPECT_EQ(s.input.cut_short, reader->fileState().cut_short);
    ASSERT_TRUE(opensPlainly(repaired));
    const Reader again(repaired);
    EXPECT_TRUE(again.fileState().closed_by_writer);
    EXPECT_FALSE(again.fileState().cut_short);
    expectSameFrames(*reader, again);
    EXPECT_NE(again.has(std::string(path::kParameters) + "/repaired_from"), false);
  }
  fs::remove(cut);
  fs::remove(repaired);
}

TEST(Repair, KilledRunBecomesAPlainFileWithEveryFrame) {
  Fixture f{out("repair_killed.h5"), {}};
  cut_harness::writeFramesAndDie(f.path, f.length_after);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_FALSE(opensPlainly(f.path));  // flagged open for SWMR writing
  const std::string repaired = f.path + ".repaired.h5";
  const RepairSummary s = repairTrajectory(f.path, repaired);
  EXPECT_FALSE(s.input.closed_by_writer);
  EXPECT_EQ(s.frames, static_cast<std::size_t>(cut_harness::kFrames));
  EXPECT_EQ(s.track_samples, static_cast<std::size_t>(cut_harness::kFrames));
  ASSERT_TRUE(opensPlainly(repaired));
  expectSameFrames(Reader(f.path), Reader(repaired));
  // h5dump, which refuses a file open for SWMR writing, reads it.
  const auto dump = ::shakebox::testing::runCommand("h5dump -H " + repaired);
  EXPECT_EQ(dump.exit_code, 0) << dump.output;
  fs::remove(repaired);
  fs::remove(f.path);
}

TEST(Repair, KilledRunCutAnywhereKeepsWhatTheReaderReads) {
  Fixture f{out("repair_cut_killed.h5"), {}};
  cut_harness::writeFramesAndDie(f.path, f.length_after);
  ASSERT_FALSE(HasFatalFailure());
  repairEveryCut(f);
  fs::remove(f.path);
}

TEST(Repair, FinishedRunCutAnywhereKeepsWhatTheReaderReads) {
  Fixture f{out("repair_cut_finished.h5"), {}};
  cut_harness::writeFrames(f.path, false, f.length_after);
  repairEveryCut(f);
  fs::remove(f.path);
}

TEST(Repair, InPlaceReplacesTheFileAndItsSidecar) {
  Fixture f{out("repair_in_place.h5"), {}};
  cut_harness::writeFramesAndDie(f.path, f.length_after);
  ASSERT_FALSE(HasFatalFailure());
  const std::uintmax_t length = f.length_after[10] + 100;
  fs::resize_file(f.path, length);
  const std::string copy = f.path + ".copy";
  fs::copy_file(f.path, copy);
  const RepairSummary s = repairInPlace(f.path);
  EXPECT_TRUE(s.input.cut_short);
  EXPECT_EQ(s.frames, cut_harness::framesWithin(f, length));
  ASSERT_TRUE(opensPlainly(f.path));
  expectSameFrames(Reader(copy), Reader(f.path));
  fs::path xmf(f.path);
  xmf.replace_extension(".xmf");
  const std::string sidecar = bytesOf(xmf.string());
  EXPECT_NE(sidecar.find(fs::path(f.path).filename().string() + ":/particles/all/position"),
            std::string::npos)
      << sidecar;
  EXPECT_EQ(sidecar.find(".repair.tmp"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(fs::path(f.path).parent_path()))
    EXPECT_EQ(entry.path().string().find(".repair.tmp"), std::string::npos) << entry.path();
  fs::remove(copy);
  fs::remove(xmf);
  fs::remove(f.path);
}

TEST(RepairCli, NeverOverwritesItsInputUnlessAsked) {
  Fixture f{out("repair_cli.h5"), {}};
  cut_harness::writeFramesAndDie(f.path, f.length_after);
  ASSERT_FALSE(HasFatalFailure());
  const std::string sb = ::shakebox::testing::shakebox() + " repair ";
  const std::string before = bytesOf(f.path);
  auto r = ::shakebox::testing::runCommand(sb + f.path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--in-place"), std::string::npos) << r.output;
  r = ::shakebox::testing::runCommand(sb + f.path + " -o " + f.path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = ::shakebox::testing::runCommand(sb + f.path + " -o " + f.path + " --in-place");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(bytesOf(f.path), before);
  const std::string repaired = f.path + ".fixed.h5";
  r = ::shakebox::testing::runCommand(sb + f.path + " -o " + repaired);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("30 complete frames"), std::string::npos) << r.output;
  EXPECT_EQ(bytesOf(f.path), before);
  EXPECT_TRUE(opensPlainly(repaired));
  r = ::shakebox::testing::runCommand(sb + f.path + " --in-place");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(opensPlainly(f.path));
  expectSameFrames(Reader(repaired), Reader(f.path));
  const std::string junk = f.path + ".junk";
  std::ofstream(junk) << "not hdf5";
  r = ::shakebox::testing::runCommand(sb + junk + " -o " + junk + ".h5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(junk + ".h5"));
  for (const std::string& p : {repaired, junk, f.path}) {
    fs::path xmf(p);
    xmf.replace_extension(".xmf");
    fs::remove(xmf);
    fs::remove(p);
  }
}

}  // namespace
}  // namespace shakebox::traj
