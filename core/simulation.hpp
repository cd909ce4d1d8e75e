#pragma once
// One simulated system: model (what the user chose), properties and walls (what the
// scene built), state (what the step changes), and derived data (neighbour list).

#include <cstdint>
#include <vector>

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

  // One velocity-Verlet step (SPEC.md §1):
  //   v += dt/2 F/m, x += dt v          (kick_drift)
  //   walls to t + dt                    (move_walls)
  //   neighbour list, if stale           (update_neighbours)
  //   v* = v(t+dt/2) + dt/2 F(t)/m       (predict_velocities)
  //   F(x(t+dt), v*)                     (compute_forces)
  //   v += dt/2 F/m                      (kick)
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

  // Use the O(N^2) reference loop instead of the fast kernel (tests only).
  void use_reference_forces(bool on) { reference_ = on; }

 private:
  void kick_drift();
  void move_walls();
  void update_neighbours();
  void predict_velocities();
  void compute_forces();
  void kick();

  Model model_;
  DiskProperties props_;
  WallGeometry walls_;
  State state_;
  std::vector<std::uint32_t> mobile_;
  NeighbourList list_;
  ForceKernel kernel_;
  ForceScratch scratch_;
  // v* = v(t) + dt a(t), the velocities the velocity-dependent forces see (derived from
  // the state each step; not state).
  DiskState predicted_;
  bool reference_ = false;
};

}  // namespace shearcell
