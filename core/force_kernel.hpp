#pragma once
// The fast force kernel's stages, shared by the step (simulation.cpp) and by
// fast_forces() (forces.cpp), which the tests hold against the reference loop.
//
// Layout: the pair pass reads one 64-byte line per disk (HotDisk: position, the
// velocities the forces see, radius) and writes one 32-byte PairOut per listed pair; the
// gather walks each disk's pairs in ascending partner id.

#include <cstdint>
#include <vector>

#include "contact_law.hpp"
#include "neighbour_list.hpp"
#include "state.hpp"

namespace shearcell {

struct alignas(64) HotDisk {
  double x, y, vx, vy, spin, radius, pad0, pad1;
};
static_assert(sizeof(HotDisk) == 64);

// What pair p gives: the force on its i (its j receives the exact negation: -1.0 * f is
// -f, and a + (-f) is a - f, bit for bit) and the torques on i and j. 32 bytes, one store
// of half a cache line per pair: the pass is bound by its stores as much as by sqrt.
struct PairOut {
  double fx, fy;
  double torque[2];  // on i, on j
};
static_assert(sizeof(PairOut) == 32);

// Forces of pairs [begin, end); +0.0 when the disks do not touch (adding +0.0 to a sum
// that started at +0.0 is the same as skipping it).
template <bool kClampAttraction>
inline void pair_pass(const ContactLaw& law, const HotDisk* __restrict hot,
                      const std::uint32_t* __restrict pi, const std::uint32_t* __restrict pj,
                      std::size_t begin, std::size_t end, PairOut* __restrict out) {
  for (std::size_t p = begin; p < end; ++p) {
    const HotDisk& a = hot[pi[p]];
    const HotDisk& b = hot[pj[p]];
    PairForce f;
    if (contact_force<kClampAttraction>(law, {a.x, a.y, a.vx, a.vy, a.spin, a.radius},
                                        {b.x, b.y, b.vx, b.vy, b.spin, b.radius}, f))
      out[p] = {f.fx, f.fy, {f.torque_i, f.torque_j}};
    else
      out[p] = {0.0, 0.0, {0.0, 0.0}};
  }
}

// +1 for a pair's i, -1 for its j.
inline constexpr double kSideSign[2] = {1.0, -1.0};

// The same pass four pairs at a time with AVX, bit-identical (pair_pass_avx.cpp).
bool cpu_has_avx();
template <bool kClampAttraction>
void pair_pass_avx(const ContactLaw& law, const HotDisk* hot, const std::uint32_t* pi,
                   const std::uint32_t* pj, std::size_t begin, std::size_t end, PairOut* out);

// The fastest pass this processor runs.
template <bool kClampAttraction>
inline void pair_pass_best(const ContactLaw& law, const HotDisk* hot, const std::uint32_t* pi,
                           const std::uint32_t* pj, std::size_t begin, std::size_t end,
                           PairOut* out) {
  if (cpu_has_avx())
    pair_pass_avx<kClampAttraction>(law, hot, pi, pj, begin, end, out);
  else
    pair_pass<kClampAttraction>(law, hot, pi, pj, begin, end, out);
}

// Sum of disk d's contact forces, in ascending partner id, from +0.0.
inline void gather(const NeighbourList& list, const PairOut* out, std::uint32_t d, double& fx,
                   double& fy, double& torque) {
  const std::uint32_t* entry = list.gather_entry().data();
  fx = 0.0;
  fy = 0.0;
  torque = 0.0;
  for (std::uint32_t k = list.gather_offset()[d]; k < list.gather_offset()[d + 1]; ++k) {
    const PairOut& o = out[entry[k] >> 1];
    const std::uint32_t side = entry[k] & 1u;
    fx += kSideSign[side] * o.fx;
    fy += kSideSign[side] * o.fy;
    torque += o.torque[side];
  }
}

}  // namespace shearcell
