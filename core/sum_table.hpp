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
inline constexpr std::size_t kSumTerm = 3;                 // doubles per term: fx, fy, torque
inline constexpr std::size_t kSumRow = kSumTerm * kSumLanes;  // doubles per row
inline constexpr std::size_t kSumFy = 1, kSumTorque = 2;      // offsets in a term

// Four pairs' live flags (one byte each) from their touch mask: byte q is bit q of the
// index. The vector pair passes store four flags at once from it.
inline constexpr std::uint32_t kLiveBytes[16] = {
    0x00000000, 0x00000001, 0x00000100, 0x00000101, 0x00010000, 0x00010001, 0x00010100,
    0x00010101, 0x01000000, 0x01000001, 0x01000100, 0x01000101, 0x01010000, 0x01010001,
    0x01010100, 0x01010101};

// What the pair pass writes: the table, and per pair whether its terms are live (nonzero
// possible).
struct SumTerms {
  double* value;
  std::uint8_t* live;
};

class SumTable {
 public:
  // All +0.0, no pair live: for a new list of `pairs` pairs and `values` table entries.
  // Storage grows with room to spare: a rebuild's table is often a few rows larger than
  // the last one's, and each new allocation of a large cell's table (megabytes) costs
  // page faults, where reusing it costs only the zeroing.
  void reset(std::size_t values, std::size_t pairs) {
    const std::size_t lines = values / kLineDoubles + 1;  // never empty
    if (lines > value_.capacity()) value_.reserve(lines + lines / 8);
    value_.assign(lines, Line{});
    if (pairs > live_.capacity()) live_.reserve(pairs + pairs / 8);
    live_.assign(pairs, 0);
  }
  SumTerms terms() { return {value_.front().v, live_.data()}; }
  const double* values() const { return value_.front().v; }

 private:
  // The table starts on a cache line, so that no row's loads of four doubles straddle two
  // lines (a row is 96 bytes: it starts at 0 or 32 bytes into a line).
  static constexpr std::size_t kLineDoubles = 8;
  struct alignas(64) Line {
    double v[kLineDoubles] = {};
  };
  std::vector<Line> value_{1};
  std::vector<std::uint8_t> live_;
};

}  // namespace shearcell
