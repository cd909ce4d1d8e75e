#pragma once
// The per-disk stages of the velocity-Verlet step as plain loops over index ranges, with
// restrict-qualified arrays so that they compile to tight (vectorised where possible)
// code inside the parallel region. Each thread runs a contiguous range; no stage sums
// across disks, so the split cannot change a bit.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "force_kernel.hpp"
#include "mass_classes.hpp"

namespace shearcell::stages {

struct DiskArrays {
  double* __restrict x;
  double* __restrict y;
  double* __restrict vx;
  double* __restrict vy;
  double* __restrict angle;
  double* __restrict spin;
  double* __restrict fx;
  double* __restrict fy;
  double* __restrict torque;
  const double* __restrict inv_mass;     // 0 for non-free disks, whose forces are 0
  const double* __restrict inv_inertia;  // 0 for non-free disks
};

// v(t+dt/2) = v + dt/2 F/m; x += dt v(t+dt/2); into hot the velocity the forces see:
// v* = v(t+dt/2) + dt/2 F/m when kPredict, else v(t+dt/2).
// Non-free disks pass through unchanged in velocity (F = 0, 1/m = 0); the walls' positions
// are overwritten by the wall stage, and fixed disks have v = 0.
// Returns the largest |v(t+dt/2)|^2 of the range (no disk moved farther than dt times its
// root this step; a NaN speed is passed over, as the skin test passes over a NaN position).
template <bool kPredict>
inline double kick_drift(const DiskArrays& s, HotDisk* __restrict hot, double dt, std::size_t begin,
                         std::size_t end) {
  using namespace lanes::scalar;
  const double half = 0.5 * dt;
  double fastest2 = 0.0;
  for (std::size_t d = begin; d < end; ++d) {
    const Drift<double> m = drift<kPredict>(dt, s.x[d], s.y[d], s.vx[d], s.vy[d], s.spin[d],
                                            s.angle[d], half_kick(half, s.fx[d], s.inv_mass[d]),
                                            half_kick(half, s.fy[d], s.inv_mass[d]),
                                            half_kick(half, s.torque[d], s.inv_inertia[d]));
    s.vx[d] = m.vx;
    s.vy[d] = m.vy;
    s.spin[d] = m.spin;
    s.x[d] = m.x;
    s.y[d] = m.y;
    s.angle[d] = m.angle;
    hot[d] = {m.x, m.y, m.seen_vx, m.seen_vy, m.seen_spin};
    fastest2 = std::max(fastest2, m.speed2);
  }
  return fastest2;
}

// The same four disks at a time with AVX (kick_avx.cpp), bit-identical.
template <bool kPredict>
double kick_drift_avx(const DiskArrays& s, HotDisk* hot, double dt, std::size_t begin,
                      std::size_t end);

// The same eight disks at a time with AVX-512 (kick_avx512.cpp), bit-identical.
template <bool kPredict>
double kick_drift_avx512(const DiskArrays& s, HotDisk* hot, double dt, std::size_t begin,
                         std::size_t end);

template <bool kPredict>
inline double kick_drift_best(Kernels kernels, const DiskArrays& s, HotDisk* hot, double dt,
                              std::size_t begin, std::size_t end) {
#if SHEARCELL_X86_KERNELS
  switch (kernels) {
    case Kernels::avx512:
      return kick_drift_avx512<kPredict>(s, hot, dt, begin, end);
    case Kernels::avx2:
      return kick_drift_avx<kPredict>(s, hot, dt, begin, end);
    case Kernels::scalar:
      break;
  }
#else
  (void)kernels;  // the scalar set alone off x86-64
#endif
  return kick_drift<kPredict>(s, hot, dt, begin, end);
}

// The per-disk end of the step for disks [begin, begin + count), given their contact sums
// c_fx, c_fy, c_torque (indexed from 0): bottom friction added, F stored, v += dt/2 F/m.
// Non-free disks keep F and v. Width 1 here; four and eight disks at a time in
// kick_avx.cpp and kick_avx512.cpp, the same law (lanes/law.inl), so the same bits.
template <bool kBottomFriction>
inline void finish_kick(const DiskArrays& s, const HotDisk* __restrict hot,
                        const double* __restrict c_fx, const double* __restrict c_fy,
                        const double* __restrict c_torque, const DiskKind* __restrict kind,
                        const double* __restrict mass, const BottomFriction& bottom, double dt,
                        std::size_t begin, std::size_t count) {
  const double half = 0.5 * dt;
  for (std::size_t q = 0; q < count; ++q) {
    const std::size_t d = begin + q;
    if (kind[d] != DiskKind::free) continue;
    double fx = c_fx[q], fy = c_fy[q];
    if constexpr (kBottomFriction) {
      lanes::scalar::add_bottom_force(lanes::scalar::bottom_lanes<double>(bottom), mass[d],
                                      hot[d].vx, hot[d].vy, fx, fy);
    }
    s.fx[d] = fx;
    s.fy[d] = fy;
    s.torque[d] = c_torque[q];
    using lanes::scalar::end_kick, lanes::scalar::half_kick;
    s.vx[d] = end_kick(s.vx[d], half_kick(half, fx, s.inv_mass[d]));
    s.vy[d] = end_kick(s.vy[d], half_kick(half, fy, s.inv_mass[d]));
    s.spin[d] = end_kick(s.spin[d], half_kick(half, c_torque[q], s.inv_inertia[d]));
  }
}

// Contact forces per disk from the sum table, then bottom friction, then the second half
// kick, width 1, in blocks of disks: first each block's sums, then finish_kick on the
// block. `begin` is the first slot of a group of the table.
template <bool kBottomFriction>
inline void gather_kick_scalar(const DiskArrays& s, const HotDisk* __restrict hot,
                               double* __restrict table, const SumRows& rows,
                               const DiskKind* __restrict kind, const double* __restrict mass,
                               const BottomFriction& bottom, double dt, std::size_t begin,
                               std::size_t end) {
  constexpr std::size_t kBlock = 64;
  static_assert(kBlock % kSumLanes == 0);
  for (std::size_t b = begin; b < end; b += kBlock) {
    const std::size_t count = std::min(kBlock, end - b);
    alignas(32) double c_fx[kBlock], c_fy[kBlock], c_torque[kBlock];
    sum_groups(table, rows, b / kSumLanes, (b + count + kSumLanes - 1) / kSumLanes, c_fx, c_fy,
               c_torque);
    finish_kick<kBottomFriction>(s, hot, c_fx, c_fy, c_torque, kind, mass, bottom, dt, b, count);
  }
}

// gather_kick four disks (a group of the table) at a time with AVX (kick_avx.cpp), each
// lane the scalar stages' operations in the same order, so the same bits.
template <bool kBottomFriction>
void gather_kick_avx(const DiskArrays& s, const HotDisk* hot, double* table, const SumRows& rows,
                     const DiskKind* kind, const double* mass, const BottomFriction& bottom,
                     double dt, std::size_t begin, std::size_t end);

// Contact forces per disk in partner-id order from the sum table, then bottom friction,
// then the second half kick, by the plan's kernel set. `begin` is the first slot of a
// group of the table.
template <bool kBottomFriction>
inline void gather_kick(Kernels kernels, const DiskArrays& s, const HotDisk* __restrict hot,
                        double* __restrict table, const SumRows& rows,
                        const DiskKind* __restrict kind, const double* __restrict mass,
                        const BottomFriction& bottom, double dt, std::size_t begin,
                        std::size_t end) {
#if SHEARCELL_X86_KERNELS
  if (kernels >= Kernels::avx2)
    return gather_kick_avx<kBottomFriction>(s, hot, table, rows, kind, mass, bottom, dt, begin,
                                            end);
#else
  (void)kernels;  // the scalar set alone off x86-64
#endif
  gather_kick_scalar<kBottomFriction>(s, hot, table, rows, kind, mass, bottom, dt, begin, end);
}

// s.x, s.y of disks [begin, end) from their hot lines, where finish() leaves the positions.
inline void sync_positions(const DiskArrays& s, const HotDisk* __restrict hot, std::size_t begin,
                           std::size_t end) {
  for (std::size_t d = begin; d < end; ++d) {
    s.x[d] = hot[d].x;
    s.y[d] = hot[d].y;
  }
}

// What finish() reads besides the disk arrays: the step's sum table, kinds, masses (and
// their classes, or null: read from the arrays), bottom friction (added when
// kBottomFriction), dt.
struct FinishInputs {
  double* table;
  SumRows rows;
  GroupCounts counts;  // when counted, the groups without live terms are not read
  const DiskKind* kind;
  const double* mass;
  const MassClasses* classes;
  const BottomFriction& bottom;
  double dt;
};

// gather_kick, then the next step's kick_drift, of disks [begin, end) (begin: a group's
// first slot) in one pass: a group at a time in AVX registers (kick_avx.cpp), disk by disk
// what the two range stages do, so the same bits. Returns what kick_drift returns.
// The AVX pass keeps the positions in the hot lines alone, which it streams anyway: after
// it, s.x and s.y are stale until sync_positions.
template <bool kPredict, bool kBottomFriction>
double finish_avx(const DiskArrays& s, HotDisk* hot, const FinishInputs& in, std::size_t begin,
                  std::size_t end);

// The explicit instantiations of a vector one pass, in its file: kPredict and
// kBottomFriction on or off.
#define SHEARCELL_FINISH_INSTANCE(name, P, B)                                               \
  template double name<P, B>(const DiskArrays&, HotDisk*, const FinishInputs&, std::size_t, \
                             std::size_t);
#define SHEARCELL_FINISH_INSTANCES(name)       \
  SHEARCELL_FINISH_INSTANCE(name, true, true)  \
  SHEARCELL_FINISH_INSTANCE(name, true, false) \
  SHEARCELL_FINISH_INSTANCE(name, false, true) \
  SHEARCELL_FINISH_INSTANCE(name, false, false)

// The same eight disks (two groups) at a time with AVX-512 (kick_avx512.cpp).
template <bool kPredict, bool kBottomFriction>
double finish_avx512(const DiskArrays& s, HotDisk* hot, const FinishInputs& in, std::size_t begin,
                     std::size_t end);

template <bool kPredict, bool kBottomFriction>
inline double finish(Kernels kernels, const DiskArrays& s, HotDisk* hot, const FinishInputs& in,
                     std::size_t begin, std::size_t end) {
#if SHEARCELL_X86_KERNELS
  if (kernels >= Kernels::avx512)
    return finish_avx512<kPredict, kBottomFriction>(s, hot, in, begin, end);
  if (kernels >= Kernels::avx2)
    return finish_avx<kPredict, kBottomFriction>(s, hot, in, begin, end);
#endif
  gather_kick<kBottomFriction>(kernels, s, hot, in.table, in.rows, in.kind, in.mass, in.bottom,
                               in.dt, begin, end);
  return kick_drift<kPredict>(s, hot, in.dt, begin, end);
}

}  // namespace shearcell::stages
