#pragma once
// How fast two trajectories part: the exponential growth rate of their separation s(t)
// and the time it saturates. A pure function over arrays (no I/O).
//
// Rule (documented in README, `shearcell diff`): with s_max the largest separation and
// s_0 the first positive one, the fit range runs from s_0 to the first point where s
// reaches s_max / 100 (still two decades below saturation); ln s is fitted by least
// squares over it (at least 3 points and two decades of growth). The separation has
// saturated at the first time t_sat where s reaches s_max / 2 when it grew by three
// decades or more, at least 3 frames follow, and from t_sat to the last frame ln s grows
// at less than a tenth of the fitted rate.

#include <cstddef>
#include <vector>

namespace shearcell {

struct GrowthFit {
  bool fitted = false;
  double rate_per_s = 0.0;  // d ln s / dt
  double t_begin_s = 0.0, t_end_s = 0.0;
  std::size_t points = 0;
  double r2 = 0.0;  // of ln s against t
  bool saturated = false;
  double saturation_time_s = 0.0;
};

GrowthFit fit_separation_growth(const std::vector<double>& time_s,
                                const std::vector<double>& separation);

}  // namespace shearcell
