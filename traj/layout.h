#pragma once
// Names and units of the shakebox trajectory, an H5MD 1.1 file in two
// dimensions. Writer and reader share these so that the layout is stated once.
//
//   /h5md                         attrs version = [1,1]; groups author (name), creator (name,
//   version) /particles/all/box            attrs dimension = 2, boundary = ["none","none"];
//                                 dataset edges [2] = inner width, wall height (cm).
//                                 Periodic sides: boundary = ["periodic","none"], x of
//                                 the frames wrapped into [0, width); the intruder track
//                                 unwrapped (as far as the intruder travelled)
//   /particles/all/position       step [n] int64, time [n] s, value [n][N][2] cm   (lab frame)
//   /particles/all/velocity       ... value [n][N][2] cm s-1
//   /particles/all/angle          ... value [n][N] rad (counter-clockwise)
//   /particles/all/omega          ... value [n][N] rad s-1
//   /particles/all/force          ... value [n][N][2] dyn (total contact force; optional)
//   /particles/all/radius         [N] cm      (time-independent)
//   /particles/all/mass           [N] g
//   /particles/all/species        [N] int32   0 grain, 1 intruder, 2 wall
//   /particles/all/id             [N] int64   stable id = row index
//   /observables/box_offset       step, time, value [n] cm     (at the frames)
//   /observables/box_velocity     step, time, value [n] cm s-1 (at the frames)
//   /observables/drive_phase      step, time, value [n] rad    (φ at the frames, unwrapped)
//   /observables/drive_frequency  step, time, value [n] Hz     (f at the frames)
//   /observables/intruder_position step, time, value [m][2] cm (every track_interval_s; optional)
//   /observables/intruder_velocity step, time, value [m][2] cm s-1 (optional)
//   /observables/kinetic_energy   step, time, value [m][2] erg (translational, rotational)
//   /observables/potential_energy step, time, value [m][2] erg (gravitational, elastic)
//   /observables/energy_audit     step, time, value [m][4] erg, since shaking began: work of the
//                                 walls on the grains, dissipated by normal and by shear damping,
//                                 and the balance error ΔE − (work − dissipated)
//   /connectivity/contacts        the touching pairs of each frame (output.contacts; optional):
//                                 attrs particles_group = "/particles/all"
//     count                       step, time, value [n] int64: pairs in each frame
//     pair                        [M][2] int64 particle ids (first < second)
//     normal_force, shear_force   [M] dyn: F_N, F_S (SPEC §2; force on the first particle
//                                 F_N n + F_S t, n = branch/|branch|, t = (−n_y, n_x);
//                                 the second gets its negative)
//     branch                      [M][2] cm: r_first − r_second (lab frame)
//     overlap                     [M] cm: ξ = R_first + R_second − |branch|
//                                 Ragged: frame f's pairs are rows [Σ_{g<f} count[g], + count[f])
//                                 of the flat datasets, sorted by first id, then second. The
//                                 forces are those of the evaluation behind /particles/all/force
//                                 (at the predicted state of the frame's last step): summed over
//                                 each particle's pairs they are its force.
//   /parameters                   config (TOML text), seed, build_flags, frames_per_period,
//                                 frame_interval_s, dt_s (scalar datasets)
//
// Every value dataset carries a "unit" attribute. A file is written in SWMR
// mode and flushed after every frame, so that a killed run reads back up to
// its last complete frame.
#include <cstdint>

namespace shakebox::traj {

enum class Species : std::int32_t { Grain = 0, Intruder = 1, Wall = 2 };
// The codes as stored in /particles/all/species, for code comparing them.
inline constexpr std::int32_t kGrainCode = static_cast<std::int32_t>(Species::Grain);
inline constexpr std::int32_t kIntruderCode = static_cast<std::int32_t>(Species::Intruder);
inline constexpr std::int32_t kWallCode = static_cast<std::int32_t>(Species::Wall);

namespace path {
inline constexpr const char* kParticles = "/particles/all";
inline constexpr const char* kBox = "/particles/all/box";
inline constexpr const char* kPosition = "/particles/all/position";
inline constexpr const char* kVelocity = "/particles/all/velocity";
inline constexpr const char* kAngle = "/particles/all/angle";
inline constexpr const char* kOmega = "/particles/all/omega";
inline constexpr const char* kForce = "/particles/all/force";
inline constexpr const char* kRadius = "/particles/all/radius";
inline constexpr const char* kMass = "/particles/all/mass";
inline constexpr const char* kSpecies = "/particles/all/species";
inline constexpr const char* kId = "/particles/all/id";
inline constexpr const char* kObservables = "/observables";
inline constexpr const char* kBoxOffset = "/observables/box_offset";
inline constexpr const char* kBoxVelocity = "/observables/box_velocity";
inline constexpr const char* kDrivePhase = "/observables/drive_phase";
inline constexpr const char* kDriveFrequency = "/observables/drive_frequency";
inline constexpr const char* kIntruderPosition = "/observables/intruder_position";
inline constexpr const char* kIntruderVelocity = "/observables/intruder_velocity";
inline constexpr const char* kKineticEnergy = "/observables/kinetic_energy";
inline constexpr const char* kPotentialEnergy = "/observables/potential_energy";
inline constexpr const char* kEnergyAudit = "/observables/energy_audit";
inline constexpr const char* kConnectivity = "/connectivity";
inline constexpr const char* kContacts = "/connectivity/contacts";
inline constexpr const char* kContactCount = "/connectivity/contacts/count";
inline constexpr const char* kParameters = "/parameters";
}  // namespace path

}  // namespace shakebox::traj
