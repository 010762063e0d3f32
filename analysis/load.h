#pragma once
// Builds the plain inputs of the measurements from a trajectory
// (traj::Reader). Lab-frame positions become box-frame heights by subtracting
// /observables/box_offset at each frame; x is unchanged.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/force_ring.h"
#include "analysis/intruder.h"
#include "analysis/strobe.h"
#include "traj/reader.h"

namespace shakebox::analysis {

// Box offset at each frame (/observables/box_offset, matched to the frames by
// index and checked by time). Throws analysis::Error naming the dataset when
// it is absent, shorter than the frames or at other times.
std::vector<double> frameBoxOffsets(const traj::Reader& reader);

// The frames' drive (/observables/box_offset, box_velocity, drive_phase,
// drive_frequency), one sample per frame. Throws naming a missing dataset.
DriveSamples frameDrive(const traj::Reader& reader);

// Strobe frames offset, offset + k, ... (k = frames per period; a file whose
// frames are not phase-locked, k = 0, takes every frame, with a warning).
// Drive frequency is filled when /observables/drive_frequency exists.
StrobeSeries loadStrobes(const traj::Reader& reader, std::size_t strobe_offset,
                         std::vector<std::string>& warnings);

// Index of the intruder (first particle of species 1), or npos. A second
// intruder is reported in `warnings`.
inline constexpr std::size_t kNoIntruder = static_cast<std::size_t>(-1);
std::size_t intruderIndex(const traj::Reader& reader, std::vector<std::string>& warnings);

// The intruder's height above the floor: from /observables/intruder_position
// when present (every track_interval_s), with the box offset at the track
// times reconstructed as A sin φ(t) (analysis/intruder.h DriveModel); else from
// the intruder's row of the frames minus the frames' box offset. Fills time_s,
// height_cm, x_cm, source and radius_cm. Throws naming a missing dataset.
IntruderResult loadIntruderHeight(const traj::Reader& reader, std::size_t intruder,
                                  std::vector<std::string>& warnings);

// The ring around a centre given per frame in the BOX frame (x, y above the
// floor), for frames [first_frame, end_frame): force, velocity and position of
// each frame, centre moved to the lab frame with that frame's box offset.
// Throws naming /particles/all/force (or velocity) when absent.
std::vector<RingSample> loadRingSamples(const traj::Reader& reader, std::size_t first_frame,
                                        std::size_t end_frame,
                                        const std::vector<std::array<double, 2>>& centres_box_cm,
                                        const RingOptions& options);

// The intruder's box-frame position at frames [first_frame, end_frame).
std::vector<std::array<double, 2>> intruderBoxPositions(const traj::Reader& reader,
                                                        std::size_t intruder,
                                                        std::size_t first_frame,
                                                        std::size_t end_frame);

}  // namespace shakebox::analysis
