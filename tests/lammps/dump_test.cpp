// The text dump reader on LAMMPS's own output: gzip or plain alike, rows
// by id, a dump cut short read up to its last complete snapshot, and a
// dump lacking a column refused by name.
#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>

#include "lammps/data_file.h"
#include "lammps/dump.h"
#include "lammps/error.h"
#include "tests/common/temp_dir.h"
#include "tests/lammps/fixture.h"

namespace shakebox::lammps {
namespace {

namespace fs = std::filesystem;

std::string gunzip(const std::string& path) {
  gzFile in = gzopen(path.c_str(), "rb");
  std::string text;
  char buffer[1 << 16];
  for (int n; (n = gzread(in, buffer, sizeof buffer)) > 0;) text.append(buffer, n);
  gzclose(in);
  return text;
}

void expectSame(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.radius_cm, b.radius_cm);
  EXPECT_EQ(a.mass_g, b.mass_g);
  EXPECT_EQ(a.position_cm, b.position_cm);
  EXPECT_EQ(a.velocity_cm_per_s, b.velocity_cm_per_s);
  EXPECT_EQ(a.omega_rad_per_s, b.omega_rad_per_s);
}

TEST(TextDump, ReadsLammpsOutputAtTheStrobeSteps) {
  EXPECT_EQ(detectFormat(fixture::fixtureDump()), Format::TextDump);
  const auto dump = openTextDump(fixture::fixtureDump());
  const auto snaps = fixture::readAll(*dump);
  EXPECT_FALSE(dump->cutShort());
  const auto steps = fixture::fixtureStrobeSteps();
  ASSERT_EQ(snaps.size(), steps.size());
  const DataParticles data = readDataFile(fixture::fixtureDir() + "/data.lammps");
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const Snapshot& s = snaps[k];
    EXPECT_EQ(s.step, steps[k]);
    ASSERT_EQ(s.size(), data.size());
    ASSERT_EQ(s.position_cm.size(), 2 * data.size());
    ASSERT_EQ(s.omega_rad_per_s.size(), data.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_EQ(s.id[i], static_cast<std::int64_t>(i + 1));
      EXPECT_EQ(s.type[i], data.species[i] + 1);
      EXPECT_EQ(s.radius_cm[i], data.radius_cm[i]);
      EXPECT_NEAR(s.mass_g[i], data.mass_g[i], 1e-15 * data.mass_g[i]);
    }
  }
}

TEST(TextDump, PlainAndGzipReadAlike) {
  const testing::TempDir dir("shakebox_lammps_");
  const fs::path plain = dir.write("strobe.dump", gunzip(fixture::fixtureDump()));
  EXPECT_EQ(detectFormat(plain.string()), Format::TextDump);
  const auto a = fixture::readAll(*openTextDump(fixture::fixtureDump()));
  const auto b = fixture::readAll(*openTextDump(plain.string()));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) expectSame(a[k], b[k]);
}

TEST(TextDump, UnsortedRowsComeBackById) {
  const testing::TempDir dir("shakebox_lammps_");
  const auto path = dir.write("d.dump",
                              "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ss ss "
                              "pp\n0 1\n0 1\n0 1\nITEM: ATOMS vx vy x y radius type id\n"
                              "1 2 3 4 0.5 3 9\n5 6 7 8 0.25 1 4\n");
  const auto s = fixture::readAll(*openTextDump(path.string()));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].step, 5);
  EXPECT_EQ(s[0].id, (std::vector<std::int64_t>{4, 9}));
  EXPECT_EQ(s[0].type, (std::vector<std::int32_t>{1, 3}));
  EXPECT_EQ(s[0].position_cm, (std::vector<double>{7, 8, 3, 4}));
  EXPECT_EQ(s[0].velocity_cm_per_s, (std::vector<double>{5, 6, 1, 2}));
  EXPECT_TRUE(s[0].mass_g.empty());
  EXPECT_TRUE(s[0].omega_rad_per_s.empty());
}

TEST(TextDump, CutShortReadsItsCompleteSnapshots) {
  const testing::TempDir dir("shakebox_lammps_");
  const std::string text = gunzip(fixture::fixtureDump());
  const auto full = fixture::readAll(*openTextDump(fixture::fixtureDump()));
  // Where each snapshot after the first begins.
  std::vector<std::size_t> starts;
  for (std::size_t at = text.find("ITEM: TIMESTEP", 1); at != std::string::npos;
       at = text.find("ITEM: TIMESTEP", at + 1))
    starts.push_back(at);
  ASSERT_EQ(starts.size() + 1, full.size());
  for (std::size_t k = 0; k < starts.size(); ++k) {
    for (const std::size_t length : {starts[k], starts[k] + 7, starts[k] - 1, starts[k] - 40}) {
      SCOPED_TRACE("cut at byte " + std::to_string(length));
      const auto path = dir.write("cut.dump", text.substr(0, length));
      const auto dump = openTextDump(path.string());
      const auto snaps = fixture::readAll(*dump);
      // A cut at a snapshot's end keeps it; one inside it drops it.
      const std::size_t whole = length >= starts[k] ? k + 1 : k;
      ASSERT_EQ(snaps.size(), whole);
      EXPECT_EQ(dump->cutShort(), length != starts[k]);
      for (std::size_t j = 0; j < whole; ++j) expectSame(snaps[j], full[j]);
    }
  }
}

TEST(TextDump, CutGzipNeverPassesForData) {
  const testing::TempDir dir("shakebox_lammps_");
  std::ifstream in(fixture::fixtureDump(), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto full = fixture::readAll(*openTextDump(fixture::fixtureDump()));
  for (std::size_t length = 200; length < bytes.size(); length += bytes.size() / 7) {
    const auto path = dir.write("cut.dump.gz", bytes.substr(0, length));
    const auto dump = openTextDump(path.string());
    const auto snaps = fixture::readAll(*dump);
    EXPECT_TRUE(dump->cutShort()) << length;
    ASSERT_LT(snaps.size(), full.size());
    for (std::size_t j = 0; j < snaps.size(); ++j) expectSame(snaps[j], full[j]);
  }
}

TEST(TextDump, RefusesWhatItCannotRead) {
  const testing::TempDir dir("shakebox_lammps_");
  const auto no_radius = dir.write(
      "a.dump",
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff pp\n0 1\n0 1\n0 1\n"
      "ITEM: ATOMS id type x y vx vy\n1 1 0 0 0 0\n");
  try {
    openTextDump(no_radius.string())->next(*std::make_unique<Snapshot>());
    FAIL() << "read a dump without radii";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(no_radius.string()), std::string::npos) << e.what();
  }
  const auto backwards = dir.write(
      "b.dump",
      "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff pp\n0 1\n0 1\n0 1\n"
      "ITEM: ATOMS id type radius x y vx vy\n1 1 1 0 0 0 0\n"
      "ITEM: TIMESTEP\n3\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff pp\n0 1\n0 1\n0 1\n"
      "ITEM: ATOMS id type radius x y vx vy\n1 1 1 0 0 0 0\n");
  const auto dump = openTextDump(backwards.string());
  Snapshot s;
  EXPECT_TRUE(dump->next(s));
  EXPECT_THROW(dump->next(s), Error);
  EXPECT_EQ(detectFormat(dir.write("c.txt", "hello\n").string()), Format::NotLammps);
  EXPECT_EQ(detectFormat((dir.path() / "absent").string()), Format::NotLammps);
}

}  // namespace
}  // namespace shakebox::lammps
