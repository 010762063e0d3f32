#include "core/frame_contacts.h"

#include <algorithm>
#include <numeric>

namespace shakebox {

double advanceRecordingContacts(Simulation& sim, std::int64_t steps,
                                std::vector<PairContact>* contacts) {
  if (contacts == nullptr || steps <= 0) return sim.advance(steps);
  const double before = sim.advance(steps - 1);
  sim.touchingPairs(ContactsAt::NextStep, *contacts);
  return std::max(before, sim.advance(1));
}

void trajectoryRows(const std::vector<PairContact>& pairs, traj::Contacts& out) {
  out.clear();
  const std::size_t m = pairs.size();
  std::vector<std::uint32_t> order(m);
  std::iota(order.begin(), order.end(), 0u);
  auto low = [&](std::uint32_t k) { return std::min(pairs[k].id_i, pairs[k].id_j); };
  auto high = [&](std::uint32_t k) { return std::max(pairs[k].id_i, pairs[k].id_j); };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return low(a) != low(b) ? low(a) < low(b) : high(a) < high(b);
  });
  out.pair.reserve(2 * m);
  out.normal_dyn.reserve(m);
  out.shear_dyn.reserve(m);
  out.branch_cm.reserve(2 * m);
  out.overlap_cm.reserve(m);
  for (std::uint32_t k : order) {
    const PairContact& p = pairs[k];
    const bool turned = p.id_i > p.id_j;
    out.pair.insert(out.pair.end(), {low(k), high(k)});
    out.normal_dyn.push_back(p.normal_dyn);
    out.shear_dyn.push_back(p.shear_dyn);
    out.branch_cm.insert(out.branch_cm.end(), {turned ? -p.branch_x_cm : p.branch_x_cm,
                                               turned ? -p.branch_y_cm : p.branch_y_cm});
    out.overlap_cm.push_back(p.overlap_cm);
  }
}

}  // namespace shakebox
