#include "watchdog.hpp"

#include <cmath>
#include <utility>

#include "elementary.hpp"

namespace shearcell {

std::optional<Instability> check_stability(const Simulation& sim, const WatchdogLimits& lim) {
  const auto& s = sim.state().disks;
  const auto& p = sim.properties();
  const std::uint64_t step = sim.state().step;
  // In id order, so the report names the same disk whatever the threads.
  for (const std::uint32_t d : sim.mobile_ids()) {
    const double v2 = s.vx[d] * s.vx[d] + s.vy[d] * s.vy[d];
    if (!std::isfinite(s.x[d]) || !std::isfinite(s.y[d]) || !std::isfinite(v2) ||
        !std::isfinite(s.spin[d]))
      return Instability{step, d, "nan", 0.0, 0.0};
    if (lim.max_speed_m_s > 0.0 && v2 > lim.max_speed_m_s * lim.max_speed_m_s)
      return Instability{step, d, "speed", std::sqrt(v2), lim.max_speed_m_s};
    if (lim.annulus) {
      const double r = length(s.x[d], s.y[d]);
      const double outer = sim.state().walls.ring_radius_m + lim.ring_margin_m;
      if (r < lim.inner_radius_m || r > outer)
        return Instability{step, d, "escaped", r,
                           r < lim.inner_radius_m ? lim.inner_radius_m : outer};
    }
  }
  if (lim.max_overlap_m > 0.0) {
    // The first offending pair in (i, j) order, whatever the list's own order.
    std::optional<std::pair<std::uint32_t, std::uint32_t>> worst;
    for (const auto& [i, j] : sim.listed_pairs()) {
      const double reach = p.radius_m[i] + p.radius_m[j] - lim.max_overlap_m;
      const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      if (reach > 0.0 && dx * dx + dy * dy < reach * reach && (!worst || std::pair(i, j) < *worst))
        worst = std::pair(i, j);
    }
    if (worst) {
      const auto [i, j] = *worst;
      const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      return Instability{step, is_mobile(p.kind[i]) ? i : j, "overlap",
                         p.radius_m[i] + p.radius_m[j] - length(dx, dy), lim.max_overlap_m};
    }
  }
  return std::nullopt;
}

}  // namespace shearcell
