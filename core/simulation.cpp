#include "core/simulation.h"

#include "core/fpu.h"
#include "core/periodic.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <sstream>

namespace shakebox {

namespace {
// A block's pairs are screened for touching ones this many at a time.
constexpr std::size_t kPairBlock = 256;

const char* speciesName(std::int32_t s) {
  switch (s) {
    case 0:
      return "grain";
    case 1:
      return "intruder";
    default:
      return "wall particle";
  }
}
}  // namespace

Simulation::Simulation(const System& system, const SimulationOptions& options)
    : system_(system), options_(options), drive_(options.drive) {
  n_ = system_.size();
  dynamic_ = system_.dynamic;
  const double dt = options_.dt_s;
  gx_.resize(dynamic_);
  gy_.resize(dynamic_);
  ga_.resize(dynamic_);
  fixed_.assign(n_, 0);
  for (std::size_t p = dynamic_; p < n_; ++p) fixed_[p] = 1;
  // The strip of the memory order is set by the radii alone (not the skin).
  neighbors_.configure(system_.radius_cm, fixed_, options_.skin_cm);
  if (system_.container.present && system_.container.periodic) {
    period_cm_ = system_.container.width_cm;
    neighbors_.setPeriod(period_cm_);
  }
  strip_cm_ = 2.0 * neighbors_.ordinaryMaxRadius_cm();
  id_of_place_.resize(n_);
  const std::vector<std::uint32_t>& order =
      spatialOrder(system_.x_cm.data(), system_.y_cm.data(), dynamic_);
  for (std::size_t p = 0; p < n_; ++p)
    id_of_place_[p] = p < dynamic_ ? order[p] : static_cast<std::uint32_t>(p);
  placeConstants();
  for (std::size_t p = 0; p < dynamic_; ++p) {
    const std::size_t id = id_of_place_[p];
    gx_.r[0][p] = system_.x_cm[id];
    gy_.r[0][p] = system_.y_cm[id];
    ga_.r[0][p] = system_.angle_rad[id];
    gx_.r[1][p] = system_.vx_cm_per_s[id] * dt;
    gy_.r[1][p] = system_.vy_cm_per_s[id] * dt;
    ga_.r[1][p] = system_.omega_rad_per_s[id] * dt;
  }
  // A box too small for steps in flight takes two buffers, unshared (the
  // mapping costs the paper box ~1.5 %).
  const bool in_flight = options_.steps_in_flight_per_thread >= 2 &&
                         options_.steps_in_flight_from_grains > 0 &&
                         dynamic_ >= options_.steps_in_flight_from_grains;
  std::size_t buffers =
      in_flight ? static_cast<std::size_t>(
                      std::min(options_.steps_in_flight_per_thread * std::max(1, options_.threads),
                               kMaxStepsInFlight))
                : 2;
  for (auto* v : {&px_, &pvx_, &pw_}) v->assign(n_, 0.0);
  // The walls' x, v_x and spin never change (they move vertically only).
  for (std::size_t p = dynamic_; p < n_; ++p) px_[p] = system_.x_cm[p];
  // The grains' part shared by all buffers where the system allows it (the
  // steps in flight need that), else each buffer its own.
  const std::array<SharedPrefixArrays*, 5> arrays = {&pred_y_, &pred_vy_, &force_x_, &force_y_,
                                                     &torque_};
  shared_buffers_ = in_flight && options_.share_buffers;
  for (SharedPrefixArrays* a : arrays)
    shared_buffers_ = shared_buffers_ && a->allocate(n_, dynamic_, buffers);
  // Separate buffers each begin at a place of their own in their pages (64
  // bytes apart), so that the step's loops over several of them do not
  // alias in the low address bits (+2-3 % on the paper box). Without sharing
  // no window runs, so two do.
  if (!shared_buffers_) {
    buffers = 2;
    constexpr std::size_t kApart = 64;
    for (std::size_t a = 0; a < arrays.size(); ++a)
      if (!arrays[a]->allocate(n_, 0, buffers, a * kApart, arrays.size() * kApart))
        throw std::bad_alloc();
  }
  pred_.resize(buffers);
  force_.resize(buffers);
  block_normal_.resize(buffers);
  block_shear_.resize(buffers);
  for (std::size_t b = 0; b < buffers; ++b) {
    pred_[b].y = pred_y_[b];
    pred_[b].vy = pred_vy_[b];
    force_[b] = Forces{force_x_[b], force_y_[b], torque_[b]};
  }
  const auto slots = static_cast<std::size_t>(std::max(1, options_.threads));
  touching_.assign(slots, TouchingChunk(kPairBlock));
  block_start_.assign(1, 0);

  // Between steps the Gear values are already predicted for the next step
  // (see step()); the corrected state is kept aside for the observers.
  for (auto* v : {&cx_, &cy_, &ca_, &cvx_, &cvy_, &cw_}) v->assign(dynamic_, 0.0);
  for (std::size_t p = 0; p < dynamic_; ++p) {
    cx_[p] = gx_.r[0][p];
    cy_[p] = gy_.r[0][p];
    ca_[p] = ga_.r[0][p];
    cvx_[p] = gx_.r[1][p] * (1.0 / dt);
    cvy_[p] = gy_.r[1][p] * (1.0 / dt);
    cw_[p] = ga_.r[1][p] * (1.0 / dt);
  }
  // Start the Gear history from the real accelerations, so that the first
  // steps carry no artificial kick.
  // The forces go where the last step's are kept (force_[previous(cur_)]).
  const FlushSubnormals flush;
  loadCurrent(previous(cur_), 0.0);
  computeForces(previous(cur_));
  if (check_after_step_) {
    check_after_step_ = false;
    checkState();
  }
  const Forces& f = force_[previous(cur_)];
  for (std::size_t p = 0; p < dynamic_; ++p) {
    gx_.r[2][p] = 0.5 * dt * dt * f.x[p] * inv_mass_[p];
    gy_.r[2][p] = 0.5 * dt * dt * (f.y[p] * inv_mass_[p] - options_.g_cm_per_s2);
    ga_.r[2][p] = 0.5 * dt * dt * f.torque[p] * inv_inertia_[p];
  }
  gearPredict(gx_);
  gearPredict(gy_);
  gearPredict(ga_);
  loadDynamic(cur_, 0, dynamic_);
}

void Simulation::placeConstants() {
  radius_.resize(n_);
  mass_.resize(n_);
  inv_mass_.resize(n_);
  inv_inertia_.resize(n_);
  for (std::size_t p = 0; p < n_; ++p) {
    const std::size_t id = id_of_place_[p];
    radius_[p] = system_.radius_cm[id];
    mass_[p] = system_.mass_g[id];
    inv_mass_[p] = system_.inv_mass_per_g[id];
    inv_inertia_[p] = system_.inv_inertia_per_g_cm2[id];
  }
  neighbors_.configure(radius_, fixed_, options_.skin_cm);
}

const std::vector<std::uint32_t>& Simulation::spatialOrder(const double* x_cm, const double* y_cm,
                                                           std::size_t n) {
  if (period_cm_ == 0.0) return sorter_.sort(x_cm, y_cm, n, strip_cm_);
  // The order of places in the box: x wrapped into the period, the columns
  // folded so that the two beside the seam lie close in memory.
  wrapped_x_.resize(n);
  for (std::size_t p = 0; p < n; ++p) wrapped_x_[p] = wrapIntoPeriod(x_cm[p], period_cm_);
  return sorter_.sort(wrapped_x_.data(), y_cm, n, strip_cm_, true);
}

void Simulation::reorder(const std::vector<std::uint32_t>& order) {
  reorder_scratch_.resize(dynamic_);
  auto move = [&](double* v) {
    for (std::size_t k = 0; k < dynamic_; ++k) reorder_scratch_[k] = v[order[k]];
    std::copy(reorder_scratch_.begin(), reorder_scratch_.end(), v);
  };
  for (GearState* g : {&gx_, &gy_, &ga_})
    for (auto& values : g->r) move(values.data());
  for (auto* v : {&cx_, &cy_, &ca_, &cvx_, &cvy_, &cw_}) move(v->data());
  const Forces& last = force_[previous(cur_)];
  for (double* v : {last.x, last.y, last.torque}) move(v);
  reorder_ids_.resize(dynamic_);
  for (std::size_t k = 0; k < dynamic_; ++k) reorder_ids_[k] = id_of_place_[order[k]];
  std::copy(reorder_ids_.begin(), reorder_ids_.end(), id_of_place_.begin());
  // configure() drops the pair list; the next force evaluation rebuilds it,
  // which changes nothing but the places (the list's order is canonical).
  placeConstants();
  loadDynamic(cur_, 0, dynamic_);
}

void Simulation::restartClock(const DriveSpec& drive) {
  ++state_changes_;
  step_ = 0;
  drive_ = Drive(drive);
  options_.drive = drive;
  audit_ = {};
  have_last_power_ = false;
  dynamic_leaders_fresh_ = false;
}

void Simulation::accumulateAudit() {
  // Trapezoidal rule between the force evaluations of consecutive steps; the
  // first step after a restart has no earlier one and uses its own power.
  const double dt = options_.dt_s;
  const std::array<double, 4>& before = have_last_power_ ? last_power_ : power_;
  audit_.wall_work_erg += 0.5 * dt * (before[0] + power_[0]);
  audit_.dissipated_normal_erg += 0.5 * dt * (before[1] + power_[1]);
  audit_.dissipated_shear_erg += 0.5 * dt * (before[2] + power_[2]);
  audit_.dissipated_drag_erg += 0.5 * dt * (before[3] + power_[3]);
  last_power_ = power_;
  have_last_power_ = true;
}

SimulationState Simulation::state() const {
  SimulationState s;
  s.step = step_;
  s.drive = options_.drive;
  s.drag_per_s = options_.drag_per_s;
  s.gear_x = gx_.r;
  s.gear_y = gy_.r;
  s.gear_angle = ga_.r;
  s.corrected = {cx_, cy_, ca_, cvx_, cvy_, cw_};
  const Forces& last = force_[previous(cur_)];
  s.force_x.assign(last.x, last.x + n_);
  s.force_y.assign(last.y, last.y + n_);
  s.neighbors = neighbors_.state();
  s.id_of_place = id_of_place_;
  s.audit = audit_;
  s.last_power = last_power_;
  s.have_last_power = have_last_power_;
  return s;
}

void Simulation::restore(const SimulationState& s) {
  // Everything checked before anything changes.
  auto refuse = [](const char* why) {
    throw std::invalid_argument(std::string("Simulation::restore: ") + why);
  };
  for (const auto* g : {&s.gear_x, &s.gear_y, &s.gear_angle})
    for (const auto& order : *g)
      if (order.size() != dynamic_) refuse("state of another system");
  for (const auto& v : s.corrected)
    if (v.size() != dynamic_) refuse("state of another system");
  if (s.force_x.size() != n_ || s.force_y.size() != n_ || s.id_of_place.size() != n_)
    refuse("state of another system");
  // A permutation of the grains, the walls in place.
  std::vector<std::uint8_t> seen(n_, 0);
  for (std::size_t p = 0; p < n_; ++p) {
    const std::uint32_t id = s.id_of_place[p];
    if (id >= n_ || seen[id] || (p < dynamic_ ? id >= dynamic_ : id != p))
      refuse("id_of_place is not a valid memory order");
    seen[id] = 1;
  }
  ++state_changes_;
  id_of_place_ = s.id_of_place;
  placeConstants();
  neighbors_.restore(s.neighbors);
  resizePairArrays();
  step_ = s.step;
  options_.drive = s.drive;
  drive_ = Drive(s.drive);
  options_.drag_per_s = s.drag_per_s;
  gx_.r = s.gear_x;
  gy_.r = s.gear_y;
  ga_.r = s.gear_angle;
  cx_ = s.corrected[0];
  cy_ = s.corrected[1];
  ca_ = s.corrected[2];
  cvx_ = s.corrected[3];
  cvy_ = s.corrected[4];
  cw_ = s.corrected[5];
  std::copy(s.force_x.begin(), s.force_x.end(), force_[previous(cur_)].x);
  std::copy(s.force_y.begin(), s.force_y.end(), force_[previous(cur_)].y);
  grain_sums_zero_ = false;
  loadDynamic(cur_, 0, dynamic_);
  audit_ = s.audit;
  last_power_ = s.last_power;
  have_last_power_ = s.have_last_power;
  dynamic_leaders_fresh_ = false;
}

void Simulation::loadCurrent(int buffer, double t) {
  loadDynamic(buffer, 0, dynamic_);
  loadWalls(buffer, t);
}

void Simulation::loadDynamic(int buffer, std::size_t begin, std::size_t end) {
  const double inv_dt = 1.0 / options_.dt_s;
  Predicted& at = pred_[buffer];
  for (std::size_t p = begin; p < end; ++p) {
    px_[p] = gx_.r[0][p];
    at.y[p] = gy_.r[0][p];
    pvx_[p] = gx_.r[1][p] * inv_dt;
    at.vy[p] = gy_.r[1][p] * inv_dt;
    pw_[p] = ga_.r[1][p] * inv_dt;
  }
}

void Simulation::loadWalls(int buffer, double t) {
  const double offset = drive_.offset_cm(t);
  const double velocity = drive_.velocity_cm_per_s(t);
  Predicted& at = pred_[buffer];
  at.offset_cm = offset;
  for (std::size_t p = dynamic_; p < n_; ++p) {
    at.y[p] = system_.y_cm[p] + offset;
    at.vy[p] = velocity;
  }
}

void Simulation::computeForces(int buffer) {
  if (pairListDue(buffer)) {
    // A state gone NaN or a grain gone far must stop the run: the pair search
    // copes with it (the grid is clamped), and the step reports it once its
    // corrected state is there to describe.
    if (!predictedStateOk(buffer)) check_after_step_ = true;
    buildPairList(buffer);
  }
  const std::size_t blocks = block_start_.size() - 1;
  WorstOverlap worst;
  if (options_.threads <= 1) {
    // One thread: forces go straight to the particles, in ascending pair
    // order, which is exactly the order of the gather in threadedForces; the
    // bytes are the same as with any number of threads.
    zeroForces(buffer, dynamic_, n_);
    std::size_t zeroed = grain_sums_zero_ ? dynamic_ : 0;
    for (std::size_t b = 0; b < blocks; ++b) blockForces(buffer, b, 0, worst, zeroed);
  } else {
    threadedForces(buffer);
    // Each slot has the first pair at its largest ratio, so the first at the
    // largest of all is the one-thread answer.
    for (const WorstOverlap& w : worst_of_slot_) worst.add(w);
  }
  worst_pair_ = worst.pair;
  max_overlap_ratio_ = worst.ratio;
  const std::array<double, 3> p = powersOf(buffer);
  power_ = {p[0], p[1], p[2], power_[3]};
}

bool Simulation::pairListDue(int buffer) {
  const int threads = options_.threads;
  const Predicted& at = pred_[buffer];
  bool rebuild = !neighbors_.built();
  if (!rebuild && threads > 1) {
    const double* x = px_.data();
    const double* y = at.y;
    const double dy = at.offset_cm;
    const std::size_t n = n_;
    constexpr std::size_t kRange = 4096;
    leaders_.resize((n + kRange - 1) / kRange);
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t r = 0; r < leaders_.size(); ++r)
      leaders_[r] =
          neighbors_.largestDisplacements(x, y, dy, r * kRange, std::min(n, (r + 1) * kRange));
    NeighborList::Largest all;
    for (const auto& l : leaders_) all.add(l);
    rebuild = neighbors_.needsRebuild(all);
  } else if (!rebuild) {
    rebuild = neighbors_.needsRebuild(px_.data(), at.y, at.offset_cm);
  }
  return rebuild;
}

void Simulation::threadedForces(int buffer) {
  const int threads = options_.threads;
  const Predicted& at = pred_[buffer];
  Forces& f = force_[buffer];
  if (!parts_fresh_) assignParts();
  const std::uint32_t* first = neighbors_.first().data();
  const std::uint32_t* second = neighbors_.second().data();
  const PairKernelInput in{px_.data(), at.y,           pvx_.data(),        at.vy,
                           pw_.data(), radius_.data(), pair_m_eff_.data(), imageShifts()};
  const ContactLaw law = options_.law;
  double* block_normal = block_normal_[buffer].data();
  double* block_shear = block_shear_[buffer].data();
  const std::size_t* block_start = block_start_.data();
  // Block b's touching pairs in pair order, chunk by chunk handed to
  // add(c, count, normal, shear) with their forces, which adds them and
  // their dissipation to the block's; met in `met`.
  auto sumBlock = [&](std::size_t b, std::size_t slot, WorstOverlap& met, auto&& add) {
    TouchingChunk& c = touching_[slot];
    double normal = 0.0, shear = 0.0;
    for (std::size_t lo = block_start[b]; lo < block_start[b + 1]; lo += kPairBlock) {
      const std::size_t touching =
          selectTouching(in, first, second, lo, std::min(block_start[b + 1], lo + kPairBlock), c);
      touchingForces(law, in, c, touching, met);
      add(c, touching, normal, shear);
    }
    block_normal[b] = normal;
    block_shear[b] = shear;
  };
  // Threads: the pairs are cut into `threads` parts of whole blocks. A
  // particle whose pairs all lie in one part is owned by it and gets its
  // forces added straight away, in ascending pair order as above; the few
  // whose pairs straddle parts are shared: their pairs' forces are kept
  // and gathered in ascending pair order after all parts are done. Sums
  // are thus the one-thread ones.
  const std::size_t parts = part_block_.size() - 1;
  const std::uint16_t* owner = owner_.data();
  const std::uint32_t* shared_slot = shared_slot_.data();
  worst_of_slot_.assign(touching_.size(), WorstOverlap{});
#pragma omp parallel num_threads(threads)
  {
    const FlushSubnormals flush_here;  // each thread, so results match any thread count
    const auto slot = static_cast<std::size_t>(omp_get_thread_num());
    WorstOverlap& worst_here = worst_of_slot_[slot];
#pragma omp for schedule(static) nowait
    for (std::size_t p = grain_sums_zero_ ? dynamic_ : 0; p < n_; ++p) {
      f.x[p] = 0.0;
      f.y[p] = 0.0;
      f.torque[p] = 0.0;
    }
    // A shared particle's pair that is not touching adds zero.
#pragma omp for schedule(static)
    for (std::size_t e = 0; e < shared_force_.size(); ++e) shared_force_[e] = PairForce{};
      // Parts, not threads, fix the ownership: each part is done by one
      // thread, whatever number of threads the runtime gives.
#pragma omp for schedule(static, 1)
    for (std::size_t part = 0; part < parts; ++part)
      for (std::size_t b = part_block_[part]; b < part_block_[part + 1]; ++b)
        sumBlock(
            b, slot, worst_here,
            [&](TouchingChunk& c, std::size_t count, double& normal, double& shear) {
              for (std::size_t t = 0; t < count; ++t) {
                normal += c.normal_power_erg_per_s()[t];
                shear += c.shear_power_erg_per_s()[t];
                const std::uint32_t i = c.i()[t], j = c.j()[t];
                const double f_x = c.fx_dyn()[t], f_y = c.fy_dyn()[t];
                const double torque_i = c.torque_i_dyn_cm()[t], torque_j = c.torque_j_dyn_cm()[t];
                const bool shared_i = owner[i] == kShared, shared_j = owner[j] == kShared;
                if (shared_i || shared_j) [[unlikely]]
                  shared_force_[shared_slot[c.pair()[t]]] = PairForce{f_x, f_y, torque_i, torque_j};
                if (!shared_i) {
                  f.x[i] += f_x;
                  f.y[i] += f_y;
                  f.torque[i] += torque_i;
                }
                if (!shared_j) {
                  f.x[j] -= f_x;
                  f.y[j] -= f_y;
                  f.torque[j] += torque_j;
                }
              }
            });

    // Gather of the shared particles, in ascending pair order.
    const std::uint32_t* offset = shared_offset_.data();
    const std::uint32_t* incidence = shared_incidence_.data();
#pragma omp for schedule(static)
    for (std::size_t s = 0; s < shared_.size(); ++s) {
      double fx = 0.0, fy = 0.0, t = 0.0;
      for (std::uint32_t e = offset[s]; e < offset[s + 1]; ++e) {
        const PairForce& pf = shared_force_[incidence[e] >> 1];
        if ((incidence[e] & 1u) == 0) {
          fx += pf.fx;
          fy += pf.fy;
          t += pf.torque_i;
        } else {
          fx -= pf.fx;
          fy -= pf.fy;
          t += pf.torque_j;
        }
      }
      const std::uint32_t p = shared_[s];
      f.x[p] = fx;
      f.y[p] = fy;
      f.torque[p] = t;
    }
  }
}

void Simulation::zeroForces(int buffer, std::size_t begin, std::size_t end) {
  const Forces& f = force_[buffer];
  for (double* v : {f.x, f.y, f.torque}) std::fill(v + begin, v + end, 0.0);
}

void Simulation::blockForces(int buffer, std::size_t b, std::size_t slot, WorstOverlap& worst,
                             std::size_t& zeroed) {
  // Each particle's sums are zeroed just before the first block that adds to
  // them, so that they are still in cache when it does (none of the grains'
  // where the Gear pass before zeroed them: `zeroed` starts past them).
  const std::size_t reach = std::max(zeroed, block_reach_[b]);
  zeroForces(buffer, zeroed, reach);
  zeroed = reach;
  double normal = 0.0, shear = 0.0;
  pairForces(buffer, block_start_[b], block_start_[b + 1], slot, worst, normal, shear);
  block_normal_[buffer][b] = normal;
  block_shear_[buffer][b] = shear;
}

void Simulation::pairForces(int buffer, std::size_t begin, std::size_t end, std::size_t slot,
                            WorstOverlap& worst, double& normal, double& shear) {
  const Predicted& at = pred_[buffer];
  Forces& f = force_[buffer];
  const std::uint32_t* first = neighbors_.first().data();
  const std::uint32_t* second = neighbors_.second().data();
  // Most listed pairs are within the skin but not touching. The touching
  // pairs are picked out first, chunk by chunk, without a branch
  // (selectTouching); the law then runs over the whole chunk
  // (touchingForces), and the forces are added in pair order, with the
  // dissipation sums in the same loop, where their latency hides. A pair
  // apart adds exact zeros, which change no sum: skipped.
  const PairKernelInput in{px_.data(), at.y,           pvx_.data(),        at.vy,
                           pw_.data(), radius_.data(), pair_m_eff_.data(), imageShifts()};
  TouchingChunk& c = touching_[slot];
  double* fx = f.x;
  double* fy = f.y;
  double* torque = f.torque;
  for (std::size_t lo = begin; lo < end; lo += kPairBlock) {
    const std::size_t count =
        selectTouching(in, first, second, lo, std::min(end, lo + kPairBlock), c);
    touchingForces(options_.law, in, c, count, worst);
    const std::uint32_t* pi = c.i();
    const std::uint32_t* pj = c.j();
    const double* f_x = c.fx_dyn();
    const double* f_y = c.fy_dyn();
    const double* torque_i = c.torque_i_dyn_cm();
    const double* torque_j = c.torque_j_dyn_cm();
    const double* normal_power = c.normal_power_erg_per_s();
    const double* shear_power = c.shear_power_erg_per_s();
    double normal_sum = normal, shear_sum = shear;
    for (std::size_t t = 0; t < count; ++t) {
      normal_sum += normal_power[t];
      shear_sum += shear_power[t];
      const std::uint32_t i = pi[t], j = pj[t];
      fx[i] += f_x[t];
      fy[i] += f_y[t];
      torque[i] += torque_i[t];
      fx[j] -= f_x[t];
      fy[j] -= f_y[t];
      torque[j] += torque_j[t];
    }
    normal = normal_sum;
    shear = shear_sum;
  }
}

std::array<double, 3> Simulation::powersOf(int buffer) const {
  // The walls move only vertically, all with the box velocity: their work on
  // the grains is −v_box Σ F_y(wall).
  const std::size_t blocks = block_start_.size() - 1;
  double normal = 0.0, shear = 0.0, on_walls_y = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) {
    normal += block_normal_[buffer][b];
    shear += block_shear_[buffer][b];
  }
  for (std::size_t p = dynamic_; p < n_; ++p) on_walls_y += force_[buffer].y[p];
  const double v_box = n_ > dynamic_ ? pred_[buffer].vy[dynamic_] : 0.0;
  return {-v_box * on_walls_y, normal, shear};
}

void Simulation::correctAndPredict(int buffer, std::size_t begin, std::size_t end,
                                   bool keep_corrected) {
  // Corrector of this step and predictor of the next in one pass over
  // memory.
  const double g = options_.g_cm_per_s2, dt = options_.dt_s, drag = options_.drag_per_s;
  const double* inv_mass = inv_mass_.data();
  const GearCoefficients& k = options_.gear;
  const Forces& f = force_[buffer];
  Predicted& ahead = pred_[next(buffer)];
  auto kept = [&](std::vector<double>& v) { return keep_corrected ? v.data() : nullptr; };
  const bool zero = gearZeroesSums(keep_corrected);
  gearCorrectThenPredict(
      gx_, {f.x, inv_mass, 0.0, drag, pvx_.data(), kept(cx_), kept(cvx_), px_.data(), zero}, dt, k,
      begin, end);
  gearCorrectThenPredict(gy_,
                         {f.y, inv_mass, g, drag, ahead.vy, kept(cy_), kept(cvy_), ahead.y, zero},
                         dt, k, begin, end);
  gearCorrectThenPredict(
      ga_,
      {f.torque, inv_inertia_.data(), 0.0, drag, pw_.data(), kept(ca_), kept(cw_), nullptr, zero},
      dt, k, begin, end);
}

void Simulation::step() {
  stepKeeping(true);
}

double Simulation::advance(std::int64_t steps) {
  double worst = 0.0;
  for (std::int64_t k = 0; k < steps;) {
    // A window takes the next steps in flight (or none: one step below).
    const std::int64_t window = windowLength(steps - k);
    if (window > 0) {
      std::int64_t taken = 0;
      worst = std::max(worst, runWindow(window, k + window == steps, taken));
      k += taken;
      continue;
    }
    // The periodic check below reads the corrected state.
    stepKeeping(k + 1 == steps || (step_ + 1) % kCheckEvery == 0);
    worst = std::max(worst, max_overlap_ratio_);
    ++k;
  }
  return worst;
}

bool Simulation::predictedStateOk(int buffer) const {
  const Predicted& at = pred_[buffer];
  for (std::size_t p = 0; p < dynamic_; ++p)
    if (stateProblem(px_[p], at.y[p] - at.offset_cm, pvx_[p], at.vy[p], pw_[p]) !=
        StateProblem::kNone)
      return false;
  return true;
}

Simulation::StateProblem Simulation::stateProblem(double x_cm, double y_box_cm, double vx,
                                                  double vy, double spin) const {
  if (!std::isfinite(x_cm) || !std::isfinite(y_box_cm) || !std::isfinite(vx) ||
      !std::isfinite(vy) || !std::isfinite(spin))
    return StateProblem::kNotFinite;
  const Container& box = system_.container;
  // (With periodic sides x has no bounds: it is kept unwrapped.)
  if (box.present &&
      (y_box_cm < box.y_min_cm || (!box.periodic && (x_cm < box.x_min_cm || x_cm > box.x_max_cm))))
    return StateProblem::kOutsideBox;
  return StateProblem::kNone;
}

void Simulation::stepKeeping(bool keep_corrected) {
  const FlushSubnormals flush;
  dynamic_leaders_fresh_ = false;
  const int threads = options_.threads;
  const std::size_t dynamic = dynamic_;
  if (step_ > 0 && step_ % kResortEveryStep == 0) {
    ++state_changes_;  // whether or not the order changes
    const std::vector<std::uint32_t>& order =
        spatialOrder(gx_.r[0].data(), gy_.r[0].data(), dynamic);
    if (!isIdentity(order)) reorder(order);
  }
  // The dynamic particles' predicted state is in place (from the previous
  // step, the constructor or restore()): walls, then forces.
  const int buffer = cur_;
  loadWalls(buffer, static_cast<double>(step_ + 1) * options_.dt_s);
  computeForces(buffer);
  // A step that fails keeps its corrected state for the report.
  const bool keep =
      keep_corrected || check_after_step_ || max_overlap_ratio_ > options_.max_overlap_ratio;
  // The drag's power (preparation only) from the predicted velocities,
  // before the corrector changes them.
  const double drag = options_.drag_per_s;
  double drag_power = 0.0;
  const Predicted& at = pred_[buffer];
  if (drag != 0.0)
    for (std::size_t p = 0; p < dynamic; ++p)
      drag_power += drag * (mass_[p] * (pvx_[p] * pvx_[p] + at.vy[p] * at.vy[p]) +
                            pw_[p] * pw_[p] / inv_inertia_[p]);
  power_[3] = drag_power;
  // Every operation of the Gear pass is per particle, so the ranges threads
  // take change nothing.
  if (threads > 1) {
#pragma omp parallel num_threads(threads)
    {
      const FlushSubnormals flush_here;
      const auto part = static_cast<std::size_t>(omp_get_thread_num());
      const auto parts = static_cast<std::size_t>(omp_get_num_threads());
      correctAndPredict(buffer, dynamic * part / parts, dynamic * (part + 1) / parts, keep);
    }
  } else {
    correctAndPredict(buffer, 0, dynamic, keep);
  }
  grain_sums_zero_ = gearZeroesSums(keep);
  accumulateAudit();
  ++step_;
  cur_ = next(cur_);

  if (max_overlap_ratio_ > options_.max_overlap_ratio) {
    const std::uint32_t i = neighbors_.first()[worst_pair_], j = neighbors_.second()[worst_pair_];
    std::ostringstream m;
    m << "runaway overlap at t = " << time_s() << " s (step " << step_ << "): " << describe(i)
      << " and " << describe(j) << " overlap by " << max_overlap_ratio_
      << " of the smaller radius (limit run.max_overlap_ratio = " << options_.max_overlap_ratio
      << "); the time step may be too large or the stiffness too low for this load";
    throw RunFailure(m.str());
  }
  if (check_after_step_ || step_ % kCheckEvery == 0) {
    check_after_step_ = false;
    checkState();
  }
}

std::string Simulation::describe(std::size_t p) const {
  std::ostringstream m;
  const double offset = drive_.offset_cm(time_s());
  const double x = p < dynamic_ ? cx_[p] : system_.x_cm[p];
  const double y = p < dynamic_ ? cy_[p] - offset : system_.y_cm[p];
  m << speciesName(system_.species[id_of_place_[p]]) << " id " << id_of_place_[p]
    << " (R = " << radius_[p] << " cm) at (" << x << ", " << y << ") cm in the box frame";
  return m.str();
}

Simulation::StateProblem Simulation::correctedProblem(std::size_t p, double offset_cm) const {
  return stateProblem(cx_[p], cy_[p] - offset_cm, cvx_[p], cvy_[p], cw_[p]);
}

bool Simulation::correctedStateOk(std::size_t begin, std::size_t end, double offset_cm) const {
  for (std::size_t p = begin; p < end; ++p)
    if (correctedProblem(p, offset_cm) != StateProblem::kNone) return false;
  return true;
}

void Simulation::checkState() const {
  const double offset = drive_.offset_cm(time_s());
  const Container& box = system_.container;
  for (std::size_t first = 0; first < dynamic_; ++first) {
    if (correctedProblem(first, offset) == StateProblem::kNone) continue;
    // The report names the lowest id in trouble, wherever it is in memory.
    std::size_t p = first;
    for (std::size_t q = first + 1; q < dynamic_; ++q)
      if (id_of_place_[q] < id_of_place_[p] && correctedProblem(q, offset) != StateProblem::kNone)
        p = q;
    std::ostringstream m;
    if (correctedProblem(p, offset) == StateProblem::kNotFinite)
      m << "the state became NaN or infinite at t = " << time_s() << " s (step " << step_
        << "), first at " << speciesName(system_.species[id_of_place_[p]]) << " id "
        << id_of_place_[p];
    else if (box.periodic)
      m << describe(p) << " fell through the floor (y >= " << box.y_min_cm
        << ") at t = " << time_s() << " s (step " << step_ << ")";
    else
      m << describe(p) << " left the box (x in [" << box.x_min_cm << ", " << box.x_max_cm
        << "], y >= " << box.y_min_cm << ") at t = " << time_s() << " s (step " << step_ << ")";
    throw RunFailure(m.str());
  }
}

void Simulation::positionsOf(std::vector<double>& xy, bool wrap_x) const {
  xy.resize(2 * n_);
  const double offset = drive_.offset_cm(time_s());
  const bool wrap = period_cm_ > 0.0 && wrap_x;
  for (std::size_t p = 0; p < dynamic_; ++p) {
    xy[2 * id_of_place_[p]] = wrap ? wrapIntoPeriod(cx_[p], period_cm_) : cx_[p];
    xy[2 * id_of_place_[p] + 1] = cy_[p];
  }
  for (std::size_t p = dynamic_; p < n_; ++p) {
    xy[2 * p] = system_.x_cm[p];
    xy[2 * p + 1] = system_.y_cm[p] + offset;
  }
}

void Simulation::velocities(std::vector<double>& xy) const {
  xy.resize(2 * n_);
  const double velocity = drive_.velocity_cm_per_s(time_s());
  for (std::size_t p = 0; p < dynamic_; ++p) {
    xy[2 * id_of_place_[p]] = cvx_[p];
    xy[2 * id_of_place_[p] + 1] = cvy_[p];
  }
  for (std::size_t p = dynamic_; p < n_; ++p) {
    xy[2 * p] = 0.0;
    xy[2 * p + 1] = velocity;
  }
}

void Simulation::angles(std::vector<double>& out) const {
  out.assign(n_, 0.0);
  for (std::size_t p = 0; p < dynamic_; ++p) out[id_of_place_[p]] = ca_[p];
}

void Simulation::spins(std::vector<double>& out) const {
  out.assign(n_, 0.0);
  for (std::size_t p = 0; p < dynamic_; ++p) out[id_of_place_[p]] = cw_[p];
}

System Simulation::currentSystem() const {
  System s = system_;
  for (std::size_t p = 0; p < dynamic_; ++p) {
    const std::size_t id = id_of_place_[p];
    s.x_cm[id] = period_cm_ > 0.0 ? wrapIntoPeriod(cx_[p], period_cm_) : cx_[p];
    s.y_cm[id] = cy_[p];
    s.angle_rad[id] = ca_[p];
    s.vx_cm_per_s[id] = cvx_[p];
    s.vy_cm_per_s[id] = cvy_[p];
    s.omega_rad_per_s[id] = cw_[p];
  }
  return s;
}

void Simulation::contactForces(std::vector<double>& xy) const {
  xy.resize(2 * n_);
  for (std::size_t p = 0; p < n_; ++p) {
    xy[2 * id_of_place_[p]] = force_[previous(cur_)].x[p];
    xy[2 * id_of_place_[p] + 1] = force_[previous(cur_)].y[p];
  }
}

double Simulation::meanKineticEnergyPerDynamic_erg() const {
  if (dynamic_ == 0) return 0.0;
  // Kinetic part only: the settling check runs often and needs no pair pass.
  Energies e;
  addBodyEnergies(e);
  return (e.kinetic_translational_erg + e.kinetic_rotational_erg) / static_cast<double>(dynamic_);
}

void Simulation::addBodyEnergies(Energies& e) const {
  double rotational = 0.0;
  for (std::size_t p = 0; p < dynamic_; ++p) {
    const double vx = cvx_[p], vy = cvy_[p], w = cw_[p];
    const double m = mass_[p];
    e.kinetic_translational_erg += 0.5 * m * (vx * vx + vy * vy);
    rotational += w * w / inv_inertia_[p];
    e.potential_gravitational_erg += m * options_.g_cm_per_s2 * cy_[p];
  }
  e.kinetic_rotational_erg += 0.5 * rotational;
}

Energies Simulation::energies() const {
  Energies e;
  addBodyEnergies(e);
  // Elastic energy of the contacts at the current (corrected) positions.
  const double offset = drive_.offset_cm(time_s());
  auto at = [&](std::uint32_t p, double& x, double& y) {
    if (p < dynamic_) {
      x = cx_[p];
      y = cy_[p];
    } else {
      x = system_.x_cm[p];
      y = system_.y_cm[p] + offset;
    }
  };
  const std::vector<double>& shift = neighbors_.imageShift();
  for (std::size_t k = 0; k < neighbors_.pairCount(); ++k) {
    const std::uint32_t i = neighbors_.first()[k], j = neighbors_.second()[k];
    double xi, yi, xj, yj;
    at(i, xi, yi);
    at(j, xj, yj);
    const double dx = shift.empty() ? xi - xj : xi - xj - shift[k];
    const double overlap = radius_[i] + radius_[j] - std::hypot(dx, yi - yj);
    if (overlap > 0.0)
      e.potential_elastic_erg += 0.5 * options_.law.stiffness_g_per_s2 * overlap * overlap;
  }
  return e;
}

}  // namespace shakebox
