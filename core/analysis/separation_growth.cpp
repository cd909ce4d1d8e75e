#include "separation_growth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shearcell {

std::vector<double> local_growth_rates(const std::vector<double>& t, const std::vector<double>& s) {
  const std::size_t n = std::min(t.size(), s.size());
  std::vector<double> r;
  for (std::size_t k = 0; k + 1 < n; ++k)
    r.push_back(s[k] > 0.0 && s[k + 1] > 0.0 && t[k + 1] > t[k]
                    ? std::log(s[k + 1] / s[k]) / (t[k + 1] - t[k])
                    : std::numeric_limits<double>::quiet_NaN());
  return r;
}

namespace {

// The longest steady stretch [begin, end] (frame indices) within [first, last].
bool steady_stretch(const std::vector<double>& t, const std::vector<double>& s,
                    const std::vector<double>& rate, std::size_t first, std::size_t last,
                    std::size_t& begin, std::size_t& end) {
  double best = -1.0;
  for (std::size_t i = first; i < last; ++i) {
    double lo = rate[i], hi = rate[i];
    for (std::size_t j = i + 1; j <= last; ++j) {  // the stretch of intervals i .. j-1
      const double r = rate[j - 1];
      if (!std::isfinite(r)) break;
      lo = std::min(lo, r), hi = std::max(hi, r);
      const double mean = std::log(s[j] / s[i]) / (t[j] - t[i]);
      if (!(mean > 0.0) || hi > 2.0 * mean || lo < 0.5 * mean) break;
      if (j - i >= 2 && t[j] - t[i] > best) best = t[j] - t[i], begin = i, end = j;
    }
  }
  return best > 0.0;
}

void fit_line(const std::vector<double>& t, const std::vector<double>& s, std::size_t begin,
              std::size_t end, GrowthFit& fit) {
  double st = 0, sy = 0, stt = 0, sty = 0, syy = 0;
  for (std::size_t k = begin; k <= end; ++k) {
    const double y = std::log(s[k]);
    st += t[k], sy += y, stt += t[k] * t[k], sty += t[k] * y, syy += y * y;
  }
  const double m = static_cast<double>(end - begin + 1);
  const double var_t = stt - st * st / m, var_y = syy - sy * sy / m, cov = sty - st * sy / m;
  if (!(var_t > 0.0)) return;
  fit.fitted = true;
  fit.rate_per_s = cov / var_t;
  fit.r2 = var_y > 0.0 ? cov * cov / (var_t * var_y) : 1.0;
  const double residual = std::max(0.0, var_y - cov * cov / var_t);
  fit.rate_err_per_s = m > 2.0 ? std::sqrt(residual / (m - 2.0) / var_t) : 0.0;
  fit.t_begin_s = t[begin];
  fit.t_end_s = t[end];
  fit.points = end - begin + 1;
}

}  // namespace

GrowthFit fit_separation_growth(const std::vector<double>& t, const std::vector<double>& s) {
  GrowthFit fit;
  const std::size_t n = std::min(t.size(), s.size());
  std::size_t first = n;
  double s_max = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (s[k] > 0.0 && first == n) first = k;
    s_max = std::max(s_max, s[k]);
  }
  if (first == n || s_max / s[first] < 100.0) return fit;
  std::size_t last = first;
  while (last + 1 < n && s[last] < 0.01 * s_max) ++last;
  const std::vector<double> rate = local_growth_rates(t, s);
  std::size_t begin = 0, end = 0;
  if (!steady_stretch(t, s, rate, first, last, begin, end)) return fit;
  fit_line(t, s, begin, end, fit);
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
