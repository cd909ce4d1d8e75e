#pragma once
// Width 8 of the engine's lane types (x86-64 with AVX-512 F and DQ): eight doubles in a
// register, the mask a k-register. The operations of lane_double.hpp, lane by lane the
// same IEEE operation (no FMA).

#include <immintrin.h>

#include "target.hpp"

SHEARCELL_TARGET_BEGIN("avx512f,avx512dq")
namespace shearcell::lanes {

struct F64x8 {
  __m512d v;
  F64x8() = default;
  F64x8(__m512d r) : v(r) {}  // NOLINT: a register is its lanes
  explicit F64x8(double a) : v(_mm512_set1_pd(a)) {}
  operator __m512d() const { return v; }  // NOLINT
};
struct Mask8 {
  __mmask8 m;
  int bits() const { return m; }  // lane q in bit q
};

inline F64x8 operator+(F64x8 a, F64x8 b) {
  return _mm512_add_pd(a, b);
}
inline F64x8 operator-(F64x8 a, F64x8 b) {
  return _mm512_sub_pd(a, b);
}
inline F64x8 operator*(F64x8 a, F64x8 b) {
  return _mm512_mul_pd(a, b);
}
inline F64x8 operator/(F64x8 a, F64x8 b) {
  return _mm512_div_pd(a, b);
}
inline F64x8 sqrt_of(F64x8 a) {
  return _mm512_sqrt_pd(a);
}
inline F64x8 negate(F64x8 a) {
  return _mm512_xor_pd(a, _mm512_set1_pd(-0.0));
}
inline F64x8 magnitude(F64x8 a) {
  return _mm512_andnot_pd(_mm512_set1_pd(-0.0), a);
}
inline Mask8 less(F64x8 a, F64x8 b) {
  return {_mm512_cmp_pd_mask(a, b, _CMP_LT_OQ)};
}
inline F64x8 select(Mask8 m, F64x8 yes, F64x8 no) {
  return _mm512_mask_blend_pd(m.m, no, yes);
}
// std::max(a, b) is (a < b) ? b : a; max_pd(x, y) is (x > y) ? x : y.
inline F64x8 larger(F64x8 a, F64x8 b) {
  return _mm512_max_pd(b, a);
}
inline F64x8 zero_unless(Mask8 m, F64x8 a) {
  return _mm512_maskz_mov_pd(m.m, a);
}

}  // namespace shearcell::lanes
SHEARCELL_TARGET_END
