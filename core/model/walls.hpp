#pragma once
// Rough walls: disks glued to the wheel (rotating about the origin) and to the ring
// (moving radially while it is compressed). Their motion is prescribed (SPEC.md §1).

#include <cstdint>
#include <vector>

#include "state.hpp"

namespace shearcell {

struct WallGeometry {
  double wheel_radius_m = 0.0;
  std::vector<std::uint32_t> wheel_ids;
  std::vector<double> wheel_ux, wheel_uy;  // unit vectors at wheel angle 0
  std::vector<std::uint32_t> ring_ids;
  std::vector<double> ring_ux, ring_uy;
  bool empty() const { return wheel_ids.empty() && ring_ids.empty(); }
};

// Advance the prescribed wall motion by one step, to step `next_step`.
void advance_walls(WallState& walls, std::uint64_t next_step, double dt_s);

// Put the wall disks where the wall state says, with the wall's velocity and spin: the
// wheel's, the ring's, both.
void place_wheel_disks(const WallGeometry& geometry, const WallState& walls, DiskState& disks);
void place_ring_disks(const WallGeometry& geometry, const WallState& walls, DiskState& disks);
inline void place_wall_disks(const WallGeometry& geometry, const WallState& walls,
                             DiskState& disks) {
  place_wheel_disks(geometry, walls, disks);
  place_ring_disks(geometry, walls, disks);
}

// Start a linear radial move of the ring to `to_m` over `steps` steps from `step`.
void start_ring_ramp(WallState& walls, double to_m, std::uint64_t step, std::uint64_t steps,
                     double dt_s);

}  // namespace shearcell
