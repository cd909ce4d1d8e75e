#pragma once
// The law (law.inl) at the width of F64x4 (lane_avx2.hpp), compiled for avx2: included by
// the avx2 kernels alone, which run only where cpu_features.cpp finds the instructions.

#include "lane_avx2.hpp"
#include "model.hpp"

SHEARCELL_TARGET_BEGIN("avx2")
namespace shearcell::lanes::avx2 {
#include "law.inl"
}  // namespace shearcell::lanes::avx2
SHEARCELL_TARGET_END
