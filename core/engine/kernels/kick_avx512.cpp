// kick_drift (integrator_stages.hpp) and the one pass (finish) eight disks at a time with
// AVX-512: the kick and the drift of lanes/law.inl at width 8, so the bits of every other
// width. Compiled for AVX-512; runs only where cpu_features.cpp finds it.

// GCC 12's AVX-512 intrinsics (unpack, sqrt, insert, widen) pass an undefined register
// through, which its -W(maybe-)uninitialized reports in every caller (GCC bug 105593,
// fixed in GCC 13): a false report from the compiler's own header, silenced in this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

#include "kick_lanes.hpp"
#include "lanes/law_avx512.hpp"

SHEARCELL_TARGET_BEGIN("avx512f,avx512dq")
namespace shearcell::stages {
namespace {

using lanes::F64x8;
using lanes::Mask8;

// Lane part H (disks 4H .. 4H + 3) of v.
template <int H>
inline __m256d quarter(__m512d v) {
  if constexpr (H == 0)
    return _mm512_castpd512_pd256(v);
  else
    return _mm512_extractf64x4_pd(v, 1);
}

// Disks d .. d+3's hot lines from lanes 4H .. 4H + 3: x, y, vx, vy (the velocities the
// forces see) by a 4x4 transpose, spin one by one.
template <int H>
inline void store_hot(HotDisk* __restrict hot, std::size_t d, __m512d x8, __m512d y8, __m512d vx8,
                      __m512d vy8, __m512d spin8) {
  const __m256d r0 = quarter<H>(x8), r1 = quarter<H>(y8), r2 = quarter<H>(vx8),
                r3 = quarter<H>(vy8);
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
  F64x8 half, step;
};

// The drift's results of the eight disks d .. d+7 (lanes/law.inl): the velocities and the
// angle into the arrays; into the hot lines the positions and the velocities the forces
// see. Returns the lanes' |v(t+dt/2)|^2.
inline __m512d store_drift8(const DiskArrays& s, HotDisk* __restrict hot, std::size_t d,
                            const lanes::avx512::Drift<F64x8>& r) {
  _mm512_storeu_pd(s.vx + d, r.vx);
  _mm512_storeu_pd(s.vy + d, r.vy);
  _mm512_storeu_pd(s.spin + d, r.spin);
  _mm512_storeu_pd(s.angle + d, r.angle);
  store_hot<0>(hot, d, r.x, r.y, r.seen_vx, r.seen_vy, r.seen_spin);
  store_hot<1>(hot, d + 4, r.x, r.y, r.seen_vx, r.seen_vy, r.seen_spin);
  return r.speed2;
}

// kick_drift of the eight disks d .. d+7, as drift_group (kick_avx.cpp) does for four.
// Returns the lanes' |v(t+dt/2)|^2.
template <bool kPredict>
inline __m512d drift8(const DiskArrays& s, HotDisk* __restrict hot, const Constants& k,
                      std::size_t d) {
  using namespace lanes::avx512;
  const F64x8 ax =
      half_kick<F64x8>(k.half, _mm512_loadu_pd(s.fx + d), _mm512_loadu_pd(s.inv_mass + d));
  const F64x8 ay =
      half_kick<F64x8>(k.half, _mm512_loadu_pd(s.fy + d), _mm512_loadu_pd(s.inv_mass + d));
  const F64x8 aw =
      half_kick<F64x8>(k.half, _mm512_loadu_pd(s.torque + d), _mm512_loadu_pd(s.inv_inertia + d));
  const Drift<F64x8> r =
      drift<kPredict, F64x8>(k.step, _mm512_loadu_pd(s.x + d), _mm512_loadu_pd(s.y + d),
                             _mm512_loadu_pd(s.vx + d), _mm512_loadu_pd(s.vy + d),
                             _mm512_loadu_pd(s.spin + d), _mm512_loadu_pd(s.angle + d), ax, ay, aw);
  _mm512_storeu_pd(s.x + d, r.x);
  _mm512_storeu_pd(s.y + d, r.y);
  return store_drift8(s, hot, d, r);
}

// kick_drift of disks [begin, end): eight at a time, then the last 0-7 by the four-lane
// drift; the largest |v(t+dt/2)|^2 (max_pd(a, b) is b where either is NaN: a NaN lane is
// passed over, as the scalar loop passes it over).
template <bool kPredict>
double drift_range(const DiskArrays& s, HotDisk* __restrict hot, double dt, std::size_t begin,
                   std::size_t end) {
  const Constants k{F64x8(0.5 * dt), F64x8(dt)};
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
inline __m512d join(__m256d lo, __m256d hi) {
  return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
}

// The one pass of the groups from slot d on, two at a time (eight disks) while both fit
// before `end`: what finish_groups (kick_avx.cpp) does for each of them, the sums and the
// bottom friction a group at a time, the kick and the drift in eight lanes. d ends at the
// first slot not done.
template <bool kPredict, bool kBottomFriction, bool kSparse, bool kByClass>
void finish_pairs(const DiskArrays& s, HotDisk* __restrict hot, const FinishInputs& in,
                  std::size_t& d, std::size_t end, __m512d& fastest) {
  const four::DriftConstants k4 = four::drift_constants(in.dt, in.bottom);
  const F64x8 half(0.5 * in.dt), step(in.dt);
  const four::ClassLanes classes = kByClass ? four::class_lanes(*in.classes) : four::ClassLanes{};
  const std::uint8_t* of = kByClass ? in.classes->of.data() : nullptr;
  for (; d + 2 * kSumLanes <= end; d += 2 * kSumLanes) {
    const std::size_t g = d / kSumLanes;
    if constexpr (kSparse) {
      four::prefetch_live_rows(in, g + four::kRowsAhead);
      four::prefetch_live_rows(in, g + 1 + four::kRowsAhead);
    }
    const four::MassLanes m0 =
        kByClass ? four::masses_by_class(classes, of, d) : four::masses_of(s, in.mass, d);
    const four::MassLanes m1 = kByClass ? four::masses_by_class(classes, of, d + kSumLanes)
                                        : four::masses_of(s, in.mass, d + kSumLanes);
    __m256d fx0, fy0, t0, fx1, fy1, t1;
    four::group_forces<kBottomFriction>(hot, in.table, in.rows, m0.mass, k4, d,
                                        !kSparse || in.counts.live(g), fx0, fy0, t0);
    four::group_forces<kBottomFriction>(hot, in.table, in.rows, m1.mass, k4, d + kSumLanes,
                                        !kSparse || in.counts.live(g + 1), fx1, fy1, t1);
    __m512d fx = join(fx0, fx1), fy = join(fy0, fy1), torque = join(t0, t1);
    // DiskKind::free is 0; a non-free lane keeps the force it has.
    std::uint64_t kinds;
    std::memcpy(&kinds, in.kind + d, sizeof kinds);
    const __mmask8 free = _mm512_cmpeq_epi64_mask(
        _mm512_cvtepu8_epi64(_mm_cvtsi64_si128(static_cast<long long>(kinds))),
        _mm512_setzero_si512());
    if (free != 0xFF) {
      fx = _mm512_mask_blend_pd(free, _mm512_loadu_pd(s.fx + d), fx);
      fy = _mm512_mask_blend_pd(free, _mm512_loadu_pd(s.fy + d), fy);
      torque = _mm512_mask_blend_pd(free, _mm512_loadu_pd(s.torque + d), torque);
    }
    const __m512d inv_mass = join(m0.inv_mass, m1.inv_mass);
    const __m512d inv_inertia = join(m0.inv_inertia, m1.inv_inertia);
    // The kick of the free lanes, then the next step's kick and drift of every lane, each
    // by the same half-step change.
    using namespace lanes::avx512;
    const F64x8 ax = half_kick<F64x8>(half, fx, inv_mass);
    const F64x8 ay = half_kick<F64x8>(half, fy, inv_mass);
    const F64x8 aw = half_kick<F64x8>(half, torque, inv_inertia);
    const Mask8 is_free{free};
    const F64x8 vx0 = _mm512_loadu_pd(s.vx + d), vy0 = _mm512_loadu_pd(s.vy + d);
    const F64x8 w0 = _mm512_loadu_pd(s.spin + d);
    __m256d xa, ya, xb, yb;
    four::load_pairs(hot, d, &HotDisk::x, xa, ya);
    four::load_pairs(hot, d + kSumLanes, &HotDisk::x, xb, yb);
    const Drift<F64x8> r =
        drift<kPredict, F64x8>(step, join(xa, xb), join(ya, yb),
                               select(is_free, end_kick(vx0, ax), vx0),
                               select(is_free, end_kick(vy0, ay), vy0),
                               select(is_free, end_kick(w0, aw), w0), _mm512_loadu_pd(s.angle + d),
                               ax, ay, aw);
    fastest = _mm512_max_pd(store_drift8(s, hot, d, r), fastest);
  }
}

template <bool kPredict, bool kBottomFriction>
double finish8(const DiskArrays& s, HotDisk* __restrict hot, const FinishInputs& in,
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
  return drift_range<kPredict>(s, hot, dt, begin, end);
}

template double kick_drift_avx512<true>(const DiskArrays&, HotDisk*, double, std::size_t,
                                        std::size_t);
template double kick_drift_avx512<false>(const DiskArrays&, HotDisk*, double, std::size_t,
                                         std::size_t);

}  // namespace shearcell::stages
SHEARCELL_TARGET_END
