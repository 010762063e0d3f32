#pragma once
// The cut-short harness: a trajectory of known frames written by a writer
// that finishes or is killed (SIGKILL, in a child), the file's length after
// each frame, and the lengths to cut it to. cut_short_test.cpp reads the
// cut files back; repair_test.cpp repairs them.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "tests/traj/sample_setup.h"
#include "traj/writer.h"

namespace shakebox::traj::cut_harness {

namespace fs = std::filesystem;

inline std::string out(const std::string& name) {
  return std::string(SHAKEBOX_TEST_OUTPUT_DIR) + "/" + name + "." + std::to_string(::getpid());
}

inline constexpr int kParticles = 40;
inline constexpr int kFrames = 30;

inline double positionOf(int frame, int particle, int component) {
  return 1000.0 * frame + 10.0 * particle + 0.25 * (component + 1);
}

// Frame k's contacts: k % 4 of them (none in every fourth frame), values
// that encode frame and row.
inline Contacts contactsOf(int frame) {
  Contacts c;
  for (int q = 0; q < frame % 4; ++q) {
    c.pair.insert(c.pair.end(), {q, q + 1 + frame % 7});
    c.normal_dyn.push_back(1000.0 * frame + q);
    c.shear_dyn.push_back(-1000.0 * frame - q);
    c.branch_cm.insert(c.branch_cm.end(), {0.5 * frame, 0.25 * q});
    c.overlap_cm.push_back(0.001 * (frame + q));
  }
  return c;
}

// Writes kFrames frames (with forces and a track sample each) and records
// the file's length after each frame was appended. `die` ends the process
// with SIGKILL instead of closing, as a killed run would.
inline void writeFrames(const std::string& path, bool die,
                        std::vector<std::uintmax_t>& length_after,
                        std::ostream* lengths_log = nullptr) {
  const std::vector<double> radius(kParticles, 1.0), mass(kParticles, 6.28);
  const std::vector<std::int32_t> species(kParticles, 0);
  WriterSetup setup = testing::sampleSetup(radius, mass, species, true);
  setup.contacts = true;
  Writer writer(path, setup);
  std::vector<double> pos(2 * kParticles), vel(2 * kParticles), ang(kParticles), om(kParticles),
      force(2 * kParticles);
  for (int k = 0; k < kFrames; ++k) {
    for (int p = 0; p < kParticles; ++p) {
      for (int c = 0; c < 2; ++c) {
        pos[2 * p + c] = positionOf(k, p, c);
        vel[2 * p + c] = -positionOf(k, p, c);
        force[2 * p + c] = 3.0 * positionOf(k, p, c);
      }
      ang[p] = 0.5 * k + p;
      om[p] = -ang[p];
    }
    Frame frame;
    frame.step = 100 * (k + 1);
    frame.time_s = 0.005 * (k + 1);
    frame.position_cm = pos;
    frame.velocity_cm_per_s = vel;
    frame.angle_rad = ang;
    frame.omega_rad_per_s = om;
    frame.force_dyn = force;
    frame.box_offset_cm = std::sin(k);
    frame.box_velocity_cm_per_s = std::cos(k);
    frame.drive_phase_rad = 0.5 * k;
    frame.drive_frequency_hz = 2.8;
    const Contacts contacts = contactsOf(k);
    frame.contacts = contacts.rows();
    TrackSample sample;
    sample.step = frame.step;
    sample.time_s = frame.time_s;
    sample.intruder_position_cm[1] = k;
    sample.kinetic_translational_erg = 2.0 * k;
    writer.appendTrack(sample);
    writer.appendFrame(frame);
    length_after.push_back(fs::file_size(path));
    if (lengths_log != nullptr) *lengths_log << length_after.back() << std::endl;
  }
  if (die) ::raise(SIGKILL);
  writer.close();
}

// The same in a child process that is killed mid-run; the lengths reach the
// parent through a file, one per line, written as they come.
inline void writeFramesAndDie(const std::string& path, std::vector<std::uintmax_t>& length_after) {
  const std::string lengths_path = path + ".lengths";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::ofstream lengths_file(lengths_path);
    std::vector<std::uintmax_t> lengths;
    try {
      writeFrames(path, true, lengths, &lengths_file);
    } catch (...) {
    }
    ::_exit(3);  // reached only when the writer threw
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
  std::ifstream lengths_file(lengths_path);
  for (std::uintmax_t n = 0; lengths_file >> n;) length_after.push_back(n);
  ASSERT_EQ(length_after.size(), static_cast<std::size_t>(kFrames));
  fs::remove(lengths_path);
}

struct Fixture {
  std::string path;
  std::vector<std::uintmax_t> length_after;  // file length after frame k
};

// Frames the file held whole when it was `length` bytes long.
inline std::size_t framesWithin(const Fixture& f, std::uintmax_t length) {
  std::size_t n = 0;
  while (n < f.length_after.size() && f.length_after[n] <= length) ++n;
  return n;
}

// Cut lengths: every frame's end and one byte short of it, the very start,
// and seeded random lengths across the whole file.
inline std::vector<std::uintmax_t> cutLengths(const Fixture& f) {
  std::vector<std::uintmax_t> lengths{0, 8, 512, 4096};
  for (std::uintmax_t end : f.length_after) {
    lengths.push_back(end);
    lengths.push_back(end - 1);
  }
  const std::uintmax_t full = fs::file_size(f.path);
  lengths.push_back(full);
  lengths.push_back(full - 1);
  std::mt19937_64 rng(2026);
  std::uniform_int_distribution<std::uintmax_t> anywhere(0, full);
  for (int k = 0; k < 40; ++k) lengths.push_back(anywhere(rng));
  std::sort(lengths.begin(), lengths.end());
  lengths.erase(std::unique(lengths.begin(), lengths.end()), lengths.end());
  return lengths;
}

}  // namespace shakebox::traj::cut_harness
