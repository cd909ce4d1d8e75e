#include "cpu_features.hpp"

namespace shearcell {
namespace {

Kernels widest_supported() {
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"))
    return Kernels::avx512;
  if (__builtin_cpu_supports("avx2")) return Kernels::avx2;
#endif
  return Kernels::scalar;
}

}  // namespace

Kernels widest_kernels() {
  static const Kernels supported = widest_supported();
  return supported;
}

}  // namespace shearcell
