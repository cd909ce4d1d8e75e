#include "shear_band.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shearcell {

ExpFit fit_exponential_decay(const std::vector<double>& x, const std::vector<double>& v,
                             const std::vector<double>& err) {
  ExpFit fit;
  const std::size_t n = std::min({x.size(), v.size(), err.size()});
  if (n == 0 || !(v[0] > 0.0)) return fit;
  std::size_t end = 0;
  while (end < n && v[end] > 0.0 && v[end] > 2.0 * err[end] && v[end] >= 1e-2 * v[0]) ++end;
  if (end < 3) return fit;
  // Weighted least squares of y = ln v = a + b x.
  double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
  std::vector<double> w(end), y(end);
  for (std::size_t k = 0; k < end; ++k) {
    const double sig = std::max(err[k] / v[k], 1e-6);
    w[k] = 1.0 / (sig * sig);
    y[k] = std::log(v[k]);
    S += w[k], Sx += w[k] * x[k], Sy += w[k] * y[k];
    Sxx += w[k] * x[k] * x[k], Sxy += w[k] * x[k] * y[k];
  }
  const double D = S * Sxx - Sx * Sx;
  if (!(D > 0.0)) return fit;
  const double a = (Sxx * Sy - Sx * Sxy) / D, b = (S * Sxy - Sx * Sy) / D;
  double chi2 = 0.0;
  for (std::size_t k = 0; k < end; ++k)
    chi2 += w[k] * (y[k] - a - b * x[k]) * (y[k] - a - b * x[k]);
  fit.chi2_dof = chi2 / static_cast<double>(end - 2);
  const double scale = std::max(1.0, fit.chi2_dof);
  const double var_a = Sxx / D * scale, var_b = S / D * scale;
  if (!(b < 0.0)) return fit;
  fit.ok = true;
  fit.v0 = std::exp(a);
  fit.v0_err = fit.v0 * std::sqrt(var_a);
  fit.lambda = -1.0 / b;
  fit.lambda_err = std::sqrt(var_b) / (b * b);
  fit.x_begin = x[0];
  fit.x_end = x[end - 1];
  fit.points = end;
  return fit;
}

double band_width_velocity(const std::vector<double>& x, const std::vector<double>& v,
                           const std::vector<double>& err, double v0, double fraction) {
  const std::size_t n = std::min({x.size(), v.size(), err.size()});
  const double level = fraction * v0;
  for (std::size_t k = 0; k < n; ++k) {
    const double floor_k = std::max(level, 2.0 * err[k]);
    if (v[k] >= floor_k) continue;
    if (k == 0) return x[0];
    // ln v linear between bins k-1 and k, down to the level that stopped it.
    const double y0 = std::log(std::max(v[k - 1], 1e-300)), y1 = std::log(std::max(v[k], 1e-300));
    const double yl = std::log(floor_k);
    const double f = y0 > y1 ? std::clamp((y0 - yl) / (y0 - y1), 0.0, 1.0) : 1.0;
    return x[k - 1] + f * (x[k] - x[k - 1]);
  }
  return -1.0;
}

double band_width_density(const std::vector<double>& x, const std::vector<double>& nu, double x_max,
                          double tol, double* plateau) {
  const std::size_t n = std::min(x.size(), nu.size());
  double sum = 0.0;
  std::size_t m = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (x[k] >= 0.5 * x_max && x[k] <= x_max - 2.0) sum += nu[k], ++m;
  if (m == 0) return -1.0;
  const double p = sum / static_cast<double>(m);
  if (plateau) *plateau = p;
  std::vector<double> s(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(n - 1, k + 1);
    double t = 0.0;
    for (std::size_t j = a; j <= b; ++j) t += nu[j];
    s[k] = t / static_cast<double>(b - a + 1);
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (s[k] < p - tol) continue;
    if (k == 0) return x[0];
    const double f = std::clamp((p - tol - s[k - 1]) / (s[k] - s[k - 1]), 0.0, 1.0);
    return x[k - 1] + f * (x[k] - x[k - 1]);
  }
  return -1.0;
}

RegimeVerdict classify_regime(const RegimeInputs& in) {
  // Thresholds: see README ("Flow regime"). Sub-critical: shear has stopped next to the
  // wheel (its first layer moves at under 5 % of the wheel's speed). Blocked: the wheel
  // drags its first layer but the shear does not reach into the packing (band under 2 d).
  // The wheel contact fraction is reported but not used: contacts with the wheel are
  // intermittent (0.5 % of the wheel's disks touch a grain at a time at nu = 0.804, whose
  // first layer moves at 0.35 Omega R).
  constexpr double kMinFirstBin = 0.05, kMinBandWidth = 2.0;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "first-bin v = %.3g (sub-critical below %.2g), band width %.3g d (blocked below "
                "%.2g), wheel_contact_fraction = %.3g (reported only)",
                in.first_bin_velocity, kMinFirstBin, in.band_width_d, kMinBandWidth,
                in.wheel_contact_fraction);
  if (in.first_bin_velocity < kMinFirstBin) return {"sub-critical", buf};
  if (in.band_width_d >= 0.0 && in.band_width_d < kMinBandWidth) return {"blocked", buf};
  return {"shear flow", buf};
}

}  // namespace shearcell
