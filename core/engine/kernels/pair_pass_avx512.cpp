// The pair pass eight pairs at a time with AVX-512: the law of lanes/law.inl at width 8,
// with this width's own loads and stores, so the same bits as every other width
// (tests/test_forces.cpp). Where the processor divides and takes square roots eight lanes
// at a time, this pass pays for them half as often per pair. The whole file is compiled
// for AVX-512 and runs only where cpu_features.cpp finds it.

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
#include "lanes/law_avx512.hpp"

SHEARCELL_TARGET_BEGIN("avx512f,avx512dq")

namespace shearcell {
namespace {

using lanes::F64x8;
using lanes::Mask8;

struct Lanes {
  __m512d x, y, vx, vy, spin, radius;
};

// The 16 bytes at `field` of disks first, first + 2, first + 4, first + 6.
inline __m512d halves(const double* const* d, int first, std::size_t field) {
  __m512d r = _mm512_castpd128_pd512(_mm_loadu_pd(d[first] + field));
  r = _mm512_insertf64x2(r, _mm_loadu_pd(d[first + 2] + field), 1);
  r = _mm512_insertf64x2(r, _mm_loadu_pd(d[first + 4] + field), 2);
  return _mm512_insertf64x2(r, _mm_loadu_pd(d[first + 6] + field), 3);
}

// Two adjacent fields (a, b) of eight disks, one lane each: the disks' 16-byte halves in
// the order 0 2 4 6 and 1 3 5 7, then one unpack per field (within each 128-bit part it
// takes the first or the second double of its two sources: a0 a1 | a2 a3 | ...).
inline void load_field_pair(const double* const* d, std::size_t field, __m512d& a, __m512d& b) {
  const __m512d even = halves(d, 0, field), odd = halves(d, 1, field);
  a = _mm512_unpacklo_pd(even, odd);
  b = _mm512_unpackhi_pd(even, odd);
}

// Fields of eight disks, one lane each (the radius apart: radii8).
inline Lanes load8(const HotDisk* hot, const std::uint32_t* ids) {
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
inline RadiusTable radius_table(const PairRadii& radii) {
  alignas(64) double t[PairRadii::kClasses] = {};
  if (radii.pair_class != nullptr)
    for (std::size_t c = 0; c < PairRadii::kClasses; ++c) t[c] = radii.table[c];
  return {_mm512_load_pd(t), _mm512_load_pd(t + 8)};
}
inline void radii8(const PairRadii& radii, const RadiusTable& table, const std::uint32_t* pi,
                   const std::uint32_t* pj, std::size_t p, Lanes& a, Lanes& b) {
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
inline __m128d part(__m512d v) {
  if constexpr (K == 0)
    return _mm512_castpd512_pd128(v);
  else
    return _mm512_extractf64x2_pd(v, K);
}

// Lanes 2K and 2K + 1 of (fx, fy) and torque to their places: `even` and `odd` hold
// (fx, fy) side by side, lane by lane.
template <int K>
inline void store_part(double* __restrict table, const std::uint32_t* at, __m512d even, __m512d odd,
                       __m512d torque) {
  double* t_even = table + at[4 * K];
  double* t_odd = table + at[4 * K + 2];
  _mm_storeu_pd(t_even, part<K>(even));
  _mm_storeu_pd(t_odd, part<K>(odd));
  const __m128d w = part<K>(torque);
  _mm_storel_pd(t_even + kSumTorque, w);
  _mm_storeh_pd(t_odd + kSumTorque, w);
}

// Lane q's (fx, fy) and torque to table + at[2 q]: the pair (fx, fy) in one store.
inline void store_lanes(double* __restrict table, const std::uint32_t* at, __m512d fx, __m512d fy,
                        __m512d torque) {
  const __m512d even = _mm512_unpacklo_pd(fx, fy);  // fx0 fy0 | fx2 fy2 | fx4 fy4 | fx6 fy6
  const __m512d odd = _mm512_unpackhi_pd(fx, fy);   // fx1 fy1 | fx3 fy3 | ...
  store_part<0>(table, at, even, odd, torque);
  store_part<1>(table, at, even, odd, torque);
  store_part<2>(table, at, even, odd, torque);
  store_part<3>(table, at, even, odd, torque);
}

// Eight pairs a lane each (pair_pass.inl).
struct Width8 {
  using V = F64x8;
  using Live = std::uint64_t;
  using Disks = Lanes;
  static constexpr std::size_t kWidth = 8;
  using RadiusLanes = RadiusTable;
  static RadiusLanes radius_lanes(const PairRadii& r) { return radius_table(r); }
  static Lanes load(const HotDisk* hot, const std::uint32_t* ids) { return load8(hot, ids); }
  static void radii(const PairRadii& r, const RadiusLanes& table, const std::uint32_t* pi,
                    const std::uint32_t* pj, std::size_t p, Lanes& a, Lanes& b) {
    radii8(r, table, pi, pj, p, a, b);
  }
  static Live live_bytes(int touching) {
    return kLiveBytes[touching & 15] | std::uint64_t{kLiveBytes[touching >> 4]} << 32;
  }
  using Deepest = __m512d;
  static Deepest no_overlap() { return _mm512_setzero_pd(); }
  static void raise(Deepest& d, Mask8 touch, F64x8 overlap) {
    d = _mm512_mask_max_pd(d, touch.m, overlap, d);
  }
  static double largest(Deepest d) { return _mm512_reduce_max_pd(d); }
  static void store(double* __restrict table, const std::uint32_t* at, F64x8 fx, F64x8 fy,
                    F64x8 t) {
    store_lanes(table, at, fx, fy, t);
  }
  // The last 0-7 pairs.
  template <bool kClampAttraction, bool kCount>
  static constexpr auto tail = &pair_pass_avx<kClampAttraction, kCount>;
};

namespace law = lanes::avx512;
#include "pair_pass.inl"

}  // namespace

SHEARCELL_PAIR_PASS_DEFINE(pair_pass_avx512, Width8)

}  // namespace shearcell
SHEARCELL_TARGET_END
