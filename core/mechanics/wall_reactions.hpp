#pragma once
// What the grains and the walls exert on each other, and what the bottom exerts on the
// grains: the Couette cell as a rheometer (SPEC.md §1's walls; README "Mechanics").
// Torques are about the cell's axis (the origin), counter-clockwise positive; each is what
// the wall (or the bottom) exerts ON THE GRAINS, so that the free disks' total angular
// momentum L obeys dL/dt = wheel + ring + bottom (the grains' mutual contacts conserve it
// exactly: contact_law.hpp). A wheel turned counter-clockwise drives: wheel > 0.

#include <cstdint>
#include <vector>

#include "contacts.hpp"

namespace shearcell {

struct WallReactions {
  double wheel_torque_Nm = 0.0;   // the wheel's on the grains (its motor's, when steady)
  double ring_torque_Nm = 0.0;    // the ring's on the grains
  double bottom_torque_Nm = 0.0;  // the bottom friction's on the free disks
  // The force each wall exerts on the grains.
  double wheel_fx_N = 0.0, wheel_fy_N = 0.0, ring_fx_N = 0.0, ring_fy_N = 0.0;
  // 2D pressure: the normal force per unit length with which the grains press on each
  // wall, positive in compression: the radial component at each wall disk, summed, over
  // 2π × the radius of the wall disks' centres.
  double wheel_pressure_N_m = 0.0, ring_pressure_N_m = 0.0;
  std::uint32_t grain_contacts = 0, wheel_contacts = 0, ring_contacts = 0;
};

// From the contacts of a state (contacts.hpp), in their order (ascending (i, j)): the same
// bits for any superset of candidates and any thread count. Free disks' bottom friction at
// their velocity in `disks`, in ascending id. `ring_radius_m`: the ring disks' centres' radius
// now (it moves while the ring is compressed); the wheel's are at `wheel_radius_m`.
WallReactions wall_reactions(const std::vector<Contact>& contacts, const DiskView& disks,
                             const BottomFriction& bottom, double wheel_radius_m,
                             double ring_radius_m);

// The bottom friction's force on free disk k at its velocity in `disks` (0 when off).
void bottom_force_on(const BottomFriction& bottom, const DiskView& disks, std::size_t k,
                     double& fx, double& fy);

// The free disks' total angular momentum about the axis: Σ m (x v_y - y v_x) + I ω, with
// I = m d²/8 as the engine's (its sum in ascending id, in long double: a test compares
// its change over one step with a torque, so its rounding must be far below the change).
long double angular_momentum(const DiskView& disks);

}  // namespace shearcell
