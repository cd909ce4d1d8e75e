#include "elementary.hpp"

#include <cmath>

namespace shearcell {
namespace {

// pi/2 = kPio2a + kPio2b + kPio2c, the first two with 33 significant bits, so that k * kPio2a
// and k * kPio2b are exact for |k| < 2^20 (Cody and Waite's reduction).
constexpr double kPio2a = 1.5707963267341256;     // 0x1.921fb544p+0
constexpr double kPio2b = 6.077100506303966e-11;  // 0x1.0b4611a6p-34
constexpr double kPio2c = 2.0222662487959506e-21;
constexpr double kTwoOverPi = 0.6366197723675814;
constexpr double kPi = 3.141592653589793;
constexpr double kPio2 = 1.5707963267948966;
constexpr double kPio4 = 0.7853981633974483;

// Taylor series on |r| <= pi/4, in Horner form: the first omitted terms are below 1e-18.
// Coefficients 1/n!, correctly rounded.
double sin_kernel(double r) {
  const double z = r * r;
  const double p =
      -0.16666666666666666 +
      z * (0.008333333333333333 +
           z * (-0.0001984126984126984 +
                z * (2.7557319223985893e-06 +
                     z * (-2.505210838544172e-08 +
                          z * (1.6059043836821613e-10 +
                               z * (-7.647163731819816e-13 +
                                    z * (2.8114572543455206e-15 + z * -8.22063524662433e-18)))))));
  return r + r * (z * p);
}

double cos_kernel(double r) {
  const double z = r * r;
  const double p =
      0.041666666666666664 +
      z * (-0.001388888888888889 +
           z * (2.48015873015873e-05 +
                z * (-2.755731922398589e-07 +
                     z * (2.08767569878681e-09 +
                          z * (-1.1470745597729725e-11 +
                               z * (4.779477332387385e-14 +
                                    z * (-1.5619206968586225e-16 + z * 4.110317623312165e-19)))))));
  return 1.0 + (-0.5 * z + (z * z) * p);
}

// atan on |u| <= tan(pi/8): one halving, atan(u) = 2 atan(u / (1 + sqrt(1 + u^2))), brings u
// below 0.2, where 12 terms of the series reach 1e-17.
double atan_kernel(double u) {
  const double h = u / (1.0 + std::sqrt(1.0 + u * u));
  const double z = h * h;
  double p = 1.0 / 23.0;
  for (int n = 21; n >= 1; n -= 2) p = 1.0 / n - z * p;
  return 2.0 * (h * p);
}

}  // namespace

void sincos_ieee(double x, double& sin_x, double& cos_x) {
  if (!std::isfinite(x)) {
    sin_x = cos_x = x - x;  // NaN
    return;
  }
  const double k = std::nearbyint(x * kTwoOverPi);  // exact: a rounding, not an approximation
  const double r = ((x - k * kPio2a) - k * kPio2b) - k * kPio2c;
  const double s = sin_kernel(r), c = cos_kernel(r);
  const double q = k - 4.0 * std::floor(k * 0.25);  // k mod 4, exactly
  if (q == 0.0) {
    sin_x = s, cos_x = c;
  } else if (q == 1.0) {
    sin_x = c, cos_x = -s;
  } else if (q == 2.0) {
    sin_x = -s, cos_x = -c;
  } else {
    sin_x = -c, cos_x = s;
  }
}

double sin_ieee(double x) {
  double s, c;
  sincos_ieee(x, s, c);
  return s;
}

double cos_ieee(double x) {
  double s, c;
  sincos_ieee(x, s, c);
  return c;
}

double atan2_ieee(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  if (ax == 0.0 && ay == 0.0) return 0.0;
  const bool steep = ay > ax;
  const double t = steep ? ax / ay : ay / ax;  // in [0, 1]
  double a = t > 0.41421356237309503 ? kPio4 + atan_kernel((t - 1.0) / (t + 1.0)) : atan_kernel(t);
  if (steep) a = kPio2 - a;
  if (x < 0.0) a = kPi - a;
  return y < 0.0 ? -a : a;
}

}  // namespace shearcell
