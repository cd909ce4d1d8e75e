// gather_kick, kick_drift and the one pass (integrator_stages.hpp) four disks at a time with
// AVX2: the kick and the drift of lanes/law.inl at width 4, so the bits of width 1;
// non-free lanes store back what they read. Compiled for AVX2 (kick_lanes.hpp's region).

#include <immintrin.h>

#include <cstring>

#include "kick_lanes.hpp"

SHEARCELL_TARGET_BEGIN("avx2")
namespace shearcell::stages {
namespace {

using namespace four;

// gather_kick of the four disks d .. d+3, a group of the table; their forces also in
// fx, fy, torque (a non-free lane: the force it keeps). kStoreForce: store them too (the
// two-pass step's kick_drift reads them back; the one pass's next kick takes them from
// the registers, and the last step of an advance stores them).
template <bool kBottomFriction, bool kStoreForce = true>
inline void kick_group(const DiskArrays& s, const HotDisk* __restrict hot, double* __restrict table,
                       const SumRows& rows, const DiskKind* __restrict kind, const MassLanes& m,
                       const DriftConstants& k, std::size_t d, __m256d& fx, __m256d& fy,
                       __m256d& torque, bool live = true) {
  // DiskKind::free is 0: a lane is free where its kind byte, widened to 64 bits, is 0.
  std::int32_t kinds;
  std::memcpy(&kinds, kind + d, sizeof kinds);
  const __m256d free = _mm256_castsi256_pd(
      _mm256_cmpeq_epi64(_mm256_cvtepu8_epi64(_mm_cvtsi32_si128(kinds)), _mm256_setzero_si256()));
  group_forces<kBottomFriction>(hot, table, rows, m.mass, k, d, live, fx, fy, torque);
  if (kStoreForce || _mm256_movemask_pd(free) != 0xF) {
    fx = _mm256_blendv_pd(_mm256_loadu_pd(s.fx + d), fx, free);
    fy = _mm256_blendv_pd(_mm256_loadu_pd(s.fy + d), fy, free);
    torque = _mm256_blendv_pd(_mm256_loadu_pd(s.torque + d), torque, free);
    if constexpr (kStoreForce) {
      _mm256_storeu_pd(s.fx + d, fx);
      _mm256_storeu_pd(s.fy + d, fy);
      _mm256_storeu_pd(s.torque + d, torque);
    }
  }
  kick_free(s.vx, m.inv_mass, d, k.half, fx, free);
  kick_free(s.vy, m.inv_mass, d, k.half, fy, free);
  kick_free(s.spin, m.inv_inertia, d, k.half, torque, free);
}

template <bool kBottomFriction>
void kick4(const DiskArrays& s, const HotDisk* __restrict hot, double* __restrict table,
           const SumRows& rows, const DiskKind* __restrict kind, const double* __restrict mass,
           const BottomFriction& bottom, double dt, std::size_t begin, std::size_t count) {
  const DriftConstants k = drift_constants(dt, bottom);
  std::size_t q = 0;
  for (; q + 4 <= count; q += 4) {
    __m256d fx, fy, torque;
    kick_group<kBottomFriction>(s, hot, table, rows, kind, masses_of(s, mass, begin + q), k,
                                begin + q, fx, fy, torque);
  }
  if (q == count) return;
  // The last 1-3 disks, the scalar way (their group's sums, lane by lane).
  alignas(32) double c_fx[kSumLanes], c_fy[kSumLanes], c_torque[kSumLanes];
  const std::size_t last = (begin + q) / kSumLanes;
  sum_groups(table, rows, last, last + 1, c_fx, c_fy, c_torque);
  finish_kick<kBottomFriction>(s, hot, c_fx, c_fy, c_torque, kind, mass, bottom, dt, begin + q,
                               count - q);
}

// kick_drift of the four disks d .. d+3 under the forces fx, fy, torque. The lanes' hot
// lines get x, y, vx, vy by a 4x4 transpose (every other disk's across two cache lines)
// and spin one by one. kInHot: the positions are read from the hot lines and written only
// there (the one pass: s.x and s.y are brought up to date by sync_positions); else from
// and to s.x and s.y as well. Returns the lanes' |v(t+dt/2)|^2.
template <bool kPredict, bool kInHot = false>
inline __m256d drift_group(const DiskArrays& s, HotDisk* __restrict hot, const DriftConstants& k,
                           const MassLanes& m, std::size_t d, __m256d fx, __m256d fy,
                           __m256d torque) {
  using namespace lanes::avx2;
  const F64x4 ax = half_kick<F64x4>(k.half, fx, m.inv_mass);
  const F64x4 ay = half_kick<F64x4>(k.half, fy, m.inv_mass);
  const F64x4 aw = half_kick<F64x4>(k.half, torque, m.inv_inertia);
  __m256d x0, y0;
  if constexpr (kInHot) {
    load_pairs(hot, d, &HotDisk::x, x0, y0);
  } else {
    x0 = _mm256_loadu_pd(s.x + d);
    y0 = _mm256_loadu_pd(s.y + d);
  }
  const Drift<F64x4> r =
      drift<kPredict, F64x4>(k.step, x0, y0, _mm256_loadu_pd(s.vx + d), _mm256_loadu_pd(s.vy + d),
                             _mm256_loadu_pd(s.spin + d), _mm256_loadu_pd(s.angle + d), ax, ay, aw);
  _mm256_storeu_pd(s.vx + d, r.vx);
  _mm256_storeu_pd(s.vy + d, r.vy);
  _mm256_storeu_pd(s.spin + d, r.spin);
  if constexpr (!kInHot) {
    _mm256_storeu_pd(s.x + d, r.x);
    _mm256_storeu_pd(s.y + d, r.y);
  }
  _mm256_storeu_pd(s.angle + d, r.angle);
  __m256d r0 = r.x, r1 = r.y, r2 = r.seen_vx, r3 = r.seen_vy;
  const __m256d ws = r.seen_spin;
  // columns (x, y, vx, vy) of four disks in, rows out: the same transpose either way
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  r0 = _mm256_permute2f128_pd(t0, t2, 0x20);
  r1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  r2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  r3 = _mm256_permute2f128_pd(t1, t3, 0x31);
  _mm256_storeu_pd(&hot[d].x, r0);
  _mm256_storeu_pd(&hot[d + 1].x, r1);
  _mm256_storeu_pd(&hot[d + 2].x, r2);
  _mm256_storeu_pd(&hot[d + 3].x, r3);
  const __m128d w01 = _mm256_castpd256_pd128(ws), w23 = _mm256_extractf128_pd(ws, 1);
  _mm_storel_pd(&hot[d].spin, w01);
  _mm_storeh_pd(&hot[d + 1].spin, w01);
  _mm_storel_pd(&hot[d + 2].spin, w23);
  _mm_storeh_pd(&hot[d + 3].spin, w23);
  return r.speed2;
}

// The largest of `fastest`'s lanes and `tail` (max_pd(a, b) is b where either is NaN: a
// NaN lane is passed over, as std::max(m, NaN) passes it over).
inline double largest(__m256d fastest, double tail) {
  alignas(32) double lane[4];
  _mm256_store_pd(lane, fastest);
  for (const double v : lane) tail = std::max(tail, v);
  return tail;
}

// kick_drift of disks [begin, end): four at a time, then the last 0-3 the scalar way.
template <bool kPredict>
double drift4(const DiskArrays& s, HotDisk* __restrict hot, double dt, std::size_t begin,
              std::size_t end) {
  const DriftConstants k = drift_constants(dt, BottomFriction{});
  __m256d fastest = _mm256_setzero_pd();
  std::size_t d = begin;
  for (; d + 4 <= end; d += 4)
    fastest = _mm256_max_pd(
        drift_group<kPredict>(s, hot, k, masses_of(s, nullptr, d), d, _mm256_loadu_pd(s.fx + d),
                              _mm256_loadu_pd(s.fy + d), _mm256_loadu_pd(s.torque + d)),
        fastest);
  return largest(fastest, kick_drift<kPredict>(s, hot, dt, d, end));
}

// gather_kick, then kick_drift, of the groups from slot d on while a whole group fits
// before `end`, a group at a time; d ends at the first slot not done. kSparse: the table
// is read only for the groups with live terms, whose rows are prefetched a few groups
// ahead (they are too sparse for the hardware prefetcher to see); else for every group,
// as the hardware prefetcher streams it.
// kByClass: the masses by the disks' classes (in.classes), else from the arrays.
template <bool kPredict, bool kBottomFriction, bool kSparse, bool kByClass>
void finish_groups(const DiskArrays& s, HotDisk* __restrict hot, const FinishInputs& in,
                   const DriftConstants& k, std::size_t& d, std::size_t end, __m256d& fastest) {
  const GroupCounts counts = in.counts;
  const ClassLanes classes = kByClass ? class_lanes(*in.classes) : ClassLanes{};
  const std::uint8_t* of = kByClass ? in.classes->of.data() : nullptr;
  for (; d + kSumLanes <= end; d += kSumLanes) {
    const std::size_t g = d / kSumLanes;
    if constexpr (kSparse) prefetch_live_rows(in, g + kRowsAhead);
    const MassLanes m = kByClass ? masses_by_class(classes, of, d) : masses_of(s, in.mass, d);
    __m256d fx, fy, torque;
    kick_group<kBottomFriction, false>(s, hot, in.table, in.rows, in.kind, m, k, d, fx, fy, torque,
                                       !kSparse || counts.live(g));
    fastest = _mm256_max_pd(drift_group<kPredict, true>(s, hot, k, m, d, fx, fy, torque), fastest);
  }
}

// gather_kick, then kick_drift, of disks [begin, end) (begin: a group's first slot), a
// group at a time; the last 1-3 disks the range stages' way. The table is read the
// sparse way when the pair pass counts the groups' live terms (sum_table.hpp).
template <bool kPredict, bool kBottomFriction>
double finish4(const DiskArrays& s, HotDisk* __restrict hot, const FinishInputs& in,
               std::size_t begin, std::size_t end) {
  const DriftConstants k = drift_constants(in.dt, in.bottom);
  __m256d fastest = _mm256_setzero_pd();
  std::size_t d = begin;
  const bool sparse = in.counts.count != nullptr, by_class = in.classes != nullptr;
  if (sparse && by_class)
    finish_groups<kPredict, kBottomFriction, true, true>(s, hot, in, k, d, end, fastest);
  else if (sparse)
    finish_groups<kPredict, kBottomFriction, true, false>(s, hot, in, k, d, end, fastest);
  else if (by_class)
    finish_groups<kPredict, kBottomFriction, false, true>(s, hot, in, k, d, end, fastest);
  else
    finish_groups<kPredict, kBottomFriction, false, false>(s, hot, in, k, d, end, fastest);
  double tail = 0.0;
  if (d < end) {
    kick4<kBottomFriction>(s, hot, in.table, in.rows, in.kind, in.mass, in.bottom, in.dt, d,
                           end - d);
    tail = drift4<kPredict>(s, hot, in.dt, d, end);
  }
  return largest(fastest, tail);
}

}  // namespace

template <bool kPredict>
double kick_drift_avx(const DiskArrays& s, HotDisk* hot, double dt, std::size_t begin,
                      std::size_t end) {
  return drift4<kPredict>(s, hot, dt, begin, end);
}

template double kick_drift_avx<true>(const DiskArrays&, HotDisk*, double, std::size_t, std::size_t);
template double kick_drift_avx<false>(const DiskArrays&, HotDisk*, double, std::size_t,
                                      std::size_t);

template <bool kBottomFriction>
void gather_kick_avx(const DiskArrays& s, const HotDisk* hot, double* table, const SumRows& rows,
                     const DiskKind* kind, const double* mass, const BottomFriction& bottom,
                     double dt, std::size_t begin, std::size_t end) {
  kick4<kBottomFriction>(s, hot, table, rows, kind, mass, bottom, dt, begin, end - begin);
}

template void gather_kick_avx<true>(const DiskArrays&, const HotDisk*, double*, const SumRows&,
                                    const DiskKind*, const double*, const BottomFriction&, double,
                                    std::size_t, std::size_t);
template void gather_kick_avx<false>(const DiskArrays&, const HotDisk*, double*, const SumRows&,
                                     const DiskKind*, const double*, const BottomFriction&, double,
                                     std::size_t, std::size_t);

template <bool kPredict, bool kBottomFriction>
double finish_avx(const DiskArrays& s, HotDisk* hot, const FinishInputs& in, std::size_t begin,
                  std::size_t end) {
  return finish4<kPredict, kBottomFriction>(s, hot, in, begin, end);
}

SHEARCELL_FINISH_INSTANCES(finish_avx)

}  // namespace shearcell::stages
SHEARCELL_TARGET_END
