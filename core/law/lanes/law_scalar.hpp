#pragma once
// The law (law.inl) at width 1: plain doubles, for the reference loop, the scalar kernels
// and every range's last few disks or pairs.

#include "lane_double.hpp"
#include "model.hpp"

namespace shearcell::lanes::scalar {
#include "law.inl"
}  // namespace shearcell::lanes::scalar
