#pragma once
// Classes of per-slot value tuples by their exact bits, first seen first: what lets a pass
// pick a disk's values from a few registers by a byte per disk instead of streaming them
// (mass_classes.hpp: (m, 1/m, 1/I); the neighbour list's radii). A class holds the exact
// bits of its disks' values, so picking them changes no result.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace shearcell {

// values_of(d) gives slot d's tuple, for d < n. Fills `table` with the distinct tuples and
// `of` with each slot's class; false, with both empty, when there are more than `most`.
template <std::size_t K, typename ValuesOf>
bool classes_by_bits(std::size_t n, std::size_t most, ValuesOf values_of,
                     std::vector<std::array<double, K>>& table, std::vector<std::uint8_t>& of) {
  table.clear();
  of.assign(n, 0);
  for (std::size_t d = 0; d < n; ++d) {
    const std::array<double, K> v = values_of(d);
    std::size_t c = 0;
    while (c < table.size() && std::memcmp(table[c].data(), v.data(), sizeof v) != 0) ++c;
    if (c == table.size()) {
      if (c == most) {
        table.clear();
        of.clear();
        return false;
      }
      table.push_back(v);
    }
    of[d] = static_cast<std::uint8_t>(c);
  }
  return true;
}

}  // namespace shearcell
