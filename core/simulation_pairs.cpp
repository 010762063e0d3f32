// The arrays that follow the pair list (Simulation::resizePairArrays), made
// once per build: where each block's pairs start and how far they reach,
// each pair's effective mass; and, for a step alone on threads, the parts of
// the list and who owns each particle (Simulation::assignParts), made by the
// first such step after a build: steps in flight do not use them, and at
// 10^6 grains on two threads they took 7 of the build's 56 ms.
//
// With threads every pass runs on them: at 10^6 grains the passes over all
// pairs took ~2.5 % of a two-thread run's time on one thread while the
// other waited (perf). Each result is per block, per pair or per particle,
// or a running sum over parts or ranges in their order: the same arrays on
// any thread count.
#include "core/simulation.h"

#include <omp.h>

#include <algorithm>

namespace shakebox {

namespace {
// Below this many pairs the passes stay on one thread (a team costs more
// than it saves).
constexpr std::size_t kThreadedPairsFrom = 1 << 15;
}  // namespace

void Simulation::buildPairList(int buffer, bool ahead_of_need) {
  if (options_.observer != nullptr) options_.observer->pairListBuildStarts();
  const Predicted& at = pred_[buffer];
  neighbors_.build(px_.data(), at.y, at.offset_cm, options_.threads);
  resizePairArrays();
  if (options_.observer != nullptr) options_.observer->pairListBuildEnds(ahead_of_need);
}

void Simulation::resizePairArrays() {
  const std::size_t pairs = neighbors_.pairCount();
  const std::uint32_t* first = neighbors_.first().data();
  const std::uint32_t* second = neighbors_.second().data();
  const std::size_t blocks = (n_ + kParticleBlock - 1) / kParticleBlock;
  const int team = pairs >= kThreadedPairsFrom ? std::max(1, options_.threads) : 1;
  // Where each block's pairs start (pairs are sorted by their first id),
  // and how far the pairs of blocks 0 … b reach: each block's own reach,
  // then the running maximum.
  block_start_.resize(blocks + 1);
  block_reach_.resize(blocks);
  block_start_[blocks] = pairs;
  // Each listed pair's effective mass, once per build instead of a division
  // per touching pair and step (the same expression, so the same bytes).
  pair_m_eff_.resize(pairs);
#pragma omp parallel num_threads(team) if (team > 1)
  {
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b)
      block_start_[b] = static_cast<std::size_t>(
          std::lower_bound(first, first + pairs, static_cast<std::uint32_t>(b * kParticleBlock)) -
          first);
#pragma omp for schedule(static) nowait
    for (std::size_t b = 0; b < blocks; ++b) {
      std::size_t reach = std::min((b + 1) * kParticleBlock, dynamic_);
      for (std::size_t k = block_start_[b]; k < block_start_[b + 1]; ++k)
        if (second[k] < dynamic_) reach = std::max<std::size_t>(reach, second[k] + 1);
      block_reach_[b] = reach;
    }
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < pairs; ++k)
      pair_m_eff_[k] = 1.0 / (inv_mass_[first[k]] + inv_mass_[second[k]]);
  }
  for (std::size_t b = 1; b < blocks; ++b)
    block_reach_[b] = std::max(block_reach_[b], block_reach_[b - 1]);
  for (auto* sums : {&block_normal_, &block_shear_})
    for (auto& v : *sums)
      if (v.size() < blocks) v.resize(blocks);
  parts_fresh_ = false;
}

void Simulation::assignParts() {
  parts_fresh_ = true;
  const std::size_t pairs = neighbors_.pairCount();
  const std::uint32_t* first = neighbors_.first().data();
  const std::uint32_t* second = neighbors_.second().data();
  const std::size_t blocks = block_start_.size() - 1;
  const int team = pairs >= kThreadedPairsFrom ? std::max(1, options_.threads) : 1;
  // Parts of whole blocks with about equal numbers of pairs, and who owns
  // each particle (see computeForces): the one part whose pairs name it,
  // else shared (or nobody).
  const auto parts = std::min<std::size_t>(static_cast<std::size_t>(options_.threads), kNobody);
  part_block_.resize(parts + 1);
  part_block_[0] = 0;
  for (std::size_t part = 1; part <= parts; ++part) {
    std::size_t b = part_block_[part - 1];
    while (b < blocks && block_start_[b] < pairs * part / parts) ++b;
    part_block_[part] = part == parts ? blocks : b;
  }
  auto pairsOf = [&](std::size_t part) {
    return std::pair{block_start_[part_block_[part]], block_start_[part_block_[part + 1]]};
  };
  if (named_by_part_.size() < parts) named_by_part_.resize(parts);
#pragma omp parallel for num_threads(team) schedule(static, 1) if (team > 1)
  for (std::size_t part = 0; part < parts; ++part) {
    std::vector<std::uint8_t>& named = named_by_part_[part];
    named.assign(n_, 0);
    const auto [begin, end] = pairsOf(part);
    for (std::size_t k = begin; k < end; ++k) {
      named[first[k]] = 1;
      named[second[k]] = 1;
    }
  }
  // Owners by ranges of particles; the shared ones in id order, each
  // range's after those of the ranges before it.
  owner_.resize(n_);
  shared_index_.resize(n_);
  shared_before_.assign(static_cast<std::size_t>(team) + 1, 0);
#pragma omp parallel num_threads(team) if (team > 1)
  {
    const auto range = static_cast<std::size_t>(omp_get_thread_num());
    const auto ranges = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t begin = n_ * range / ranges, end = n_ * (range + 1) / ranges;
    std::size_t shared_here = 0;
    for (std::size_t p = begin; p < end; ++p) {
      std::uint16_t owner = kNobody;
      for (std::size_t part = 0; part < parts; ++part)
        if (named_by_part_[part][p] != 0)
          owner = owner == kNobody ? static_cast<std::uint16_t>(part) : kShared;
      owner_[p] = owner;
      shared_here += owner == kShared;
    }
    shared_before_[range + 1] = shared_here;
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t r = 0; r < ranges; ++r) shared_before_[r + 1] += shared_before_[r];
      shared_.resize(shared_before_[ranges]);
    }
    auto s = static_cast<std::uint32_t>(shared_before_[range]);
    for (auto p = static_cast<std::uint32_t>(begin); p < end; ++p)
      if (owner_[p] == kShared) {
        shared_index_[p] = s;
        shared_[s++] = p;
      }
  }
  // The pairs that name a shared particle get slots, in pair order: each
  // part's count, then its slots after those of the parts before it.
  auto slotted = [&](std::size_t k) {
    return owner_[first[k]] == kShared || owner_[second[k]] == kShared;
  };
  slots_before_.assign(parts + 1, 0);
  shared_slot_.resize(pairs);
#pragma omp parallel num_threads(team) if (team > 1)
  {
#pragma omp for schedule(static, 1)
    for (std::size_t part = 0; part < parts; ++part) {
      const auto [begin, end] = pairsOf(part);
      std::size_t count = 0;
      for (std::size_t k = begin; k < end; ++k) count += slotted(k);
      slots_before_[part + 1] = count;
    }
#pragma omp single
    {
      for (std::size_t part = 0; part < parts; ++part)
        slots_before_[part + 1] += slots_before_[part];
      slotted_pair_.resize(slots_before_[parts]);
    }
#pragma omp for schedule(static, 1)
    for (std::size_t part = 0; part < parts; ++part) {
      const auto [begin, end] = pairsOf(part);
      auto slot = static_cast<std::uint32_t>(slots_before_[part]);
      for (std::size_t k = begin; k < end; ++k)
        if (slotted(k)) {
          shared_slot_[k] = slot;
          slotted_pair_[slot++] = static_cast<std::uint32_t>(k);
        }
    }
  }
  sharedIncidence();
}

void Simulation::sharedIncidence() {
  const std::uint32_t* first = neighbors_.first().data();
  const std::uint32_t* second = neighbors_.second().data();
  // The shared particles' incidence lists (slot·2 + side, ascending): few
  // pairs, on one thread. sharedEnds(slot, each) calls each(s, side) for
  // every shared end of that slot's pair: s its index among the shared
  // particles, side 0 for the first particle, 1 for the second.
  const auto slots = static_cast<std::uint32_t>(slotted_pair_.size());
  auto sharedEnds = [&](std::uint32_t slot, auto&& each) {
    const std::uint32_t k = slotted_pair_[slot];
    if (owner_[first[k]] == kShared) each(shared_index_[first[k]], 0u);
    if (owner_[second[k]] == kShared) each(shared_index_[second[k]], 1u);
  };
  shared_offset_.assign(shared_.size() + 1, 0);
  for (std::uint32_t slot = 0; slot < slots; ++slot)
    sharedEnds(slot, [&](std::uint32_t s, std::uint32_t) { ++shared_offset_[s + 1]; });
  for (std::size_t s = 0; s < shared_.size(); ++s) shared_offset_[s + 1] += shared_offset_[s];
  shared_incidence_.resize(shared_offset_.back());
  shared_fill_.assign(shared_offset_.begin(), shared_offset_.end() - 1);
  for (std::uint32_t slot = 0; slot < slots; ++slot)
    sharedEnds(slot, [&](std::uint32_t s, std::uint32_t side) {
      shared_incidence_[shared_fill_[s]++] = 2 * slot + side;
    });
  shared_force_.resize(slots);
}

}  // namespace shakebox
