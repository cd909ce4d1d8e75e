#include "wall_reactions.hpp"

#include <cmath>

#include "lanes/law_scalar.hpp"

namespace shearcell {

void bottom_force_on(const BottomFriction& bottom, const DiskView& d, std::size_t k, double& fx,
                     double& fy) {
  fx = fy = 0.0;
  if (!bottom.enabled() || !is_mobile(d.kind[k])) return;
  using namespace lanes::scalar;
  bottom_force(bottom_lanes<double>(bottom), d.mass[k], d.vx[k * d.stride], d.vy[k * d.stride],
               fx, fy);
}

WallReactions wall_reactions(const std::vector<Contact>& contacts, const DiskView& d,
                             const BottomFriction& bottom, double wheel_radius_m,
                             double ring_radius_m) {
  WallReactions w;
  const double two_pi = 2.0 * std::acos(-1.0);
  double wheel_normal = 0.0, ring_normal = 0.0;
  for (const Contact& c : contacts) {
    const DiskKind ki = d.kind[c.i], kj = d.kind[c.j];
    if (is_mobile(ki) && is_mobile(kj)) {
      ++w.grain_contacts;
      continue;
    }
    // Walls are numbered after every free disk: i is the grain, j the wall disk.
    if (!is_mobile(ki) || (kj != DiskKind::wheel && kj != DiskKind::ring)) continue;
    const double moment = c.cx * c.f.fy - c.cy * c.f.fx;  // c × f on the grain
    const double r = std::hypot(d.px(c.j), d.py(c.j));
    const double radial = (c.f.fx * d.px(c.j) + c.f.fy * d.py(c.j)) / r;  // outward on the grain
    if (kj == DiskKind::wheel) {
      ++w.wheel_contacts;
      w.wheel_torque_Nm += moment;
      w.wheel_fx_N += c.f.fx, w.wheel_fy_N += c.f.fy;
      wheel_normal += radial;
    } else {
      ++w.ring_contacts;
      w.ring_torque_Nm += moment;
      w.ring_fx_N += c.f.fx, w.ring_fy_N += c.f.fy;
      ring_normal -= radial;
    }
  }
  if (wheel_radius_m > 0.0) w.wheel_pressure_N_m = wheel_normal / (two_pi * wheel_radius_m);
  if (ring_radius_m > 0.0) w.ring_pressure_N_m = ring_normal / (two_pi * ring_radius_m);
  for (std::size_t k = 0; k < d.n; ++k) {
    double fx, fy;
    bottom_force_on(bottom, d, k, fx, fy);
    w.bottom_torque_Nm += d.px(k) * fy - d.py(k) * fx;
  }
  return w;
}

long double angular_momentum(const DiskView& d) {
  long double l = 0.0L;
  for (std::size_t k = 0; k < d.n; ++k) {
    if (!is_mobile(d.kind[k])) continue;
    const long double m = d.mass[k], r = d.radius[k];
    const long double orbital = static_cast<long double>(d.px(k)) * d.vy[k * d.stride] -
                                static_cast<long double>(d.py(k)) * d.vx[k * d.stride];
    l += m * orbital + m * (2.0L * r) * (2.0L * r) / 8.0L * d.spin[k];
  }
  return l;
}

}  // namespace shearcell
