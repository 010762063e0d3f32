// The contacts of a force evaluation, for trajectories that record them
// (output.contacts). A step keeps no per-pair forces (it adds them to the
// particles' sums as it goes); this evaluates the law again over the pair
// list at the same state, with the same operands and operations as the pair
// loop (contactForceTouching, which the four-wide kernel matches bit for
// bit), so that each pair's force is exactly the one the step added and the
// sums over a particle's pairs, in list order, are its contactForces().
#include "core/fpu.h"
#include "core/simulation.h"

namespace shakebox {

void Simulation::touchingPairs(ContactsAt at, std::vector<PairContact>& out) const {
  const FlushSubnormals flush;
  out.clear();
  const bool next = at == ContactsAt::NextStep;
  const double t = next ? static_cast<double>(step_ + 1) * options_.dt_s : time_s();
  const double offset = drive_.offset_cm(t), wall_velocity = drive_.velocity_cm_per_s(t);
  // The state by place: the dynamic particles' predicted (next) or
  // corrected (current) values; the walls' as loadWalls sets them.
  std::vector<double> x(n_), y(n_), vx(n_, 0.0), vy(n_), spin(n_, 0.0);
  const Predicted& ahead = pred_[cur_];
  for (std::size_t p = 0; p < dynamic_; ++p) {
    x[p] = next ? px_[p] : cx_[p];
    y[p] = next ? ahead.y[p] : cy_[p];
    vx[p] = next ? pvx_[p] : cvx_[p];
    vy[p] = next ? ahead.vy[p] : cvy_[p];
    spin[p] = next ? pw_[p] : cw_[p];
  }
  for (std::size_t p = dynamic_; p < n_; ++p) {
    x[p] = system_.x_cm[p];
    y[p] = system_.y_cm[p] + offset;
    vy[p] = wall_velocity;
  }
  // The list the step will use holds every touching pair in canonical
  // order; where it would be rebuilt first, a fresh one does (same order).
  const NeighborList* list = &neighbors_;
  NeighborList fresh;
  if (!neighbors_.built() || neighbors_.needsRebuild(x.data(), y.data(), offset)) {
    fresh.configure(radius_, fixed_, options_.skin_cm);
    if (period_cm_ > 0.0) fresh.setPeriod(period_cm_);
    fresh.build(x.data(), y.data(), offset, 1);
    list = &fresh;
  }
  const bool own_masses = list == &neighbors_ && pair_m_eff_.size() == list->pairCount();
  const std::uint32_t* first = list->first().data();
  const std::uint32_t* second = list->second().data();
  // With periodic sides the branch is the minimum image, as in the step.
  const std::vector<double>& shift = list->imageShift();
  for (std::size_t k = 0; k < list->pairCount(); ++k) {
    const std::uint32_t i = first[k], j = second[k];
    double dx = x[i] - x[j];
    if (!shift.empty()) dx -= shift[k];
    const double dy = y[i] - y[j];
    const double reach = radius_[i] + radius_[j];
    const double d2 = dx * dx + dy * dy;
    if (!(d2 < reach * reach)) continue;
    // The expression resizePairArrays stores for each listed pair.
    const double m_eff = own_masses ? pair_m_eff_[k] : 1.0 / (inv_mass_[i] + inv_mass_[j]);
    const ContactBody bi{x[i], y[i], vx[i], vy[i], spin[i], radius_[i]};
    const ContactBody bj{x[j], y[j], vx[j], vy[j], spin[j], radius_[j]};
    const ContactForce f = contactForceTouching(options_.law, bi, bj, m_eff, dx, dy, d2);
    out.push_back(
        {id_of_place_[i], id_of_place_[j], f.normal_dyn, f.shear_dyn, dx, dy, f.overlap_cm});
  }
}

}  // namespace shakebox
