#pragma once
// Cell list plus Verlet pair list with a skin. The list holds every pair whose surfaces
// are closer than the pair's skin when it is built; it is rebuilt only when some disk has
// moved more than half its own skin since, so every touching pair is always in it: two
// free disks' skin is s, and a free disk's pair with a wall (or fixed) disk, whose skin is
// S, has the mean (s + S) / 2, which their two moves of at most s/2 and S/2 cannot close.
// A wall disk moves rigidly with its wall, and the wheel's disks outrun the grains; a
// wider S lets the wheel turn further between rebuilds (neighbours.wall_skin). Because forces
// are then gathered by partner id (forces.hpp), results do not depend on when the list
// was rebuilt: the list is derived data, not state.
//
// Disks are named by their slot in the arrays it is given. The simulation stores them in
// an order of its own (disk_order.hpp); `id` (slot -> disk id, nullptr: the identity)
// says which disk each slot holds, so that every pair is oriented with the lower id as
// its i and every gather list walks partners in ascending id, whatever the slots.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "state.hpp"

namespace shearcell {

// Where the pair pass finds its disks' radii, which the hot lines do not carry: when the
// slots take at most kClasses distinct radii, pair p's i has radius
// table[pair_class[p] & 15] and its j table[pair_class[p] >> 4] (the same doubles as the
// slots'); otherwise pair_class is null and the radii are read by slot.
struct PairRadii {
  static constexpr std::size_t kClasses = 16;
  const double* slot;
  const std::uint8_t* pair_class;
  const double* table;
  double of_i(std::size_t p, std::uint32_t i) const {
    return pair_class != nullptr ? table[pair_class[p] & 15u] : slot[i];
  }
  double of_j(std::size_t p, std::uint32_t j) const {
    return pair_class != nullptr ? table[pair_class[p] >> 4] : slot[j];
  }
};

class NeighbourList {
 public:
  // wall_skin_m: the skin of the disks that are not free (0: skin_m).
  explicit NeighbourList(double skin_m = 0.0, double wall_skin_m = 0.0)
      : skin_m_(skin_m), wall_skin_m_(wall_skin_m > 0.0 ? wall_skin_m : skin_m) {}

  // Rebuild from scratch.
  void build(const DiskProperties& props, const DiskState& disks,
             const std::uint32_t* id = nullptr) {
    begin_build(props, disks, 1, id);
    scan(props, disks, 0, 1);
    finish_build();
  }
  // The same in three stages, so that the threads of a parallel region can share the
  // scan: begin (one thread), scan part k of `parts` (each thread its own part: a
  // contiguous range of disks), finish (one thread). The result does not depend on
  // `parts`: the parts are joined in slot order. `id` must outlive finish_build().
  void begin_build(const DiskProperties& props, const DiskState& disks, std::size_t parts,
                   const std::uint32_t* id = nullptr);
  void scan(const DiskProperties& props, const DiskState& disks, std::size_t part,
            std::size_t parts);
  void finish_build();
  // The slots below `prefix` in cell order (rows of cells, ascending slot within a cell):
  // an order in which neighbours sit close in memory.
  std::vector<std::uint32_t> cell_order(const DiskProperties& props, const DiskState& disks,
                                        std::size_t prefix);
  // True when some disk has moved more than half its skin since the last build.
  bool needs_rebuild(const DiskProperties& props, const DiskState& disks) const;
  void update(const DiskProperties& props, const DiskState& disks) {
    if (pair_i_.empty() && anchor_x_.empty()) return build(props, disks);
    if (needs_rebuild(props, disks)) build(props, disks);
  }

  // True when free disk d, now at (x, y), is more than half the skin from where it was at
  // the last build.
  bool moved_far(std::size_t d, double x, double y) const { return moved2(d, x, y) > limit2(); }
  // The same for a wall (or fixed) disk d, by half the walls' skin.
  bool wall_moved_far(std::size_t d, double x, double y) const {
    return moved2(d, x, y) > wall_limit2();
  }

  // The largest squared distance of disks [begin, end), now at x, y, from where they were
  // at the last build (a NaN passed over, as moved_far passes it over): moved_far holds for
  // one of them exactly when this exceeds limit2().
  double farthest2(const double* x, const double* y, std::size_t begin, std::size_t end) const {
    double far2 = 0.0;
    for (std::size_t d = begin; d < end; ++d) {
      const double dx = x[d] - anchor_x_[d], dy = y[d] - anchor_y_[d];
      far2 = std::max(far2, dx * dx + dy * dy);
    }
    return far2;
  }
  double limit2() const { return 0.25 * skin_m_ * skin_m_; }
  double wall_limit2() const { return 0.25 * wall_skin_m_ * wall_skin_m_; }
  double skin_m() const { return skin_m_; }
  double wall_skin_m() const { return wall_skin_m_; }
  std::uint64_t rebuilds() const { return rebuilds_; }
  std::size_t pair_count() const { return pair_i_.size(); }
  // How many of the pairs touched when the list was built.
  std::size_t touching_at_build() const { return touching_at_build_; }

  // Pairs of slots (i, j), id(i) < id(j): by their first free slot (the lower of their
  // free disks' slots; the scan's order within one) in blocks of kPairBlock, within a block
  // those that touched at the build (or, since, at the last sort_blocks) first. Nothing may depend
  // on this order (the sum table fixes every sum's order); what must not, picks by ids.
  static constexpr std::size_t kPairBlock = 64;
  const std::vector<std::uint32_t>& pair_i() const { return pair_i_; }
  const std::vector<std::uint32_t>& pair_j() const { return pair_j_; }
  // The pairs' radii (PairRadii), as the last build found them.
  PairRadii radii() const {
    return {radius_.data(), radius_table_.empty() ? nullptr : pair_class_.data(),
            radius_table_.data()};
  }
  // The first pair, in the build's order, whose first free slot is `slot` or later: pairs
  // [pairs_from(a), pairs_from(b)) are those of the free disks in slots [a, b), give or
  // take the pairs that sort_blocks moved within a block.
  std::size_t pairs_from(std::size_t slot) const { return slot == 0 ? 0 : key_start_[slot - 1]; }

  // The contact sums' table (force_kernel.hpp): the disks in groups of kSumLanes
  // consecutive slots, group g owning rows sum_rows[g] .. sum_rows[g + 1]; row k of a
  // group holds the k-th term, in ascending partner id, of each of its disks' sums. Pair p
  // writes its term for its i at sum_at[2p] and for its j at sum_at[2p + 1].
  const std::vector<std::uint32_t>& sum_at() const { return sum_at_; }
  // The same places, to move: a sweep (sweep_plan.hpp) lays the table out its own way.
  // Where a term is written changes no sum, as long as its readers look there.
  std::uint32_t* sum_places() { return sum_at_.data(); }
  const std::vector<std::uint32_t>& sum_rows() const { return sum_rows_; }
  std::size_t sum_table_size() const;
  std::size_t sum_groups() const { return sum_rows_.empty() ? 0 : sum_rows_.size() - 1; }

  // Within each whole block of kPairBlock pairs in [begin, end), the pairs whose flag in
  // `live` (one per pair, 0 or 1) is set first, each part in its order; their table places
  // and flags move with them. That is the order a build gives them when those are the
  // pairs that touch: the pair pass, which computes eight pairs at a time and skips eight
  // that are all apart, then skips as many as after a build. Only the pairs' order changes;
  // disjoint ranges may be sorted at once.
  void sort_blocks(std::uint8_t* live, std::size_t begin, std::size_t end);

  // Where pairs move to, and their fields on the way (kept to avoid reallocation).
  struct PairMoves {
    std::vector<std::uint32_t> from, i, j, at;
    std::vector<std::uint8_t> cls, live;
  };
  // Pairs [begin, end) reordered so that those whose flag in `first` (one per pair of the
  // range, 0 or 1) is set come first, each part in its order; their table places, radius
  // classes and flags in `live` (one per pair) move with them. Returns where the second
  // part begins. Only the pairs' order changes (nothing may depend on it).
  std::size_t partition_pairs(std::uint8_t* live, std::size_t begin, std::size_t end,
                              const std::vector<std::uint8_t>& first, PairMoves& moves);

 private:
  // Pairs [begin, begin + n) become the pairs from[0 .. n) (a permutation of them), by way
  // of the scratch arrays (n entries each; at: 2n).
  struct PairScratch {
    std::uint32_t *i, *j, *at;
    std::uint8_t *cls, *live;
  };
  void move_pairs(std::uint8_t* live, std::size_t begin, const std::uint32_t* from, std::size_t n,
                  const PairScratch& scratch);
  void sort_into_cells(const DiskProperties& props, const DiskState& disks);
  // finish_build's stages, in order.
  void join_parts();
  void order_blocks();
  void build_gather();
  static void sort_by_key(std::uint32_t* entry, std::uint32_t* key, std::size_t count);
  void lay_sum_table();

  double moved2(std::size_t d, double x, double y) const {
    const double dx = x - anchor_x_[d], dy = y - anchor_y_[d];
    return dx * dx + dy * dy;
  }
  // The skin of a pair with a wall (or fixed) disk: the mean of the two.
  double mixed_skin_m() const { return 0.5 * (skin_m_ + wall_skin_m_); }

  double skin_m_, wall_skin_m_;
  std::uint64_t rebuilds_ = 0;
  std::size_t touching_at_build_ = 0;
  const std::uint32_t* id_ = nullptr;  // of the build in progress
  DiskDoubles anchor_x_, anchor_y_;
  std::vector<std::uint32_t> pair_i_, pair_j_;
  DiskDoubles radius_;                      // by slot, as built, when not by class
  std::vector<double> radius_table_;        // the distinct radii (then zeros), or empty: too many
  std::vector<std::uint8_t> radius_class_;  // by slot: into radius_table_
  std::vector<std::uint8_t> pair_class_;    // per pair: i's class | j's class << 4
  std::vector<std::uint32_t> sum_at_, sum_rows_;
  // Cell-list scratch, kept to avoid reallocation.
  std::vector<std::uint32_t> cell_start_, cell_disks_, cell_of_;
  std::vector<std::uint32_t> place_;  // where each disk is in cell_disks_
  std::size_t nx_ = 0, ny_ = 0;
  // The pairs one part of the scan found, and whether they touch, and their first free slot.
  // Each part's own cache lines: its thread grows these vectors at every pair found, and
  // two parts' vectors side by side made the two threads' scan slower than one thread's
  // (tools/bench/README.md).
  struct alignas(64) ScanPart {
    std::vector<std::uint32_t> i, j, key;
    std::vector<std::uint8_t> touch;
  };
  std::vector<ScanPart> parts_;
  std::vector<std::uint32_t> joined_i_, joined_j_, slot_;    // finish_build's scratch
  std::vector<std::uint32_t> gather_offset_, gather_entry_, gather_key_;
  std::vector<std::uint8_t> joined_touch_;
  std::vector<std::uint32_t> key_start_;
};

}  // namespace shearcell
