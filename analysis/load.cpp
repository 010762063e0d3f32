#include "analysis/load.h"

#include <cmath>
#include <string>

#include "analysis/error.h"
#include "traj/box_frame.h"
#include "traj/layout.h"

namespace shakebox::analysis {

namespace {

// One observable sampled at the frames, checked against the frame times
// (traj/box_frame.h): absent, it is missing input (a measurement skipped);
// not matching the frames, an error.
std::vector<double> atFrames(const traj::Reader& reader, const char* group) {
  try {
    return traj::observableAtFrames(reader, group);
  } catch (const traj::MissingData& e) {
    throw MissingInput(e.what());
  } catch (const traj::FrameMismatch& e) {
    throw Error(e.what());
  }
}

}  // namespace

std::vector<double> frameBoxOffsets(const traj::Reader& reader) {
  return atFrames(reader, traj::path::kBoxOffset);
}

DriveSamples frameDrive(const traj::Reader& reader) {
  DriveSamples d;
  d.time_s = reader.frameTime_s();
  d.time_s.resize(reader.frameCount());
  d.box_offset_cm = atFrames(reader, traj::path::kBoxOffset);
  d.box_velocity_cm_per_s = atFrames(reader, traj::path::kBoxVelocity);
  d.phase_rad = atFrames(reader, traj::path::kDrivePhase);
  d.frequency_hz = atFrames(reader, traj::path::kDriveFrequency);
  return d;
}

StrobeSeries loadStrobes(const traj::Reader& reader, std::size_t strobe_offset,
                         std::vector<std::string>& warnings) {
  StrobeSeries s;
  s.box_width_cm = reader.boxWidth_cm();
  s.periodic_x = reader.periodicX();
  if (!std::isfinite(s.box_width_cm) || !(s.box_width_cm > 0.0)) {
    throw MissingInput(reader.path() + ": missing or invalid " + std::string(traj::path::kBox) +
                       "/edges (the box width is needed)");
  }
  s.radius_cm = reader.radius_cm();
  s.species = reader.species();
  int k = reader.framesPerPeriod();
  if (k <= 0) {
    warnings.push_back(
        "frames are not phase-locked to the drive (/parameters/frames_per_period absent or 0): "
        "every frame is taken as a strobe frame, and 'per period' means per frame interval");
    k = 1;
  }
  s.frames_per_period = k;
  s.strobe_offset = strobe_offset;
  const std::vector<double> offsets = frameBoxOffsets(reader);
  std::vector<double> frequency;
  if (reader.has(traj::path::kDriveFrequency))
    frequency = atFrames(reader, traj::path::kDriveFrequency);
  s.frame = strobeFrameIndices(reader.frameCount(), k, strobe_offset);
  std::vector<double> buffer;
  for (std::size_t f : s.frame) {
    reader.position_cm(f, buffer);
    for (std::size_t i = 0; i < s.particles(); ++i) buffer[2 * i + 1] -= offsets[f];
    s.position_cm.push_back(buffer);
    s.time_s.push_back(reader.frameTime_s()[f]);
    if (!frequency.empty()) s.frequency_hz.push_back(frequency[f]);
  }
  return s;
}

std::size_t intruderIndex(const traj::Reader& reader, std::vector<std::string>& warnings) {
  std::size_t found = kNoIntruder, count = 0;
  const auto& species = reader.species();
  for (std::size_t i = 0; i < species.size(); ++i) {
    if (species[i] != static_cast<std::int32_t>(traj::Species::Intruder)) continue;
    if (found == kNoIntruder) found = i;
    ++count;
  }
  if (count > 1) {
    warnings.push_back(std::to_string(count) + " particles of species 1 (intruder): the intruder " +
                       "measurements use the first, particle " + std::to_string(found));
  }
  return found;
}

IntruderResult loadIntruderHeight(const traj::Reader& reader, std::size_t intruder,
                                  std::vector<std::string>& warnings) {
  IntruderResult r;
  r.radius_cm = reader.radius_cm().at(intruder);
  if (reader.has(traj::path::kIntruderPosition)) {
    r.source = "track";
    const DriveModel drive = fitDrive(frameDrive(reader));
    const double tolerance = 1e-6 * std::max(1.0, std::abs(drive.amplitude_cm));
    if (drive.max_residual_cm > tolerance) {
      warnings.push_back("the frames' box offset departs from A sin(phase) by up to " +
                         std::to_string(drive.max_residual_cm) +
                         " cm (A = " + std::to_string(drive.amplitude_cm) +
                         " cm): the intruder heights between frames are approximate");
    }
    const traj::Series track = reader.observable(traj::path::kIntruderPosition);
    if (track.width != 2) {
      throw Error(reader.path() + ": " + traj::path::kIntruderPosition + " has " +
                  std::to_string(track.width) + " values per sample, expected 2");
    }
    std::size_t dropped = 0;
    for (std::size_t k = 0; k < track.size(); ++k) {
      double offset = 0.0;
      if (!boxOffsetAt(drive, track.time_s[k], offset)) {
        ++dropped;
        continue;
      }
      r.time_s.push_back(track.time_s[k]);
      r.x_cm.push_back(track.value[2 * k]);
      r.height_cm.push_back(track.value[2 * k + 1] - offset);
    }
    if (dropped > 0) {
      warnings.push_back(
          std::to_string(dropped) + " intruder track samples lie more than one " +
          "frame interval outside the frames and were dropped (no box offset there)");
    }
    return r;
  }
  r.source = "frames";
  warnings.push_back(std::string("no ") + traj::path::kIntruderPosition +
                     ": the intruder height is sampled at the frames only");
  const std::vector<double> offsets = frameBoxOffsets(reader);
  std::vector<double> buffer;
  for (std::size_t f = 0; f < reader.frameCount(); ++f) {
    reader.position_cm(f, buffer);
    r.time_s.push_back(reader.frameTime_s()[f]);
    r.x_cm.push_back(buffer[2 * intruder]);
    r.height_cm.push_back(buffer[2 * intruder + 1] - offsets[f]);
  }
  return r;
}

std::vector<RingSample> loadRingSamples(const traj::Reader& reader, std::size_t first_frame,
                                        std::size_t end_frame,
                                        const std::vector<std::array<double, 2>>& centres_box_cm,
                                        const RingOptions& options) {
  if (end_frame > reader.frameCount() || first_frame > end_frame ||
      centres_box_cm.size() != end_frame - first_frame) {
    throw Error(reader.path() + ": force ring frames [" + std::to_string(first_frame) + ", " +
                std::to_string(end_frame) + ") do not fit the file's " +
                std::to_string(reader.frameCount()) + " frames or the centres given");
  }
  for (const char* needed : {traj::path::kForce, traj::path::kVelocity}) {
    if (!reader.has(std::string(needed) + "/value")) {
      throw MissingInput(reader.path() + ": missing dataset " + std::string(needed) + "/value");
    }
  }
  const std::vector<double> offsets = frameBoxOffsets(reader);
  std::vector<RingSample> out;
  std::vector<double> position, velocity, force;
  for (std::size_t f = first_frame; f < end_frame; ++f) {
    reader.position_cm(f, position);
    reader.velocity_cm_per_s(f, velocity);
    reader.force_dyn(f, force);
    const auto& c = centres_box_cm[f - first_frame];
    out.push_back(ringSample(reader.frameTime_s()[f], position, velocity, force, reader.species(),
                             c[0], c[1] + offsets[f], options));
  }
  return out;
}

std::vector<std::array<double, 2>> intruderBoxPositions(const traj::Reader& reader,
                                                        std::size_t intruder,
                                                        std::size_t first_frame,
                                                        std::size_t end_frame) {
  const std::vector<double> offsets = frameBoxOffsets(reader);
  std::vector<std::array<double, 2>> out;
  std::vector<double> position;
  for (std::size_t f = first_frame; f < end_frame; ++f) {
    reader.position_cm(f, position);
    out.push_back({position[2 * intruder], position[2 * intruder + 1] - offsets[f]});
  }
  return out;
}

}  // namespace shakebox::analysis
