#pragma once
// The pair contact law of SPEC.md §1, written once and used by both the fast kernel and
// the reference loop, so the two cannot drift apart.

#include <algorithm>
#include <cmath>

#include "model.hpp"

namespace shearcell {

struct PairForce {
  double fx, fy;     // force on disk i; disk j receives the exact negation
  double torque_i;   // torque on i about its centre
  double torque_j;   // torque on j about its centre
  double overlap_m;  // δ > 0 in contact
};

struct DiskKinematics {
  double x, y, vx, vy, spin, radius;
};

// Force of the linear contact law on disk i from disk j; false when they do not touch.
// n points from j to i, t = ẑ × n. The contact point sits at branch lengths a − δ/2 from
// each centre, which makes the pair conserve angular momentum exactly (SPEC.md §1).
template <bool kClampAttraction>
inline bool contact_force(const ContactLaw& law, const DiskKinematics& i, const DiskKinematics& j,
                          PairForce& out) {
  const double dx = i.x - j.x;
  const double dy = i.y - j.y;
  const double reach = i.radius + j.radius;
  const double dist2 = dx * dx + dy * dy;
  if (!(dist2 < reach * reach)) return false;
  const double dist = std::sqrt(dist2);
  const double inv_dist = 1.0 / dist;
  const double nx = dx * inv_dist;
  const double ny = dy * inv_dist;
  const double overlap = reach - dist;
  const double dvx = i.vx - j.vx;
  const double dvy = i.vy - j.vy;
  const double overlap_rate = -(dvx * nx + dvy * ny);
  double fn = law.k_n_N_m * overlap + law.gamma_n_kg_s * overlap_rate;
  if constexpr (kClampAttraction) fn = std::max(fn, 0.0);

  // Tangential: viscous, capped at μ|f_n|, opposing the slip of i's surface against j's.
  const double tx = -ny;
  const double ty = nx;
  const double arm_i = i.radius - 0.5 * overlap;
  const double arm_j = j.radius - 0.5 * overlap;
  const double slip = (dvx * tx + dvy * ty) - (arm_i * i.spin + arm_j * j.spin);
  const double cap = law.mu * std::fabs(fn);
  const double ft = std::clamp(-law.gamma_t_kg_s * slip, -cap, cap);

  out.fx = fn * nx + ft * tx;
  out.fy = fn * ny + ft * ty;
  out.torque_i = -arm_i * ft;
  out.torque_j = -arm_j * ft;
  out.overlap_m = overlap;
  return true;
}

// Bottom-plate friction on one free disk (SPEC.md §1), regularised below v_reg.
inline void bottom_friction_force(const BottomFriction& b, double mass_kg, double vx, double vy,
                                  double& fx, double& fy) {
  const double speed = std::sqrt(vx * vx + vy * vy);
  const double scale = b.mu_b * mass_kg * b.g_m_s2 / std::max(speed, b.v_reg_m_s);
  fx = -scale * vx;
  fy = -scale * vy;
}

}  // namespace shearcell
