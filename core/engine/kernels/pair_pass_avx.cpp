// The pair pass four pairs at a time with AVX2: the law of lanes/law.inl at width 4, with
// this width's own loads of the disks' hot lines and stores into the sum table. The whole
// file is compiled for AVX2 and runs only where cpu_features.cpp finds it.

#include <immintrin.h>

#include <algorithm>
#include <cstring>

#include "force_kernel.hpp"
#include "lanes/law_avx2.hpp"

SHEARCELL_TARGET_BEGIN("avx2")

namespace shearcell {
namespace {

using lanes::F64x4;
using lanes::Mask4;

struct Lanes {
  __m256d x, y, vx, vy, spin, radius;
};

// Two adjacent fields of four disks, one lane each: (a, b) at `field` of each line. Two
// halves per register straight from memory, then one unpack per field (fewer shuffles
// than a 4x4 transpose, which this pass is bound by as much as by sqrt).
inline void load_field_pair(const double* d0, const double* d1, const double* d2, const double* d3,
                            std::size_t field, __m256d& a, __m256d& b) {
  const __m256d r02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(d0 + field)),
                                           _mm_loadu_pd(d2 + field), 1);  // a0 b0 a2 b2
  const __m256d r13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(d1 + field)),
                                           _mm_loadu_pd(d3 + field), 1);  // a1 b1 a3 b3
  a = _mm256_unpacklo_pd(r02, r13);
  b = _mm256_unpackhi_pd(r02, r13);
}

// Fields of four disks, one lane each (the radius apart: radii4).
inline Lanes load4(const HotDisk* hot, const std::uint32_t* ids) {
  const double* d0 = &hot[ids[0]].x;
  const double* d1 = &hot[ids[1]].x;
  const double* d2 = &hot[ids[2]].x;
  const double* d3 = &hot[ids[3]].x;
  Lanes l;
  load_field_pair(d0, d1, d2, d3, 0, l.x, l.y);
  load_field_pair(d0, d1, d2, d3, 2, l.vx, l.vy);
  __m256d vy_again;
  load_field_pair(d0, d1, d2, d3, 3, vy_again, l.spin);  // (vy, spin): the line's last 16 bytes
  return l;
}

// The radii of pairs p .. p+3's i into a, their j's into b (PairRadii).
inline void radii4(const PairRadii& radii, const std::uint32_t* pi, const std::uint32_t* pj,
                   std::size_t p, Lanes& a, Lanes& b) {
  a.radius = _mm256_setr_pd(radii.of_i(p, pi[p]), radii.of_i(p + 1, pi[p + 1]),
                            radii.of_i(p + 2, pi[p + 2]), radii.of_i(p + 3, pi[p + 3]));
  b.radius = _mm256_setr_pd(radii.of_j(p, pj[p]), radii.of_j(p + 1, pj[p + 1]),
                            radii.of_j(p + 2, pj[p + 2]), radii.of_j(p + 3, pj[p + 3]));
}

// Lane q's (fx, fy) and torque to table + at[2 q]: the pair (fx, fy) in one store.
inline void store_lanes(double* __restrict table, const std::uint32_t* at, __m256d fx, __m256d fy,
                        __m256d torque) {
  const __m256d lo = _mm256_unpacklo_pd(fx, fy);  // fx0 fy0 fx2 fy2
  const __m256d hi = _mm256_unpackhi_pd(fx, fy);  // fx1 fy1 fx3 fy3
  double *t0 = table + at[0], *t1 = table + at[2], *t2 = table + at[4], *t3 = table + at[6];
  _mm_storeu_pd(t0, _mm256_castpd256_pd128(lo));
  _mm_storeu_pd(t1, _mm256_castpd256_pd128(hi));
  _mm_storeu_pd(t2, _mm256_extractf128_pd(lo, 1));
  _mm_storeu_pd(t3, _mm256_extractf128_pd(hi, 1));
  const __m128d w01 = _mm256_castpd256_pd128(torque), w23 = _mm256_extractf128_pd(torque, 1);
  _mm_storel_pd(t0 + kSumTorque, w01);
  _mm_storeh_pd(t1 + kSumTorque, w01);
  _mm_storel_pd(t2 + kSumTorque, w23);
  _mm_storeh_pd(t3 + kSumTorque, w23);
}

// Four pairs a lane each (pair_pass.inl).
struct Width4 {
  using V = F64x4;
  using Live = std::uint32_t;
  using Disks = Lanes;
  static constexpr std::size_t kWidth = 4;
  struct RadiusLanes {};
  static RadiusLanes radius_lanes(const PairRadii&) { return {}; }
  static Lanes load(const HotDisk* hot, const std::uint32_t* ids) { return load4(hot, ids); }
  static void radii(const PairRadii& r, RadiusLanes, const std::uint32_t* pi,
                    const std::uint32_t* pj, std::size_t p, Lanes& a, Lanes& b) {
    radii4(r, pi, pj, p, a, b);
  }
  static Live live_bytes(int touching) { return kLiveBytes[touching]; }
  using Deepest = __m256d;
  static Deepest no_overlap() { return _mm256_setzero_pd(); }
  static void raise(Deepest& d, Mask4 touch, F64x4 overlap) {
    d = _mm256_max_pd(zero_unless(touch, overlap), d);  // +0.0 where apart
  }
  static double largest(Deepest d) {
    alignas(32) double lane[4];
    _mm256_store_pd(lane, d);
    return std::max({lane[0], lane[1], lane[2], lane[3]});
  }
  static void store(double* __restrict table, const std::uint32_t* at, F64x4 fx, F64x4 fy,
                    F64x4 t) {
    store_lanes(table, at, fx, fy, t);
  }
  // The last 0-3 pairs.
  template <bool kClampAttraction, bool kCount>
  static constexpr auto tail = &pair_pass<kClampAttraction, kCount>;
};

namespace law = lanes::avx2;
#include "pair_pass.inl"

}  // namespace

SHEARCELL_PAIR_PASS_DEFINE(pair_pass_avx, Width4)

}  // namespace shearcell
SHEARCELL_TARGET_END
