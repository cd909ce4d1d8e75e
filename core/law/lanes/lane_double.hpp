#pragma once
// Width 1 of the engine's lane types: a plain double, its mask a bool. The law
// (lanes/law.inl) is written once over a lane type V; these are the operations it asks of
// V beyond + - * /, each with the meaning of the C++ expression named, so that every width
// gives the bits the scalar expression gives (SPEC.md §3: no FMA, IEEE sqrt and division).

#include <algorithm>
#include <cmath>

namespace shearcell::lanes {

inline double sqrt_of(double a) {
  return std::sqrt(a);
}
inline double negate(double a) {
  return -a;
}  // the sign flipped
inline double magnitude(double a) {
  return std::fabs(a);
}  // the sign cleared
inline bool less(double a, double b) {
  return a < b;
}  // false where either is NaN
inline double select(bool m, double yes, double no) {
  return m ? yes : no;
}
inline double larger(double a, double b) {
  return std::max(a, b);
}  // (a < b) ? b : a
inline double zero_unless(bool m, double a) {
  return m ? a : 0.0;
}

}  // namespace shearcell::lanes
