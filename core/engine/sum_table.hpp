#pragma once
// The layout of the contact sums' table. The pair pass writes each pair's terms into it,
// and the gather adds each disk's terms up from it, in a fixed order, with no indirection:
// the disks are in groups of kSumLanes consecutive slots, a row holds one term of each
// disk of a group, lane after lane, each lane's (fx, fy, torque) side by side; row k of a
// group holds its disks' k-th terms in ascending partner id, and +0.0 in the lane of a
// disk with fewer terms (adding +0.0 to a sum that started at +0.0 changes no bit: such a
// sum is never -0.0).

//
// A pair apart writes +0.0 terms; the table remembers per pair whether its terms may be
// nonzero (it touched when it was last computed), so that a pair that stays apart writes
// nothing: what the table holds is always what writing every pair would leave in it.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace shearcell {

inline constexpr std::size_t kSumLanes = 4;
inline constexpr std::size_t kSumTerm = 3;                    // doubles per term: fx, fy, torque
inline constexpr std::size_t kSumRow = kSumTerm * kSumLanes;  // doubles per row
inline constexpr std::size_t kSumFy = 1, kSumTorque = 2;      // offsets in a term

// Four pairs' live flags (one byte each) from their touch mask: byte q is bit q of the
// index. The vector pair passes store four flags at once from it.
inline constexpr std::uint32_t kLiveBytes[16] = {
    0x00000000, 0x00000001, 0x00000100, 0x00000101, 0x00010000, 0x00010001, 0x00010100, 0x00010101,
    0x01000000, 0x01000001, 0x01000100, 0x01000101, 0x01010000, 0x01010001, 0x01010100, 0x01010101};

// What the pair pass writes: the table; per pair whether its terms are live (nonzero
// possible); and the count of live terms per group, in this writer's set of counts. A
// group's true count is the sum over the sets (a pair may turn live in one thread's pass
// and apart in another's, after the threads' shares moved), so one set's count may be
// negative; the sum is never. count: null when the terms are not counted. deepest: when
// not null, raised to the largest overlap of the pairs that touch (the step's bound on how
// far the disks can drift, step_bound.hpp; never a bit of the state).
struct SumTerms {
  double* value;
  std::uint8_t* live;
  std::int32_t* count;
  double* deepest = nullptr;
};

// Pair p's live flag from `was` to `now` (0 or 1): the counts of its disks' groups follow.
inline void count_live(SumTerms out, std::uint32_t i, std::uint32_t j, int was, int now) {
  const int delta = now - was;
  out.count[i / kSumLanes] += delta;
  out.count[j / kSumLanes] += delta;
}

// Which groups hold live terms: the sum of a group's counts over the sets. A group with
// none sums to +0.0 in every lane without reading its rows (each row holds +0.0 or -0.0
// there, and +0.0 + -0.0 is +0.0). count: null when the table's terms are not counted.
struct GroupCounts {
  const std::int32_t* count;
  std::size_t groups, stride, sets;
  bool live(std::size_t g) const {
    std::int32_t sum = 0;
    for (std::size_t k = 0; k < sets; ++k) sum += count[k * stride + g];
    return sum != 0;
  }
};

// Where a reader of the table finds each group's rows: group g's are rows first[g] ..
// end[g] - 1. The list's layout puts them one after another (packed: first is the list's
// sum_rows, end the same array one on); a sweep (sweep_plan.hpp) puts them where it reuses
// rows, and has the reader clear them (+0.0) once it has added them up.
struct SumRows {
  const std::uint32_t* first;
  const std::uint32_t* end;
  bool clear;
  static SumRows packed(const std::uint32_t* rows) { return {rows, rows + 1, false}; }
};

class SumTable {
 public:
  // All +0.0, no pair live: for a new list of `pairs` pairs and `values` table entries,
  // its terms counted for each of `groups` groups (none: not counted).
  // Storage grows with room to spare: a rebuild's table is often a few rows larger than
  // the last one's, and each new allocation of a large cell's table (megabytes) costs
  // page faults, where reusing it costs only the zeroing.
  void reset(std::size_t values, std::size_t pairs, std::size_t groups) {
    const std::size_t lines = values / kLineDoubles + 1;  // never empty
    if (lines > value_.capacity()) value_.reserve(lines + lines / 8);
    value_.assign(lines, Line{});
    if (pairs > live_.capacity()) live_.reserve(pairs + pairs / 8);
    live_.assign(pairs, 0);
    groups_ = groups;
    stride_ = (groups + 15) / 16 * 16;  // each set on cache lines of its own
    count_.assign(stride_ * sets_, 0);
  }
  // At least `sets` sets of counts, one per thread of the step's pair pass (more sets do
  // not change a sum).
  void use_sets(std::size_t sets) {
    if (sets <= sets_) return;
    sets_ = sets;
    count_.resize(stride_ * sets_, 0);
  }
  // What pair-pass thread `set` writes.
  SumTerms terms(std::size_t set = 0) {
    return {value_.front().v, live_.data(), counted() ? count_.data() + set * stride_ : nullptr,
            nullptr};
  }
  const double* values() const { return value_.front().v; }
  double* values() { return value_.front().v; }
  GroupCounts counts() const {
    return {counted() ? count_.data() : nullptr, groups_, stride_, sets_};
  }

 private:
  // The table starts on a cache line, so that no row's loads of four doubles straddle two
  // lines (a row is 96 bytes: it starts at 0 or 32 bytes into a line).
  static constexpr std::size_t kLineDoubles = 8;
  struct alignas(64) Line {
    double v[kLineDoubles] = {};
  };
  std::vector<Line> value_{1};
  std::vector<std::uint8_t> live_;
  bool counted() const { return stride_ != 0; }
  std::vector<std::int32_t> count_;  // sets_ sets of stride_ counts
  std::size_t groups_ = 0, stride_ = 0, sets_ = 1;
};

}  // namespace shearcell
