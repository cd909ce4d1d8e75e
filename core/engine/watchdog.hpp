#pragma once
// A cheap check for a run that has gone unstable (SPEC.md §6): NaN, an overlap beyond a
// fraction of the smallest diameter, a free disk outside the annulus, a disk faster than
// any the scene can produce. O(N + pairs); the run calls it every few steps.

#include <cstdint>
#include <optional>
#include <string>

#include "simulation.hpp"

namespace shearcell {

struct WatchdogLimits {
  double max_overlap_m = 0.0;  // 0: no overlap check
  double max_speed_m_s = 0.0;  // 0: no speed check
  // Annulus of the Couette cell: free disk centres must stay in (inner, ring + margin).
  bool annulus = false;
  double inner_radius_m = 0.0;
  double ring_margin_m = 0.0;
};

struct Instability {
  std::uint64_t step = 0;
  std::uint32_t disk = 0;
  std::string cause;  // "nan", "overlap", "escaped", "speed"
  double value = 0.0;
  double limit = 0.0;
};

std::optional<Instability> check_stability(const Simulation& sim, const WatchdogLimits& limits);

}  // namespace shearcell
