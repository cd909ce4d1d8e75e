#pragma once
// The per-disk stages of the velocity-Verlet step as plain loops over index ranges, with
// restrict-qualified arrays so that they compile to tight (vectorised where possible)
// code inside the parallel region. Each thread runs a contiguous range; no stage sums
// across disks, so the split cannot change a bit.

#include <cstddef>
#include <cstdint>

#include "force_kernel.hpp"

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
// Returns whether some disk in the range moved more than half the skin.
template <bool kPredict>
inline bool kick_drift(const DiskArrays& s, HotDisk* __restrict hot,
                       const double* __restrict anchor_x, const double* __restrict anchor_y,
                       double limit2, double dt, std::size_t begin, std::size_t end) {
  const double half = 0.5 * dt;
  bool moved = false;
  for (std::size_t d = begin; d < end; ++d) {
    const double ax = half * s.fx[d] * s.inv_mass[d];
    const double ay = half * s.fy[d] * s.inv_mass[d];
    const double aw = half * s.torque[d] * s.inv_inertia[d];
    const double vx = s.vx[d] + ax, vy = s.vy[d] + ay, w = s.spin[d] + aw;
    const double x = s.x[d] + dt * vx, y = s.y[d] + dt * vy;
    s.vx[d] = vx;
    s.vy[d] = vy;
    s.spin[d] = w;
    s.x[d] = x;
    s.y[d] = y;
    s.angle[d] += dt * w;
    hot[d].x = x;
    hot[d].y = y;
    hot[d].vx = kPredict ? vx + ax : vx;
    hot[d].vy = kPredict ? vy + ay : vy;
    hot[d].spin = kPredict ? w + aw : w;
    const double dx = x - anchor_x[d], dy = y - anchor_y[d];
    moved |= dx * dx + dy * dy > limit2;
  }
  return moved;
}

// Contact forces per disk in partner-id order, then bottom friction, then the second
// half kick. Non-free disks keep F = 0.
template <bool kBottomFriction>
inline void gather_kick(const DiskArrays& s, const HotDisk* __restrict hot,
                        const PairOut* __restrict out, const std::uint32_t* __restrict offset,
                        const std::uint32_t* __restrict entry, const DiskKind* __restrict kind,
                        const double* __restrict mass, const BottomFriction& bottom, double dt,
                        std::size_t begin, std::size_t end) {
  const double half = 0.5 * dt;
  for (std::size_t d = begin; d < end; ++d) {
    if (kind[d] != DiskKind::free) continue;
    double fx = 0.0, fy = 0.0, torque = 0.0;
    for (std::uint32_t k = offset[d]; k < offset[d + 1]; ++k) {
      const PairOut& o = out[entry[k] >> 1];
      const std::uint32_t side = entry[k] & 1u;
      fx += kSideSign[side] * o.fx;
      fy += kSideSign[side] * o.fy;
      torque += o.torque[side];
    }
    if constexpr (kBottomFriction) {
      double bx, by;
      bottom_friction_force(bottom, mass[d], hot[d].vx, hot[d].vy, bx, by);
      fx += bx;
      fy += by;
    }
    s.fx[d] = fx;
    s.fy[d] = fy;
    s.torque[d] = torque;
    s.vx[d] += half * fx * s.inv_mass[d];
    s.vy[d] += half * fy * s.inv_mass[d];
    s.spin[d] += half * torque * s.inv_inertia[d];
  }
}

}  // namespace shearcell::stages
