#pragma once
// The law (law.inl) at the width of F64x8 (lane_avx512.hpp), compiled for avx512f,avx512dq:
// included by the avx512 kernels alone, which run only where cpu_features.cpp finds the
// instructions.

#include "lane_avx512.hpp"
#include "model.hpp"

SHEARCELL_TARGET_BEGIN("avx512f,avx512dq")
namespace shearcell::lanes::avx512 {
#include "law.inl"
}  // namespace shearcell::lanes::avx512
SHEARCELL_TARGET_END
