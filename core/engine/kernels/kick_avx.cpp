// gather_kick, kick_drift and the one pass (integrator_stages.hpp) four disks at a time with
// AVX2: the kick and the drift of lanes/law.inl at width 4 (the one pass and kick_drift
// composed once for every width in finish.inl), so the bits of width 1; non-free lanes
// store back what they read. Compiled for AVX2 (kick_lanes.hpp's region).

#include <immintrin.h>

#include "kick_lanes.hpp"

SHEARCELL_TARGET_BEGIN("avx2")
namespace shearcell::stages {
namespace {

using namespace four;

template <bool kBottomFriction>
void kick4(const DiskArrays& s, const HotDisk* __restrict hot, double* __restrict table,
           const SumRows& rows, const DiskKind* __restrict kind, const double* __restrict mass,
           const BottomFriction& bottom, double dt, std::size_t begin, std::size_t count);

// Four disks a lane each, a group of the table (finish.inl).
struct Width4 {
  using V = F64x4;
  using Mask = lanes::Mask4;
  static constexpr std::size_t kWidth = 4;
  static constexpr int kAllLanes = 0xF;
  using Constants = DriftConstants;
  static Constants constants(double dt, const BottomFriction& b) { return drift_constants(dt, b); }
  static V load(const double* p) { return _mm256_loadu_pd(p); }
  static void store(double* p, V v) { _mm256_storeu_pd(p, v); }
  static Mask free_lanes(const DiskKind* kind, std::size_t d) { return four::free_lanes(kind, d); }
  using Masses = MassLanes;
  using Classes = ClassLanes;
  static Classes classes(const MassClasses& c) { return class_lanes(c); }
  static Masses masses_of(const DiskArrays& s, const double* mass, std::size_t d) {
    return four::masses_of(s, mass, d);
  }
  static Masses masses_by_class(const Classes& c, const std::uint8_t* of, std::size_t d) {
    return four::masses_by_class(c, of, d);
  }
  static void prefetch_rows(const FinishInputs& in, std::size_t d) {
    prefetch_live_rows(in, d / kSumLanes + kRowsAhead);
  }
  template <bool kBottomFriction, bool kSparse>
  static void forces(const HotDisk* hot, const FinishInputs& in, const Masses& m,
                     const Constants& k, std::size_t d, V& fx, V& fy, V& torque) {
    __m256d x, y, t;
    group_forces<kBottomFriction>(hot, in.table, in.rows, m.mass, k, d,
                                  !kSparse || in.counts.live(d / kSumLanes), x, y, t);
    fx = x;
    fy = y;
    torque = t;
  }
  static void positions(const HotDisk* hot, std::size_t d, V& x, V& y) {
    __m256d a, b;
    load_pairs(hot, d, &HotDisk::x, a, b);
    x = a;
    y = b;
  }
  // x, y and the velocities the forces see by a 4x4 transpose, the spin one by one.
  static void store_hot(HotDisk* __restrict hot, std::size_t d, const lanes::avx2::Drift<V>& r) {
    four::store_hot(hot, d, r.x, r.y, r.seen_vx, r.seen_vy, r.seen_spin);
  }
  // The last 0-3 disks the scalar way.
  template <bool kPredict>
  static double drift_tail(const DiskArrays& s, HotDisk* hot, double dt, std::size_t d,
                           std::size_t end) {
    return kick_drift<kPredict>(s, hot, dt, d, end);
  }
  // The last 1-3 disks the range stages' way: gather_kick, then kick_drift.
  template <bool kPredict, bool kBottomFriction>
  static double finish_tail(const DiskArrays& s, HotDisk* hot, const FinishInputs& in,
                            std::size_t d, std::size_t end) {
    kick4<kBottomFriction>(s, hot, in.table, in.rows, in.kind, in.mass, in.bottom, in.dt, d,
                           end - d);
    return kick_drift<kPredict>(s, hot, in.dt, d, end);
  }
};

namespace law = lanes::avx2;
#include "finish.inl"

// gather_kick of disks [begin, begin + count) (begin: a group's first slot): a group at a
// time (finish.inl), the last 1-3 disks by the scalar stage (integrator_stages.hpp).
template <bool kBottomFriction>
void kick4(const DiskArrays& s, const HotDisk* __restrict hot, double* __restrict table,
           const SumRows& rows, const DiskKind* __restrict kind, const double* __restrict mass,
           const BottomFriction& bottom, double dt, std::size_t begin, std::size_t count) {
  const FinishInputs in{table, rows, GroupCounts{nullptr, 0, 0, 0}, kind, mass, nullptr, bottom,
                        dt};
  std::size_t d = begin;
  const std::size_t end = begin + count;
  kick_range<Width4, kBottomFriction>(s, hot, in, d, end);
  gather_kick_scalar<kBottomFriction>(s, hot, table, rows, kind, mass, bottom, dt, d, end);
}

}  // namespace

template <bool kPredict>
double kick_drift_avx(const DiskArrays& s, HotDisk* hot, double dt, std::size_t begin,
                      std::size_t end) {
  return drift_disks<Width4, kPredict>(s, hot, dt, begin, end);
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
  return finish_disks<Width4, kPredict, kBottomFriction>(s, hot, in, begin, end);
}

SHEARCELL_FINISH_INSTANCES(finish_avx)

}  // namespace shearcell::stages
SHEARCELL_TARGET_END
