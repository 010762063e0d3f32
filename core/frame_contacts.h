#pragma once
// The contacts a run records with its frames (output.contacts): taking them
// from the engine just before the step whose forces a frame writes, and
// putting them in the trajectory's order.
#include <cstdint>
#include <vector>

#include "core/simulation.h"
#include "traj/contacts.h"

namespace shakebox {

// sim.advance(steps), with the pairs of its last step's force evaluation in
// `contacts` when that is not null (evaluated just before that step: the
// steps themselves are the same either way). Returns advance's largest
// overlap ratio.
double advanceRecordingContacts(Simulation& sim, std::int64_t steps,
                                std::vector<PairContact>* contacts);

// The pairs as the trajectory stores them: first id < second id, sorted by
// first, then second (a pair turned round keeps F_N and F_S, its branch
// changes sign: traj/contacts.h).
void trajectoryRows(const std::vector<PairContact>& pairs, traj::Contacts& out);

}  // namespace shakebox
