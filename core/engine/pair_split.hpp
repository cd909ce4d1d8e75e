#pragma once
// Which listed pairs each thread of the fast step computes in the unswept schedules: those
// of its free disks (the list's range from its first slot), with the pairs that touch
// another thread's lines first. Such a pair reads the hot line of a disk another thread
// drifts, or of a wall disk another thread moves, or writes its term into another thread's
// rows of the sum table. Each thread arrives at a barrier once it has computed those, and
// waits for the others' arrival only before its gather and drift; the rest of its pairs
// touch only its own lines (simulation_fast.cpp), the first half of which it computes
// before the threads meet (ahead_end). Each thread's time is then balanced on its whole
// step, and the threads wait for each other once a step, where they meet.
//
// Which thread computes a pair, and in what order, never changes a bit: the sum table fixes
// every sum's order.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "neighbour_list.hpp"

namespace shearcell {

class PairSplit {
 public:
  // Thread t's pairs for the free slots [cut[t], cut[t + 1]) of each thread t (cut's last
  // entry ends the free slots; the wall disks, after them, are the last thread's), its
  // pairs that touch other threads' lines first. Nothing moves when the cuts are those of
  // the last split since the list was built. live: the table's flags, one per pair.
  void split(NeighbourList& list, std::uint8_t* live, const std::vector<std::size_t>& cut);

  std::size_t begin(std::size_t t) const { return begin_[t]; }
  // The end of thread t's pairs that touch another thread's lines.
  std::size_t shared_end(std::size_t t) const { return shared_end_[t]; }
  std::size_t end(std::size_t t) const { return begin_[t + 1]; }
  // The end of the first half or so of thread t's other pairs, which it computes ahead,
  // before the threads meet (simulation_fast.cpp); on a block of the list
  // (NeighbourList::kPairBlock), where the pair pass's eight pairs at a time stay aligned.
  std::size_t ahead_end(std::size_t t) const {
    const std::size_t half = shared_end_[t] + (end(t) - shared_end_[t]) / 2;
    return std::max(shared_end_[t], half / NeighbourList::kPairBlock * NeighbourList::kPairBlock);
  }

 private:
  std::vector<std::size_t> cut_;                 // the slot cuts of the last split
  std::uint64_t built_ = 0;                      // ... and the list's rebuilds() then
  std::vector<std::size_t> begin_, shared_end_;  // per thread (begin_: and the end)
  std::vector<std::uint8_t> first_;  // a thread's pairs: whether they touch others' lines
  NeighbourList::PairMoves moves_;
};

}  // namespace shearcell
