// kick_drift (integrator_stages.hpp) and the one pass (finish) eight disks at a time with
// AVX-512: each lane does the scalar loop's operations in the same order — no FMA, IEEE
// sqrt and division — as the four-lane stages (kick_avx.cpp) do, so the same bits.

// GCC 12's AVX-512 intrinsics (unpack, sqrt, insert, widen) pass an undefined register
// through, which its -W(maybe-)uninitialized reports in every caller (GCC bug 105593,
// fixed in GCC 13): a false report from the compiler's own header, silenced in this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

#include "kick_lanes.hpp"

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

// The end of the drift of the eight disks d .. d+7 from their new velocities v(t+dt/2)
// (vx, vy, w), positions (x, y) and the half-step changes (ax, ay, aw): the velocities and
// the angle into the arrays; into the hot lines the positions and the velocities the forces
// see (v + the change again when kPredict). Returns the lanes' |v(t+dt/2)|^2.
template <bool kPredict>
SHEARCELL_AVX512 inline __m512d end_drift8(const DiskArrays& s, HotDisk* __restrict hot,
                                           __m512d step, std::size_t d, __m512d x, __m512d y,
                                           __m512d vx, __m512d vy, __m512d w, __m512d ax,
                                           __m512d ay, __m512d aw) {
  _mm512_storeu_pd(s.vx + d, vx);
  _mm512_storeu_pd(s.vy + d, vy);
  _mm512_storeu_pd(s.spin + d, w);
  _mm512_storeu_pd(s.angle + d, _mm512_add_pd(_mm512_loadu_pd(s.angle + d), _mm512_mul_pd(step, w)));
  const __m512d vsx = kPredict ? _mm512_add_pd(vx, ax) : vx;
  const __m512d vsy = kPredict ? _mm512_add_pd(vy, ay) : vy;
  const __m512d ws = kPredict ? _mm512_add_pd(w, aw) : w;
  store_hot<0>(hot, d, x, y, vsx, vsy, ws);
  store_hot<1>(hot, d + 4, x, y, vsx, vsy, ws);
  return _mm512_add_pd(_mm512_mul_pd(vx, vx), _mm512_mul_pd(vy, vy));
}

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
  _mm512_storeu_pd(s.x + d, x);
  _mm512_storeu_pd(s.y + d, y);
  return end_drift8<kPredict>(s, hot, step, d, x, y, vx, vy, w, ax, ay, aw);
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

// Lanes 0-3 from lo, 4-7 from hi.
SHEARCELL_AVX512 inline __m512d join(__m256d lo, __m256d hi) {
  return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
}

// The one pass of the groups from slot d on, two at a time (eight disks) while both fit
// before `end`: what finish_groups (kick_avx.cpp) does for each of them, the sums and the
// bottom friction a group at a time, the kick and the drift in eight lanes. d ends at the
// first slot not done.
template <bool kPredict, bool kBottomFriction, bool kSparse, bool kByClass>
SHEARCELL_AVX512 void finish_pairs(const DiskArrays& s, HotDisk* __restrict hot,
                                   const FinishInputs& in, std::size_t& d, std::size_t end,
                                   __m512d& fastest) {
  const lanes::DriftConstants k4 = lanes::drift_constants(in.dt, in.bottom);
  const __m512d half = _mm512_set1_pd(0.5 * in.dt), step = _mm512_set1_pd(in.dt);
  const lanes::ClassLanes classes = kByClass ? lanes::class_lanes(*in.classes) : lanes::ClassLanes{};
  const std::uint8_t* of = kByClass ? in.classes->of.data() : nullptr;
  for (; d + 2 * kSumLanes <= end; d += 2 * kSumLanes) {
    const std::size_t g = d / kSumLanes;
    if constexpr (kSparse) {
      lanes::prefetch_live_rows(in, g + lanes::kRowsAhead);
      lanes::prefetch_live_rows(in, g + 1 + lanes::kRowsAhead);
    }
    const lanes::MassLanes m0 = kByClass ? lanes::masses_by_class(classes, of, d)
                                         : lanes::masses_of(s, in.mass, d);
    const lanes::MassLanes m1 = kByClass ? lanes::masses_by_class(classes, of, d + kSumLanes)
                                         : lanes::masses_of(s, in.mass, d + kSumLanes);
    __m256d fx0, fy0, t0, fx1, fy1, t1;
    lanes::group_forces<kBottomFriction>(hot, in.table, in.rows, m0.mass, k4, d,
                                         !kSparse || in.counts.live(g), fx0, fy0, t0);
    lanes::group_forces<kBottomFriction>(hot, in.table, in.rows, m1.mass, k4, d + kSumLanes,
                                         !kSparse || in.counts.live(g + 1), fx1, fy1, t1);
    __m512d fx = join(fx0, fx1), fy = join(fy0, fy1), torque = join(t0, t1);
    // DiskKind::free is 0; a non-free lane keeps the force it has.
    std::uint64_t kinds;
    std::memcpy(&kinds, in.kind + d, sizeof kinds);
    const __mmask8 free = _mm512_cmpeq_epi64_mask(
        _mm512_cvtepu8_epi64(_mm_cvtsi64_si128(static_cast<long long>(kinds))), _mm512_setzero_si512());
    if (free != 0xFF) {
      fx = _mm512_mask_blend_pd(free, _mm512_loadu_pd(s.fx + d), fx);
      fy = _mm512_mask_blend_pd(free, _mm512_loadu_pd(s.fy + d), fy);
      torque = _mm512_mask_blend_pd(free, _mm512_loadu_pd(s.torque + d), torque);
    }
    const __m512d inv_mass = join(m0.inv_mass, m1.inv_mass);
    const __m512d inv_inertia = join(m0.inv_inertia, m1.inv_inertia);
    // The kick of the free lanes, then the next step's kick and drift of every lane, each
    // by the same half-step change.
    const __m512d ax = _mm512_mul_pd(_mm512_mul_pd(half, fx), inv_mass);
    const __m512d ay = _mm512_mul_pd(_mm512_mul_pd(half, fy), inv_mass);
    const __m512d aw = _mm512_mul_pd(_mm512_mul_pd(half, torque), inv_inertia);
    const __m512d vx0 = _mm512_loadu_pd(s.vx + d), vy0 = _mm512_loadu_pd(s.vy + d);
    const __m512d w0 = _mm512_loadu_pd(s.spin + d);
    const __m512d vx = _mm512_add_pd(_mm512_mask_add_pd(vx0, free, vx0, ax), ax);
    const __m512d vy = _mm512_add_pd(_mm512_mask_add_pd(vy0, free, vy0, ay), ay);
    const __m512d w = _mm512_add_pd(_mm512_mask_add_pd(w0, free, w0, aw), aw);
    __m256d xa, ya, xb, yb;
    lanes::load_pairs(hot, d, &HotDisk::x, xa, ya);
    lanes::load_pairs(hot, d + kSumLanes, &HotDisk::x, xb, yb);
    const __m512d x = _mm512_add_pd(join(xa, xb), _mm512_mul_pd(step, vx));
    const __m512d y = _mm512_add_pd(join(ya, yb), _mm512_mul_pd(step, vy));
    fastest = _mm512_max_pd(end_drift8<kPredict>(s, hot, step, d, x, y, vx, vy, w, ax, ay, aw),
                            fastest);
  }
}

template <bool kPredict, bool kBottomFriction>
SHEARCELL_AVX512 double finish8(const DiskArrays& s, HotDisk* __restrict hot, const FinishInputs& in,
                                std::size_t begin, std::size_t end) {
  __m512d fastest = _mm512_setzero_pd();
  std::size_t d = begin;
  const bool sparse = in.counts.count != nullptr, by_class = in.classes != nullptr;
  if (sparse && by_class)
    finish_pairs<kPredict, kBottomFriction, true, true>(s, hot, in, d, end, fastest);
  else if (sparse)
    finish_pairs<kPredict, kBottomFriction, true, false>(s, hot, in, d, end, fastest);
  else if (by_class)
    finish_pairs<kPredict, kBottomFriction, false, true>(s, hot, in, d, end, fastest);
  else
    finish_pairs<kPredict, kBottomFriction, false, false>(s, hot, in, d, end, fastest);
  // The last group and the last 1-3 disks, as the four-lane pass takes them.
  double largest = d < end ? finish_avx<kPredict, kBottomFriction>(s, hot, in, d, end) : 0.0;
  alignas(64) double lane[8];
  _mm512_store_pd(lane, fastest);
  for (const double v : lane) largest = std::max(largest, v);
  return largest;
}

}  // namespace

template <bool kPredict, bool kBottomFriction>
double finish_avx512(const DiskArrays& s, HotDisk* hot, const FinishInputs& in, std::size_t begin,
                     std::size_t end) {
  return finish8<kPredict, kBottomFriction>(s, hot, in, begin, end);
}

SHEARCELL_FINISH_INSTANCES(finish_avx512)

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
