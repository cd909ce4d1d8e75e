#pragma once
// The kernel sets of the fast step, and the one place that asks the processor which it
// runs (cpu_features.cpp). Every set gives the same bits (lanes/law.inl); which one a step
// runs is its plan's (step_plan.hpp): the widest the processor runs, at most the tuning's.
//   scalar  width 1, every processor (the only set off x86-64)
//   avx2    width 4: AVX2
//   avx512  width 8: AVX-512 F and DQ, with the operating system saving the registers

// Whether this build holds the x86-64 kernels (core/CMakeLists.txt compiles them there only).
#if defined(__x86_64__)
#define SHEARCELL_X86_KERNELS 1
#else
#define SHEARCELL_X86_KERNELS 0
#endif

namespace shearcell {

enum class Kernels { scalar, avx2, avx512 };
Kernels widest_kernels();  // the widest this processor runs
inline const char* kernels_name(Kernels k) {
  switch (k) {
    case Kernels::avx512:
      return "avx512";
    case Kernels::avx2:
      return "avx2";
    case Kernels::scalar:
      break;
  }
  return "scalar";
}

// Hints of the hardware, which change no bit: a spin-wait's pause, and a prefetch of the
// cache line at p for reading.
inline void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}
inline void prefetch_line(const void* p) {
  __builtin_prefetch(p, 0, 3);
}

}  // namespace shearcell
