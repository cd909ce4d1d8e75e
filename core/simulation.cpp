#include "simulation.hpp"

#include <stdexcept>

namespace shearcell {

Simulation::Simulation(Model model, DiskProperties props, WallGeometry walls, State state)
    : model_(model),
      props_(std::move(props)),
      walls_(std::move(walls)),
      state_(std::move(state)),
      list_(model.skin_m),
      kernel_(select_force_kernel(model)) {
  if (state_.disks.size() != props_.size())
    throw std::invalid_argument("state and disk properties differ in size");
  for (std::size_t d = 0; d < props_.size(); ++d)
    if (is_mobile(props_.kind[d])) mobile_.push_back(static_cast<std::uint32_t>(d));
  place_wall_disks(walls_, state_.walls, state_.disks);
  list_.build(props_, state_.disks);
}

void Simulation::compute_initial_forces() {
  // At rest in time: the state's own velocities are the ones to use.
  predicted_ = state_.disks;
  compute_forces();
}

void Simulation::step() {
  kick_drift();
  move_walls();
  update_neighbours();
  predict_velocities();
  compute_forces();
  kick();
  ++state_.step;
  state_.time_s = static_cast<double>(state_.step) * model_.dt_s;
}

void Simulation::kick_drift() {
  const double dt = model_.dt_s, half = 0.5 * model_.dt_s;
  DiskState& s = state_.disks;
  for (const std::uint32_t d : mobile_) {
    s.vx[d] += half * s.fx[d] * props_.inv_mass[d];
    s.vy[d] += half * s.fy[d] * props_.inv_mass[d];
    s.spin[d] += half * s.torque[d] * props_.inv_inertia[d];
    s.x[d] += dt * s.vx[d];
    s.y[d] += dt * s.vy[d];
    s.angle[d] += dt * s.spin[d];
  }
}

void Simulation::move_walls() {
  if (walls_.empty()) return;
  advance_walls(state_.walls, state_.step + 1, model_.dt_s);
  place_wall_disks(walls_, state_.walls, state_.disks);
}

void Simulation::update_neighbours() { list_.update(props_, state_.disks); }

// Velocity-dependent forces (dashpots, tangential and bottom friction) would otherwise
// see the half-step velocity, half a step late: a first-order error in t_c and e.
void Simulation::predict_velocities() {
  const double half = 0.5 * model_.dt_s;
  const DiskState& s = state_.disks;
  predicted_.x = s.x;
  predicted_.y = s.y;
  predicted_.vx = s.vx;
  predicted_.vy = s.vy;
  predicted_.spin = s.spin;
  for (const std::uint32_t d : mobile_) {
    predicted_.vx[d] = s.vx[d] + half * s.fx[d] * props_.inv_mass[d];
    predicted_.vy[d] = s.vy[d] + half * s.fy[d] * props_.inv_mass[d];
    predicted_.spin[d] = s.spin[d] + half * s.torque[d] * props_.inv_inertia[d];
  }
}

void Simulation::compute_forces() {
  predicted_.fx.resize(props_.size());
  predicted_.fy.resize(props_.size());
  predicted_.torque.resize(props_.size());
  if (reference_)
    reference_forces(model_, props_, predicted_);
  else
    kernel_(model_, props_, mobile_, list_, predicted_, scratch_);
  std::swap(state_.disks.fx, predicted_.fx);
  std::swap(state_.disks.fy, predicted_.fy);
  std::swap(state_.disks.torque, predicted_.torque);
}

void Simulation::kick() {
  const double half = 0.5 * model_.dt_s;
  DiskState& s = state_.disks;
  for (const std::uint32_t d : mobile_) {
    s.vx[d] += half * s.fx[d] * props_.inv_mass[d];
    s.vy[d] += half * s.fy[d] * props_.inv_mass[d];
    s.spin[d] += half * s.torque[d] * props_.inv_inertia[d];
  }
}

void Simulation::set_wheel_omega(double omega_rad_s) {
  state_.walls.wheel_omega_rad_s = omega_rad_s;
  place_wall_disks(walls_, state_.walls, state_.disks);
}

void Simulation::start_ring_ramp(double to_m, std::uint64_t steps) {
  shearcell::start_ring_ramp(state_.walls, to_m, state_.step, steps, model_.dt_s);
  place_wall_disks(walls_, state_.walls, state_.disks);
}

}  // namespace shearcell
