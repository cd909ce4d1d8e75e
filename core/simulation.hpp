#pragma once
// One simulated system: model (what the user chose), properties and walls (what the
// scene built), state (what the step changes), and derived data (neighbour list and the
// kernel's scratch arrays, rebuilt from the state at will).

#include <cstdint>
#include <vector>

#include "force_kernel.hpp"
#include "forces.hpp"
#include "model.hpp"
#include "neighbour_list.hpp"
#include "state.hpp"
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
  // The fast path runs the stages in one parallel region per step.
  void step();
  void advance(std::uint64_t steps) {
    for (std::uint64_t k = 0; k < steps; ++k) step();
  }

  const Model& model() const { return model_; }
  const DiskProperties& properties() const { return props_; }
  const WallGeometry& wall_geometry() const { return walls_; }
  const State& state() const { return state_; }
  const NeighbourList& neighbours() const { return list_; }
  const std::vector<std::uint32_t>& mobile_ids() const { return mobile_; }

  // Changes of the prescribed wall motion, made between steps by the phase plan.
  void set_wheel_omega(double omega_rad_s);
  void start_ring_ramp(double to_m, std::uint64_t steps);
  void set_phase(std::uint32_t phase) { state_.phase = phase; }

  // Step with the O(N^2) reference loop instead of the fast kernel (tests only).
  void use_reference_forces(bool on) { reference_ = on; }
  // Use the kernel with bottom friction in its loop even when mu_b = 0 (tests: a term that
  // is off must change nothing but the cost).
  void force_bottom_friction_term();

 private:
  template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
  void step_fast();
  void step_reference();
  void step_gear();
  void start_gear();
  void select_step(bool bottom_friction);
  void move_walls();
  void finish_step();

  Model model_;
  DiskProperties props_;
  WallGeometry walls_;
  State state_;
  std::vector<std::uint32_t> mobile_;
  NeighbourList list_;
  void (Simulation::*step_fn_)();  // the fast step for this model's terms, chosen once
  std::vector<HotDisk> hot_;
  std::vector<PairOut> pair_out_;
  std::vector<std::uint8_t> moved_;  // per-thread flags, one cache line apart
  bool reference_ = false;
};

}  // namespace shearcell
