#pragma once
// Copies a trajectory's leading frames and track samples, as a reader reads
// them, into a new file: `shakebox repair` (traj/repair.h) and a resumed
// run's rebuilt trajectory (core/run.cpp) both start that way.
#include <atomic>
#include <cstddef>

#include "traj/reader.h"
#include "traj/writer.h"

namespace shakebox::traj {

// The setup that writes a file like `in`: its particles, box, optional
// groups and /parameters. Its spans point into `in`, which must outlive it.
WriterSetup setupLike(const Reader& in);

// Track samples (intruder track, energies, energy audit) that every track
// group of `in` holds, complete.
std::size_t trackSamples(const Reader& in);

// Appends frames [0, frames) and track samples [0, samples) of `in` to
// `out`, bit for bit: per-particle data, the frame observables, forces and
// contacts when `setup` has them. Throws traj::Error naming the file when
// `in` holds fewer; files::Interrupted when `stop` turns true (checked
// before each frame).
void copyFrames(const Reader& in, Writer& out, const WriterSetup& setup, std::size_t frames,
                std::size_t samples, const std::atomic<bool>* stop = nullptr);

}  // namespace shakebox::traj
