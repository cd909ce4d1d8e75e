#pragma once
// sin, cos and atan2 from IEEE basic operations only (+, -, *, / and sqrt, which IEEE 754
// rounds correctly on every machine), for whatever reaches the state: the wall disks' unit
// vectors and the wheel's rotation each step, the placement's random directions, the
// spatial numbering. The libm's results depend on the code path glibc picks for the
// processor (FMA or not) and on its version, in the last bit; these do not, on any x86-64
// or other IEEE machine, with any compiler that keeps -ffp-contract=off.
//
// Accuracy (tests/test_forces.cpp, against glibc): sin and cos within 1 ulp for |x| <= 1000,
// 2 ulp up to 2^20 pi/2 = 1.6e6 rad (beyond, the reduction's error grows like ulp(x));
// atan2 within 4 ulp.
#include <cmath>

namespace shearcell {

void sincos_ieee(double x, double& sin_x, double& cos_x);
double sin_ieee(double x);
double cos_ieee(double x);
double atan2_ieee(double y, double x);  // in [-pi, pi], as std::atan2 (atan2(0, 0) = 0)

// |(dx, dy)| as sqrt(dx^2 + dy^2): std::hypot comes from the libm.
inline double length(double dx, double dy) {
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace shearcell
