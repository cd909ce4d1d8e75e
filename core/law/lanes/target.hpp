#pragma once
// Compile a region of a file for an instruction set (x86-64): every function defined
// between SHEARCELL_TARGET_BEGIN("avx2") and SHEARCELL_TARGET_END carries
// __attribute__((target("avx2"))), so that the law (lanes/law.inl), included there inside
// a namespace of that width's own, inlines the width's intrinsics while the rest of the
// program stays baseline x86-64 (no function outside the region may run an instruction
// the processor lacks; cpu_features.cpp says which regions run).

#define SHEARCELL_PRAGMA(x) _Pragma(#x)
#if defined(__clang__)
#define SHEARCELL_TARGET_BEGIN(isa) \
  SHEARCELL_PRAGMA(clang attribute push(__attribute__((target(isa))), apply_to = function))
#define SHEARCELL_TARGET_END SHEARCELL_PRAGMA(clang attribute pop)
#elif defined(__GNUC__)
#define SHEARCELL_TARGET_BEGIN(isa) \
  SHEARCELL_PRAGMA(GCC push_options) SHEARCELL_PRAGMA(GCC target(isa))
#define SHEARCELL_TARGET_END SHEARCELL_PRAGMA(GCC pop_options)
#else
#error "shearcell's vector kernels need GCC or Clang"
#endif
