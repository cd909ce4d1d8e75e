// The pair pass eight pairs at a time with AVX-512. Every lane does exactly the operations
// of contact_force() (contact_law.hpp) in the same order — no FMA, IEEE sqrt and division
// — as the four-lane pass (pair_pass_avx.cpp) does, so all three passes give the same bits
// (tests/test_forces.cpp). Where the processor divides and takes square roots eight lanes
// at a time, this pass pays for them half as often per pair.

// GCC 12's AVX-512 intrinsics (unpack, sqrt, insert, widen) pass an undefined register
// through, which its -W(maybe-)uninitialized reports in every caller (GCC bug 105593,
// fixed in GCC 13): a false report from the compiler's own header, silenced in this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

#include <algorithm>
#include <cstring>

#include "force_kernel.hpp"

namespace shearcell {
namespace {

#define SHEARCELL_AVX512 __attribute__((target("avx512f,avx512dq")))

struct Lanes {
  __m512d x, y, vx, vy, spin, radius;
};

// The 16 bytes at `field` of disks first, first + 2, first + 4, first + 6.
SHEARCELL_AVX512 inline __m512d halves(const double* const* d, int first, std::size_t field) {
  __m512d r = _mm512_castpd128_pd512(_mm_loadu_pd(d[first] + field));
  r = _mm512_insertf64x2(r, _mm_loadu_pd(d[first + 2] + field), 1);
  r = _mm512_insertf64x2(r, _mm_loadu_pd(d[first + 4] + field), 2);
  return _mm512_insertf64x2(r, _mm_loadu_pd(d[first + 6] + field), 3);
}

// Two adjacent fields (a, b) of eight disks, one lane each: the disks' 16-byte halves in
// the order 0 2 4 6 and 1 3 5 7, then one unpack per field (within each 128-bit part it
// takes the first or the second double of its two sources: a0 a1 | a2 a3 | ...).
SHEARCELL_AVX512 inline void load_field_pair(const double* const* d, std::size_t field,
                                             __m512d& a, __m512d& b) {
  const __m512d even = halves(d, 0, field), odd = halves(d, 1, field);
  a = _mm512_unpacklo_pd(even, odd);
  b = _mm512_unpackhi_pd(even, odd);
}

// Fields of eight disks, one lane each (the radius apart: radii8).
SHEARCELL_AVX512 inline Lanes load8(const HotDisk* hot, const std::uint32_t* ids) {
  const double* d[8];
  for (int q = 0; q < 8; ++q) d[q] = &hot[ids[q]].x;
  Lanes l;
  load_field_pair(d, 0, l.x, l.y);
  load_field_pair(d, 2, l.vx, l.vy);
  __m512d vy_again;
  load_field_pair(d, 3, vy_again, l.spin);  // (vy, spin): the line's last 16 bytes
  return l;
}

// The radii of pairs p .. p+7's i into a, their j's into b (PairRadii): by class, the
// sixteen radii in two registers and one two-source permute per side; else by slot.
struct RadiusTable {
  __m512d lo, hi;
};
SHEARCELL_AVX512 inline RadiusTable radius_table(const PairRadii& radii) {
  alignas(64) double t[PairRadii::kClasses] = {};
  if (radii.pair_class != nullptr)
    for (std::size_t c = 0; c < PairRadii::kClasses; ++c) t[c] = radii.table[c];
  return {_mm512_load_pd(t), _mm512_load_pd(t + 8)};
}
SHEARCELL_AVX512 inline void radii8(const PairRadii& radii, const RadiusTable& table,
                                    const std::uint32_t* pi, const std::uint32_t* pj,
                                    std::size_t p, Lanes& a, Lanes& b) {
  if (radii.pair_class != nullptr) {
    std::uint64_t bytes;
    std::memcpy(&bytes, radii.pair_class + p, sizeof bytes);
    const __m512i c = _mm512_cvtepu8_epi64(_mm_cvtsi64_si128(static_cast<long long>(bytes)));
    const __m512i ci = _mm512_and_si512(c, _mm512_set1_epi64(15)), cj = _mm512_srli_epi64(c, 4);
    a.radius = _mm512_permutex2var_pd(table.lo, ci, table.hi);
    b.radius = _mm512_permutex2var_pd(table.lo, cj, table.hi);
  } else {
    alignas(64) double ri[8], rj[8];
    for (std::size_t q = 0; q < 8; ++q) {
      ri[q] = radii.slot[pi[p + q]];
      rj[q] = radii.slot[pj[p + q]];
    }
    a.radius = _mm512_load_pd(ri);
    b.radius = _mm512_load_pd(rj);
  }
}

// 128-bit part K of v.
template <int K>
SHEARCELL_AVX512 inline __m128d part(__m512d v) {
  if constexpr (K == 0)
    return _mm512_castpd512_pd128(v);
  else
    return _mm512_extractf64x2_pd(v, K);
}

// Lanes 2K and 2K + 1 of (fx, fy) and torque to their places: `even` and `odd` hold
// (fx, fy) side by side, lane by lane.
template <int K>
SHEARCELL_AVX512 inline void store_part(double* __restrict table, const std::uint32_t* at,
                                        __m512d even, __m512d odd, __m512d torque) {
  double* t_even = table + at[4 * K];
  double* t_odd = table + at[4 * K + 2];
  _mm_storeu_pd(t_even, part<K>(even));
  _mm_storeu_pd(t_odd, part<K>(odd));
  const __m128d w = part<K>(torque);
  _mm_storel_pd(t_even + kSumTorque, w);
  _mm_storeh_pd(t_odd + kSumTorque, w);
}

// Lane q's (fx, fy) and torque to table + at[2 q]: the pair (fx, fy) in one store.
SHEARCELL_AVX512 inline void store_lanes(double* __restrict table, const std::uint32_t* at,
                                         __m512d fx, __m512d fy, __m512d torque) {
  const __m512d even = _mm512_unpacklo_pd(fx, fy);  // fx0 fy0 | fx2 fy2 | fx4 fy4 | fx6 fy6
  const __m512d odd = _mm512_unpackhi_pd(fx, fy);   // fx1 fy1 | fx3 fy3 | ...
  store_part<0>(table, at, even, odd, torque);
  store_part<1>(table, at, even, odd, torque);
  store_part<2>(table, at, even, odd, torque);
  store_part<3>(table, at, even, odd, torque);
}

template <bool kClampAttraction, bool kCount>
SHEARCELL_AVX512 void pass(const ContactLaw& law, const HotDisk* __restrict hot,
                           const std::uint32_t* __restrict pi, const std::uint32_t* __restrict pj,
                           const std::uint32_t* __restrict at, PairRadii radii, std::size_t begin,
                           std::size_t end, SumTerms out) {
  const RadiusTable radius_lanes = radius_table(radii);
  double* __restrict table = out.value;
  const __m512d k = _mm512_set1_pd(law.k_n_N_m), gn = _mm512_set1_pd(law.gamma_n_kg_s);
  const __m512d neg_gt = _mm512_set1_pd(-law.gamma_t_kg_s), mu = _mm512_set1_pd(law.mu);
  const __m512d half = _mm512_set1_pd(0.5), one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd();
  const __m512d sign = _mm512_set1_pd(-0.0);
  __m512d deepest = zero;  // the largest overlap of the touching lanes (out.deepest)
  std::size_t p = begin;
  for (; p + 8 <= end; p += 8) {
    if constexpr (kCount) prefetch_positions<8>(out, at, p, end);
    Lanes a = load8(hot, pi + p), b = load8(hot, pj + p);
    radii8(radii, radius_lanes, pi, pj, p, a, b);
    const __m512d dx = _mm512_sub_pd(a.x, b.x), dy = _mm512_sub_pd(a.y, b.y);
    const __m512d reach = _mm512_add_pd(a.radius, b.radius);
    const __m512d dist2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    const __mmask8 touch = _mm512_cmp_pd_mask(dist2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
    if (touch == 0) {
      std::uint64_t live;  // the eight pairs' flags at once
      std::memcpy(&live, out.live + p, sizeof live);
      if (live != 0)
        for (std::size_t q = 0; q < 8; ++q) store_apart<kCount>(out, pi, pj, at, p + q);
      continue;
    }
    const std::uint64_t now = kLiveBytes[touch & 15u] | std::uint64_t{kLiveBytes[touch >> 4]} << 32;
    std::uint64_t was;
    std::memcpy(&was, out.live + p, sizeof was);
    if (kCount && was != now) count_changes(out, pi, pj, p, was, now);
    std::memcpy(out.live + p, &now, sizeof now);
    const __m512d dist = _mm512_sqrt_pd(dist2);
    const __m512d inv = _mm512_div_pd(one, dist);
    const __m512d nx = _mm512_mul_pd(dx, inv), ny = _mm512_mul_pd(dy, inv);
    const __m512d overlap = _mm512_sub_pd(reach, dist);
    deepest = _mm512_mask_max_pd(deepest, touch, overlap, deepest);
    const __m512d dvx = _mm512_sub_pd(a.vx, b.vx), dvy = _mm512_sub_pd(a.vy, b.vy);
    const __m512d rate =
        _mm512_xor_pd(_mm512_add_pd(_mm512_mul_pd(dvx, nx), _mm512_mul_pd(dvy, ny)), sign);
    __m512d fn = _mm512_add_pd(_mm512_mul_pd(k, overlap), _mm512_mul_pd(gn, rate));
    if constexpr (kClampAttraction)
      fn = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(fn, zero, _CMP_LT_OQ), fn, zero);
    const __m512d tx = _mm512_xor_pd(ny, sign), ty = nx;
    const __m512d arm_i = _mm512_sub_pd(a.radius, _mm512_mul_pd(half, overlap));
    const __m512d arm_j = _mm512_sub_pd(b.radius, _mm512_mul_pd(half, overlap));
    const __m512d slip =
        _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(dvx, tx), _mm512_mul_pd(dvy, ty)),
                      _mm512_add_pd(_mm512_mul_pd(arm_i, a.spin), _mm512_mul_pd(arm_j, b.spin)));
    const __m512d cap = _mm512_mul_pd(mu, _mm512_andnot_pd(sign, fn));
    const __m512d neg_cap = _mm512_xor_pd(cap, sign);
    const __m512d ft0 = _mm512_mul_pd(neg_gt, slip);
    // std::clamp(ft0, -cap, cap): (ft0 < -cap) ? -cap : (cap < ft0) ? cap : ft0
    const __m512d upper = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(cap, ft0, _CMP_LT_OQ), ft0, cap);
    const __m512d ft =
        _mm512_mask_blend_pd(_mm512_cmp_pd_mask(ft0, neg_cap, _CMP_LT_OQ), upper, neg_cap);
    // +0.0 where the disks do not touch.
    const __m512d fx = _mm512_maskz_mov_pd(
        touch, _mm512_add_pd(_mm512_mul_pd(fn, nx), _mm512_mul_pd(ft, tx)));
    const __m512d fy = _mm512_maskz_mov_pd(
        touch, _mm512_add_pd(_mm512_mul_pd(fn, ny), _mm512_mul_pd(ft, ty)));
    const __m512d ti = _mm512_maskz_mov_pd(touch, _mm512_mul_pd(_mm512_xor_pd(arm_i, sign), ft));
    const __m512d tj = _mm512_maskz_mov_pd(touch, _mm512_mul_pd(_mm512_xor_pd(arm_j, sign), ft));
    // Each lane's terms to its two places in the table (store_terms' values: -f is the
    // sign flipped, as the xor does).
    store_lanes(table, at + 2 * p, fx, fy, ti);
    store_lanes(table, at + 2 * p + 1, _mm512_xor_pd(fx, sign), _mm512_xor_pd(fy, sign), tj);
  }
  if (out.deepest != nullptr) *out.deepest = std::max(*out.deepest, _mm512_reduce_max_pd(deepest));
  pair_pass_avx<kClampAttraction, kCount>(law, hot, pi, pj, at, radii, p, end, out);  // the last 0-7 pairs
}

}  // namespace

template <bool kClampAttraction, bool kCount>
void pair_pass_avx512(const ContactLaw& law, const HotDisk* hot, const std::uint32_t* pi,
                      const std::uint32_t* pj, const std::uint32_t* at, PairRadii radii,
                      std::size_t begin, std::size_t end, SumTerms out) {
  pass<kClampAttraction, kCount>(law, hot, pi, pj, at, radii, begin, end, out);
}

SHEARCELL_PAIR_PASS_INSTANCES(pair_pass_avx512)

}  // namespace shearcell
