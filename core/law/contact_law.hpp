#pragma once
// The pair contact law of SPEC.md §1 for one pair, as the reference loop and the tests
// take it: the law itself is written once, over every lane width, in lanes/law.inl.

#include <algorithm>
#include <cmath>

#include "lanes/law_scalar.hpp"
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

// Force of the linear contact law on disk i from disk j (lanes/law.inl, at width 1);
// false when they do not touch.
template <bool kClampAttraction>
inline bool contact_force(const ContactLaw& law, const DiskKinematics& i, const DiskKinematics& j,
                          PairForce& out) {
  using namespace lanes::scalar;
  const Gap<double> g = gap(i.x, i.y, i.radius, j.x, j.y, j.radius);
  if (!gap_touches(g)) return false;
  const Terms<double> t = contact_terms<kClampAttraction>(
      law_lanes<double>(law), g, i.vx, i.vy, i.spin, i.radius, j.vx, j.vy, j.spin, j.radius);
  out = {t.fx, t.fy, t.torque_i, t.torque_j, t.overlap};
  return true;
}

}  // namespace shearcell
