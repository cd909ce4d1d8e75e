#pragma once
// The shear band of a profile (SPEC.md §2, the paper's §5): the exponential fit of the
// velocity profile, the band widths from the velocity and the density profiles, and the
// flow regime. Pure functions over arrays; every rule is stated here and in README.

#include <cstddef>
#include <string>
#include <vector>

namespace shearcell {

// v(x) ~ v0 exp(-x/lambda), fitted as ln v linear in x by weighted least squares
// (weights from the standard errors, sigma_ln = max(err/v, 1e-6)) over the decaying
// range: from the bin next to the wheel outwards while v > 0, v > 2 err and
// v >= 1e-2 v(first bin), the band itself (the first bin that fails ends it). Errors from the fit's
// covariance, scaled up by sqrt(chi2/dof) when that exceeds 1.
struct ExpFit {
  bool ok = false;
  double v0 = 0, v0_err = 0, lambda = 0, lambda_err = 0;
  double x_begin = 0, x_end = 0;
  std::size_t points = 0;
  double chi2_dof = 0;
};
ExpFit fit_exponential_decay(const std::vector<double>& x, const std::vector<double>& v,
                             const std::vector<double>& v_err);

// Velocity band width: the x where v first falls below `fraction` v0 or below 2 err (the
// noise floor), interpolated in ln v between that bin and the one before. -1: never.
double band_width_velocity(const std::vector<double>& x, const std::vector<double>& v,
                           const std::vector<double>& v_err, double v0, double fraction = 0.01);

// Density band width: the outer plateau nu_p is the mean of nu over the bins with
// x_max/2 <= x <= x_max - 2 (away from the ring's layering); nu smoothed over 3 bins; the
// band ends at the first x from the wheel where the smoothed nu reaches nu_p - tol
// (interpolated). -1: never.
double band_width_density(const std::vector<double>& x, const std::vector<double>& nu, double x_max,
                          double tol = 0.02, double* plateau = nullptr);

// Flow regime (Table II: sub-critical, shear flow, blocked) from measured quantities.
struct RegimeInputs {
  double wheel_contact_fraction = 0;  // wheel wall disks touching a free disk, mean
  double v0 = 0;                      // fitted v0 (or v of the first bin when no fit)
  double first_bin_velocity = 0;      // v_theta/(Omega R) next to the wheel
  double band_width_d = 0;            // from the velocity profile
};
struct RegimeVerdict {
  std::string regime;  // "sub-critical", "shear flow", "blocked"
  std::string reason;
};
RegimeVerdict classify_regime(const RegimeInputs& in);

}  // namespace shearcell
