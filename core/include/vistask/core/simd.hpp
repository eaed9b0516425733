#pragma once
//! \file simd.hpp
//! Kernels with two builds: the baseline the library is compiled for, and AVX2, chosen when
//! the processor runs it. vistask is built without `-march`, so that one binary runs on
//! every x86-64; a hot kernel that gains from AVX2 is compiled a second time with
//! `VISTASK_AVX2_TARGET` and run through `cpu_has_avx2()`. Both builds give the same
//! results: neither uses fused multiply-add (the AVX2 target does not enable it) nor
//! reorders a reduction, and each such kernel has a test that runs both.

#if defined(__GNUC__) && defined(__x86_64__)
//! 1 where kernels have an AVX2 build (GCC or Clang on x86-64).
#define VISTASK_AVX2_BUILDS 1
//! The attribute of a kernel's AVX2 build.
#define VISTASK_AVX2_TARGET __attribute__((target("avx2,popcnt")))
//! On the functions a kernel's body calls, so that each build compiles its own copy.
#define VISTASK_KERNEL_INLINE inline __attribute__((always_inline))
#else
#define VISTASK_AVX2_BUILDS 0
#define VISTASK_AVX2_TARGET
#define VISTASK_KERNEL_INLINE inline
#endif

namespace vistask {

//! Which build of such a kernel runs: the best the processor has, or the baseline.
enum class KernelBuild { Best, Baseline };

//! Whether this processor runs the kernels' AVX2 builds (AVX2 and POPCNT); false where
//! there are none.
inline bool cpu_has_avx2() {
#if VISTASK_AVX2_BUILDS
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
  return has;
#else
  return false;
#endif
}

}  // namespace vistask
