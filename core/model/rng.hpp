#pragma once
// SplitMix64: a tiny generator whose whole state is one integer, so it is saved and
// hashed with the state, and gives the same numbers on every platform.
#include <cstdint>

namespace shearcell {

inline std::uint64_t splitmix64_next(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Uniform in [0, 1) with 53 random bits.
inline double uniform01(std::uint64_t& s) {
  return static_cast<double>(splitmix64_next(s) >> 11) * 0x1.0p-53;
}

}  // namespace shearcell
