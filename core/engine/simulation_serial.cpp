// The serial steps: the O(N^2) reference loop the tests hold the fast step against, and
// Gear's predictor-corrector (SPEC.md §6's second integrator). Neither is the fast path
// (simulation.cpp); both keep the slots in the order they were given.
#include <stdexcept>

#include "simulation.hpp"

namespace shearcell {

// Gear starts from rest in its higher derivatives: dt^2/2 a from the state's forces, 0
// above (also when a gear5 run starts from a state another integrator made).
void Simulation::start_gear() {
  DiskState& s = state_.disks;
  const double h2 = 0.5 * model_.dt_s * model_.dt_s;
  s.gear.assign(slot_props_.size() * DiskState::kGearValues, 0.0);
  for (const std::uint32_t d : mobile_slots_) {
    double* g = s.gear.data() + d * DiskState::kGearValues;
    g[0] = h2 * s.fx[d] * slot_props_.inv_mass[d];
    g[4] = h2 * s.fy[d] * slot_props_.inv_mass[d];
    g[8] = h2 * s.torque[d] * slot_props_.inv_inertia[d];
  }
}

// The same step, serially, with the O(N^2) reference loop: the same arithmetic in the
// same order, so the two agree bit for bit (tests/test_forces.cpp).
void Simulation::step_reference() {
  const double dt = model_.dt_s, half = 0.5 * model_.dt_s;
  DiskState& s = state_.disks;
  DiskState seen = s;  // positions and the velocities the forces see
  using lanes::scalar::end_kick, lanes::scalar::half_kick;
  for (const std::uint32_t d : mobile_slots_) {
    s.vx[d] += half * s.fx[d] * slot_props_.inv_mass[d];
    s.vy[d] += half * s.fy[d] * slot_props_.inv_mass[d];
    s.spin[d] += half * s.torque[d] * slot_props_.inv_inertia[d];
    s.x[d] += dt * s.vx[d];
    s.y[d] += dt * s.vy[d];
    s.angle[d] += dt * s.spin[d];
  }
  move_walls();
  list_.update(slot_props_, s);
  seen = s;
  if (model_.integrator == Integrator::verlet)
    for (const std::uint32_t d : mobile_slots_) {
      seen.vx[d] = s.vx[d] + half * s.fx[d] * slot_props_.inv_mass[d];
      seen.vy[d] = s.vy[d] + half * s.fy[d] * slot_props_.inv_mass[d];
      seen.spin[d] = s.spin[d] + half * s.torque[d] * slot_props_.inv_inertia[d];
    }
  reference_forces(model_, slot_props_, seen);
  for (const std::uint32_t d : mobile_slots_) {
    s.fx[d] = seen.fx[d];
    s.fy[d] = seen.fy[d];
    s.torque[d] = seen.torque[d];
    s.vx[d] = end_kick(s.vx[d], half_kick(half, s.fx[d], slot_props_.inv_mass[d]));
    s.vy[d] = end_kick(s.vy[d], half_kick(half, s.fy[d], slot_props_.inv_mass[d]));
    s.spin[d] = end_kick(s.spin[d], half_kick(half, s.torque[d], slot_props_.inv_inertia[d]));
  }
  finish_step();
}

// Gear's 6-value predictor-corrector (SPEC.md §6's second integrator), serially: predict
// every free disk (Pascal's triangle on the scaled derivatives), walls, neighbour list,
// forces at the predicted positions and velocities, correct with the difference of the
// predicted and the new acceleration.
void Simulation::step_gear() {
  const double dt = model_.dt_s, inv_dt = 1.0 / model_.dt_s, h2 = 0.5 * dt * dt;
  DiskState& s = state_.disks;
  if (s.gear.size() != slot_props_.size() * DiskState::kGearValues)
    throw std::logic_error("gear5 state without its derivatives");
  double* q[3] = {s.x.data(), s.y.data(), s.angle.data()};
  double* v[3] = {s.vx.data(), s.vy.data(), s.spin.data()};
  bool stale = false;
  for (const std::uint32_t d : mobile_slots_) {
    double* g = s.gear.data() + d * DiskState::kGearValues;
    for (int c = 0; c < 3; ++c) {
      double* r = g + 4 * c;  // r2..r5
      const double r1 = v[c][d] * dt;
      q[c][d] = q[c][d] + r1 + r[0] + r[1] + r[2] + r[3];
      v[c][d] = (r1 + 2.0 * r[0] + 3.0 * r[1] + 4.0 * r[2] + 5.0 * r[3]) * inv_dt;
      r[0] = r[0] + 3.0 * r[1] + 6.0 * r[2] + 10.0 * r[3];
      r[1] = r[1] + 4.0 * r[2] + 10.0 * r[3];
      r[2] = r[2] + 5.0 * r[3];
    }
    hot_[d] = {s.x[d], s.y[d], s.vx[d], s.vy[d], s.spin[d]};
    stale |= list_.moved_far(d, s.x[d], s.y[d]);
  }
  move_walls();
  for (const auto* ids : {&walls_.wheel_ids, &walls_.ring_ids})
    for (const std::uint32_t d : *ids) {
      hot_[d] = {s.x[d], s.y[d], s.vx[d], s.vy[d], s.spin[d]};
      stale |= list_.wall_moved_far(d, s.x[d], s.y[d]);
    }
  if (stale) {
    list_.build(slot_props_, s);
    reset_sums();
  }
  pair_pass_all(plan(1).kernels, model_.contact, hot_.data(), list_, sums_.terms());
  constexpr double kC0 = 3.0 / 16.0, kC1 = 251.0 / 360.0, kC3 = 11.0 / 18.0, kC4 = 1.0 / 6.0,
                   kC5 = 1.0 / 60.0;
  for (const std::uint32_t d : mobile_slots_) {
    double fx, fy, torque;
    gather(list_, sums_.values(), d, fx, fy, torque);
    finish_disk_forces(model_, slot_props_, d, fx, fy, torque, s);
    const double acc[3] = {s.fx[d] * slot_props_.inv_mass[d], s.fy[d] * slot_props_.inv_mass[d],
                           s.torque[d] * slot_props_.inv_inertia[d]};
    double* g = s.gear.data() + d * DiskState::kGearValues;
    for (int c = 0; c < 3; ++c) {
      double* r = g + 4 * c;
      const double delta = h2 * acc[c] - r[0];
      q[c][d] += kC0 * delta;
      v[c][d] = (v[c][d] * dt + kC1 * delta) * inv_dt;
      r[0] += delta;
      r[1] += kC3 * delta;
      r[2] += kC4 * delta;
      r[3] += kC5 * delta;
    }
  }
  finish_step();
}

}  // namespace shearcell
