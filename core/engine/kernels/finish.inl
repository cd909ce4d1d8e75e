// The one pass (the end of a step and the start of the next), the gather and kick and the
// kick and drift of the two-pass step,
// kWidth disks at a time, written once over a width W (kick_avx.cpp: four lanes,
// kick_avx512.cpp: eight). The arithmetic is lanes/law.inl's; what W gives is memory:
//   V, Mask, kWidth, kAllLanes   the lane type, its mask, the disks a step of the loop takes
//   Constants, constants         dt/2 and dt (k.half, k.step) and the bottom friction's
//   load, store                  kWidth consecutive doubles of a per-disk array
//   free_lanes                   the lanes whose disk is free, from the kind bytes
//   masses_of, masses_by_class   m, 1/m, 1/I from the arrays or by class (Classes, classes)
//   forces, prefetch_rows        the contact sums (and the bottom friction) from the table
//   positions, store_hot         x, y from the hot lines; the drift's results into them
//   drift_tail, finish_tail      the last disks, fewer than kWidth, by a narrower pass
// No include guard: each width's file includes it once, in its target region, after
// `namespace law = lanes::<width>;` (select and larger, the lane type's own, by its namespace).

// The drift's results of the kWidth disks from slot d: the velocities and the angle into
// the arrays, the positions and the velocities the forces see into the hot lines. Returns
// the lanes' |v(t+dt/2)|^2.
template <class W>
inline typename W::V store_drift(const DiskArrays& s, HotDisk* __restrict hot, std::size_t d,
                                 const law::Drift<typename W::V>& r) {
  W::store(s.vx + d, r.vx);
  W::store(s.vy + d, r.vy);
  W::store(s.spin + d, r.spin);
  W::store(s.angle + d, r.angle);
  W::store_hot(hot, d, r);
  return r.speed2;
}

// The kick and drift of the kWidth disks from slot d, under the forces in the arrays
// (kick_drift, integrator_stages.hpp), positions from and to the arrays as well.
template <class W, bool kPredict>
inline typename W::V drift_lanes(const DiskArrays& s, HotDisk* __restrict hot,
                                 const typename W::Constants& k, std::size_t d) {
  using V = typename W::V;
  const V ax = law::half_kick<V>(k.half, W::load(s.fx + d), W::load(s.inv_mass + d));
  const V ay = law::half_kick<V>(k.half, W::load(s.fy + d), W::load(s.inv_mass + d));
  const V aw = law::half_kick<V>(k.half, W::load(s.torque + d), W::load(s.inv_inertia + d));
  const law::Drift<V> r = law::drift<kPredict, V>(
      k.step, W::load(s.x + d), W::load(s.y + d), W::load(s.vx + d), W::load(s.vy + d),
      W::load(s.spin + d), W::load(s.angle + d), ax, ay, aw);
  W::store(s.x + d, r.x);
  W::store(s.y + d, r.y);
  return store_drift<W>(s, hot, d, r);
}

// kick_drift of the disks from slot d while kWidth fit before `end`; d ends at the first
// not done, `fastest` raised to their |v(t+dt/2)|^2 (larger passes a NaN lane over).
template <class W, bool kPredict>
inline void drift_range(const DiskArrays& s, HotDisk* __restrict hot, double dt, std::size_t& d,
                        std::size_t end, typename W::V& fastest) {
  const typename W::Constants k = W::constants(dt, BottomFriction{});
  for (; d + W::kWidth <= end; d += W::kWidth)
    fastest = larger(fastest, drift_lanes<W, kPredict>(s, hot, k, d));
}

// gather_kick of the disks from slot d (a group's first) while kWidth fit before `end`:
// their forces (contact sums, then the bottom friction when kBottomFriction), stored for
// the two-pass step's kick_drift, and the kick that ends the step. A lane whose disk is
// not free keeps its force and its velocity.
template <class W, bool kBottomFriction>
inline void kick_range(const DiskArrays& s, const HotDisk* __restrict hot, const FinishInputs& in,
                       std::size_t& d, std::size_t end) {
  using V = typename W::V;
  const typename W::Constants k = W::constants(in.dt, in.bottom);
  for (; d + W::kWidth <= end; d += W::kWidth) {
    const typename W::Masses m = W::masses_of(s, in.mass, d);
    V fx, fy, torque;
    W::template forces<kBottomFriction, false>(hot, in, m, k, d, fx, fy, torque);
    const typename W::Mask free = W::free_lanes(in.kind, d);
    fx = select(free, fx, W::load(s.fx + d));
    fy = select(free, fy, W::load(s.fy + d));
    torque = select(free, torque, W::load(s.torque + d));
    W::store(s.fx + d, fx);
    W::store(s.fy + d, fy);
    W::store(s.torque + d, torque);
    const V ax = law::half_kick<V>(k.half, fx, m.inv_mass);
    const V ay = law::half_kick<V>(k.half, fy, m.inv_mass);
    const V aw = law::half_kick<V>(k.half, torque, m.inv_inertia);
    const V vx = W::load(s.vx + d), vy = W::load(s.vy + d), spin = W::load(s.spin + d);
    W::store(s.vx + d, select(free, law::end_kick(vx, ax), vx));
    W::store(s.vy + d, select(free, law::end_kick(vy, ay), vy));
    W::store(s.spin + d, select(free, law::end_kick(spin, aw), spin));
  }
}

// The one pass of the disks from slot d (a group's first) while kWidth fit before `end`:
// their forces (contact sums, then the bottom friction when kBottomFriction), the kick
// that ends the step, then the next step's kick and drift, positions in the hot lines
// alone (sync_positions writes them back). A lane whose disk is not free keeps its force
// and its velocity. kSparse: only the groups with live terms read the table
// (sum_table.hpp); kByClass: the masses by class (mass_classes.hpp).
template <class W, bool kPredict, bool kBottomFriction, bool kSparse, bool kByClass>
inline void finish_range(const DiskArrays& s, HotDisk* __restrict hot, const FinishInputs& in,
                         std::size_t& d, std::size_t end, typename W::V& fastest) {
  using V = typename W::V;
  const typename W::Constants k = W::constants(in.dt, in.bottom);
  const typename W::Classes classes = kByClass ? W::classes(*in.classes) : typename W::Classes{};
  const std::uint8_t* of = kByClass ? in.classes->of.data() : nullptr;
  for (; d + W::kWidth <= end; d += W::kWidth) {
    if constexpr (kSparse) W::prefetch_rows(in, d);
    const typename W::Masses m =
        kByClass ? W::masses_by_class(classes, of, d) : W::masses_of(s, in.mass, d);
    V fx, fy, torque;
    W::template forces<kBottomFriction, kSparse>(hot, in, m, k, d, fx, fy, torque);
    const typename W::Mask free = W::free_lanes(in.kind, d);
    if (free.bits() != W::kAllLanes) {
      fx = select(free, fx, W::load(s.fx + d));
      fy = select(free, fy, W::load(s.fy + d));
      torque = select(free, torque, W::load(s.torque + d));
    }
    const V ax = law::half_kick<V>(k.half, fx, m.inv_mass);
    const V ay = law::half_kick<V>(k.half, fy, m.inv_mass);
    const V aw = law::half_kick<V>(k.half, torque, m.inv_inertia);
    const V vx = W::load(s.vx + d), vy = W::load(s.vy + d), spin = W::load(s.spin + d);
    V x, y;
    W::positions(hot, d, x, y);
    const law::Drift<V> r = law::drift<kPredict, V>(
        k.step, x, y, select(free, law::end_kick(vx, ax), vx),
        select(free, law::end_kick(vy, ay), vy),
        select(free, law::end_kick(spin, aw), spin), W::load(s.angle + d), ax, ay, aw);
    fastest = larger(fastest, store_drift<W>(s, hot, d, r));
  }
}

// finish_range by the table's and the masses' layout.
template <class W, bool kPredict, bool kBottomFriction>
inline void finish_layout(const DiskArrays& s, HotDisk* __restrict hot, const FinishInputs& in,
                          std::size_t& d, std::size_t end, typename W::V& fastest) {
  const bool sparse = in.counts.count != nullptr, by_class = in.classes != nullptr;
  if (sparse && by_class)
    finish_range<W, kPredict, kBottomFriction, true, true>(s, hot, in, d, end, fastest);
  else if (sparse)
    finish_range<W, kPredict, kBottomFriction, true, false>(s, hot, in, d, end, fastest);
  else if (by_class)
    finish_range<W, kPredict, kBottomFriction, false, true>(s, hot, in, d, end, fastest);
  else
    finish_range<W, kPredict, kBottomFriction, false, false>(s, hot, in, d, end, fastest);
}

// The largest of `fastest`'s lanes and `tail` (a NaN lane passed over, as std::max(m, NaN)
// passes it over).
template <class W>
inline double largest(typename W::V fastest, double tail) {
  double lane[W::kWidth];
  W::store(lane, fastest);
  for (const double v : lane) tail = std::max(tail, v);
  return tail;
}

// kick_drift of disks [begin, end): kWidth at a time, then the rest by W's narrower pass.
// Returns their largest |v(t+dt/2)|^2.
template <class W, bool kPredict>
inline double drift_disks(const DiskArrays& s, HotDisk* __restrict hot, double dt,
                          std::size_t begin, std::size_t end) {
  typename W::V fastest(0.0);
  std::size_t d = begin;
  drift_range<W, kPredict>(s, hot, dt, d, end, fastest);
  return largest<W>(fastest, d < end ? W::template drift_tail<kPredict>(s, hot, dt, d, end) : 0.0);
}

// The one pass of disks [begin, end) (begin: a group's first slot): kWidth at a time, then
// the rest by W's narrower pass.
template <class W, bool kPredict, bool kBottomFriction>
inline double finish_disks(const DiskArrays& s, HotDisk* __restrict hot, const FinishInputs& in,
                           std::size_t begin, std::size_t end) {
  typename W::V fastest(0.0);
  std::size_t d = begin;
  finish_layout<W, kPredict, kBottomFriction>(s, hot, in, d, end, fastest);
  return largest<W>(
      fastest, d < end ? W::template finish_tail<kPredict, kBottomFriction>(s, hot, in, d, end)
                       : 0.0);
}
