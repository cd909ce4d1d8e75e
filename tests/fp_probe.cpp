// Whether the engine's own flags keep a * b + c two roundings (SPEC.md §3): product_plus
// (core/model/fp_contract.cpp) is compiled with the core target's flags where the processor has
// FMA, so a build with contraction on fuses it. Exit 0: not fused; 1: fused; 77: this
// processor cannot fuse, so nothing was checked (ctest reports it as skipped).

#include <cmath>
#include <cstdio>

#include "fp_contract.hpp"

int main(int argc, char**) {
  if (!shearcell::can_fuse()) {
    std::printf("fp_probe: this processor has no FMA: contraction not checked\n");
    return 77;
  }
  // a b = 1 - 2^-60 exactly, which rounds to 1: two roundings give 0, one gives -2^-60.
  // argc keeps the compiler from folding the inputs here.
  const double a = 1.0 + std::ldexp(1.0, -30) * argc, b = 1.0 - std::ldexp(1.0, -30) * argc;
  const double two_roundings = shearcell::product_plus(a, b, -1.0);
  const double one_rounding = std::fma(a, b, -1.0);
  std::printf("fp_probe: a*b + c = %a as the engine computes it (fused: %a)\n", two_roundings,
              one_rounding);
  if (one_rounding != -std::ldexp(1.0, -60)) {
    std::printf("fp_probe: std::fma does not give the one rounding: nothing checked\n");
    return 1;
  }
  if (two_roundings != 0.0) {
    std::printf("fp_probe: FAIL: the engine's build fuses a multiply and an add\n");
    return 1;
  }
  std::printf("fp_probe: the engine's flags keep a*b + c two roundings\n");
  return 0;
}
