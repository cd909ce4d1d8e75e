#pragma once
// Where the step keeps each disk: its slot in the arrays, apart from its id. At
// neighbour-list rebuilds the simulation renumbers the slots of the free and fixed disks
// in cell order, so that disks that touch sit close in memory however far the flow has
// mixed them. Ids, and with them the order of every sum, never change: the pair list
// orients each pair by id and the gather lists walk partners in ascending id
// (neighbour_list.hpp), so the slots change no bit of the state.

#include <cstdint>
#include <vector>

#include "force_kernel.hpp"
#include "state.hpp"

namespace shearcell {

struct DiskOrder {
  std::vector<std::uint32_t> id;    // slot -> disk id
  std::vector<std::uint32_t> slot;  // disk id -> slot
  void reset(std::size_t n);        // the identity
  bool is_identity() const;
  // Slot k takes what slot from[k] held, for k < from.size(); the slots after stay.
  void renumber(const std::vector<std::uint32_t>& from);
};

// The same renumbering of per-disk arrays (gear5's derivatives are not renumbered: its
// step keeps the identity).
void renumber(DiskState& disks, const std::vector<std::uint32_t>& from);
void renumber(DiskProperties& props, const std::vector<std::uint32_t>& from);
void renumber(HotLines& hot, const std::vector<std::uint32_t>& from);

// The disks by id, from the disks by slot.
void disks_by_id(const DiskState& by_slot, const DiskOrder& order, DiskState& by_id);

}  // namespace shearcell
