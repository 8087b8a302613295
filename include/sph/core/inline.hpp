#pragma once
// SPH_ALWAYS_INLINE marks a loop body that must be compiled inside its caller: the unrolled
// steps of the local expansions, and the gravity group sums that src/simd/gravity_targets.cpp
// compiles once per instruction set (each copy then vectorises at its own width; a call to one
// shared out-of-line copy would run the baseline's). GCC and Clang are told so; other compilers
// decide themselves.
#if defined(__GNUC__) || defined(__clang__)
#define SPH_ALWAYS_INLINE [[gnu::always_inline]] inline
#else
#define SPH_ALWAYS_INLINE inline
#endif
