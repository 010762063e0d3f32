// The H5MD trajectory: what the writer puts in, the reader gives back, with
// its layout and units; broken and foreign files give clear errors.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/traj/sample_setup.h"
#include "traj/box_frame.h"
#include "traj/reader.h"
#include "traj/writer.h"

namespace shakebox::traj {
namespace {

std::string out(const std::string& name) {
  return std::string(SHAKEBOX_TEST_OUTPUT_DIR) + "/" + name;
}

// Three particles (grain, intruder, wall), `frames` frames with values that
// encode particle, frame and component.
void writeSample(const std::string& path, int frames, bool forces) {
  const std::vector<double> radius{1.0, 4.0, 1.0}, mass{6.28, 100.5, 6.28};
  const std::vector<std::int32_t> species{0, 1, 2};
  const WriterSetup setup = testing::sampleSetup(radius, mass, species, forces);
  Writer w(path, setup);
  for (int k = 0; k < frames; ++k) {
    std::vector<double> pos(6), vel(6), ang(3), om(3), f(6);
    for (int p = 0; p < 3; ++p) {
      pos[2 * p] = 100 * k + 10 * p + 0.25;
      pos[2 * p + 1] = 100 * k + 10 * p + 0.5;
      vel[2 * p] = -pos[2 * p];
      vel[2 * p + 1] = -pos[2 * p + 1];
      ang[p] = 0.1 * k + p;
      om[p] = -ang[p];
      f[2 * p] = 1e5 * k + p;
      f[2 * p + 1] = -1e5 * k - p;
    }
    Frame fr;
    fr.step = 1000 * k;
    fr.time_s = 0.05 * k;
    fr.position_cm = pos;
    fr.velocity_cm_per_s = vel;
    fr.angle_rad = ang;
    fr.omega_rad_per_s = om;
    if (forces) fr.force_dyn = f;
    fr.box_offset_cm = std::sin(k);
    fr.box_velocity_cm_per_s = std::cos(k);
    fr.drive_phase_rad = M_PI / 2 * k;
    fr.drive_frequency_hz = 2.8;
    w.appendFrame(fr);
    TrackSample s;
    s.step = 1000 * k;
    s.time_s = 0.05 * k;
    s.intruder_position_cm[0] = 30;
    s.intruder_position_cm[1] = 5 + k;
    s.kinetic_translational_erg = k;
    s.potential_gravitational_erg = 2 * k;
    w.appendTrack(s);
  }
  w.close();
}

TEST(Trajectory, ReadsBackWhatWasWritten) {
  const std::string path = out("roundtrip.h5");
  writeSample(path, 5, true);
  Reader r(path);
  EXPECT_EQ(r.particleCount(), 3u);
  EXPECT_EQ(r.frameCount(), 5u);
  EXPECT_EQ(r.radius_cm(), (std::vector<double>{1.0, 4.0, 1.0}));
  EXPECT_EQ(r.species(), (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_EQ(r.id(), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(r.boxWidth_cm(), 60.0);
  EXPECT_EQ(r.wallHeight_cm(), 180.0);
  EXPECT_EQ(r.frameStep()[3], 3000);
  EXPECT_DOUBLE_EQ(r.frameTime_s()[3], 0.15);
  EXPECT_EQ(r.seed(), 42u);
  EXPECT_EQ(r.framesPerPeriod(), 4);
  EXPECT_EQ(r.dt_s(), 5e-5);
  EXPECT_EQ(r.configToml(), "[box]\nwidth_cm = 60.0\n");
  std::vector<double> v;
  r.position_cm(3, v);
  EXPECT_EQ(v, (std::vector<double>{300.25, 300.5, 310.25, 310.5, 320.25, 320.5}));
  r.velocity_cm_per_s(2, v);
  EXPECT_EQ(v[5], -220.5);
  r.angle_rad(4, v);
  EXPECT_DOUBLE_EQ(v[2], 2.4);
  r.omega_rad_per_s(4, v);
  EXPECT_DOUBLE_EQ(v[2], -2.4);
  r.force_dyn(1, v);
  EXPECT_EQ(v[3], -100001.0);
  const Series offset = r.observable(path::kBoxOffset);
  ASSERT_EQ(offset.size(), 5u);
  EXPECT_EQ(offset.value[2], std::sin(2));
  EXPECT_EQ(offset.unit, "cm");
  const Series track = r.observable(path::kIntruderPosition);
  EXPECT_EQ(track.width, 2u);
  EXPECT_EQ(track.value[2 * 4 + 1], 9.0);
  EXPECT_EQ(r.observable(path::kKineticEnergy).unit, "erg");
  EXPECT_EQ(r.observable(path::kDriveFrequency).unit, "Hz");
}

TEST(Trajectory, ContactsReadBackFrameByFrame) {
  const std::string path = out("contacts.h5");
  const std::vector<double> radius{1.0, 4.0, 1.0}, mass{6.28, 100.5, 6.28};
  const std::vector<std::int32_t> species{0, 1, 2};
  WriterSetup setup = testing::sampleSetup(radius, mass, species, false);
  setup.contacts = true;
  {
    Writer w(path, setup);
    std::vector<double> pos(6, 0.0), vel(6, 0.0), ang(3, 0.0), om(3, 0.0);
    for (int k = 0; k < 3; ++k) {
      // Frame 1 has no contact; frames 0 and 2 have k + 1.
      Contacts c;
      for (int q = 0; k != 1 && q <= k; ++q) {
        c.pair.insert(c.pair.end(), {q, 2});
        c.normal_dyn.push_back(10.0 * k + q);
        c.shear_dyn.push_back(-q);
        c.branch_cm.insert(c.branch_cm.end(), {1.5, -0.5 * q});
        c.overlap_cm.push_back(0.01 * q);
      }
      Frame fr;
      fr.step = 10 * k;
      fr.time_s = 0.1 * k;
      fr.position_cm = pos;
      fr.velocity_cm_per_s = vel;
      fr.angle_rad = ang;
      fr.omega_rad_per_s = om;
      fr.contacts = c.rows();
      w.appendFrame(fr);
    }
    // Rows of unequal lengths are refused.
    Contacts bad;
    bad.pair = {0, 1};
    bad.normal_dyn = {1.0};
    Frame fr;
    fr.position_cm = pos;
    fr.velocity_cm_per_s = vel;
    fr.angle_rad = ang;
    fr.omega_rad_per_s = om;
    fr.contacts = bad.rows();
    EXPECT_THROW(w.appendFrame(fr), Error);
    w.close();
  }
  Reader r(path);
  ASSERT_TRUE(r.hasContacts());
  Contacts c;
  r.contacts(0, c);
  EXPECT_EQ(c.pair, (std::vector<std::int64_t>{0, 2}));
  r.contacts(1, c);
  EXPECT_EQ(c.size(), 0u);
  r.contacts(2, c);
  EXPECT_EQ(c.pair, (std::vector<std::int64_t>{0, 2, 1, 2, 2, 2}));
  EXPECT_EQ(c.normal_dyn, (std::vector<double>{20.0, 21.0, 22.0}));
  EXPECT_EQ(c.shear_dyn, (std::vector<double>{0.0, -1.0, -2.0}));
  EXPECT_EQ(c.branch_cm, (std::vector<double>{1.5, 0.0, 1.5, -0.5, 1.5, -1.0}));
  EXPECT_EQ(c.overlap_cm, (std::vector<double>{0.0, 0.01, 0.02}));
  EXPECT_THROW(r.contacts(3, c), Error);
  EXPECT_TRUE(r.has(std::string(path::kContacts) + "/normal_force"));

  // Without contacts: none, and a message that says how to get them.
  const std::string plain = out("no_contacts.h5");
  writeSample(plain, 2, false);
  Reader p(plain);
  EXPECT_FALSE(p.hasContacts());
  try {
    p.contacts(0, c);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("output.contacts = true"), std::string::npos) << e.what();
  }
}

TEST(Trajectory, LayoutIsH5md) {
  const std::string path = out("layout.h5");
  writeSample(path, 2, false);
  Reader r(path);
  for (const char* object :
       {"/h5md", "/h5md/author", "/h5md/creator", path::kBox, "/particles/all/position/step",
        "/particles/all/position/time", "/particles/all/position/value", path::kRadius, path::kMass,
        path::kSpecies, path::kId, path::kBoxOffset, "/parameters/config"})
    EXPECT_TRUE(r.has(object)) << object;
  EXPECT_FALSE(r.has(path::kForce));
  std::vector<double> v;
  try {
    r.force_dyn(0, v);
    FAIL() << "force of a file without forces";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/particles/all/force"), std::string::npos) << e.what();
  }
  // Units and H5MD attributes, read with the plain HDF5 API.
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  // H5MD's units module: a scalar, variable-length ASCII string.
  auto unitOf = [&](const char* object) {
    hid_t d = H5Dopen2(f, object, H5P_DEFAULT);
    hid_t a = H5Aopen(d, "unit", H5P_DEFAULT);
    hid_t t = H5Aget_type(a);
    EXPECT_GT(H5Tis_variable_str(t), 0) << object;
    EXPECT_EQ(H5Tget_cset(t), H5T_CSET_ASCII) << object;
    char* text = nullptr;
    H5Aread(a, t, &text);
    const std::string s = text != nullptr ? text : "";
    H5free_memory(text);
    H5Tclose(t);
    H5Aclose(a);
    H5Dclose(d);
    return s;
  };
  EXPECT_EQ(unitOf("/particles/all/position/value"), "cm");
  EXPECT_EQ(unitOf("/particles/all/velocity/value"), "cm s-1");
  EXPECT_EQ(unitOf("/particles/all/position/time"), "s");
  EXPECT_EQ(unitOf("/particles/all/radius"), "cm");
  EXPECT_EQ(unitOf("/particles/all/mass"), "g");
  hid_t h5md = H5Gopen2(f, "/h5md", H5P_DEFAULT);
  int version[2] = {0, 0};
  hid_t a = H5Aopen(h5md, "version", H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_INT, version);
  EXPECT_EQ(version[0], 1);
  EXPECT_EQ(version[1], 1);
  H5Aclose(a);
  H5Gclose(h5md);
  H5Fclose(f);
  EXPECT_TRUE(std::filesystem::exists(out("layout.xmf")));
}

TEST(Trajectory, FrameOutOfRangeIsAClearError) {
  const std::string path = out("range.h5");
  writeSample(path, 2, false);
  Reader r(path);
  std::vector<double> v;
  try {
    r.position_cm(2, v);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2 is out of range"), std::string::npos) << e.what();
  }
}

TEST(Trajectory, MissingFileNotHdf5AndForeignHdf5AreClearErrors) {
  auto message = [](const std::string& path) {
    try {
      Reader r(path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(out("does-not-exist.h5")).find("cannot open the file"), std::string::npos);
  {
    std::ofstream text(out("text.h5"));
    text << "x_cm,y_cm\n1,2\n";
  }
  EXPECT_NE(message(out("text.h5")).find("not an HDF5 file"), std::string::npos);
  {
    hid_t f = H5Fcreate(out("foreign.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    hid_t g = H5Gcreate2(f, "/something_else", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(g);
    H5Fclose(f);
  }
  EXPECT_NE(message(out("foreign.h5")).find("missing group /particles/all"), std::string::npos)
      << message(out("foreign.h5"));
}

// The box frame: lab-frame y less that frame's box offset, x as it is.
TEST(BoxFrame, SubtractsThatFramesBoxOffset) {
  const std::string path = out("box_frame.h5");
  writeSample(path, 5, false);
  const Reader r(path);
  const BoxFrame f = boxFrame(r, 3);
  EXPECT_EQ(f.box_offset_cm, std::sin(3));
  EXPECT_DOUBLE_EQ(f.time_s, 0.15);
  std::vector<double> lab;
  r.position_cm(3, lab);
  ASSERT_EQ(f.x_cm.size(), 3u);
  for (std::size_t p = 0; p < 3; ++p) {
    EXPECT_EQ(f.x_cm[p], lab[2 * p]);
    EXPECT_EQ(f.y_cm[p], lab[2 * p + 1] - std::sin(3));
  }
  EXPECT_THROW(boxFrame(r, 5), Error);
}

// A missing offset is refused, never read as 0; so are offsets that are not
// at the frames' times.
TEST(BoxFrame, AMissingOrMisplacedOffsetIsRefusedNamingTheDataset) {
  const std::string missing = out("box_frame_missing.h5");
  writeSample(missing, 3, false);
  {
    hid_t f = H5Fopen(missing.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, path::kBoxOffset, H5P_DEFAULT), 0);
    H5Fclose(f);
  }
  try {
    boxFrame(Reader(missing), 1);
    FAIL() << "a frame without its box offset";
  } catch (const MissingData& e) {
    EXPECT_NE(std::string(e.what()).find(path::kBoxOffset), std::string::npos) << e.what();
  }
  const std::string shifted = out("box_frame_shifted.h5");
  writeSample(shifted, 3, false);
  {
    hid_t f = H5Fopen(shifted.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const std::string time = std::string(path::kBoxOffset) + "/time";
    hid_t d = H5Dopen2(f, time.c_str(), H5P_DEFAULT);
    ASSERT_GE(d, 0);
    const double later[3] = {0.0, 0.06, 0.1};
    ASSERT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, later), 0);
    H5Dclose(d);
    H5Fclose(f);
  }
  try {
    boxFrame(Reader(shifted), 0);
    FAIL() << "box offsets at other times than the frames";
  } catch (const FrameMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("sample 1 is at t = 0.06"), std::string::npos) << e.what();
  }
}

// Files cut short: cut_short_test.cpp.

TEST(Trajectory, UnwritablePathIsAClearError) {
  WriterSetup setup;
  try {
    Writer w("/nonexistent-folder/x.h5", setup);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/x.h5"), std::string::npos);
  }
}

}  // namespace
}  // namespace shakebox::traj
