#pragma once
// One MD system advancing in time: Gear predictor–corrector on x, y and the
// angle of every dynamic particle, walls moving with the box, the contact law
// over a Verlet pair list, gravity. No allocation inside step() once the pair
// list has reached its working size; results are the same on any thread count.
//
// Particles are kept in memory in their own order (core/memory_order.h),
// re-sorted along the box every kResortEveryStep steps; everything the class
// reports is in id order, the order of the System it was built on.
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/contact.h"
#include "core/drive.h"
#include "core/flight_scheduler.h"
#include "core/gear.h"
#include "core/memory_order.h"
#include "core/neighbor.h"
#include "core/pair_kernel.h"
#include "core/shared_prefix.h"
#include "core/step_observer.h"
#include "core/system.h"

namespace shakebox {

// A run that went physically wrong: NaN, a runaway overlap, an escaped grain.
// The message says what, where and when.
class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimulationOptions {
  ContactLaw law;
  double g_cm_per_s2 = 981.0;
  double dt_s = 5e-5;
  DriveSpec drive;
  double max_overlap_ratio = 0.5;
  // Trajectories do not depend on it (the pair order is canonical); 0.8 cm
  // was fastest on the paper box and on wide boxes of 1e5-1e6 grains
  // (skins of 0.2-1.6 cm measured).
  double skin_cm = 0.8;
  int threads = 1;
  // Preparation only: a drag −m·drag·v (and −I·drag·Ω) that keeps grains
  // falling into place slow enough to land without runaway overlaps. Zero in
  // every measured run.
  double drag_per_s = 0.0;
  GearCoefficients gear = GearCoefficients::velocityDependent();
  // From this many dynamic particles on (0: never), steps are taken several
  // at a time in one sweep over memory, each a block behind the one before:
  // a wide box's state does not fit in the caches, and one sweep for several
  // steps saves most of the traffic. Each thread takes a sweep of this many
  // steps, the threads' sweeps following each other: a grain's data then
  // crosses from one core to another once per threads × this many steps
  // (one sweep shared out made it cross within every sweep). In all at most
  // kMaxStepsInFlight. The same bytes either way (tests). 1: one step at a
  // time.
  int steps_in_flight_per_thread = 8;
  std::size_t steps_in_flight_from_grains = 16384;
  // Tests only: false lets every window run to its full length, whatever the
  // displacements, so that windows in which the pair list had to be rebuilt
  // are met (and taken again step by step).
  bool window_lookahead = true;
  // Where the skin's room would allow only a short window, the pair list
  // is built ahead of need, at that window's start (core/simulation_pipeline.cpp).
  // The same bytes either way; false: built only where a step alone would
  // build it (tests compare the builds).
  bool early_rebuild = true;
  // Tests only: false takes the way of a system that cannot share the
  // buffers' grains part (no memfd): separate buffers, no steps in flight.
  bool share_buffers = true;
  // What watches the pair-list builds and the windows (core/step_observer.h;
  // tests, shakebox-bench); null: nothing does, as in every run. It must
  // outlive the Simulation. Results do not depend on it.
  StepObserver* observer = nullptr;
};

// One touching pair of a force evaluation, by id: the force on i is
// F_N n + F_S t with n = branch / |branch| and t = (−n_y, n_x) (SPEC §2), j
// gets its negative.
struct PairContact {
  std::uint32_t id_i = 0, id_j = 0;
  double normal_dyn = 0.0, shear_dyn = 0.0;     // F_N, F_S
  double branch_x_cm = 0.0, branch_y_cm = 0.0;  // r_i − r_j
  double overlap_cm = 0.0;                      // ξ
};

// Which state touchingPairs evaluates the contact law at.
enum class ContactsAt {
  // The predicted state the next step computes its forces at: called
  // before a step, it gives the pairs behind that step's contactForces().
  NextStep,
  // The corrected state now, walls at the current time: before the first
  // step, the state the constructor computed its forces at.
  Current,
};

struct Energies {
  double kinetic_translational_erg = 0, kinetic_rotational_erg = 0;
  double potential_gravitational_erg = 0, potential_elastic_erg = 0;
};

// Energy that entered and left the grains since the clock was last
// restarted, erg. The balance: change of (kinetic + potential) energy =
// wall_work − dissipated (normal + shear + drag); the powers are integrated
// with the trapezoidal rule over the steps.
struct EnergyAudit {
  double wall_work_erg = 0;  // Σ over wall contacts of (force on the grain)·(wall velocity)
  double dissipated_normal_erg = 0, dissipated_shear_erg = 0, dissipated_drag_erg = 0;
  double dissipated_erg() const {
    return dissipated_normal_erg + dissipated_shear_erg + dissipated_drag_erg;
  }
};

// Everything that determines the future of a Simulation, for checkpoints:
// the Gear values, the clock and the pair list (its order fixes the
// summation order, so it is saved rather than rebuilt). Per-particle arrays
// are in memory order: place k holds the particle id_of_place[k], and the
// pair list names places too.
struct SimulationState {
  std::int64_t step = 0;
  DriveSpec drive;
  double drag_per_s = 0.0;
  // Predicted for the next step, as they are between steps.
  std::array<std::vector<double>, 6> gear_x, gear_y, gear_angle;
  // Corrected x, y, angle, vx, vy, spin of the last step.
  std::array<std::vector<double>, 6> corrected;
  // The last step's contact forces on every particle (a frame due right
  // after a resume writes them).
  std::vector<double> force_x, force_y;
  NeighborList::State neighbors;
  std::vector<std::uint32_t> id_of_place;  // all particles; walls keep their ids
  EnergyAudit audit;
  std::array<double, 4> last_power{};  // wall, normal, shear, drag at the last force evaluation
  bool have_last_power = false;
};

class Simulation {
 public:
  Simulation(const System& system, const SimulationOptions& options);

  // Advances one Δt. Throws RunFailure when the state has gone bad.
  void step();
  // Advances `steps` Δt (the same as as many step() calls, to the last bit)
  // and returns the largest overlap ratio met on the way. The corrected
  // state that positions(), energies(), state() ... report is written only
  // at the last step (and where a check needs it): between observations
  // that saves a tenth of the Gear pass's memory traffic.
  double advance(std::int64_t steps);
  // Restarts the clock at t = 0 with another drive (after settling): the
  // state is kept, the box is at its rest position at φ = 0.
  void restartClock(const DriveSpec& drive);
  void setDrag(double drag_per_s) {
    options_.drag_per_s = drag_per_s;
    ++state_changes_;
  }
  SimulationState state() const;
  // Continues from a saved state of a Simulation built on the same System and
  // options: every later step gives the same bytes as the original would.
  void restore(const SimulationState& state);

  std::int64_t stepCount() const { return step_; }
  double time_s() const { return static_cast<double>(step_) * options_.dt_s; }
  const Drive& drive() const { return drive_; }
  const System& system() const { return system_; }
  std::size_t size() const { return system_.size(); }

  // Current state of all particles in id order, lab frame, interleaved x,y.
  // With periodic sides x is wrapped into the period [0, W).
  void positions(std::vector<double>& xy) const { positionsOf(xy, true); }
  // The same with x as each particle has travelled since it was placed,
  // unwrapped (the intruder's track); positions() without periodic sides.
  void unwrappedPositions(std::vector<double>& xy) const { positionsOf(xy, false); }
  // The period of x, cm; 0 without periodic sides.
  double period_cm() const { return period_cm_; }
  void velocities(std::vector<double>& xy) const;
  void angles(std::vector<double>& out) const;
  void spins(std::vector<double>& out) const;
  // The particles with the dynamic ones at their current state (box frame
  // = lab frame while the box is at rest): a System to start another run from.
  System currentSystem() const;
  // Total contact force on each particle (gravity excluded), from the last
  // force evaluation (at the predicted state of the last step).
  void contactForces(std::vector<double>& xy) const;
  // The touching pairs and their forces at `at`, in pair-list order (each
  // particle's pairs in the order its force sums add them), computed afresh
  // by the same law and arithmetic as a step's: nothing a step does depends
  // on it, and it costs a step's force evaluation (for frames that record
  // their contacts: core/simulation_contacts.cpp).
  void touchingPairs(ContactsAt at, std::vector<PairContact>& out) const;
  Energies energies() const;
  // Energy budget since the last restartClock() (or construction).
  const EnergyAudit& audit() const { return audit_; }
  double meanKineticEnergyPerDynamic_erg() const;
  // Largest ξ / min(R_i, R_j) seen in the last force evaluation.
  double maxOverlapRatio() const { return max_overlap_ratio_; }
  // Its pairs name places in memory; idOfPlace() turns them into ids.
  const NeighborList& neighbors() const { return neighbors_; }
  const std::vector<std::uint32_t>& idOfPlace() const { return id_of_place_; }
  // Throws RunFailure when any dynamic particle is NaN or has left the box.
  void checkState() const;
  // How many steps a window takes at a time here (1: none in flight): the
  // steps in flight per thread times the threads, at most this many.
  static constexpr int kMaxStepsInFlight = 64;
  int stepsInFlight() const;

 private:
  // The dissipation of the pairs is summed per block of pairs whose first
  // particle lies in one range of this many places, block sums then in
  // block order: the same sums on any thread count and for any skin (pairs
  // apart add nothing), without a serial pass over all pairs.
  static constexpr std::size_t kParticleBlock = 512;
  // NaN spreads from one particle to all within a few steps: the state is
  // checked every this many steps (and before every frame, by the caller).
  static constexpr std::int64_t kCheckEvery = 64;
  // The longest window of steps in flight (its copy of the state at the
  // start is amortised over it; the pair list's life ends it sooner).
  static constexpr std::int64_t kWindowMax = 256;
  // The predicted y and v_y of all particles and the box offset, for one
  // force evaluation; x, v_x and the spin have one array for all steps (px_,
  // pvx_, pw_): the walls' are the same at every step, and each grain's is
  // read by the steps in flight one after another, just as its Gear values
  // are. So are a grain's y, v_y and force sums: their buffers share the
  // grains' part (SharedPrefixArrays) and differ in the walls'.
  struct Predicted {
    double* y = nullptr;
    double* vy = nullptr;
    double offset_cm = 0.0;
  };
  struct Forces {
    double* x = nullptr;
    double* y = nullptr;
    double* torque = nullptr;
  };
  void stepKeeping(bool keep_corrected);
  // Takes the particles into the memory order `order` (place k gets the one
  // now at order[k]) and drops the pair list, which names places.
  void reorder(const std::vector<std::uint32_t>& order);
  // Per-particle constants and the pair search for the current id_of_place_.
  void placeConstants();
  // Whether the predicted state (before a pair-list build) is finite and in
  // the box; when not, the step keeps its corrected state and checkState()
  // reports after it.
  bool predictedStateOk(int buffer) const;
  // Whether the corrected state of dynamic particles [begin, end) is finite
  // and in the box at box offset offset_cm (checkState() reports).
  bool correctedStateOk(std::size_t begin, std::size_t end, double offset_cm) const;
  enum class StateProblem { kNone, kNotFinite, kOutsideBox };
  // What is wrong with dynamic particle p's corrected state at box offset
  // offset_cm.
  StateProblem correctedProblem(std::size_t p, double offset_cm) const;
  // What is wrong with one dynamic particle's state (y in the box frame).
  StateProblem stateProblem(double x_cm, double y_box_cm, double vx_cm_per_s, double vy_cm_per_s,
                            double spin_rad_per_s) const;
  void loadCurrent(int buffer, double t_s);
  void loadDynamic(int buffer, std::size_t begin, std::size_t end);
  void loadWalls(int buffer, double t_s);
  // Forces at pred_[buffer] into force_[buffer], the pair list refreshed
  // first where it needs it; the powers into power_.
  void computeForces(int buffer);
  // Whether the pair list must be built before the forces at pred_[buffer].
  bool pairListDue(int buffer);
  // computeForces on threads: parts of the pair list, each adding to the
  // particles it owns, then the shared particles gathered in pair order;
  // each thread's worst overlap in worst_of_slot_.
  void threadedForces(int buffer);
  // One thread (with touching_[slot]): the forces of pairs [begin, end) added to force_[buffer]
  // (whose entries they name must be zeroed or partly summed), their
  // dissipation to normal and shear, in pair order.
  void pairForces(int buffer, std::size_t begin, std::size_t end, std::size_t slot,
                  WorstOverlap& worst, double& normal, double& shear);
  // The audit powers (wall, normal, shear) of the step whose forces are in
  // force_[buffer].
  std::array<double, 3> powersOf(int buffer) const;
  void zeroForces(int buffer, std::size_t begin, std::size_t end);
  // One thread (touching_[slot]): block b's forces into force_[buffer],
  // the sums of the particles it reaches zeroed first from `zeroed` on
  // (which follows), its dissipation into block_normal_/block_shear_.
  void blockForces(int buffer, std::size_t b, std::size_t slot, WorstOverlap& worst,
                   std::size_t& zeroed);
  // Corrector of the step that read pred_[buffer] and predictor of the next
  // (into pred_[next(buffer)]) for dynamic particles [begin, end). A step
  // that does not keep its corrected state does not keep its forces either:
  // with shared buffers the pass zeroes the grains' sums as it reads them,
  // for the next step (see grain_sums_zero_).
  void correctAndPredict(int buffer, std::size_t begin, std::size_t end, bool keep_corrected);
  // The rule for that: whether the Gear pass of a step that keeps (or not)
  // its corrected state zeroes the grains' force sums for the next step.
  bool gearZeroesSums(bool keep_corrected) const { return shared_buffers_ && !keep_corrected; }
  void resizePairArrays();
  // The parts of the pair list and the particles' owners for computeForces
  // on threads (part_block_ … shared_force_), once per pair list.
  void assignParts();
  // Of assignParts: the shared particles' incidence lists (shared_offset_,
  // shared_incidence_) from the slotted pairs.
  void sharedIncidence();
  // The pair list built at pred_[buffer], and the pair arrays that follow
  // it; ahead_of_need: at a window's start, before a step alone would need
  // it (for the observer).
  void buildPairList(int buffer, bool ahead_of_need = false);
  void accumulateAudit();
  // Kinetic and gravitational energy of the dynamic particles, added to e.
  void addBodyEnergies(Energies& e) const;
  // The particle at place p, by id, species, radius and position.
  std::string describe(std::size_t p) const;

  // Steps in flight (core/simulation_pipeline.cpp): how many of the next
  // `remaining` steps a window can take (0: none, step one by one; the pair
  // list built first where it is due or has room for only a short window), and the
  // window itself, which takes them (or, where one of them would have
  // rebuilt the pair list or failed, takes them again one by one from a
  // copy of the state at its start, up to that step: the same bytes as one
  // by one).
  std::int64_t windowLength(std::int64_t remaining);
  // How many steps the skin's room left allows a window from displacements
  // `leaders`, as far as the growth seen lately tells.
  std::int64_t stepsTheSkinAllows(const NeighborList::Largest& leaders) const;
  // Returns the largest overlap ratio met; `taken` says how many of the
  // steps it took (fewer where it was taken again up to a rebuild).
  double runWindow(std::int64_t steps, bool keep_last, std::int64_t& taken);
  // Its parts (core/simulation_pipeline.cpp): the stages the scheduler
  // runs, the set-up (whether this window copies the Gear values at its
  // start), the first step that must be taken again (steps: none), the
  // displacements' growth, and the two ends: taken again step by step from
  // the copy, or kept.
  struct WindowStages;
  bool beginWindow(std::int64_t steps);
  std::int64_t firstStepToTakeAgain(std::int64_t steps);
  void rememberGrowth(std::int64_t steps, bool taken_again);
  double takeAgain(const WindowStages& window, std::int64_t steps);
  double keepWindow(const WindowStages& window);
  // Gear array k of 18: x, y and the angle, orders 0 … 5 each.
  std::vector<double>& gearValues(std::size_t k);

  System system_;  // in id order, as given
  // Where each particle is (the walls never move: place = id for them) and
  // the constants the step reads, in memory order.
  std::vector<std::uint32_t> id_of_place_;
  std::vector<double> radius_, mass_, inv_mass_, inv_inertia_;
  std::vector<std::uint8_t> fixed_;  // the walls, which never interact with each other
  double strip_cm_ = 0.0;            // of the memory order: one ordinary grain's diameter
  SpatialOrder sorter_;
  // Periodic sides: the period of x (0: none) and, for the memory order, x
  // wrapped into it.
  double period_cm_ = 0.0;
  std::vector<double> wrapped_x_;
  void positionsOf(std::vector<double>& xy, bool wrap_x) const;
  // The order of places for the first n dynamic particles at (x, y).
  const std::vector<std::uint32_t>& spatialOrder(const double* x_cm, const double* y_cm,
                                                 std::size_t n);
  // The pair list's image shifts, or null without a period.
  const double* imageShifts() const {
    return period_cm_ > 0.0 ? neighbors_.imageShift().data() : nullptr;
  }
  std::vector<double> reorder_scratch_;
  std::vector<std::uint32_t> reorder_ids_;
  SimulationOptions options_;
  Drive drive_;
  std::int64_t step_ = 0;
  std::size_t n_ = 0, dynamic_ = 0;
  // Between steps: Gear values predicted for the next step; the corrected
  // state of the last one (value and rate) in cx_ … cw_.
  GearState gx_, gy_, ga_;
  std::vector<double> cx_, cy_, ca_, cvx_, cvy_, cw_;
  // One of each per step in flight (at least two), steps taking them in
  // turn: the next step reads pred_[cur_] and sums into force_[cur_], and its
  // Gear pass writes pred_[next(cur_)]; force_[previous(cur_)] holds the last
  // step's forces.
  std::vector<Predicted> pred_;
  std::vector<double> px_, pvx_, pw_;
  std::vector<Forces> force_;
  // Where pred_'s and force_'s arrays live: the grains' part is one copy for
  // all buffers (shared_buffers_; without it, no steps in flight).
  SharedPrefixArrays pred_y_, pred_vy_, force_x_, force_y_, torque_;
  bool shared_buffers_ = false;
  int cur_ = 0;
  int next(int buffer) const {
    return buffer + 1 == static_cast<int>(pred_.size()) ? 0 : buffer + 1;
  }
  int previous(int buffer) const {
    return buffer == 0 ? static_cast<int>(pred_.size()) - 1 : buffer - 1;
  }
  // With threads: the first block of each part of the pair list
  // (computeForces), each particle's owning part (or shared, or no pairs),
  // the shared particles in id order and, for their pairs, the force on the
  // first particle and both torques, side by side so that the gather reads
  // one cache line per pair. shared_slot_[k] is pair k's place among those
  // pairs; shared_incidence_[shared_offset_[s] ...) lists 2·slot + side for
  // shared particle s in ascending pair order.
  struct PairForce {
    double fx = 0.0, fy = 0.0, torque_i = 0.0, torque_j = 0.0;
  };
  std::vector<std::size_t> part_block_;
  bool parts_fresh_ = false;  // the arrays below made for the current pair list
  // Owner of a particle with threads: a part's number, or one of these.
  static constexpr std::uint16_t kShared = 0xFFFF, kNobody = 0xFFFE;
  std::vector<std::uint16_t> owner_;
  std::vector<std::uint32_t> shared_, shared_index_, shared_slot_;
  std::vector<std::uint32_t> shared_offset_, shared_incidence_, shared_fill_;
  std::vector<PairForce> shared_force_;
  // Of resizePairArrays on threads: which particles each part's pairs name,
  // the shared particles and the slotted pairs up to each range or part,
  // the slotted pairs in order.
  std::vector<std::vector<std::uint8_t>> named_by_part_;
  std::vector<std::size_t> shared_before_, slots_before_;
  std::vector<std::uint32_t> slotted_pair_;
  std::vector<std::size_t> block_start_;  // first pair of each block
  // Dynamic particles [0, block_reach_[b]) hold every dynamic particle that
  // blocks 0 … b's pairs name (at least the block's own).
  std::vector<std::size_t> block_reach_;
  std::vector<std::vector<double>> block_normal_, block_shear_;  // per buffer, per block
  std::vector<double> pair_m_eff_;              // m_i m_j / (m_i + m_j) of each listed pair, g
  std::vector<NeighborList::Largest> leaders_;  // displacements per range (threads)
  // Per thread, a chunk of one block's touching pairs: their separations
  // (which the contact law reuses), then their forces.
  std::vector<TouchingChunk> touching_;
  std::vector<WorstOverlap> worst_of_slot_;
  NeighborList neighbors_;
  double max_overlap_ratio_ = 0.0;
  std::uint32_t worst_pair_ = 0;
  // Of the windows: the Gear values at the start of the first window since
  // the pair list was built (to take a window again step by step from
  // there), what else that needs, each step's displacements, and how fast
  // the sum of the two largest grew per step in the last windows, cm.
  std::array<std::vector<double>, 18> window_start_;
  struct WindowStart {
    std::int64_t step = -1;  // < 0: none
    int buffer = 0;
    std::size_t builds = 0;
    std::uint64_t state_changes = 0;
    EnergyAudit audit;
    std::array<double, 4> last_power{};
    bool have_last_power = false;
  };
  WindowStart window_start_at_;
  // Counts what changes the state other than a step (restore(), a new
  // clock, the drag, a re-sort): a window start taken before is no longer
  // one to take steps again from.
  std::uint64_t state_changes_ = 0;
  std::vector<NeighborList::Largest> window_leaders_;
  std::vector<WorstOverlap> window_worst_;
  // The scheduler's slots (core/flight_scheduler.h), kept from window to
  // window.
  std::unique_ptr<Flight[]> flights_;
  std::size_t flight_slots_ = 0;
  std::vector<NeighborList::Largest> window_wall_leaders_;
  std::vector<std::array<double, 3>> window_power_;
  double displacement_growth_cm_ = -1.0;  // < 0: not measured yet
  // The displacements of the dynamic particles at pred_[cur_], as the last
  // window's Gear pass found them (while fresh: nothing has changed since).
  NeighborList::Largest dynamic_leaders_;
  bool dynamic_leaders_fresh_ = false;
  EnergyAudit audit_;
  std::array<double, 4> power_{}, last_power_{};  // wall, normal, shear, drag (erg/s)
  bool have_last_power_ = false;
  bool check_after_step_ = false;
  // Whether the grains' force sums (one array for all buffers where they are
  // shared) are all +0.0, the last Gear pass having zeroed them as it read
  // them: the next force evaluation then zeroes only the walls' (at 10^6
  // grains the separate zeroing was 3-4 % of a step's samples, perf). False
  // wherever the sums are a step's forces, kept for what reports them: so
  // always outside advance(), whose last step keeps its state (restore()
  // clears it all the same).
  bool grain_sums_zero_ = false;
};

}  // namespace shakebox
