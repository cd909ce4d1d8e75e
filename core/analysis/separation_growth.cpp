#include "separation_growth.hpp"

#include <algorithm>
#include <cmath>

namespace shearcell {

GrowthFit fit_separation_growth(const std::vector<double>& t, const std::vector<double>& s) {
  GrowthFit fit;
  const std::size_t n = std::min(t.size(), s.size());
  std::size_t first = n;
  double s_max = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (s[k] > 0.0 && first == n) first = k;
    s_max = std::max(s_max, s[k]);
  }
  if (first == n) return fit;
  std::size_t last = first;
  while (last + 1 < n && s[last] < 0.01 * s_max) ++last;
  // Least squares of ln s over [first, last], positive points only.
  double st = 0, sy = 0, stt = 0, sty = 0, syy = 0;
  std::size_t m = 0;
  for (std::size_t k = first; k <= last; ++k) {
    if (!(s[k] > 0.0)) continue;
    const double y = std::log(s[k]);
    st += t[k], sy += y, stt += t[k] * t[k], sty += t[k] * y, syy += y * y;
    ++m;
  }
  const double mm = static_cast<double>(m);
  const double var_t = stt - st * st / mm, var_y = syy - sy * sy / mm, cov = sty - st * sy / mm;
  if (m >= 3 && var_t > 0.0 && s_max / s[first] >= 100.0) {
    fit.fitted = true;
    fit.rate_per_s = cov / var_t;
    fit.r2 = var_y > 0.0 ? cov * cov / (var_t * var_y) : 1.0;
    fit.t_begin_s = t[first];
    fit.t_end_s = t[last];
    fit.points = m;
  }
  if (fit.fitted && s_max / s[first] >= 1e3) {
    std::size_t k = first;
    while (k < n && s[k] < 0.5 * s_max) ++k;
    const std::size_t tail = n - 1;
    if (k + 3 <= tail && t[tail] > t[k] && s[k] > 0.0 && s[tail] > 0.0) {
      const double late_rate = std::log(s[tail] / s[k]) / (t[tail] - t[k]);
      if (late_rate < 0.1 * fit.rate_per_s) {
        fit.saturated = true;
        fit.saturation_time_s = t[k];
      }
    }
  }
  return fit;
}

}  // namespace shearcell
