#pragma once
// Width 4 of the engine's lane types (x86-64 with AVX2): four doubles in a register, the
// mask a register of all-ones or all-zeros lanes. The operations of lane_double.hpp, lane
// by lane the same IEEE operation (no FMA: _mm256_mul_pd and _mm256_add_pd stay apart).

#include <immintrin.h>

#include "target.hpp"

SHEARCELL_TARGET_BEGIN("avx2")
namespace shearcell::lanes {

struct F64x4 {
  __m256d v;
  F64x4() = default;
  F64x4(__m256d r) : v(r) {}  // NOLINT: a register is its lanes
  explicit F64x4(double a) : v(_mm256_set1_pd(a)) {}
  operator __m256d() const { return v; }  // NOLINT
};
struct Mask4 {
  __m256d m;
  int bits() const { return _mm256_movemask_pd(m); }  // lane q in bit q
};

inline F64x4 operator+(F64x4 a, F64x4 b) {
  return _mm256_add_pd(a, b);
}
inline F64x4 operator-(F64x4 a, F64x4 b) {
  return _mm256_sub_pd(a, b);
}
inline F64x4 operator*(F64x4 a, F64x4 b) {
  return _mm256_mul_pd(a, b);
}
inline F64x4 operator/(F64x4 a, F64x4 b) {
  return _mm256_div_pd(a, b);
}
inline F64x4 sqrt_of(F64x4 a) {
  return _mm256_sqrt_pd(a);
}
inline F64x4 negate(F64x4 a) {
  return _mm256_xor_pd(a, _mm256_set1_pd(-0.0));
}
inline F64x4 magnitude(F64x4 a) {
  return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a);
}
inline Mask4 less(F64x4 a, F64x4 b) {
  return {_mm256_cmp_pd(a, b, _CMP_LT_OQ)};
}
inline F64x4 select(Mask4 m, F64x4 yes, F64x4 no) {
  return _mm256_blendv_pd(no, yes, m.m);
}
// std::max(a, b) is (a < b) ? b : a; max_pd(x, y) is (x > y) ? x : y.
inline F64x4 larger(F64x4 a, F64x4 b) {
  return _mm256_max_pd(b, a);
}
inline F64x4 zero_unless(Mask4 m, F64x4 a) {
  return _mm256_and_pd(a, m.m);
}

}  // namespace shearcell::lanes
SHEARCELL_TARGET_END
