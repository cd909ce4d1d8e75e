#pragma once
// The contacts of a state, found and evaluated apart from the step: what the walls and the
// bottom receive (wall_reactions.hpp) and how stress is carried across the gap
// (contact_stress.hpp). The model has no tangential spring, so a contact's force is a
// function of the two disks' positions, velocities and spins alone: the engine's own law
// (law/contact_law.hpp, the width-1 form of every kernel width) gives here, from the same
// inputs, the same bits the step applies.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "contact_law.hpp"
#include "model.hpp"
#include "state.hpp"

namespace shearcell {

// Per-disk arrays by id, as a state holds them (stride 1) or as a frame does (positions
// and velocities interleaved x, y: stride 2).
struct DiskView {
  std::size_t n = 0;
  const double *x = nullptr, *y = nullptr, *vx = nullptr, *vy = nullptr;
  std::size_t stride = 1;  // of x, y, vx, vy
  const double* spin = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
  const DiskKind* kind = nullptr;

  static DiskView of(const DiskState& s, const DiskProperties& p);
  static DiskView of_frame(const double* position, const double* velocity, const double* spin,
                           const DiskProperties& p);
  double px(std::size_t k) const { return x[k * stride]; }
  double py(std::size_t k) const { return y[k * stride]; }
  DiskKinematics kinematics(std::size_t k) const {
    return {px(k), py(k), vx[k * stride], vy[k * stride], spin[k], radius[k]};
  }
};

using DiskPair = std::pair<std::uint32_t, std::uint32_t>;

// One touching pair, i < j: the force on i (j takes its negation), the torques about each
// centre, and the contact point c = x_i - (r_i - δ/2) n, at which the force acts (the
// law's torques are (c - x) × f, so a contact's moment about any point is c × f).
struct Contact {
  std::uint32_t i = 0, j = 0;
  PairForce f{};
  double cx = 0.0, cy = 0.0;
};

// The contact point of i and j touching with force f: x_i − (r_i − δ/2) n.
inline void contact_point(const DiskKinematics& i, const DiskKinematics& j, const PairForce& f,
                          double& cx, double& cy) {
  const double dx = i.x - j.x, dy = i.y - j.y;
  const double dist = std::sqrt(dx * dx + dy * dy);
  const double arm_i = i.radius - 0.5 * f.overlap_m;
  cx = i.x - arm_i * dx / dist;
  cy = i.y - arm_i * dy / dist;
}

// The law's force on i from j (contact_law.hpp) with the model's attraction setting.
inline bool law_force(const ContactLaw& law, const DiskKinematics& i, const DiskKinematics& j,
                      PairForce& out) {
  return law.clamp_attraction ? contact_force<true>(law, i, j, out)
                              : contact_force<false>(law, i, j, out);
}

// Every pair that could touch: i < j, at least one of them free, their centres nearer
// than r_i + r_j (a grid of cells of the largest diameter). Ascending (i, j).
std::vector<DiskPair> touching_candidates(const DiskView& disks);

// The touching pairs among `candidates` (any superset of the touching ones, e.g. the
// neighbour list's pairs), evaluated by the law, in ascending (i, j) whatever the
// candidates' order: so every superset gives the same contacts, in the same order.
std::vector<Contact> evaluate_contacts(const ContactLaw& law, const DiskView& disks,
                                       std::vector<DiskPair> candidates);

inline std::vector<Contact> find_contacts(const ContactLaw& law, const DiskView& disks) {
  return evaluate_contacts(law, disks, touching_candidates(disks));
}

}  // namespace shearcell
