#include "walls.hpp"

#include <cmath>

#include "elementary.hpp"

namespace shearcell {

void advance_walls(WallState& w, std::uint64_t next_step, double dt_s) {
  w.wheel_angle_rad += w.wheel_omega_rad_s * dt_s;
  if (w.ramp_steps == 0) return;
  const std::uint64_t done = next_step - w.ramp_start_step;
  if (done >= w.ramp_steps) {
    w.ring_radius_m = w.ramp_to_m;
    w.ring_velocity_m_s = 0.0;
    w.ramp_steps = 0;
    return;
  }
  const double fraction = static_cast<double>(done) / static_cast<double>(w.ramp_steps);
  w.ring_radius_m = w.ramp_from_m + (w.ramp_to_m - w.ramp_from_m) * fraction;
}

void start_ring_ramp(WallState& w, double to_m, std::uint64_t step, std::uint64_t steps,
                     double dt_s) {
  w.ramp_from_m = w.ring_radius_m;
  w.ramp_to_m = to_m;
  w.ramp_start_step = step;
  w.ramp_steps = steps;
  w.ring_velocity_m_s =
      steps == 0 ? 0.0 : (to_m - w.ring_radius_m) / (static_cast<double>(steps) * dt_s);
  if (steps == 0) w.ring_radius_m = to_m;
}

void place_wheel_disks(const WallGeometry& g, const WallState& w, DiskState& s) {
  // One rotation per step for the whole wheel, not one sin/cos per wall disk; sin and cos
  // from IEEE operations (elementary.hpp), the same on every machine.
  double sn, c;
  sincos_ieee(w.wheel_angle_rad, sn, c);
  const double omega = w.wheel_omega_rad_s;
  for (std::size_t k = 0; k < g.wheel_ids.size(); ++k) {
    const std::uint32_t d = g.wheel_ids[k];
    const double ux = c * g.wheel_ux[k] - sn * g.wheel_uy[k];
    const double uy = sn * g.wheel_ux[k] + c * g.wheel_uy[k];
    s.x[d] = g.wheel_radius_m * ux;
    s.y[d] = g.wheel_radius_m * uy;
    s.vx[d] = -omega * s.y[d];
    s.vy[d] = omega * s.x[d];
    s.angle[d] = w.wheel_angle_rad;
    s.spin[d] = omega;
  }
}

void place_ring_disks(const WallGeometry& g, const WallState& w, DiskState& s) {
  for (std::size_t k = 0; k < g.ring_ids.size(); ++k) {
    const std::uint32_t d = g.ring_ids[k];
    s.x[d] = w.ring_radius_m * g.ring_ux[k];
    s.y[d] = w.ring_radius_m * g.ring_uy[k];
    s.vx[d] = w.ring_velocity_m_s * g.ring_ux[k];
    s.vy[d] = w.ring_velocity_m_s * g.ring_uy[k];
  }
}

}  // namespace shearcell
