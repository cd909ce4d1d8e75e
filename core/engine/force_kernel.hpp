#pragma once
// The fast force kernel's stages, shared by the step (simulation.cpp) and by
// fast_forces() (forces.cpp), which the tests hold against the reference loop.
//
// Layout: the pair pass reads 40 bytes per disk (HotDisk: position, the velocities the
// forces see; the radii by class, neighbour_list.hpp) and writes each listed pair's terms into the
// sum table (sum_table.hpp), where the gather adds each disk's terms in ascending partner id.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "contact_law.hpp"
#include "cpu_features.hpp"
#include "neighbour_list.hpp"
#include "state.hpp"
#include "sum_table.hpp"

namespace shearcell {

// The vector passes load it 16 bytes at a time: (x, y), (vx, vy) and (vy, spin). 40 bytes,
// no radius (PairRadii): a large cell's step moves each disk's hot line across memory
// twice (fetched by the pair pass, written back after the one pass), and its time follows
// the bytes it moves (tools/bench/README.md).
struct HotDisk {
  double x, y, vx, vy, spin;
};
static_assert(sizeof(HotDisk) == 40);
using HotLines = std::vector<HotDisk, LineAligned<HotDisk>>;

// Pair p's terms: the force on its i at table[at[2p]] (fx), + kSumFy, and its torque at
// + kSumTorque; for its j at at[2p + 1] the exact negation of the force (-f is -1.0 * f,
// and a + (-f) is a - f, bit for bit) and its own torque. +0.0 everywhere when the disks
// do not touch.
inline void store_terms(double* __restrict table, const std::uint32_t* __restrict at, std::size_t p,
                        double fx, double fy, double torque_i, double torque_j) {
  double* ti = table + at[2 * p];
  double* tj = table + at[2 * p + 1];
  ti[0] = fx;
  ti[kSumFy] = fy;
  ti[kSumTorque] = torque_i;
  tj[0] = -fx;
  tj[kSumFy] = -fy;
  tj[kSumTorque] = torque_j;
}

// Pair p apart: +0.0 terms, written only if the table may hold others.
template <bool kCount>
inline void store_apart(SumTerms out, const std::uint32_t* __restrict pi,
                        const std::uint32_t* __restrict pj, const std::uint32_t* __restrict at,
                        std::size_t p) {
  if (!out.live[p]) return;
  store_terms(out.value, at, p, 0.0, 0.0, 0.0, 0.0);
  out.live[p] = 0;
  if constexpr (kCount) count_live(out, pi[p], pj[p], 1, 0);
}

// The pairs from p on whose live flags (one byte each, pair p in the lowest) went from
// `was` to `now`: their groups' counts.
template <typename Bytes>
inline void count_changes(SumTerms out, const std::uint32_t* __restrict pi,
                          const std::uint32_t* __restrict pj, std::size_t p, Bytes was, Bytes now) {
  for (Bytes changed = was ^ now; changed != 0; changed &= changed - 1) {
    const auto q = static_cast<std::size_t>(__builtin_ctzll(changed) / 8);
    count_live(out, pi[p + q], pj[p + q], static_cast<int>(was >> (8 * q) & 1u),
               static_cast<int>(now >> (8 * q) & 1u));
  }
}

// A sparse list's vector pass (kCount: few pairs touch, sum_table.hpp) reads the table
// positions `at` only for the kLanes pairs of which one touches, too sparsely for the
// hardware prefetcher to follow: those of the kLanes pairs kPositionsAhead after p are
// prefetched when one of them was live at the last step.
inline constexpr std::size_t kPositionsAhead = 128;
template <std::size_t kLanes>
inline void prefetch_positions(SumTerms out, const std::uint32_t* at, std::size_t p,
                               std::size_t end) {
  const std::size_t q = p + kPositionsAhead;
  if (q + 8 > end) return;
  std::uint64_t live;  // 8 flags: those of kLanes = 4 or 8 pairs
  std::memcpy(&live, out.live + q, sizeof live);
  if (kLanes < 8) live &= 0xFFFFFFFFu;
  if (live == 0) return;
  __builtin_prefetch(at + 2 * q);
  __builtin_prefetch(at + 2 * (q + kLanes) - 1);  // the same line, or the next
}

// Forces of pairs [begin, end) into the sum table; kCount: the groups' live terms
// counted too (out.count).
template <bool kClampAttraction, bool kCount>
inline void pair_pass(const ContactLaw& law, const HotDisk* __restrict hot,
                      const std::uint32_t* __restrict pi, const std::uint32_t* __restrict pj,
                      const std::uint32_t* __restrict at, PairRadii radii, std::size_t begin,
                      std::size_t end, SumTerms out) {
  for (std::size_t p = begin; p < end; ++p) {
    const HotDisk& a = hot[pi[p]];
    const HotDisk& b = hot[pj[p]];
    PairForce f;
    if (contact_force<kClampAttraction>(law, {a.x, a.y, a.vx, a.vy, a.spin, radii.of_i(p, pi[p])},
                                        {b.x, b.y, b.vx, b.vy, b.spin, radii.of_j(p, pj[p])}, f)) {
      store_terms(out.value, at, p, f.fx, f.fy, f.torque_i, f.torque_j);
      if (out.deepest != nullptr) *out.deepest = std::max(*out.deepest, f.overlap_m);
      if (kCount && !out.live[p]) count_live(out, pi[p], pj[p], 0, 1);
      out.live[p] = 1;
    } else {
      store_apart<kCount>(out, pi, pj, at, p);
    }
  }
}

// The same pass four pairs at a time with AVX2, and eight at a time with AVX-512
// (pair_pass_avx.cpp, pair_pass_avx512.cpp): the law of lanes/law.inl at each width, so the
// same bits. Which runs: kernels() (cpu_features.hpp).
template <bool kClampAttraction, bool kCount>
void pair_pass_avx(const ContactLaw& law, const HotDisk* hot, const std::uint32_t* pi,
                   const std::uint32_t* pj, const std::uint32_t* at, PairRadii radii,
                   std::size_t begin, std::size_t end, SumTerms out);
template <bool kClampAttraction, bool kCount>
void pair_pass_avx512(const ContactLaw& law, const HotDisk* hot, const std::uint32_t* pi,
                      const std::uint32_t* pj, const std::uint32_t* at, PairRadii radii,
                      std::size_t begin, std::size_t end, SumTerms out);

// The explicit instantiations of a vector pass, in its file: the attraction clamp on or
// off, the counts kept or not.
#define SHEARCELL_PAIR_PASS_INSTANCE(name, C, K)                                               \
  template void name<C, K>(const ContactLaw&, const HotDisk*, const std::uint32_t*,            \
                           const std::uint32_t*, const std::uint32_t*, PairRadii, std::size_t, \
                           std::size_t, SumTerms);
#define SHEARCELL_PAIR_PASS_INSTANCES(name)       \
  SHEARCELL_PAIR_PASS_INSTANCE(name, true, true)  \
  SHEARCELL_PAIR_PASS_INSTANCE(name, true, false) \
  SHEARCELL_PAIR_PASS_INSTANCE(name, false, true) \
  SHEARCELL_PAIR_PASS_INSTANCE(name, false, false)

// The fastest pass this processor runs, over the list's pairs [begin, end).
template <bool kClampAttraction, bool kCount>
inline void pair_pass_kernel(Kernels kernels, const ContactLaw& law, const HotDisk* hot,
                             const NeighbourList& list, std::size_t begin, std::size_t end,
                             SumTerms out) {
  const std::uint32_t *pi = list.pair_i().data(), *pj = list.pair_j().data();
  const std::uint32_t* at = list.sum_at().data();
  const PairRadii radii = list.radii();
#if SHEARCELL_X86_KERNELS
  switch (kernels) {
    case Kernels::avx512:
      return pair_pass_avx512<kClampAttraction, kCount>(law, hot, pi, pj, at, radii, begin, end,
                                                        out);
    case Kernels::avx2:
      return pair_pass_avx<kClampAttraction, kCount>(law, hot, pi, pj, at, radii, begin, end, out);
    case Kernels::scalar:
      break;
  }
#else
  (void)kernels;  // the scalar set alone off x86-64
#endif
  pair_pass<kClampAttraction, kCount>(law, hot, pi, pj, at, radii, begin, end, out);
}

// The pass of kernel set `kernels` over the list's pairs [begin, end).
template <bool kClampAttraction>
inline void pair_pass_best(Kernels kernels, const ContactLaw& law, const HotDisk* hot,
                           const NeighbourList& list, std::size_t begin, std::size_t end,
                           SumTerms out) {
  if (out.count != nullptr)
    pair_pass_kernel<kClampAttraction, true>(kernels, law, hot, list, begin, end, out);
  else
    pair_pass_kernel<kClampAttraction, false>(kernels, law, hot, list, begin, end, out);
}

// The same over all the list's pairs, the attraction clamp as `law` has it, chosen at run
// time: for passes outside the step's loop (which has it compiled in).
inline void pair_pass_all(Kernels kernels, const ContactLaw& law, const HotDisk* hot,
                          const NeighbourList& list, SumTerms out) {
  if (law.clamp_attraction)
    pair_pass_best<true>(kernels, law, hot, list, 0, list.pair_count(), out);
  else
    pair_pass_best<false>(kernels, law, hot, list, 0, list.pair_count(), out);
}

// Sums of the disks of groups [g0, g1) from the table, lane by lane: out[4 (g - g0) + lane].
// Each lane adds its rows in order from +0.0 (the compiler may run the lanes side by side;
// each lane's chain keeps its order).
// Cleared after when rows.clear says so.
inline void sum_groups(double* __restrict table, const SumRows& rows, std::size_t g0,
                       std::size_t g1, double* __restrict fx, double* __restrict fy,
                       double* __restrict torque) {
  for (std::size_t g = g0; g < g1; ++g) {
    double sx[kSumLanes] = {}, sy[kSumLanes] = {}, st[kSumLanes] = {};
    for (std::uint32_t r = rows.first[g]; r < rows.end[g]; ++r) {
      const double* row = table + r * kSumRow;
      for (std::size_t l = 0; l < kSumLanes; ++l) {
        sx[l] += row[l * kSumTerm];
        sy[l] += row[l * kSumTerm + kSumFy];
        st[l] += row[l * kSumTerm + kSumTorque];
      }
    }
    if (rows.clear) std::fill(table + rows.first[g] * kSumRow, table + rows.end[g] * kSumRow, 0.0);
    for (std::size_t l = 0; l < kSumLanes; ++l) {
      fx[(g - g0) * kSumLanes + l] = sx[l];
      fy[(g - g0) * kSumLanes + l] = sy[l];
      torque[(g - g0) * kSumLanes + l] = st[l];
    }
  }
}

// Sum of disk d's contact forces, in ascending partner id, from +0.0.
inline void gather(const NeighbourList& list, const double* table, std::uint32_t d, double& fx,
                   double& fy, double& torque) {
  const std::size_t g = d / kSumLanes, lane = d % kSumLanes;
  fx = 0.0;
  fy = 0.0;
  torque = 0.0;
  for (std::uint32_t r = list.sum_rows()[g]; r < list.sum_rows()[g + 1]; ++r) {
    const double* row = table + r * kSumRow + lane * kSumTerm;
    fx += row[0];
    fy += row[kSumFy];
    torque += row[kSumTorque];
  }
}

}  // namespace shearcell
