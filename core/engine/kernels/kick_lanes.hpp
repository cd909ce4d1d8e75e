#pragma once
// The four-lane pieces of the one pass and the kicks (kick_avx.cpp), shared with the
// eight-lane one pass (kick_avx512.cpp), which takes a disk group's sums, masses and
// bottom friction four lanes at a time as these do and joins two groups' lanes. The
// arithmetic is the law's (lanes/law.inl), composed once in finish.inl; what is here is
// how the lanes are loaded and stored. Compiled for AVX2: included by the x86-64 kernels alone.

#include <immintrin.h>

#include <cstring>

#include "integrator_stages.hpp"
#include "lanes/law_avx2.hpp"

SHEARCELL_TARGET_BEGIN("avx2")
namespace shearcell::stages::four {

using lanes::F64x4;

// Two adjacent fields of disks d .. d+3 (`first` and the one after it), a register each.
inline void load_pairs(const HotDisk* hot, std::size_t d, double HotDisk::*first, __m256d& a,
                       __m256d& b) {
  const __m128d r0 = _mm_loadu_pd(&(hot[d].*first)), r1 = _mm_loadu_pd(&(hot[d + 1].*first));
  const __m128d r2 = _mm_loadu_pd(&(hot[d + 2].*first)), r3 = _mm_loadu_pd(&(hot[d + 3].*first));
  const __m256d lo = _mm256_insertf128_pd(_mm256_castpd128_pd256(r0), r2, 1);  // a0 b0 a2 b2
  const __m256d hi = _mm256_insertf128_pd(_mm256_castpd128_pd256(r1), r3, 1);  // a1 b1 a3 b3
  a = _mm256_unpacklo_pd(lo, hi);                                              // a0 a1 a2 a3
  b = _mm256_unpackhi_pd(lo, hi);
}

// The lanes of disks d .. d+3 that are free: DiskKind::free is 0, so where the kind byte,
// widened to 64 bits, is 0.
inline lanes::Mask4 free_lanes(const DiskKind* __restrict kind, std::size_t d) {
  std::int32_t kinds;
  std::memcpy(&kinds, kind + d, sizeof kinds);
  return {_mm256_castsi256_pd(
      _mm256_cmpeq_epi64(_mm256_cvtepu8_epi64(_mm_cvtsi32_si128(kinds)), _mm256_setzero_si256()))};
}

// Disks d .. d+3's hot lines: x, y, vx, vy (the velocities the forces see) by a 4x4
// transpose (every other disk's line across two cache lines), spin one by one.
inline void store_hot(HotDisk* __restrict hot, std::size_t d, __m256d x, __m256d y, __m256d vx,
                      __m256d vy, __m256d spin) {
  const __m256d t0 = _mm256_unpacklo_pd(x, y), t1 = _mm256_unpackhi_pd(x, y);
  const __m256d t2 = _mm256_unpacklo_pd(vx, vy), t3 = _mm256_unpackhi_pd(vx, vy);
  _mm256_storeu_pd(&hot[d].x, _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm256_storeu_pd(&hot[d + 1].x, _mm256_permute2f128_pd(t1, t3, 0x20));
  _mm256_storeu_pd(&hot[d + 2].x, _mm256_permute2f128_pd(t0, t2, 0x31));
  _mm256_storeu_pd(&hot[d + 3].x, _mm256_permute2f128_pd(t1, t3, 0x31));
  const __m128d w01 = _mm256_castpd256_pd128(spin), w23 = _mm256_extractf128_pd(spin, 1);
  _mm_storel_pd(&hot[d].spin, w01);
  _mm_storeh_pd(&hot[d + 1].spin, w01);
  _mm_storel_pd(&hot[d + 2].spin, w23);
  _mm_storeh_pd(&hot[d + 3].spin, w23);
}

// The masses of four disks, a register each.
struct MassLanes {
  __m256d mass, inv_mass, inv_inertia;
};

// Disks d .. d+3's masses from the per-disk arrays (mass null: the drift's, without it).
inline MassLanes masses_of(const DiskArrays& s, const double* __restrict mass, std::size_t d) {
  return {mass != nullptr ? _mm256_loadu_pd(mass + d) : _mm256_setzero_pd(),
          _mm256_loadu_pd(s.inv_mass + d), _mm256_loadu_pd(s.inv_inertia + d)};
}

// The classes' values (mass_classes.hpp), class c in lane c.
struct ClassLanes {
  __m256d mass, inv_mass, inv_inertia;
};

inline ClassLanes class_lanes(const MassClasses& c) {
  return {_mm256_loadu_pd(c.mass), _mm256_loadu_pd(c.inv_mass), _mm256_loadu_pd(c.inv_inertia)};
}

// The doubles of v that `halves` names by their 32-bit halves (2c, 2c + 1 for lane c).
inline __m256d pick(__m256d v, __m256i halves) {
  return _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), halves));
}

// Disks d .. d+3's masses by their class bytes: lane q takes lane of[d + q] of each class
// register (one cross-lane permute per value).
inline MassLanes masses_by_class(const ClassLanes& c, const std::uint8_t* __restrict of,
                                 std::size_t d) {
  std::int32_t bytes;
  std::memcpy(&bytes, of + d, sizeof bytes);
  const __m256i twice = _mm256_slli_epi64(_mm256_cvtepu8_epi64(_mm_cvtsi32_si128(bytes)), 1);
  const __m256i halves =
      _mm256_or_si256(twice, _mm256_slli_epi64(_mm256_add_epi64(twice, _mm256_set1_epi64x(1)), 32));
  return {pick(c.mass, halves), pick(c.inv_mass, halves), pick(c.inv_inertia, halves)};
}

// The contact sums of the four disks of group g (sum_table.hpp): each lane adds its rows
// in order from +0.0, as sum_groups does. A row is three registers,
//   a = fx0 fy0 t0 fx1,  b = fy1 t1 fx2 fy2,  c = t2 fx3 fy3 t3,
// each summed down the rows; then one de-interleave gives the lanes' fx, fy and torque.
// Then, when rows.clear says so, each row +0.0 again.
inline void sum_group(double* __restrict table, const SumRows& rows, std::size_t g, __m256d& fx,
                      __m256d& fy, __m256d& torque) {
  const __m256d zero = _mm256_setzero_pd();
  F64x4 a = zero, b = a, c = a;  // the law's additions, lane by lane
  // Each row cleared as soon as it is read: a loop of stores alone would become a call to
  // memset for a few hundred bytes (4 % of a swept 300k step).
  for (std::uint32_t r = rows.first[g]; r < rows.end[g]; ++r) {
    double* row = table + r * kSumRow;
    a = a + F64x4(_mm256_load_pd(row));
    b = b + F64x4(_mm256_load_pd(row + 4));
    c = c + F64x4(_mm256_load_pd(row + 8));
    if (rows.clear) {
      _mm256_store_pd(row, zero);
      _mm256_store_pd(row + 4, zero);
      _mm256_store_pd(row + 8, zero);
    }
  }
  // fx = a0 a3 b2 c1, fy = a1 b0 b3 c2, torque = a2 b1 c0 c3 (blends pick the lanes, a
  // permute orders them)
  fx = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b0100), c, 0b0010),
                             _MM_SHUFFLE(1, 2, 3, 0));
  fy = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b1001), c, 0b0100),
                             _MM_SHUFFLE(2, 3, 0, 1));
  torque = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(a, b, 0b0010), c, 0b1001),
                                 _MM_SHUFFLE(3, 0, 1, 2));
}

// The constants of the kick and the drift, in registers.
struct DriftConstants {
  F64x4 half, step;
  lanes::avx2::BottomLanes<F64x4> bottom;
};

inline DriftConstants drift_constants(double dt, const BottomFriction& bottom) {
  return {F64x4(0.5 * dt), F64x4(dt), lanes::avx2::bottom_lanes<F64x4>(bottom)};
}

// The forces of the four disks d .. d+3 (a group of the table) before the kick: their
// contact sums (+0.0 when the group has no live terms: what its rows would sum to,
// sum_table.hpp, GroupCounts), plus the bottom friction when kBottomFriction.
template <bool kBottomFriction>
inline void group_forces(const HotDisk* __restrict hot, double* __restrict table,
                         const SumRows& rows, __m256d mass, const DriftConstants& k, std::size_t d,
                         bool live, __m256d& fx, __m256d& fy, __m256d& torque) {
  if (live)
    sum_group(table, rows, d / kSumLanes, fx, fy, torque);
  else
    fx = fy = torque = _mm256_setzero_pd();
  if constexpr (kBottomFriction) {
    __m256d vsx, vsy;  // the velocity the forces see, from the hot lines
    load_pairs(hot, d, &HotDisk::vx, vsx, vsy);
    F64x4 fx4 = fx, fy4 = fy;
    lanes::avx2::add_bottom_force<F64x4>(k.bottom, mass, vsx, vsy, fx4, fy4);
    fx = fx4;
    fy = fy4;
  }
}

// How many groups ahead the one pass over a sparse table prefetches the rows of the next
// live group (they are too sparse for the hardware prefetcher to see).
inline constexpr std::size_t kRowsAhead = 8;

// The rows of group g into the cache when it is live.
inline void prefetch_live_rows(const FinishInputs& in, std::size_t g) {
  if (g >= in.counts.groups || !in.counts.live(g)) return;
  const auto* from = reinterpret_cast<const char*>(in.table + in.rows.first[g] * kSumRow);
  const auto* to = reinterpret_cast<const char*>(in.table + in.rows.end[g] * kSumRow);
  for (; from < to; from += 64) _mm_prefetch(from, _MM_HINT_T0);
}

}  // namespace shearcell::stages::four
SHEARCELL_TARGET_END
