#pragma once
// SPH_COMPILED_TARGETS(X) expands X(T) for every Highway target T that the including translation
// unit compiles (its HWY_TARGETS), best first: Highway numbers the better targets of an
// architecture lower. The run-time tables of src/simd/*_targets.cpp are written with it. Include
// it in the HWY_ONCE part of such a file, after its own HWY_DISABLED_TARGETS.
#include <hwy/highway.h>

#if HWY_TARGETS & HWY_AVX3_DL
#define SPH_TARGET_AVX3_DL_(X) X(AVX3_DL)
#else
#define SPH_TARGET_AVX3_DL_(X)
#endif
#if HWY_TARGETS & HWY_AVX3
#define SPH_TARGET_AVX3_(X) X(AVX3)
#else
#define SPH_TARGET_AVX3_(X)
#endif
#if HWY_TARGETS & HWY_AVX2
#define SPH_TARGET_AVX2_(X) X(AVX2)
#else
#define SPH_TARGET_AVX2_(X)
#endif
#if HWY_TARGETS & HWY_SSE4
#define SPH_TARGET_SSE4_(X) X(SSE4)
#else
#define SPH_TARGET_SSE4_(X)
#endif
#if HWY_TARGETS & HWY_SSSE3
#define SPH_TARGET_SSSE3_(X) X(SSSE3)
#else
#define SPH_TARGET_SSSE3_(X)
#endif
#if HWY_TARGETS & HWY_SVE2
#define SPH_TARGET_SVE2_(X) X(SVE2)
#else
#define SPH_TARGET_SVE2_(X)
#endif
#if HWY_TARGETS & HWY_SVE
#define SPH_TARGET_SVE_(X) X(SVE)
#else
#define SPH_TARGET_SVE_(X)
#endif
#if HWY_TARGETS & HWY_NEON
#define SPH_TARGET_NEON_(X) X(NEON)
#else
#define SPH_TARGET_NEON_(X)
#endif
#if HWY_TARGETS & HWY_EMU128
#define SPH_TARGET_EMU128_(X) X(EMU128)
#else
#define SPH_TARGET_EMU128_(X)
#endif
#if HWY_TARGETS & HWY_SCALAR
#define SPH_TARGET_SCALAR_(X) X(SCALAR)
#else
#define SPH_TARGET_SCALAR_(X)
#endif

// clang-format off
#define SPH_COMPILED_TARGETS(X)                                                              \
  SPH_TARGET_AVX3_DL_(X) SPH_TARGET_AVX3_(X) SPH_TARGET_AVX2_(X) SPH_TARGET_SSE4_(X)         \
  SPH_TARGET_SSSE3_(X) SPH_TARGET_SVE2_(X) SPH_TARGET_SVE_(X) SPH_TARGET_NEON_(X)            \
  SPH_TARGET_EMU128_(X) SPH_TARGET_SCALAR_(X)
// clang-format on
