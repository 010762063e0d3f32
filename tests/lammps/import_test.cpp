// LAMMPS's frames as a shakebox trajectory: positions as dumped, the box's
// motion from the run's config (checked against the walls), phase-locked
// strobes; the same frames from a dump h5md; `shakebox analyze` and
// `render` on them; a wrong config refused.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/config.h"
#include "core/drive.h"
#include "core/run.h"
#include "lammps/dump.h"
#include "lammps/error.h"
#include "lammps/import.h"
#include "tests/common/command.h"
#include "tests/common/temp_dir.h"
#include "tests/lammps/fixture.h"
#include "traj/reader.h"

namespace shakebox::lammps {
namespace {

namespace fs = std::filesystem;

ImportRequest fixtureImport(const fs::path& out) {
  ImportRequest r;
  r.dump_path = fixture::fixtureDump();
  r.config_path = fixture::fixtureDir() + "/config.toml";
  r.config = loadConfig(r.config_path);
  r.output_path = out.string();
  return r;
}

TEST(Import, FramesAsDumpedBoxAsTheConfigDrivesIt) {
  const shakebox::testing::TempDir dir("shakebox_lammps_");
  const ImportRequest request = fixtureImport(dir.path() / "t.h5");
  const ImportSummary s = importLammps(request);
  const auto snaps = fixture::readAll(*openTextDump(fixture::fixtureDump()));
  EXPECT_EQ(s.format, Format::TextDump);
  EXPECT_EQ(s.frames, snaps.size());
  EXPECT_EQ(s.frames_per_period, 1);
  EXPECT_FALSE(s.cut_short);
  // The walls moved as the deck's ramp drive says, to the dump's rounding.
  EXPECT_LT(s.wall_mismatch_cm, 1e-10);
  const traj::Reader r(request.output_path);
  ASSERT_EQ(r.frameCount(), snaps.size());
  EXPECT_EQ(r.framesPerPeriod(), 1);
  EXPECT_EQ(r.boxWidth_cm(), request.config.box.width_cm);
  const Drive drive(driveSpec(request.config));
  const traj::Series offset = r.observable(traj::path::kBoxOffset);
  const traj::Series phase = r.observable(traj::path::kDrivePhase);
  std::vector<double> pos, vel, omega;
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const double t = static_cast<double>(snaps[k].step) * request.config.run.dt_s;
    EXPECT_EQ(r.frameStep()[k], snaps[k].step);
    EXPECT_EQ(r.frameTime_s()[k], t);
    EXPECT_EQ(offset.value[k], drive.offset_cm(t));
    // Strobe frames: the first step at or after a multiple of 2 pi.
    EXPECT_NEAR(phase.value[k], 2.0 * M_PI * static_cast<double>(k), 2.0 * M_PI * 3.2 * 5e-5);
    EXPECT_GE(phase.value[k], 2.0 * M_PI * static_cast<double>(k) * (1 - 1e-12));
    r.position_cm(k, pos);
    r.velocity_cm_per_s(k, vel);
    r.omega_rad_per_s(k, omega);
    EXPECT_EQ(pos, snaps[k].position_cm);
    EXPECT_EQ(vel, snaps[k].velocity_cm_per_s);
    EXPECT_EQ(omega, snaps[k].omega_rad_per_s);
  }
  for (std::size_t i = 0; i < snaps[0].size(); ++i) {
    EXPECT_EQ(r.species()[i], snaps[0].type[i] - 1);
    EXPECT_EQ(r.radius_cm()[i], snaps[0].radius_cm[i]);
    EXPECT_EQ(r.mass_g()[i], snaps[0].mass_g[i]);
  }
}

TEST(Import, AnotherDriveIsRefused) {
  const shakebox::testing::TempDir dir("shakebox_lammps_");
  ImportRequest request = fixtureImport(dir.path() / "t.h5");
  request.config.box.ramp_s = 0.0;  // constant 2.6 Hz: not what the walls did
  try {
    importLammps(request);
    FAIL() << "imported with the wrong drive";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is it the run's config"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(request.output_path));
}

// A dump h5md file as LAMMPS's H5MD package writes it (ch5md): creator
// "lammps", position, velocity and species as time series of the group
// "all", a time-dependent box; no radii.
void writeH5mdDump(const std::string& path, const std::vector<Snapshot>& snaps,
                   bool species_fixed) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  auto group = [](hid_t parent, const char* name) {
    return H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  };
  auto text = [](hid_t object, const char* name, const char* value) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, std::strlen(value) + 1);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, value);
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
  };
  auto dataset = [](hid_t parent, const char* name, hid_t type, std::vector<hsize_t> dims,
                    const void* data) {
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t set = H5Dcreate2(parent, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(set);
    H5Sclose(space);
  };
  const hsize_t n = snaps.size(), atoms = snaps[0].size();
  std::vector<std::int64_t> step;
  std::vector<double> time, position, velocity;
  std::vector<std::int32_t> type;
  for (const Snapshot& s : snaps) {
    step.push_back(s.step);
    time.push_back(static_cast<double>(s.step) * 5e-5);
    position.insert(position.end(), s.position_cm.begin(), s.position_cm.end());
    velocity.insert(velocity.end(), s.velocity_cm_per_s.begin(), s.velocity_cm_per_s.end());
    type.insert(type.end(), s.type.begin(), s.type.end());
  }
  const hid_t h5md = group(file, "h5md");
  const hid_t creator = group(h5md, "creator");
  text(creator, "name", "lammps");
  text(creator, "version", "29 Sep 2021");
  const hid_t particles = group(file, "particles");
  const hid_t all = group(particles, "all");
  auto series = [&](const char* name, hid_t t, std::vector<hsize_t> dims, const void* data) {
    const hid_t g = group(all, name);
    dataset(g, "step", H5T_NATIVE_INT64, {n}, step.data());
    dataset(g, "time", H5T_NATIVE_DOUBLE, {n}, time.data());
    dataset(g, "value", t, dims, data);
    H5Gclose(g);
  };
  series("position", H5T_NATIVE_DOUBLE, {n, atoms, 2}, position.data());
  series("velocity", H5T_NATIVE_DOUBLE, {n, atoms, 2}, velocity.data());
  if (species_fixed)
    dataset(all, "species", H5T_NATIVE_INT32, {atoms}, snaps[0].type.data());
  else
    series("species", H5T_NATIVE_INT32, {n, atoms}, type.data());
  const hid_t box = group(all, "box");
  std::vector<double> edges(2 * n, 40.0);
  const hid_t edge = group(box, "edges");
  dataset(edge, "step", H5T_NATIVE_INT64, {n}, step.data());
  dataset(edge, "value", H5T_NATIVE_DOUBLE, {n, 2}, edges.data());
  for (hid_t g : {edge, box, all, particles, creator, h5md}) H5Gclose(g);
  H5Fclose(file);
}

TEST(Import, DumpH5mdGivesTheSameTrajectory) {
  const shakebox::testing::TempDir dir("shakebox_lammps_");
  const auto snaps = fixture::readAll(*openTextDump(fixture::fixtureDump()));
  for (const bool fixed : {false, true}) {
    const std::string h5 = (dir.path() / (fixed ? "fixed.h5" : "dump.h5")).string();
    writeH5mdDump(h5, snaps, fixed);
    EXPECT_EQ(detectFormat(h5), Format::H5md);
    ImportRequest request = fixtureImport(dir.path() / "from_h5md.h5");
    request.dump_path = h5;
    // No radii in a dump h5md: the data file is needed, and named.
    try {
      importLammps(request);
      FAIL() << "imported a dump h5md without radii";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--lammps-data"), std::string::npos) << e.what();
    }
    request.data_path = fixture::fixtureDir() + "/data.lammps";
    const ImportSummary s = importLammps(request);
    EXPECT_EQ(s.format, Format::H5md);
    EXPECT_EQ(s.frames, snaps.size());
    EXPECT_EQ(s.frames_per_period, 1);
    const traj::Reader r(request.output_path);
    std::vector<double> pos;
    for (std::size_t k = 0; k < snaps.size(); ++k) {
      r.position_cm(k, pos);
      EXPECT_EQ(pos, snaps[k].position_cm);
    }
    for (std::size_t i = 0; i < snaps[0].size(); ++i) {
      EXPECT_EQ(r.radius_cm()[i], snaps[0].radius_cm[i]);
      EXPECT_NEAR(r.mass_g()[i], snaps[0].mass_g[i], 1e-15 * snaps[0].mass_g[i]);
    }
  }
}

TEST(AnalyzeCli, AnalysesALammpsDumpAndRendersIt) {
  const shakebox::testing::TempDir dir("shakebox_lammps_");
  const std::string sb = shakebox::testing::shakebox();
  const std::string analysis = (dir.path() / "a.h5").string();
  auto r = shakebox::testing::runCommand(sb + " analyze " + fixture::fixtureDump() + " -o " +
                                         analysis + " --from-period 0 --periods 8");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("LAMMPS text dump: 10 frames of 85 atoms, 1 a period"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("velocity field"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ramp (plane"), std::string::npos) << r.output;
  // The temporary trajectory is named nowhere, and gone.
  EXPECT_EQ(r.output.find("shakebox-lammps-"), std::string::npos) << r.output;
  for (const char* what : {"field", "plot --what flux", "plot --what height"}) {
    r = shakebox::testing::runCommand(sb + " render " + what + " " + analysis + " -o " +
                                      (dir.path() / "p.png").string());
    EXPECT_EQ(r.exit_code, 0) << what << ": " << r.output;
  }
  // A dump away from its config: the config is asked for by name.
  fs::copy_file(fixture::fixtureDump(), dir.path() / "alone.dump.gz");
  r = shakebox::testing::runCommand(sb + " analyze " + (dir.path() / "alone.dump.gz").string() +
                                    " -o " + (dir.path() / "b.h5").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--config"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "b.h5"));
  r = shakebox::testing::runCommand(sb + " analyze " + (dir.path() / "alone.dump.gz").string() +
                                    " -o " + (dir.path() / "b.h5").string() + " --config " +
                                    fixture::fixtureDir() + "/config.toml --periods 4 " +
                                    "--from-period 2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace shakebox::lammps
