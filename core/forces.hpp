#pragma once
// Contact and bottom forces on every free disk.
//
// Summation order (SPEC.md §3.4): each disk starts from +0.0 and adds its contacts in
// ascending partner id, each pair's force computed once with the lower id as "i" (the
// higher-id partner adds the exact negation), then its bottom friction. Whatever the
// thread count or neighbour-list history, the bits are the same, and the reference loop
// below, which knows nothing of neighbour lists, reproduces them exactly.

#include <cstdint>
#include <vector>

#include "model.hpp"
#include "neighbour_list.hpp"
#include "state.hpp"

namespace shearcell {

struct ForceScratch {
  std::vector<double> fx, fy, torque_i, torque_j;  // one entry per listed pair
};

struct ForceStats {
  std::uint64_t contacts = 0;  // touching pairs this evaluation
  double max_overlap_m = 0.0;
};

using ForceKernel = void (*)(const Model&, const DiskProperties&, const std::vector<std::uint32_t>&,
                             const NeighbourList&, DiskState&, ForceScratch&);

// The kernel for this model, assembled once: terms that are off are not in its loop.
ForceKernel select_force_kernel(const Model& model);

// Plain O(N^2) loop over all pairs: the test oracle for the fast kernel.
void reference_forces(const Model& model, const DiskProperties& props, DiskState& disks);

// Contacts and largest overlap in the current state (diagnostics; not on the step path).
ForceStats contact_stats(const DiskProperties& props, const DiskState& disks,
                         const NeighbourList& list);

}  // namespace shearcell
