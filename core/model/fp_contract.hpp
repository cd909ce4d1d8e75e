#pragma once
// The engine's arithmetic is IEEE exactly as written (SPEC.md §3): no fast-math, no
// multiply and add fused into one rounding. A build that breaks the first fails here; one
// that breaks the second fails tests/fp_probe.cpp, which runs product_plus() as the engine
// compiled it.

#if defined(__FAST_MATH__)
#error "shearcell's engine must not be compiled with -ffast-math (or -Ofast): SPEC.md §3"
#endif

namespace shearcell {

// a * b + c, compiled with the engine's flags where the processor could fuse it into one
// FMA (x86-64: in an FMA target region; ARM64: always): with contraction on it would be
// fused, and give another result for inputs whose product is not exact.
double product_plus(double a, double b, double c);
// Whether this processor runs product_plus (x86-64: it has FMA; ARM64: always).
bool can_fuse();

}  // namespace shearcell
