#pragma once
// A hash of every bit of the state, in disk-id order (SPEC.md §3.3).
#include <cstdint>
#include <string>

#include "state.hpp"

namespace shearcell {

std::uint64_t state_hash(const State& state, const DiskProperties& props);
std::string hash_hex(std::uint64_t h);

}  // namespace shearcell
