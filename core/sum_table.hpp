#pragma once
// The layout of the contact sums' table. The pair pass writes each pair's terms into it,
// and the gather adds each disk's terms up from it, in a fixed order, with no indirection:
// the disks are in groups of kSumLanes consecutive slots, a row holds one term of each
// disk of a group, as kSumLanes values of fx, then of fy, then of the torque; row k of a
// group holds its disks' k-th terms in ascending partner id, and +0.0 in the lane of a
// disk with fewer terms (adding +0.0 to a sum that started at +0.0 changes no bit: such a
// sum is never -0.0).

#include <cstddef>

namespace shearcell {

inline constexpr std::size_t kSumLanes = 4;
inline constexpr std::size_t kSumRow = 3 * kSumLanes;  // doubles per row
inline constexpr std::size_t kSumFy = kSumLanes, kSumTorque = 2 * kSumLanes;  // offsets in a row

}  // namespace shearcell
