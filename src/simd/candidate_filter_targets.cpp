// Run-time dispatch of the octree's candidate filter (tree/candidate_filter.hpp): Highway's
// foreach_target.h includes this file once per instruction set of the architecture (SSSE3,
// SSE4, AVX2, AVX-512 on x86; NEON, SVE on Arm; plus the baseline), each time compiling
// tree/candidate_filter-inl.hpp for it; the best set this CPU runs is chosen on first use.
// Compiled with -ffp-contract=off (src/simd/CMakeLists.txt): the filter's r^2 is then the same
// on every instruction set.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/candidate_filter_targets.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "sph/tree/candidate_filter-inl.hpp"

// Every filter the engine instantiates: dimension, scalar, symmetric query, periodic box.
#define SPH_FILTERS_OF(X, D, S) X(D, S, false, false) X(D, S, false, true) X(D, S, true, false) X(D, S, true, true)
#define SPH_FILTERS(X)         \
  SPH_FILTERS_OF(X, 1, float)  \
  SPH_FILTERS_OF(X, 1, double) \
  SPH_FILTERS_OF(X, 2, float) SPH_FILTERS_OF(X, 2, double) SPH_FILTERS_OF(X, 3, float) SPH_FILTERS_OF(X, 3, double)

#ifndef SPH_SIMD_FILTER_TABLE_  // once, not per target
#define SPH_SIMD_FILTER_TABLE_
namespace sph::detail {
using AnyFilter = void (*)();
inline constexpr std::size_t filter_count = 24;
template <int D, class S, bool Sym, bool Periodic>
constexpr std::size_t filter_index() {
  return ((static_cast<std::size_t>(D) - 1) * 2 + (sizeof(S) == 8)) * 4 + 2 * Sym + Periodic;
}
}  // namespace sph::detail
#endif

HWY_BEFORE_NAMESPACE();
namespace sph::detail {
namespace HWY_NAMESPACE {
// This target's filters, by filter_index.
inline void fill_filters(AnyFilter* table) {
#define SPH_PUT(D, S, SYM, P) \
  table[filter_index<D, S, SYM, P>()] = reinterpret_cast<AnyFilter>(&select_candidates<D, S, SYM, P>);
  SPH_FILTERS(SPH_PUT)
#undef SPH_PUT
}
inline std::size_t lanes_double() { return lanes<double>(); }
}  // namespace HWY_NAMESPACE
}  // namespace sph::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <cstring>

#include "simd/compiled_targets.hpp"
#include "sph/tree/candidate_filter.hpp"

namespace sph::detail {
namespace {

struct TargetEntry {
  std::int64_t bit;
  void (*fill)(AnyFilter*);
  std::size_t (*lanes)();
};

// The compiled targets, best first.
#define SPH_ENTRY(T) {HWY_##T, &N_##T::fill_filters, &N_##T::lanes_double},
const TargetEntry compiled[] = {SPH_COMPILED_TARGETS(SPH_ENTRY)};
#undef SPH_ENTRY

struct Chosen {
  const TargetEntry* entry = nullptr;
  AnyFilter filter[filter_count] = {};
  void set(const TargetEntry& e) {
    entry = &e;
    e.fill(filter);
  }
};

bool runnable(const TargetEntry& e) { return (hwy::SupportedTargets() & e.bit) != 0; }

Chosen make_chosen() {
  Chosen c;
  for (const TargetEntry& e : compiled)
    if (runnable(e)) {
      c.set(e);
      return c;
    }
  c.set(compiled[sizeof(compiled) / sizeof(compiled[0]) - 1]);  // the baseline always runs
  return c;
}

Chosen& chosen() {
  static Chosen c = make_chosen();
  return c;
}

}  // namespace

template <int D, class S, bool Sym, bool Periodic>
std::size_t select_candidates(const std::array<S, D>& xi, S hi, S support, S tol, const ChunkList<D, S>& c,
                              const Positions<D, S>& pos, std::uint32_t* kept, const Hits<D, S>& out) {
  using Fn = std::size_t (*)(const std::array<S, D>&, S, S, S, const ChunkList<D, S>&, const Positions<D, S>&,
                             std::uint32_t*, const Hits<D, S>&);
  const Fn f = reinterpret_cast<Fn>(chosen().filter[filter_index<D, S, Sym, Periodic>()]);
  return f(xi, hi, support, tol, c, pos, kept, out);
}

#define SPH_INSTANTIATE(D, S, SYM, P)                                                                            \
  template std::size_t select_candidates<D, S, SYM, P>(const std::array<S, D>&, S, S, S, const ChunkList<D, S>&, \
                                                       const Positions<D, S>&, std::uint32_t*, const Hits<D, S>&);
SPH_FILTERS(SPH_INSTANTIATE)
#undef SPH_INSTANTIATE

const char* simd_target() { return hwy::TargetName(chosen().entry->bit); }
std::int64_t simd_target_bit() { return chosen().entry->bit; }
std::size_t simd_lanes_double() { return chosen().entry->lanes(); }

std::size_t simd_targets(SimdTarget* out, std::size_t capacity) {
  std::size_t n = 0;
  for (const TargetEntry& e : compiled)
    if (n < capacity) out[n++] = SimdTarget{hwy::TargetName(e.bit), runnable(e)};
  return n;
}

bool use_simd_target(const std::string& name) {
  for (const TargetEntry& e : compiled)
    if (name == hwy::TargetName(e.bit)) {
      if (!runnable(e)) return false;
      chosen().set(e);
      return true;
    }
  return false;
}

}  // namespace sph::detail
#endif  // HWY_ONCE
