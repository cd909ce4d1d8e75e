#pragma once
// One simulated system: model (what the user chose), properties and walls (what the
// scene built), state (what the step changes), and derived data (neighbour list and the
// kernel's scratch arrays, rebuilt from the state at will).
//
// The step keeps the disks in slots of its own (disk_order.hpp), renumbered in space when
// it is built and at neighbour-list rebuilds; what this class gives out (state(),
// properties(), ids) is by disk id, as the scene made it.

#include <cmath>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "contact_law.hpp"
#include "disk_order.hpp"
#include "force_kernel.hpp"
#include "forces.hpp"
#include "integrator_stages.hpp"
#include "mass_classes.hpp"
#include "model.hpp"
#include "neighbour_list.hpp"
#include "pair_split.hpp"
#include "spin_barrier.hpp"
#include "state.hpp"
#include "step_bound.hpp"
#include "step_plan.hpp"
#include "sweep_plan.hpp"
#include "thread_shares.hpp"
#include "walls.hpp"

namespace shearcell {

class Simulation {
 public:
  Simulation(Model model, DiskProperties props, WallGeometry walls, State state);

  // Forces of the current positions and velocities, for a state that has none yet
  // (a freshly built scene). A restored state carries its own.
  void compute_initial_forces();

  // One velocity-Verlet step (SPEC.md §1), in stages:
  //   kick_drift   v(t+dt/2) = v + dt/2 F/m, x += dt v(t+dt/2), v* = v(t+dt/2) + dt/2 F/m
  //   walls        prescribed wall motion to t + dt
  //   neighbours   rebuild the Verlet list if some disk moved half the skin
  //   pair forces  F(x(t+dt), v*) for every listed pair
  //   gather_kick  sum per disk in partner-id order, bottom friction, v += dt/2 F/m
  // v*, the predicted end-of-step velocity, is what the velocity-dependent forces see
  // (with the half-step velocity, t_c and e would be only first-order accurate).
  // The fast path runs the steps of one advance() in one parallel region, and each step's
  // gather_kick with the next step's kick_drift on disks still in cache: the same
  // operations, so the same bits as steps one at a time.
  void step() { advance(1); }
  void advance(std::uint64_t steps);
  // advance(steps) with `after_each` called after every step, on the thread that moves the
  // walls, while the others wait: what a torque-limited wheel reads (kinematics(), wall_state())
  // and sets (set_wheel_omega) each step. It sees the disks where the step left them, but neither
  // state() nor the step count, which an advance brings up to date at its end. The same
  // bits as advance(1) then after_each, step by step, in one parallel region: the steps
  // take two passes (step_plan.hpp), whose gather leaves every disk's state in its arrays.
  using AfterStep = std::function<void(Simulation&)>;
  void advance(std::uint64_t steps, const AfterStep& after_each);

  const Model& model() const { return model_; }
  const DiskProperties& properties() const { return props_; }
  const WallGeometry& wall_geometry() const { return walls_; }
  // The state, disks by id.
  const State& state() const;
  // The walls' state now (also within advance's after_each).
  const WallState& wall_state() const { return state_.walls; }
  // Disk `id`'s position, velocity, spin and radius now, from its slot: what state() holds,
  // without refreshing all of it (a torque-limited wheel reads its contacts every step).
  DiskKinematics kinematics(std::uint32_t id) const {
    const std::uint32_t k = order_.slot[id];
    const DiskState& s = state_.disks;
    return {s.x[k], s.y[k], s.vx[k], s.vy[k], s.spin[k], slot_props_.radius_m[k]};
  }
  // The neighbour list (counts; its pairs are by slot: listed_pairs() gives them by id).
  const NeighbourList& neighbours() const { return list_; }
  // The listed pairs as ids (i, j), i < j, in the list's order.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> listed_pairs() const;
  const std::vector<std::uint32_t>& mobile_ids() const { return mobile_; }
  // How the fast step is scheduled (step_plan.hpp): the forced modes and the thresholds
  // it is chosen by. Set between steps; changes no bit.
  const EngineTuning& tuning() const { return tuning_; }
  void set_tuning(const EngineTuning& tuning);
  // The plan an advance on `threads` threads would take now (step_plan.hpp).
  StepPlan plan(std::size_t threads) const;
  // Whether the pair pass counts each group's live terms, so that the one pass reads only
  // the groups of the sum table that hold some (chosen at each rebuild: when few listed
  // pairs touch; speed only, never bits).
  bool sums_counted() const { return sums_.counts().count != nullptr; }
  // Whether the last advance left the step swept (sweep_plan.hpp), and how.
  bool swept() const { return sweep_.active(); }
  SweepPlan::Counts sweep_counts() const { return sweep_.counts(); }
  // How many steps so far were taken several in one sweep (simulation_paired.cpp).
  std::uint64_t paired_steps() const { return paired_; }
  // Whether the one pass picks the disks' masses by class (mass_classes.hpp): the slots
  // take at most MassClasses::kMax distinct values.
  bool masses_by_class() const { return classes_.usable(); }
  // Whether the slots are still the ids (false once a rebuild has renumbered them).
  bool slots_are_ids() const { return order_.is_identity(); }

  // Changes of the prescribed wall motion, made between steps by the phase plan.
  void set_wheel_omega(double omega_rad_s);
  void start_ring_ramp(double to_m, std::uint64_t steps);
  void set_phase(std::uint32_t phase) {
    state_.phase = phase;
    view_fresh_ = false;
  }

  // Step with the O(N^2) reference loop instead of the fast kernel (tests only); the slots
  // go back to id order, since that loop sums in slot order.
  void use_reference_forces(bool on);
  // Keep the slots in id order at rebuilds (tests: the renumbering must change no bit).
  void keep_id_order() {
    restore_id_order();
    renumber_ = false;
  }
  // Each stage of the fast step timed alone on a copy of this simulation (1 thread), the
  // fastest of `reps` runs, in µs (stage_timing.cpp; benchmarks only).
  struct StageTimes {
    double pair_pass_us = 0, gather_kick_us = 0, kick_drift_us = 0, walls_us = 0;
  };
  StageTimes time_stages(int reps) const;
  // Use the kernel with bottom friction in its loop even when mu_b = 0 (tests: a term that
  // is off must change nothing but the cost).
  void force_bottom_friction_term();

 private:
  // The fast path's advance and its stages (simulation_fast.cpp).
  struct Worker;
  template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
  void run_fast(std::uint64_t steps);
  void begin_advance(std::size_t threads);
  void take_range(Worker& w) const;
  void split_pairs(std::size_t threads);
  template <bool kClampAttraction>
  void meet_after_drift(Worker& w, std::uint64_t step);
  void rebalance(Worker& w);
  bool list_stale(Worker& w, double& all_fastest2);
  void rebuild(Worker& w);
  stages::FinishInputs finish_inputs(const SumRows& rows);
  template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
  void unswept_step(Worker& w, std::uint64_t step, bool last, double all_fastest2);
  template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
  std::uint64_t swept_step(Worker& w, std::uint64_t step, std::uint64_t left, double all_fastest2);
  double half_skin() const { return std::sqrt(list_.limit2()); }
  void step_reference();
  void step_gear();
  void start_gear();
  void select_step(bool bottom_friction);
  void move_walls();
  bool move_wall_disks(std::uint64_t next_step);
  bool ring_in_hot(const WallState& w) const;
  void finish_step();
  void end_of_step(Worker& w);
  stages::DiskArrays disk_arrays();  // the step's per-disk arrays, by slot
  void renumber_in_space();
  void restore_id_order();
  void renumber_slots(const std::vector<std::uint32_t>& from);
  void reset_sums();
  // The first slot of thread t's free disks, of `threads`, by the threads' shares.
  std::size_t slot_cut(std::size_t t, std::size_t threads) const;
  void plan_sweep(std::size_t threads);  // or back to the list's layout when it cannot
  void unsweep();
  template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
  double sweep_pairs(std::size_t tid, bool last, const stages::DiskArrays& arrays,
                     const stages::FinishInputs& in, double* deepest);
  // Up to kSweepSteps steps in one sweep (simulation_paired.cpp): how many, what they
  // measured. Each step in flight holds a table (a few hundred KB at 300k); the later
  // steps cost less than the first, the more of them the less (tools/bench/README.md).
  static constexpr int kSweepSteps = 8;
  struct SweptSteps {
    int count = 0;
    double fastest[kSweepSteps] = {};  // each step's largest |v(t+dt/2)|^2
    double deepest[kSweepSteps] = {};  // each step's deepest overlap
  };
  void start_bound();
  void note_partners();
  int stage_walls(std::uint64_t next_step, int extra);
  template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
  void sweep_steps(bool last, const stages::DiskArrays& arrays, const stages::FinishInputs& in,
                   SweptSteps& out);
  template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
  std::uint64_t several_steps(Worker& w, std::uint64_t step, std::uint64_t left,
                              SweptSteps& several);
  template <bool kBottomFriction, bool kPredict>
  double finish_runs(const SweepPlan::Run* from, const SweepPlan::Run* to, bool last,
                     const stages::DiskArrays& arrays, const stages::FinishInputs& in);

  Model model_;
  EngineTuning tuning_;
  StepPlan plan_;         // the running advance's (chosen at its start and at each rebuild)
  DiskProperties props_;  // by id
  WallGeometry walls_;    // wall disks: their slots are their ids
  State state_;           // disks by slot
  DiskOrder order_;
  DiskProperties slot_props_;   // props_ by slot
  MassClasses classes_;         // of slot_props_
  std::size_t renumbered_ = 0;  // slots [0, renumbered_) may be renumbered: below every wall disk
  bool renumber_ = true;
  std::uint64_t next_renumber_ = 0;  // renumber at the rebuild that brings this count
  mutable State view_;  // state_ with disks by id, refreshed when asked for after a change
  mutable bool view_fresh_ = false;
  std::vector<std::uint32_t> mobile_;        // ids of the free disks, ascending
  std::vector<std::uint32_t> mobile_slots_;  // their slots, ascending
  NeighbourList list_;
  void (Simulation::*run_fn_)(std::uint64_t) =
      nullptr;  // the fast steps for this model's terms, chosen once
  HotLines hot_;
  SumTable sums_;  // of the list (sum_table.hpp), or laid out by sweep_
  SweepPlan sweep_;
  std::vector<SumTable> tables_;  // the later steps' tables when steps share a sweep (its layout)
  std::vector<HotDisk> staged_;   // the wall disks' hot lines for those steps
  StepBound bound_;               // how far the next steps can drift (one thread)
  std::uint64_t paired_ = 0;
  std::vector<std::uint8_t> moved_;  // per-thread flags, one cache line apart
  std::vector<double> reach_;        // per thread, a line apart: fastest |v|^2, farthest^2
  ThreadShares shares_;      // the threads' split of the step's work: speed only, never bits
  PairSplit split_;          // the threads' pairs in the unswept schedules
  SpinBarrier meet_;         // where the step's threads meet, once a step
  SpinBarrier shared_done_;  // each thread's pairs that touch other threads' lines computed
  bool reference_ = false;
  const AfterStep* after_each_ = nullptr;  // advance's, while it runs
  // The ring (radius, velocity) whose disks the hot lines and positions hold, once placed
  // by move_wall_disks.
  bool ring_in_hot_ = false;
  double ring_hot_[2] = {0.0, 0.0};
};

}  // namespace shearcell
