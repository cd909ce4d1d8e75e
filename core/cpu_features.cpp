#include "cpu_features.hpp"

#include <algorithm>

namespace shearcell {
namespace {

Kernels widest_allowed = Kernels::avx512;

Kernels widest_supported() {
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) return Kernels::avx512;
  if (__builtin_cpu_supports("avx2")) return Kernels::avx2;
#endif
  return Kernels::scalar;
}

}  // namespace

Kernels widest_kernels() {
  static const Kernels supported = widest_supported();
  return supported;
}

Kernels kernels() { return std::min(widest_kernels(), widest_allowed); }

void limit_kernels(Kernels widest) { widest_allowed = widest; }

}  // namespace shearcell
