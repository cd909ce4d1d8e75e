// The pair pass four pairs at a time with AVX. Every lane does exactly the operations of
// contact_force() (contact_law.hpp) in the same order — no FMA, IEEE sqrt and division —
// so the results are bit-identical to the scalar pass (tests/test_forces.cpp holds the
// whole step to the reference loop).

#include <immintrin.h>

#include <algorithm>
#include <cstring>

#include "force_kernel.hpp"

namespace shearcell {
namespace {

#define SHEARCELL_AVX __attribute__((target("avx2")))

struct Lanes {
  __m256d x, y, vx, vy, spin, radius;
};

// Two adjacent fields of four disks, one lane each: (a, b) at `field` of each line. Two
// halves per register straight from memory, then one unpack per field (fewer shuffles
// than a 4x4 transpose, which this pass is bound by as much as by sqrt).
SHEARCELL_AVX inline void load_field_pair(const double* d0, const double* d1, const double* d2,
                                          const double* d3, std::size_t field, __m256d& a,
                                          __m256d& b) {
  const __m256d r02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(d0 + field)),
                                           _mm_loadu_pd(d2 + field), 1);  // a0 b0 a2 b2
  const __m256d r13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(d1 + field)),
                                           _mm_loadu_pd(d3 + field), 1);  // a1 b1 a3 b3
  a = _mm256_unpacklo_pd(r02, r13);
  b = _mm256_unpackhi_pd(r02, r13);
}

// Fields of four disks, one lane each (the radius apart: radii4).
SHEARCELL_AVX inline Lanes load4(const HotDisk* hot, const std::uint32_t* ids) {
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
SHEARCELL_AVX inline void radii4(const PairRadii& radii, const std::uint32_t* pi,
                                 const std::uint32_t* pj, std::size_t p, Lanes& a, Lanes& b) {
  a.radius = _mm256_setr_pd(radii.of_i(p, pi[p]), radii.of_i(p + 1, pi[p + 1]),
                            radii.of_i(p + 2, pi[p + 2]), radii.of_i(p + 3, pi[p + 3]));
  b.radius = _mm256_setr_pd(radii.of_j(p, pj[p]), radii.of_j(p + 1, pj[p + 1]),
                            radii.of_j(p + 2, pj[p + 2]), radii.of_j(p + 3, pj[p + 3]));
}

// Lane q's (fx, fy) and torque to table + at[2 q]: the pair (fx, fy) in one store.
SHEARCELL_AVX inline void store_lanes(double* __restrict table, const std::uint32_t* at,
                                      __m256d fx, __m256d fy, __m256d torque) {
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

template <bool kClampAttraction, bool kCount>
SHEARCELL_AVX void pass(const ContactLaw& law, const HotDisk* __restrict hot,
                        const std::uint32_t* __restrict pi, const std::uint32_t* __restrict pj,
                        const std::uint32_t* __restrict at, PairRadii radii, std::size_t begin,
                        std::size_t end, SumTerms out) {
  double* __restrict table = out.value;
  const __m256d k = _mm256_set1_pd(law.k_n_N_m), gn = _mm256_set1_pd(law.gamma_n_kg_s);
  const __m256d neg_gt = _mm256_set1_pd(-law.gamma_t_kg_s), mu = _mm256_set1_pd(law.mu);
  const __m256d half = _mm256_set1_pd(0.5), one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  const __m256d sign = _mm256_set1_pd(-0.0);
  __m256d deepest = zero;  // the largest overlap of the touching lanes (out.deepest)
  std::size_t p = begin;
  for (; p + 4 <= end; p += 4) {
    if constexpr (kCount) prefetch_positions<4>(out, at, p, end);
    Lanes a = load4(hot, pi + p), b = load4(hot, pj + p);
    radii4(radii, pi, pj, p, a, b);
    const __m256d dx = _mm256_sub_pd(a.x, b.x), dy = _mm256_sub_pd(a.y, b.y);
    const __m256d reach = _mm256_add_pd(a.radius, b.radius);
    const __m256d dist2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    const __m256d touch = _mm256_cmp_pd(dist2, _mm256_mul_pd(reach, reach), _CMP_LT_OQ);
    const int touching = _mm256_movemask_pd(touch);
    if (touching == 0) {
      std::uint32_t live;  // the four pairs' flags at once
      std::memcpy(&live, out.live + p, sizeof live);
      if (live != 0)
        for (std::size_t q = 0; q < 4; ++q) store_apart<kCount>(out, pi, pj, at, p + q);
      continue;
    }
    const std::uint32_t now = kLiveBytes[touching];
    std::uint32_t was;
    std::memcpy(&was, out.live + p, sizeof was);
    if (kCount && was != now) count_changes(out, pi, pj, p, was, now);
    std::memcpy(out.live + p, &now, sizeof now);
    const __m256d dist = _mm256_sqrt_pd(dist2);
    const __m256d inv = _mm256_div_pd(one, dist);
    const __m256d nx = _mm256_mul_pd(dx, inv), ny = _mm256_mul_pd(dy, inv);
    const __m256d overlap = _mm256_sub_pd(reach, dist);
    deepest = _mm256_max_pd(_mm256_and_pd(overlap, touch), deepest);  // +0.0 where apart
    const __m256d dvx = _mm256_sub_pd(a.vx, b.vx), dvy = _mm256_sub_pd(a.vy, b.vy);
    const __m256d rate =
        _mm256_xor_pd(_mm256_add_pd(_mm256_mul_pd(dvx, nx), _mm256_mul_pd(dvy, ny)), sign);
    __m256d fn = _mm256_add_pd(_mm256_mul_pd(k, overlap), _mm256_mul_pd(gn, rate));
    if constexpr (kClampAttraction)
      fn = _mm256_blendv_pd(fn, zero, _mm256_cmp_pd(fn, zero, _CMP_LT_OQ));
    const __m256d tx = _mm256_xor_pd(ny, sign), ty = nx;
    const __m256d arm_i = _mm256_sub_pd(a.radius, _mm256_mul_pd(half, overlap));
    const __m256d arm_j = _mm256_sub_pd(b.radius, _mm256_mul_pd(half, overlap));
    const __m256d slip =
        _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(dvx, tx), _mm256_mul_pd(dvy, ty)),
                      _mm256_add_pd(_mm256_mul_pd(arm_i, a.spin), _mm256_mul_pd(arm_j, b.spin)));
    const __m256d cap = _mm256_mul_pd(mu, _mm256_andnot_pd(sign, fn));
    const __m256d neg_cap = _mm256_xor_pd(cap, sign);
    const __m256d ft0 = _mm256_mul_pd(neg_gt, slip);
    // std::clamp(ft0, -cap, cap): (ft0 < -cap) ? -cap : (cap < ft0) ? cap : ft0
    const __m256d upper = _mm256_blendv_pd(ft0, cap, _mm256_cmp_pd(cap, ft0, _CMP_LT_OQ));
    const __m256d ft = _mm256_blendv_pd(upper, neg_cap, _mm256_cmp_pd(ft0, neg_cap, _CMP_LT_OQ));
    __m256d fx = _mm256_add_pd(_mm256_mul_pd(fn, nx), _mm256_mul_pd(ft, tx));
    __m256d fy = _mm256_add_pd(_mm256_mul_pd(fn, ny), _mm256_mul_pd(ft, ty));
    __m256d ti = _mm256_mul_pd(_mm256_xor_pd(arm_i, sign), ft);
    __m256d tj = _mm256_mul_pd(_mm256_xor_pd(arm_j, sign), ft);
    fx = _mm256_and_pd(fx, touch);  // +0.0 where the disks do not touch
    fy = _mm256_and_pd(fy, touch);
    ti = _mm256_and_pd(ti, touch);
    tj = _mm256_and_pd(tj, touch);
    // Each lane's terms to its two places in the table, straight from the registers
    // (store_terms' values: -f is the sign flipped, as the xor does).
    store_lanes(table, at + 2 * p, fx, fy, ti);
    store_lanes(table, at + 2 * p + 1, _mm256_xor_pd(fx, sign), _mm256_xor_pd(fy, sign), tj);
  }
  if (out.deepest != nullptr) {
    alignas(32) double lane[4];
    _mm256_store_pd(lane, deepest);
    for (const double d : lane) *out.deepest = std::max(*out.deepest, d);
  }
  pair_pass<kClampAttraction, kCount>(law, hot, pi, pj, at, radii, p, end, out);  // the last 0-3 pairs
}

}  // namespace

namespace {
Kernels widest_allowed = Kernels::avx512;

Kernels widest_supported() {
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) return Kernels::avx512;
  if (__builtin_cpu_supports("avx2")) return Kernels::avx2;
  return Kernels::scalar;
}
}  // namespace

Kernels kernels() {
  static const Kernels supported = widest_supported();
  return std::min(supported, widest_allowed);
}

void limit_kernels(Kernels widest) { widest_allowed = widest; }

template <bool kClampAttraction, bool kCount>
void pair_pass_avx(const ContactLaw& law, const HotDisk* hot, const std::uint32_t* pi,
                   const std::uint32_t* pj, const std::uint32_t* at, PairRadii radii,
                   std::size_t begin, std::size_t end, SumTerms out) {
  pass<kClampAttraction, kCount>(law, hot, pi, pj, at, radii, begin, end, out);
}

SHEARCELL_PAIR_PASS_INSTANCES(pair_pass_avx)

}  // namespace shearcell
