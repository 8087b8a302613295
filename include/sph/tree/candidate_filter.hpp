#pragma once
// The innermost loops of the octree's grouped walk. The particles, in tree order, are cut into
// chunks of 8 consecutive ones, each with a bounding box. A group walk lists candidate chunks
// (with their periodic image shift s); for one particle i the filter then
//   1. culls the chunks whose image box lies beyond reach of x_i (box distance > reach + tol),
//   2. tests every particle j of the kept chunks exactly:
//        r_ij = (x_i - x_j) + s,   r^2 = |r_ij|^2,
//        gather:     r^2 < (support h_i)^2
//        symmetric:  r^2 < (support max(h_i, h_j))^2
//   and writes, for each hit in candidate order, its index j, the components of r_ij and r^2
//   to the arrays of Hits (structure of arrays); it returns the number of hits.
// Buffers: the chunk list's arrays hold a multiple of chunk_size entries (GroupScratch pads
// them with boxes out of reach), kept holds count + 16 entries, each array of Hits
// 8 * count + 16 (whole-vector stores).
//
// One source for every instruction set (tree/candidate_filter-inl.hpp, written with Highway),
// chosen in one of two ways:
//   - static (the default for a header-only user): compiled for the instruction set the
//     compiler flags select (-march=...);
//   - run-time dispatch (SPH_SIMD_DISPATCH defined, as for the project's own programs, which
//     link sph_simd): compiled once per instruction set of the architecture in
//     src/simd/candidate_filter_targets.cpp, and the best one the CPU has is chosen when the
//     program starts, so a portable binary runs AVX2 or AVX-512 where they exist.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sph/tree/candidate_chunks.hpp"

#if !defined(SPH_SIMD_DISPATCH)
#include <hwy/highway.h>

#include "sph/tree/candidate_filter-inl.hpp"
#endif

namespace sph::detail {

#if defined(SPH_SIMD_DISPATCH)

/// The hits of particle i among the candidate chunks (see the header comment); defined, for
/// D = 1, 2, 3, S = float, double, in src/simd/candidate_filter_targets.cpp.
template <int D, class S, bool Sym, bool Periodic>
std::size_t select_candidates(const std::array<S, D>& xi, S hi, S support, S tol, const ChunkList<D, S>& c,
                              const Positions<D, S>& pos, std::uint32_t* kept, const Hits<D, S>& out);

/// The instruction set the filter runs ("AVX2", "SSE4", "NEON", "EMU128", ...).
const char* simd_target();
/// The same set as Highway's target bit (HWY_AVX2, ...; better sets have lower bits).
std::int64_t simd_target_bit();
/// Doubles per vector of the filter on that instruction set.
std::size_t simd_lanes_double();
/// The instruction sets this binary holds the filter for, best first, and whether this CPU runs
/// each (the first runnable one is the default).
struct SimdTarget {
  const char* name;
  bool runnable;
};
std::size_t simd_targets(SimdTarget* out, std::size_t capacity);
/// Runs the filter on the named instruction set from now on (for benches and tests); returns
/// false, and changes nothing, when the binary lacks it or the CPU cannot run it.
bool use_simd_target(const std::string& name);

#else

template <int D, class S, bool Sym, bool Periodic>
std::size_t select_candidates(const std::array<S, D>& xi, S hi, S support, S tol, const ChunkList<D, S>& c,
                              const Positions<D, S>& pos, std::uint32_t* kept, const Hits<D, S>& out) {
  return HWY_NAMESPACE::select_candidates<D, S, Sym, Periodic>(xi, hi, support, tol, c, pos, kept, out);
}
inline const char* simd_target() { return hwy::TargetName(HWY_TARGET); }
inline std::size_t simd_lanes_double() { return HWY_NAMESPACE::lanes<double>(); }

#endif

}  // namespace sph::detail
