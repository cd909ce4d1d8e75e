#include "collision_probe.hpp"

#include <cmath>

#include "contact_time.hpp"
#include "elementary.hpp"
#include "particles_scene.hpp"

namespace shearcell {

CollisionResult probe_collision(const CollisionSetup& c, const Model& model) {
  // a at the origin moving +x; b ahead of it at rest (or fixed), offset by the impact
  // parameter along y; first touch after a short free flight.
  const double ra = 0.5 * c.diameter_a_m, rb = 0.5 * c.diameter_b_m;
  const double gap_time = 10.0 * model.dt_s + 0.37 * model.dt_s;  // onset between steps
  const double bx = std::sqrt((ra + rb) * (ra + rb) - c.impact_parameter_m * c.impact_parameter_m) +
                    c.approach_speed_m_s * gap_time;
  std::vector<DiskRecord> disks = {
      {0, 0.0, 0.0, c.approach_speed_m_s, 0.0, c.spin_a_rad_s, c.diameter_a_m, c.mass_a_kg, false},
      {1, bx, c.impact_parameter_m, 0.0, 0.0, 0.0, c.diameter_b_m, c.mass_b_kg, c.b_fixed}};
  Simulation sim = build_particles(disks, model);

  const auto& s = sim.state().disks;
  const auto& props = sim.properties();
  const auto overlap = [&] { return ra + rb - length(s.x[0] - s.x[1], s.y[0] - s.y[1]); };
  const auto angular_momentum = [&] {
    double L = 0.0;
    for (std::size_t d = 0; d < 2; ++d) {
      if (!is_mobile(props.kind[d])) continue;
      const double m = props.mass_kg[d];
      L += m * (s.x[d] * s.vy[d] - s.y[d] * s.vx[d]) + s.spin[d] / props.inv_inertia[d];
    }
    return L;
  };
  // Line of centres at first touch (from b to a) and its tangent.
  const double n0x =
      -std::sqrt((ra + rb) * (ra + rb) - c.impact_parameter_m * c.impact_parameter_m) / (ra + rb);
  const double n0y = -c.impact_parameter_m / (ra + rb);
  const double t0x = -n0y, t0y = n0x;

  CollisionResult r;
  r.angular_momentum_before = angular_momentum();
  const double vax0 = s.vx[0], vay0 = s.vy[0];
  const double vrel_n0 = (s.vx[0] - s.vx[1]) * n0x + (s.vy[0] - s.vy[1]) * n0y;
  double prev = overlap();
  double t_on = -1.0;
  const double max_time =
      gap_time + 20.0 * pair_timing(model.contact, c.mass_a_kg, c.mass_b_kg).contact_duration_s;
  while (sim.state().time_s < max_time) {
    const double t_prev = sim.state().time_s;
    sim.step();
    const double now = overlap();
    if (t_on < 0.0 && prev < 0.0 && now >= 0.0) t_on = t_prev + model.dt_s * (-prev) / (now - prev);
    if (t_on >= 0.0 && prev >= 0.0 && now < 0.0) {
      const double t_off = t_prev + model.dt_s * prev / (prev - now);
      r.contact_duration_s = t_off - t_on;
      r.completed = true;
      break;
    }
    prev = now;
  }
  if (!r.completed) return r;
  // One more step so no force acts any more (the last step's force is already applied).
  sim.step();
  const double vrel_n1 = (s.vx[0] - s.vx[1]) * n0x + (s.vy[0] - s.vy[1]) * n0y;
  r.restitution = -vrel_n1 / vrel_n0;
  r.normal_impulse_N_s = c.mass_a_kg * ((s.vx[0] - vax0) * n0x + (s.vy[0] - vay0) * n0y);
  r.tangential_impulse_N_s = c.mass_a_kg * ((s.vx[0] - vax0) * t0x + (s.vy[0] - vay0) * t0y);
  r.vt_a_after_m_s = s.vx[0] * t0x + s.vy[0] * t0y;
  r.spin_a_after_rad_s = s.spin[0];
  r.spin_b_after_rad_s = s.spin[1];
  r.angular_momentum_after = angular_momentum();
  return r;
}

}  // namespace shearcell
