// kick_drift (integrator_stages.hpp) eight disks at a time with AVX-512: each lane does the
// scalar loop's operations in the same order — no FMA, IEEE sqrt and division — as the
// four-lane drift (kick_avx.cpp) does, so the same bits.

// GCC 12's AVX-512 intrinsics (unpack, sqrt, insert, widen) pass an undefined register
// through, which its -W(maybe-)uninitialized reports in every caller (GCC bug 105593,
// fixed in GCC 13): a false report from the compiler's own header, silenced in this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

#include "integrator_stages.hpp"

namespace shearcell::stages {
namespace {

#define SHEARCELL_AVX512 __attribute__((target("avx512f,avx512dq")))

// Lane part H (disks 4H .. 4H + 3) of v.
template <int H>
SHEARCELL_AVX512 inline __m256d quarter(__m512d v) {
  if constexpr (H == 0)
    return _mm512_castpd512_pd256(v);
  else
    return _mm512_extractf64x4_pd(v, 1);
}

// Disks d .. d+3's hot lines from lanes 4H .. 4H + 3: x, y, vx, vy (the velocities the
// forces see) by a 4x4 transpose, spin one by one.
template <int H>
SHEARCELL_AVX512 inline void store_hot(HotDisk* __restrict hot, std::size_t d, __m512d x8,
                                       __m512d y8, __m512d vx8, __m512d vy8, __m512d spin8) {
  const __m256d r0 = quarter<H>(x8), r1 = quarter<H>(y8), r2 = quarter<H>(vx8), r3 = quarter<H>(vy8);
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  _mm256_storeu_pd(&hot[d].x, _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm256_storeu_pd(&hot[d + 1].x, _mm256_permute2f128_pd(t1, t3, 0x20));
  _mm256_storeu_pd(&hot[d + 2].x, _mm256_permute2f128_pd(t0, t2, 0x31));
  _mm256_storeu_pd(&hot[d + 3].x, _mm256_permute2f128_pd(t1, t3, 0x31));
  const __m256d ws = quarter<H>(spin8);
  const __m128d w01 = _mm256_castpd256_pd128(ws), w23 = _mm256_extractf128_pd(ws, 1);
  _mm_storel_pd(&hot[d].spin, w01);
  _mm_storeh_pd(&hot[d + 1].spin, w01);
  _mm_storel_pd(&hot[d + 2].spin, w23);
  _mm_storeh_pd(&hot[d + 3].spin, w23);
}

struct Constants {
  __m512d half, step;
};

// kick_drift of the eight disks d .. d+7, as drift_group (kick_avx.cpp) does for four.
// Returns the lanes' |v(t+dt/2)|^2.
template <bool kPredict>
SHEARCELL_AVX512 inline __m512d drift8(const DiskArrays& s, HotDisk* __restrict hot,
                                       const Constants& k, std::size_t d) {
  const __m512d half = k.half, step = k.step;
  const __m512d ax = _mm512_mul_pd(_mm512_mul_pd(half, _mm512_loadu_pd(s.fx + d)),
                                   _mm512_loadu_pd(s.inv_mass + d));
  const __m512d ay = _mm512_mul_pd(_mm512_mul_pd(half, _mm512_loadu_pd(s.fy + d)),
                                   _mm512_loadu_pd(s.inv_mass + d));
  const __m512d aw = _mm512_mul_pd(_mm512_mul_pd(half, _mm512_loadu_pd(s.torque + d)),
                                   _mm512_loadu_pd(s.inv_inertia + d));
  const __m512d vx = _mm512_add_pd(_mm512_loadu_pd(s.vx + d), ax);
  const __m512d vy = _mm512_add_pd(_mm512_loadu_pd(s.vy + d), ay);
  const __m512d w = _mm512_add_pd(_mm512_loadu_pd(s.spin + d), aw);
  const __m512d x = _mm512_add_pd(_mm512_loadu_pd(s.x + d), _mm512_mul_pd(step, vx));
  const __m512d y = _mm512_add_pd(_mm512_loadu_pd(s.y + d), _mm512_mul_pd(step, vy));
  _mm512_storeu_pd(s.vx + d, vx);
  _mm512_storeu_pd(s.vy + d, vy);
  _mm512_storeu_pd(s.spin + d, w);
  _mm512_storeu_pd(s.x + d, x);
  _mm512_storeu_pd(s.y + d, y);
  _mm512_storeu_pd(s.angle + d, _mm512_add_pd(_mm512_loadu_pd(s.angle + d), _mm512_mul_pd(step, w)));
  const __m512d vsx = kPredict ? _mm512_add_pd(vx, ax) : vx;
  const __m512d vsy = kPredict ? _mm512_add_pd(vy, ay) : vy;
  const __m512d ws = kPredict ? _mm512_add_pd(w, aw) : w;
  store_hot<0>(hot, d, x, y, vsx, vsy, ws);
  store_hot<1>(hot, d + 4, x, y, vsx, vsy, ws);
  return _mm512_add_pd(_mm512_mul_pd(vx, vx), _mm512_mul_pd(vy, vy));
}

// kick_drift of disks [begin, end): eight at a time, then the last 0-7 by the four-lane
// drift; the largest |v(t+dt/2)|^2 (max_pd(a, b) is b where either is NaN: a NaN lane is
// passed over, as the scalar loop passes it over).
template <bool kPredict>
SHEARCELL_AVX512 double drift(const DiskArrays& s, HotDisk* __restrict hot, double dt,
                              std::size_t begin, std::size_t end) {
  const Constants k{_mm512_set1_pd(0.5 * dt), _mm512_set1_pd(dt)};
  __m512d fastest = _mm512_setzero_pd();
  std::size_t d = begin;
  for (; d + 8 <= end; d += 8) fastest = _mm512_max_pd(drift8<kPredict>(s, hot, k, d), fastest);
  double largest = d < end ? kick_drift_avx<kPredict>(s, hot, dt, d, end) : 0.0;
  alignas(64) double lane[8];
  _mm512_store_pd(lane, fastest);
  for (const double v : lane) largest = std::max(largest, v);
  return largest;
}

}  // namespace

template <bool kPredict>
double kick_drift_avx512(const DiskArrays& s, HotDisk* hot, double dt, std::size_t begin,
                         std::size_t end) {
  return drift<kPredict>(s, hot, dt, begin, end);
}

template double kick_drift_avx512<true>(const DiskArrays&, HotDisk*, double, std::size_t,
                                        std::size_t);
template double kick_drift_avx512<false>(const DiskArrays&, HotDisk*, double, std::size_t,
                                         std::size_t);

}  // namespace shearcell::stages
