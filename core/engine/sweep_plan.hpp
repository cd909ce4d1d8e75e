#pragma once
// The swept step: for a cell whose sum table is far larger than the cache, each thread
// runs the pair pass and the one pass as one sweep over its pairs. It computes them a
// chunk at a time, and after each chunk runs the one pass of the groups (sum_table.hpp)
// whose last pair was in it. Since the pairs are in the order of their first free slot
// (neighbour_list.hpp), a group's terms are then written within a few chunks, and read
// soon after: the plan gives each group rows in a small ring that its thread reuses (the
// one pass clears them, +0.0, once it has added them up), so that the table stays in the
// cache instead of crossing memory three times a step (the pair pass's fetch and write
// back, the one pass's read).
//
// Every sum is the same, term for term in the same order: only where the terms are
// written changes, and when each group's one pass runs, always after its last pair and
// before any later pair could read its new positions (no later pair touches it).
// - A group that another thread's pairs touch (next to the cut between two threads'
//   disks), or one without pairs, has rows of its own, and its one pass runs after the
//   threads meet. So does no other thread ever read a disk this thread has moved on.
// - A group whose pairs span more than kSpan chunks has rows of its own too.
// - A wall disk's terms go to rows of its thread's that no one reads: the step does not
//   integrate wall disks, and no free disk shares their groups but the last one's, whose
//   wall lanes its one pass passes over.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "neighbour_list.hpp"
#include "sum_table.hpp"

namespace shearcell {

class SweepPlan {
 public:
  static constexpr std::size_t kChunk = 1024;  // pairs
  static constexpr std::uint32_t kSpan = 4;    // chunks a group may hold its ring rows

  struct Run {  // slots [begin, end): whole groups, clipped to the free disks
    std::uint32_t begin, end;
  };

  bool active() const { return active_; }
  // The threads' free disks it was made for (plan's `cut`).
  const std::vector<std::size_t>& slot_cut() const { return slot_cut_; }

  // Lays the table out for threads whose free disks are slots [cut[t], cut[t + 1]) (cut[0]
  // = 0, each a multiple of 2 kSumLanes, the last the end of the free disks) and moves the
  // list's terms there. False, and the layout left as it was, when the rings would not fit
  // in kMaxRingRows. `chunk`: pairs, a multiple of kPairBlock (sort_blocks then keeps each
  // pair in its chunk). `several`: one thread's sweep will take several steps (pairs_steps).
  bool plan(NeighbourList& list, const std::vector<std::size_t>& cut, std::size_t chunk = kChunk,
            bool several = false);
  // Moves the list's terms back to where the list put them (when active).
  void unplan(NeighbourList& list);
  // The list was rebuilt: its terms are where it put them.
  void forget() { active_ = false; }

  std::size_t table_size() const { return rows_total_ * kSumRow; }  // doubles
  SumRows rows() const { return {layout_.first.data(), end_.data(), true}; }

  // Thread t's pairs [pair_begin(t), pair_end(t)), in chunks c = first_chunk(t) ..
  // last_chunk(t) - 1 (pairs [c chunk(), (c + 1) chunk()) of its range), each followed by
  // runs(t, c); then, after the threads meet, runs_after(t).
  std::size_t chunk() const { return chunk_; }
  std::size_t pair_begin(std::size_t t) const { return layout_.pair_cut[t]; }
  std::size_t pair_end(std::size_t t) const { return layout_.pair_cut[t + 1]; }
  std::size_t first_chunk(std::size_t t) const { return pair_begin(t) / chunk_; }
  std::size_t last_chunk(std::size_t t) const { return (pair_end(t) + chunk_ - 1) / chunk_; }
  const Run* runs(std::size_t t, std::size_t c) const {
    return runs_.data() + run_at_[t][c - first_chunk(t)];
  }
  const Run* runs_end(std::size_t t, std::size_t c) const {
    return runs_.data() + run_at_[t][c - first_chunk(t) + 1];
  }
  const std::vector<Run>& runs_after(std::size_t t) const { return after_[t]; }

  // Several steps in one sweep (simulation_paired.cpp), when planned for them (one thread):
  // a step's chunk c may run once the step before has run chunk ready(c) (every disk its
  // pairs read has then been moved by it: the groups after the chunk of their last pair,
  // the wall disks' hot lines, walls_after(c), after the chunk of theirs); nondecreasing.
  bool pairs_steps() const { return several_; }
  std::size_t ready(std::size_t c) const { return ready_[c - first_chunk(0)]; }
  const std::uint32_t* walls_after(std::size_t c) const {
    return walls_.data() + wall_at_[c - first_chunk(0)];
  }
  const std::uint32_t* walls_after_end(std::size_t c) const {
    return walls_.data() + wall_at_[c - first_chunk(0) + 1];
  }

  // How many groups have ring rows, rows of their own, and how many rows the rings hold.
  struct Counts {
    std::size_t ring_groups, own_groups, ring_rows;
  };
  Counts counts() const { return counts_; }

 private:
  static constexpr std::size_t kMaxRingRows = std::size_t{1} << 14;  // 1.5 MB a thread
  // Where each group's rows start (first, a group's rows are consecutive) and, for the wall
  // disks' groups (from free_groups), each thread's rows no one reads; the threads' pairs.
  struct Layout {
    std::vector<std::uint32_t> first;
    std::vector<std::uint32_t> dump;  // per thread; empty: the wall groups have their own rows
    std::vector<std::size_t> pair_cut;
    std::size_t free_groups = 0;
  };
  // Each free group's thread, the first and the last chunk of its pairs, and where its rows
  // go: a ring of its thread's, rows of its own, or after the threads meet (another
  // thread's pairs touch it, or none do).
  enum Kind : std::uint8_t { ring, own, after };
  struct Spans {
    std::vector<std::uint32_t> owner, first_chunk, last_chunk;
    std::vector<std::uint8_t> kind;
  };
  // Each thread's groups in runs of consecutive ones: after each chunk, and after the meet.
  struct Runs {
    std::vector<std::vector<std::uint32_t>> at;  // per thread, per chunk: into all
    std::vector<Run> all;
    std::vector<std::vector<Run>> after;
  };
  static std::vector<std::size_t> pair_cuts(const NeighbourList& list,
                                            const std::vector<std::size_t>& cut);
  static Spans group_spans(const NeighbourList& list, const std::vector<std::size_t>& cut,
                           const std::vector<std::size_t>& pair_cut, std::size_t chunk);
  // The rows: the groups with their own, each thread's ring, each thread's rows for the
  // wall disks' terms. False when a ring would not fit in kMaxRingRows.
  static bool lay_rows(const NeighbourList& list, const Spans& spans, std::size_t threads,
                       Layout& to, std::vector<std::uint32_t>& end, std::size_t& rows_total,
                       Counts& counts);
  static Runs group_runs(const Spans& spans, const Layout& to, const std::vector<std::size_t>& cut,
                         std::size_t chunk);
  static void move_terms(NeighbourList& list, const Layout& from, const Layout& to);
  Layout packed_layout(const NeighbourList& list) const;

  bool active_ = false;
  std::size_t chunk_ = kChunk;
  Layout layout_;                   // when active
  std::vector<std::uint32_t> end_;  // each group's rows end (layout_.first: where they start)
  std::vector<std::size_t> slot_cut_;
  std::size_t rows_total_ = 0;
  std::vector<std::vector<std::uint32_t>> run_at_;  // per thread, per chunk: into runs_
  std::vector<Run> runs_;
  std::vector<std::vector<Run>> after_;
  bool several_ = false;
  std::vector<std::size_t> ready_;      // per chunk of thread 0, when several_
  std::vector<std::uint32_t> walls_;    // wall slots by the chunk of their last pair
  std::vector<std::uint32_t> wall_at_;  // per chunk: into walls_
  void plan_pairs(const NeighbourList& list, std::size_t free_end,
                  const std::vector<std::uint32_t>& lc, std::size_t chunk);
  Counts counts_{};
};

}  // namespace shearcell
