#include "ring_profiles.hpp"

#include <algorithm>
#include <cmath>

namespace shearcell {

std::size_t RingBins::count() const {
  const double span = (ring_radius_m - wheel_radius_m) / (bin_d * d_m);
  return static_cast<std::size_t>(std::ceil(span - 1e-9));
}
double RingBins::inner_m(std::size_t k) const {
  return wheel_radius_m + static_cast<double>(k) * bin_d * d_m;
}
double RingBins::outer_m(std::size_t k) const {
  return std::min(ring_radius_m, inner_m(k + 1));
}
double RingBins::centre_d(std::size_t k) const {
  return (0.5 * (inner_m(k) + outer_m(k)) - wheel_radius_m) / d_m;
}
double RingBins::area_m2(std::size_t k) const {
  const double a = inner_m(k), b = outer_m(k);
  return M_PI * (b * b - a * a);
}

double disk_area_inside(double rho, double a, double r) {
  if (r <= 0.0) return 0.0;
  if (rho + a <= r) return M_PI * a * a;
  if (rho >= r + a) return 0.0;
  if (rho + r <= a) return M_PI * r * r;
  const double c1 = std::clamp((rho * rho + a * a - r * r) / (2.0 * rho * a), -1.0, 1.0);
  const double c2 = std::clamp((rho * rho + r * r - a * a) / (2.0 * rho * r), -1.0, 1.0);
  const double k = (-rho + a + r) * (rho + a - r) * (rho - a + r) * (rho + a + r);
  return a * a * std::acos(c1) + r * r * std::acos(c2) - 0.5 * std::sqrt(std::max(0.0, k));
}

double tangential_velocity(double x, double y, double vx, double vy) {
  const double r = std::hypot(x, y);
  return r > 0.0 ? (x * vy - y * vx) / r : 0.0;
}

FrameProfile frame_profile(const RingBins& bins, const FrameInput& f, double omega) {
  const std::size_t nb = bins.count();
  FrameProfile p;
  p.nu.assign(nb, 0.0);
  p.v_sum.assign(nb, 0.0);
  p.s_sum.assign(nb, 0.0);
  p.count.assign(nb, 0.0);
  const double R = bins.wheel_radius_m, w = bins.bin_d * bins.d_m;
  const double v_unit = omega * R, s_unit = omega * 2.0 * R / bins.d_m;  // S d/(Omega D)
  for (std::size_t i = 0; i < f.n; ++i) {
    const double x = f.position[2 * i], y = f.position[2 * i + 1], a = f.radius_m[i];
    const double rho = std::hypot(x, y);
    // Area split: every bin the disk crosses gets the part of it between its radii.
    const double lo = std::max(0.0, std::floor((rho - a - R) / w));
    const double hi = std::floor((rho + a - R) / w);
    for (double kb = lo; kb <= hi; kb += 1.0) {
      const auto k = static_cast<std::size_t>(kb);
      if (k >= nb) break;
      p.nu[k] +=
          disk_area_inside(rho, a, bins.outer_m(k)) - disk_area_inside(rho, a, bins.inner_m(k));
    }
    if (!f.free_disk[i] || rho < R) continue;
    const auto k = static_cast<std::size_t>((rho - R) / w);
    if (k >= nb) continue;
    p.v_sum[k] += tangential_velocity(x, y, f.velocity[2 * i], f.velocity[2 * i + 1]) / v_unit;
    p.s_sum[k] += f.spin[i] / s_unit;
    p.count[k] += 1.0;
  }
  for (std::size_t k = 0; k < nb; ++k) p.nu[k] /= bins.area_m2(k);
  return p;
}

}  // namespace shearcell
