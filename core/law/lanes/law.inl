// The contact law, the bottom friction, the kick and the drift of SPEC.md §1, written once
// over a lane type V: double (lane_double.hpp), F64x4 (lane_avx2.hpp), F64x8
// (lane_avx512.hpp). Every width runs these same operations in this same order, so every
// width gives the bits of width 1 (tests/test_forces.cpp, tests/test_paired.cpp).
//
// No include guard: a file includes it once per width, inside a namespace of that width's
// own and, on x86-64, inside that width's target region (lanes/target.hpp), e.g.
//   SHEARCELL_TARGET_BEGIN("avx2") namespace shearcell::lanes::avx2 { #include "law.inl" }
// so that each width's copy inlines its own intrinsics. It needs model.hpp and the lane
// type's header included before.

// The law's constants, one per lane.
template <class V>
struct LawLanes {
  V k_n, gamma_n, neg_gamma_t, mu;
};
template <class V>
inline LawLanes<V> law_lanes(const ContactLaw& law) {
  return {V(law.k_n_N_m), V(law.gamma_n_kg_s), V(-law.gamma_t_kg_s), V(law.mu)};
}

// Disk i's separation from disk j: they touch where dist2 < reach² (gap_touches).
template <class V>
struct Gap {
  V dx, dy, reach, dist2;
};
template <class V>
inline Gap<V> gap(V xi, V yi, V ri, V xj, V yj, V rj) {
  const V dx = xi - xj, dy = yi - yj;
  return {dx, dy, ri + rj, dx * dx + dy * dy};
}
template <class V>
inline auto gap_touches(const Gap<V>& g) {
  return less(g.dist2, g.reach * g.reach);
}

// What the pair's contact gives: the force on i (j takes its exact negation), the torques
// about each centre, and the overlap δ.
template <class V>
struct Terms {
  V fx, fy, torque_i, torque_j, overlap;
};

// The linear contact law on disk i from disk j, where they touch (SPEC.md §1). n points
// from j to i, t = ẑ × n. The contact point sits at branch lengths r − δ/2 from each
// centre, which makes the pair conserve angular momentum exactly. Tangential: viscous,
// capped at μ|f_n| (std::clamp), opposing the slip of i's surface against j's.
template <bool kClampAttraction, class V>
inline Terms<V> contact_terms(const LawLanes<V>& law, const Gap<V>& g, V vxi, V vyi, V wi, V ri,
                              V vxj, V vyj, V wj, V rj) {
  const V dist = sqrt_of(g.dist2);
  const V inv_dist = V(1.0) / dist;
  const V nx = g.dx * inv_dist, ny = g.dy * inv_dist;
  const V overlap = g.reach - dist;
  const V dvx = vxi - vxj, dvy = vyi - vyj;
  const V overlap_rate = negate(dvx * nx + dvy * ny);
  V fn = law.k_n * overlap + law.gamma_n * overlap_rate;
  if constexpr (kClampAttraction) fn = select(less(fn, V(0.0)), V(0.0), fn);  // std::max(fn, 0.0)
  const V tx = negate(ny), ty = nx;
  const V arm_i = ri - V(0.5) * overlap, arm_j = rj - V(0.5) * overlap;
  const V slip = (dvx * tx + dvy * ty) - (arm_i * wi + arm_j * wj);
  const V cap = law.mu * magnitude(fn), neg_cap = negate(cap);
  const V ft0 = law.neg_gamma_t * slip;
  // std::clamp(ft0, -cap, cap): (ft0 < -cap) ? -cap : (cap < ft0) ? cap : ft0
  const V ft = select(less(ft0, neg_cap), neg_cap, select(less(cap, ft0), cap, ft0));
  return {fn * nx + ft * tx, fn * ny + ft * ty, negate(arm_i) * ft, negate(arm_j) * ft, overlap};
}

// Bottom-plate friction on free disks of mass m at velocity (vx, vy) (SPEC.md §1),
// regularised below v_reg: f = −μ_b m g v / max(|v|, v_reg).
template <class V>
struct BottomLanes {
  V mu_b, g, v_reg;
};
template <class V>
inline BottomLanes<V> bottom_lanes(const BottomFriction& b) {
  return {V(b.mu_b), V(b.g_m_s2), V(b.v_reg_m_s)};
}
template <class V>
inline void bottom_force(const BottomLanes<V>& b, V mass, V vx, V vy, V& fx, V& fy) {
  const V speed = sqrt_of(vx * vx + vy * vy);
  const V neg_scale = negate(b.mu_b * mass * b.g / larger(speed, b.v_reg));
  fx = neg_scale * vx;
  fy = neg_scale * vy;
}

// A free disk's force: its contact sums (fx, fy) with the bottom friction at the velocity
// (vx, vy) the forces see added last (SPEC.md §3's order).
template <class V>
inline void add_bottom_force(const BottomLanes<V>& b, V mass, V vx, V vy, V& fx, V& fy) {
  V bx, by;
  bottom_force(b, mass, vx, vy, bx, by);
  fx = fx + bx;
  fy = fy + by;
}

// A half kick's change of velocity (or spin): dt/2 · F · 1/m.
template <class V>
inline V half_kick(V half_dt, V f, V inv_mass) {
  return half_dt * f * inv_mass;
}

// Rest (SPEC.md §1's bottom friction, made continuous near v = 0): a velocity component
// or a spin that the second half kick, which ends a step, leaves below kRestSpeed in
// magnitude is exactly 0. Below v_reg the regularised friction slows a disk exponentially,
// for ever: without this rule a resting grain's velocity would sink into subnormal numbers
// (about 36 s into the rest of the paper's cell), on which processors compute many times
// slower. With it the state's velocities are 0 or at least 1e-30, and what a kick adds to
// them is 0 or a normal number, so no sum is subnormal (a sum's ulp is at least its smaller
// operand's). 1e-30 m/s moves a disk 1e-25 m in a day; a NaN stays NaN (the watchdog sees it).
inline constexpr double kRestSpeed = 1e-30;  // m/s, and rad/s for the spin
template <class V>
inline V at_rest(V v) {
  return select(less(magnitude(v), V(kRestSpeed)), V(0.0), v);
}

// The second half kick, which ends a step: v(t+dt) = v(t+dt/2) + a (a = half_kick), at
// rest below kRestSpeed.
template <class V>
inline V end_kick(V v, V a) {
  return at_rest(v + a);
}

// A disk's motion through the first half of a step: v(t+dt/2) = v + a (a = half_kick),
// x += dt v(t+dt/2), angle += dt ω(t+dt/2); the velocity the forces see, v* = v(t+dt/2) + a
// when kPredict (verlet), else v(t+dt/2) (verlet_half); and |v(t+dt/2)|², by which the
// step bounds how far the disks moved.
template <class V>
struct Drift {
  V x, y, vx, vy, spin, angle;    // after the drift
  V seen_vx, seen_vy, seen_spin;  // what the forces see
  V speed2;
};
template <bool kPredict, class V>
inline Drift<V> drift(V step_dt, V x, V y, V vx, V vy, V spin, V angle, V ax, V ay, V aw) {
  Drift<V> d;
  d.vx = vx + ax;
  d.vy = vy + ay;
  d.spin = spin + aw;
  d.x = x + step_dt * d.vx;
  d.y = y + step_dt * d.vy;
  d.angle = angle + step_dt * d.spin;
  d.seen_vx = kPredict ? d.vx + ax : d.vx;
  d.seen_vy = kPredict ? d.vy + ay : d.vy;
  d.seen_spin = kPredict ? d.spin + aw : d.spin;
  d.speed2 = d.vx * d.vx + d.vy * d.vy;
  return d;
}
