#pragma once
// Stress across the gap of a Couette cell, per radial bin, in polar components
// (README "Mechanics", core/README.md "Stress"). Compression positive: σ = (1/A) Σ f ⊗ b,
// b = x_i − x_j the branch from j to i and f the force on i, plus the kinetic part
// (1/A) Σ m v' ⊗ v' with v' the velocity about the bin's mean rotation, v' = v − ω̄ ẑ × x
// (a rigid rotation has none).
//
// Contact part: the coarse-grained line integral (Goldhirsch; Weinhart et al.'s MercuryCG)
// with a top-hat function in r: each contact's branch segment, wall contacts included
// (from the wall disk's centre), is shared among the bins by the length of it inside
// each, its components taken in the polar basis at the middle of that length. It is the
// form whose divergence balances the contact forces exactly, so that the walls' reactions
// and the stress at the walls agree, where a particle-weighted ring average (Lätzel et al.)
// does so only on average.
//
// Torque across a circle r: T(r) = Σ c × f over the contacts with one disk's centre inside r
// and the other's outside (f on the outer one, c the contact point), plus the angular
// momentum the disks carry across it, 2π r² ⟨m v'_r v'_θ⟩ over a window one bin wide about
// the circle: the torque the inside exerts on the outside. The grains with centres inside r
// obey dL/dt = wheel + bottom_inside(r) − T(r), the contact part exactly, so a steady cell
// has T(r) = wheel + bottom_inside(r): flat without bottom friction. The circles are the
// edges between bins (a circle inside a bin's first layer, which no centre reaches, would
// get a kinetic part smeared from the layer beyond it).

#include <cstddef>
#include <vector>

#include "contacts.hpp"

namespace shearcell {

// Bins [r0 + k Δ, r0 + (k+1) Δ), k < count, the last one ending at end_m instead when that
// is set (> 0): analyze's bins from the wheel to the ring, whose last may be narrower.
struct RadialBins {
  double r0_m = 0.0, width_m = 0.0;
  std::size_t count = 0;
  double end_m = 0.0;
  double edge(std::size_t k) const {
    return k == count && end_m > 0.0 ? end_m : r0_m + static_cast<double>(k) * width_m;
  }
  double centre(std::size_t k) const { return 0.5 * (edge(k) + edge(k + 1)); }
  double area(std::size_t k) const;
  // The bin of radius r, or count when outside.
  std::size_t of(double r) const;
};

// One frame's stress, per bin (N/m: 2D stress), and what it is made of.
struct FrameStress {
  std::vector<double> rr, tt, rt, tr;  // contact part; rt: force θ on normal r (σ_θr)
  std::vector<double> kin_rr, kin_tt, kin_rt;  // kinetic part
  std::vector<double> torque;         // T at bin k's outer edge (N·m); NaN for the last bin
  std::vector<double> bottom_inside;  // the bottom's torque on the free disks inside it
  std::vector<double> contacts, free_disks;    // per bin: contacts of its free disks, and they
};

// `mean_omega`: each bin's mean angular velocity ω̄ = ⟨v_θ/r⟩ (rad/s) over the window.
FrameStress frame_stress(const RadialBins& bins, const std::vector<Contact>& contacts,
                         const DiskView& disks, const BottomFriction& bottom,
                         const std::vector<double>& mean_omega);

}  // namespace shearcell
