#pragma once
// The slots' masses by class. A scene's disks take few distinct (mass, 1/m, 1/I) values —
// the Couette cell's two species and the walls' zeros — so the one pass over a large cell
// (kick_avx.cpp) reads a byte per disk and picks the values from registers, instead of
// streaming three doubles per disk from memory. A class holds the exact bits of its disks'
// values, so picking them changes no result.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bit_classes.hpp"
#include "state.hpp"

namespace shearcell {

struct MassClasses {
  static constexpr std::size_t kMax = 4;  // the lanes of one AVX register of doubles
  double mass[kMax] = {}, inv_mass[kMax] = {}, inv_inertia[kMax] = {};
  std::vector<std::uint8_t> of;  // per slot; empty when the slots take more than kMax

  bool usable() const { return !of.empty(); }

  // The classes of p's slots, in order of first appearance (bit_classes.hpp).
  void assign(const DiskProperties& p) {
    std::vector<std::array<double, 3>> distinct;
    const auto values = [&](std::size_t d) {
      return std::array<double, 3>{p.mass_kg[d], p.inv_mass[d], p.inv_inertia[d]};
    };
    if (!classes_by_bits<3>(p.size(), kMax, values, distinct, of)) return;
    for (std::size_t c = 0; c < distinct.size(); ++c) {
      mass[c] = distinct[c][0];
      inv_mass[c] = distinct[c][1];
      inv_inertia[c] = distinct[c][2];
    }
  }
};

}  // namespace shearcell
