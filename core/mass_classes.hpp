#pragma once
// The slots' masses by class. A scene's disks take few distinct (mass, 1/m, 1/I) values —
// the Couette cell's two species and the walls' zeros — so the one pass over a large cell
// (kick_avx.cpp) reads a byte per disk and picks the values from registers, instead of
// streaming three doubles per disk from memory. A class holds the exact bits of its disks'
// values, so picking them changes no result.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "state.hpp"

namespace shearcell {

struct MassClasses {
  static constexpr std::size_t kMax = 4;  // the lanes of one AVX register of doubles
  double mass[kMax] = {}, inv_mass[kMax] = {}, inv_inertia[kMax] = {};
  std::vector<std::uint8_t> of;  // per slot; empty when the slots take more than kMax

  bool usable() const { return !of.empty(); }

  // The classes of p's slots, in order of first appearance.
  void assign(const DiskProperties& p) {
    const std::size_t n = p.size();
    std::size_t classes = 0;
    of.assign(n, 0);
    for (std::size_t d = 0; d < n; ++d) {
      const double v[3] = {p.mass_kg[d], p.inv_mass[d], p.inv_inertia[d]};
      std::size_t c = 0;
      while (c < classes && !same_bits(c, v)) ++c;
      if (c == classes) {
        if (classes == kMax) {
          of.clear();
          return;
        }
        mass[c] = v[0];
        inv_mass[c] = v[1];
        inv_inertia[c] = v[2];
        ++classes;
      }
      of[d] = static_cast<std::uint8_t>(c);
    }
  }

 private:
  bool same_bits(std::size_t c, const double (&v)[3]) const {
    return std::memcmp(&mass[c], &v[0], sizeof(double)) == 0 &&
           std::memcmp(&inv_mass[c], &v[1], sizeof(double)) == 0 &&
           std::memcmp(&inv_inertia[c], &v[2], sizeof(double)) == 0;
  }
};

}  // namespace shearcell
