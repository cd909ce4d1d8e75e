// kick_drift (integrator_stages.hpp) and the one pass (finish) eight disks at a time with
// AVX-512: the kick and the drift of lanes/law.inl at width 8, composed as for every width
// in finish.inl, so the bits of every other width. Compiled for AVX-512; runs only where
// cpu_features.cpp finds it.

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

// Lanes 0-3 from lo, 4-7 from hi.
inline __m512d join(__m256d lo, __m256d hi) {
  return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
}

// The constants of the kick and the drift: dt/2 and dt in eight lanes, and the four-lane
// ones for the bottom friction, which is taken a group at a time.
struct Constants8 {
  F64x8 half, step;
  four::DriftConstants four;
};

// The masses of eight disks, a register each.
struct MassLanes8 {
  __m512d mass, inv_mass, inv_inertia;
};
inline MassLanes8 join(const four::MassLanes& lo, const four::MassLanes& hi) {
  return {join(lo.mass, hi.mass), join(lo.inv_mass, hi.inv_mass),
          join(lo.inv_inertia, hi.inv_inertia)};
}

// Eight disks a lane each, two groups of the table (finish.inl): each group's sums, masses
// and bottom friction four lanes at a time (kick_lanes.hpp), joined.
struct Width8 {
  using V = F64x8;
  using Mask = Mask8;
  static constexpr std::size_t kWidth = 2 * kSumLanes;
  static constexpr int kAllLanes = 0xFF;
  using Constants = Constants8;
  static Constants constants(double dt, const BottomFriction& b) {
    return {F64x8(0.5 * dt), F64x8(dt), four::drift_constants(dt, b)};
  }
  static V load(const double* p) { return _mm512_loadu_pd(p); }
  static void store(double* p, V v) { _mm512_storeu_pd(p, v); }
  // DiskKind::free is 0.
  static Mask free_lanes(const DiskKind* kind, std::size_t d) {
    std::uint64_t kinds;
    std::memcpy(&kinds, kind + d, sizeof kinds);
    return {_mm512_cmpeq_epi64_mask(
        _mm512_cvtepu8_epi64(_mm_cvtsi64_si128(static_cast<long long>(kinds))),
        _mm512_setzero_si512())};
  }
  using Masses = MassLanes8;
  using Classes = four::ClassLanes;
  static Classes classes(const MassClasses& c) { return four::class_lanes(c); }
  static Masses masses_of(const DiskArrays& s, const double* mass, std::size_t d) {
    return join(four::masses_of(s, mass, d), four::masses_of(s, mass, d + kSumLanes));
  }
  static Masses masses_by_class(const Classes& c, const std::uint8_t* of, std::size_t d) {
    return join(four::masses_by_class(c, of, d), four::masses_by_class(c, of, d + kSumLanes));
  }
  // forces and prefetch_rows always inlined into the loop: the compiler's size heuristics
  // left them calls, 5 % of the step (the four-lane pieces they join are inlined).
  [[gnu::always_inline]] static void prefetch_rows(const FinishInputs& in, std::size_t d) {
    four::prefetch_live_rows(in, d / kSumLanes + four::kRowsAhead);
    four::prefetch_live_rows(in, d / kSumLanes + 1 + four::kRowsAhead);
  }
  template <bool kBottomFriction, bool kSparse>
  [[gnu::always_inline]] static void forces(const HotDisk* hot, const FinishInputs& in,
                                            const Masses& m, const Constants& k, std::size_t d,
                                            V& fx, V& fy, V& torque) {
    const std::size_t g = d / kSumLanes;
    __m256d fx0, fy0, t0, fx1, fy1, t1;
    four::group_forces<kBottomFriction>(hot, in.table, in.rows, _mm512_castpd512_pd256(m.mass),
                                        k.four, d, !kSparse || in.counts.live(g), fx0, fy0, t0);
    four::group_forces<kBottomFriction>(hot, in.table, in.rows,
                                        _mm512_extractf64x4_pd(m.mass, 1), k.four, d + kSumLanes,
                                        !kSparse || in.counts.live(g + 1), fx1, fy1, t1);
    fx = join(fx0, fx1);
    fy = join(fy0, fy1);
    torque = join(t0, t1);
  }
  static void positions(const HotDisk* hot, std::size_t d, V& x, V& y) {
    __m256d xa, ya, xb, yb;
    four::load_pairs(hot, d, &HotDisk::x, xa, ya);
    four::load_pairs(hot, d + kSumLanes, &HotDisk::x, xb, yb);
    x = join(xa, xb);
    y = join(ya, yb);
  }
  // The positions and the velocities the forces see, four disks' lines at a time.
  static void store_hot(HotDisk* __restrict hot, std::size_t d, const lanes::avx512::Drift<V>& r) {
    four::store_hot(hot, d, quarter<0>(r.x), quarter<0>(r.y), quarter<0>(r.seen_vx),
                    quarter<0>(r.seen_vy), quarter<0>(r.seen_spin));
    four::store_hot(hot, d + kSumLanes, quarter<1>(r.x), quarter<1>(r.y), quarter<1>(r.seen_vx),
                    quarter<1>(r.seen_vy), quarter<1>(r.seen_spin));
  }
  // The last 0-7 disks by the four-lane pass.
  template <bool kPredict>
  static double drift_tail(const DiskArrays& s, HotDisk* hot, double dt, std::size_t d,
                           std::size_t end) {
    return kick_drift_avx<kPredict>(s, hot, dt, d, end);
  }
  // The last group and the last 1-3 disks, as the four-lane pass takes them.
  template <bool kPredict, bool kBottomFriction>
  static double finish_tail(const DiskArrays& s, HotDisk* hot, const FinishInputs& in,
                            std::size_t d, std::size_t end) {
    return finish_avx<kPredict, kBottomFriction>(s, hot, in, d, end);
  }
};

namespace law = lanes::avx512;
#include "finish.inl"

}  // namespace

template <bool kPredict, bool kBottomFriction>
double finish_avx512(const DiskArrays& s, HotDisk* hot, const FinishInputs& in, std::size_t begin,
                     std::size_t end) {
  return finish_disks<Width8, kPredict, kBottomFriction>(s, hot, in, begin, end);
}

SHEARCELL_FINISH_INSTANCES(finish_avx512)

template <bool kPredict>
double kick_drift_avx512(const DiskArrays& s, HotDisk* hot, double dt, std::size_t begin,
                         std::size_t end) {
  return drift_disks<Width8, kPredict>(s, hot, dt, begin, end);
}

template double kick_drift_avx512<true>(const DiskArrays&, HotDisk*, double, std::size_t,
                                        std::size_t);
template double kick_drift_avx512<false>(const DiskArrays&, HotDisk*, double, std::size_t,
                                         std::size_t);

}  // namespace shearcell::stages
SHEARCELL_TARGET_END
