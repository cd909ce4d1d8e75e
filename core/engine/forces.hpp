#pragma once
// Contact and bottom forces on every free disk.
//
// Summation order (SPEC.md §3.4): each disk starts from +0.0 and adds its contacts in
// ascending partner id, each pair's force computed once with the lower id as "i" (the
// higher-id partner adds the exact negation), then its bottom friction. Whatever the
// thread count or neighbour-list history, the bits are the same, and the reference loop
// below, which knows nothing of neighbour lists, reproduces them exactly.

#include <cstdint>
#include <utility>
#include <vector>

#include "cpu_features.hpp"
#include "model.hpp"
#include "neighbour_list.hpp"
#include "state.hpp"

namespace shearcell {

struct ForceStats {
  std::uint64_t contacts = 0;  // touching pairs
  double max_overlap_m = 0.0;
};

// The fast kernel's pair pass and gather on `disks` (positions and the velocities the
// forces see), writing fx, fy, torque, with the kernel set `kernels` (the widest this
// processor runs unless said). Forces of non-free disks are set to 0.
void fast_forces(const Model& model, const DiskProperties& props, const NeighbourList& list,
                 DiskState& disks, Kernels kernels = widest_kernels());

// Plain O(N^2) loop over all pairs: the test oracle for the fast kernel.
void reference_forces(const Model& model, const DiskProperties& props, DiskState& disks);

// Disk d's last force term, bottom friction at its velocity in `disks`, added to its
// contact sums, and the totals stored: the tail every force loop shares.
void finish_disk_forces(const Model& model, const DiskProperties& props, std::size_t d, double fx,
                        double fy, double torque, DiskState& disks);

// Contacts and largest overlap in the current state (diagnostics; not on the step path).
// `pairs`: ids (Simulation::listed_pairs()).
ForceStats contact_stats(const DiskProperties& props, const DiskState& disks,
                         const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs);

}  // namespace shearcell
