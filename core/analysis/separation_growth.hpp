#pragma once
// How fast two trajectories part: the exponential growth rate of their separation s(t)
// and the time it saturates. A pure function over arrays (no I/O).
//
// Rule (README, `shearcell diff`): the local rate between frames, r_k = d ln s/dt =
// ln(s_{k+1}/s_k)/(t_{k+1} − t_k), over the growth phase, from the first positive s to
// the first point where s reaches s_max/100 (two decades below saturation). The fit is
// the least squares of ln s over the longest stretch, in time, of consecutive intervals
// whose local rates all lie within a factor of 2 of the stretch's mean rate (with at
// least 3 points and a positive mean): the steady exponential regime, not a mix of a fast
// transient with the slower growth after it. Its error is the slope's standard error.
// The separation has saturated at the first time t_sat where s reaches s_max/2 when it
// grew by three decades or more, at least 3 frames follow, and from t_sat to the last
// frame ln s grows at less than a tenth of the fitted rate.

#include <cstddef>
#include <vector>

namespace shearcell {

struct GrowthFit {
  bool fitted = false;
  double rate_per_s = 0.0;  // d ln s / dt
  double rate_err_per_s = 0.0;
  double t_begin_s = 0.0, t_end_s = 0.0;
  std::size_t points = 0;
  double r2 = 0.0;  // of ln s against t
  bool saturated = false;
  double saturation_time_s = 0.0;
};

GrowthFit fit_separation_growth(const std::vector<double>& time_s,
                                const std::vector<double>& separation);

// The local rates d ln s/dt between consecutive frames (NaN where s is not positive).
std::vector<double> local_growth_rates(const std::vector<double>& time_s,
                                       const std::vector<double>& separation);

}  // namespace shearcell
