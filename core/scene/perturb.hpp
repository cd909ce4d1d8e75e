#pragma once
// Displace every free disk by the same small distance in a random direction (for
// measuring how fast two trajectories part). Directions come from a seeded SplitMix64 by
// rejection sampling in the unit disk, so only +, -, *, / and sqrt are used: the same
// bits on every machine (no libm).

#include <cstdint>

#include "state.hpp"

namespace shearcell {

void perturb_free_disks(DiskState& disks, const DiskProperties& props, double distance_m,
                        std::uint64_t seed);

}  // namespace shearcell
