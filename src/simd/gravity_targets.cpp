// Run-time dispatch of the gravity group sums and M2L (gravity/group_sums.hpp): Highway's
// foreach_target.h includes this file once per instruction set, and each inclusion compiles the
// header's loops (inlined, SPH_ALWAYS_INLINE) for its set, which the compiler vectorises at that
// width with fused multiply-adds where the set has them. Highway's intrinsics are not used; only
// its per-target compilation and its CPU detection.
//
// SSSE3 and SSE4 add nothing to these floating-point loops over the x86-64 baseline, nor AVX3_DL
// over AVX3: they are not compiled here (unless the compiler flags make one of them the
// baseline). A call runs the best set compiled here that this CPU has and that is no better than
// the neighbour filter's current one (src/simd/candidate_filter_targets.cpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/gravity_targets.cpp"
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS ((HWY_SSSE3 | HWY_SSE4 | HWY_AVX3_DL) & ~HWY_BASELINE_TARGETS)
#endif
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>

#include "sph/gravity/group_sums.hpp"

HWY_BEFORE_NAMESPACE();
namespace sph::detail {
namespace HWY_NAMESPACE {
using Expansion = LocalExpansion<dispatched_gravity_order, double>;
constexpr int P = dispatched_gravity_order;

/// F: the far field's type (double, or float with GravityParams::single_precision_far_field).
template <class F>
void sums(const Expansion& E, const GravityLists<double, F>& L, const GroupTargets<double>& t, bool quadrupole) {
  if (quadrupole) group_sums_inline<P, true>(E, L, t);
  else group_sums_inline<P, false>(E, L, t);
}
inline void to_local(Expansion& E, const NodeList<double>& list, bool quadrupole) {
  if (quadrupole) list_to_local_inline<P, true>(E, list);
  else list_to_local_inline<P, false>(E, list);
}
inline void near_cubic(const NearParticles<double>& L, const GroupTargets<double>& t, const double* h) {
  near_sums_inline<SoftenedGravity<CubicSpline<3, double>>>(L, t, h);
}
inline void near_wendland_c2(const NearParticles<double>& L, const GroupTargets<double>& t, const double* h) {
  near_sums_inline<SoftenedGravity<WendlandC2<3, double>>>(L, t, h);
}
inline void near_wendland_c4(const NearParticles<double>& L, const GroupTargets<double>& t, const double* h) {
  near_sums_inline<SoftenedGravity<WendlandC4<3, double>>>(L, t, h);
}
}  // namespace HWY_NAMESPACE
}  // namespace sph::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <cstdint>

#include <hwy/targets.h>

#include "simd/compiled_targets.hpp"
#include "sph/tree/candidate_filter.hpp"

namespace sph::detail {
namespace {

using Expansion = LocalExpansion<dispatched_gravity_order, double>;

struct GravityEntry {
  std::int64_t bit;
  void (*sums_double)(const Expansion&, const GravityLists<double, double>&, const GroupTargets<double>&, bool);
  void (*sums_float)(const Expansion&, const GravityLists<double, float>&, const GroupTargets<double>&, bool);
  void (*to_local)(Expansion&, const NodeList<double>&, bool);
  using Near = void (*)(const NearParticles<double>&, const GroupTargets<double>&, const double*);
  Near near_cubic, near_wendland_c2, near_wendland_c4;
};

// The compiled targets, best first.
#define SPH_ENTRY(T)         \
  {HWY_##T,                  \
   &N_##T::sums<double>,     \
   &N_##T::sums<float>,      \
   &N_##T::to_local,         \
   &N_##T::near_cubic,       \
   &N_##T::near_wendland_c2, \
   &N_##T::near_wendland_c4},
const GravityEntry compiled[] = {SPH_COMPILED_TARGETS(SPH_ENTRY)};
#undef SPH_ENTRY
constexpr std::size_t n_compiled = sizeof(compiled) / sizeof(compiled[0]);

/// The best compiled set this CPU runs that is no better than the filter's (the baseline, last,
/// always runs).
const GravityEntry& entry() {
  const std::int64_t filter = simd_target_bit();
  static const std::int64_t supported = hwy::SupportedTargets();  // a CPUID query: once
  for (const GravityEntry& e : compiled)
    if (e.bit >= filter && (supported & e.bit) != 0) return e;
  return compiled[n_compiled - 1];
}

}  // namespace

void group_sums(const Expansion& E, const GravityLists<double, double>& L, const GroupTargets<double>& t,
                bool quadrupole) {
  entry().sums_double(E, L, t, quadrupole);
}
void group_sums(const Expansion& E, const GravityLists<double, float>& L, const GroupTargets<double>& t,
                bool quadrupole) {
  entry().sums_float(E, L, t, quadrupole);
}
void list_to_local(Expansion& E, const NodeList<double>& list, bool quadrupole) {
  entry().to_local(E, list, quadrupole);
}
void near_sums(const NearParticles<double>& L, const GroupTargets<double>& t, const double* h,
               std::type_identity<SoftenedGravity<CubicSpline<3, double>>>) {
  entry().near_cubic(L, t, h);
}
void near_sums(const NearParticles<double>& L, const GroupTargets<double>& t, const double* h,
               std::type_identity<SoftenedGravity<WendlandC2<3, double>>>) {
  entry().near_wendland_c2(L, t, h);
}
void near_sums(const NearParticles<double>& L, const GroupTargets<double>& t, const double* h,
               std::type_identity<SoftenedGravity<WendlandC4<3, double>>>) {
  entry().near_wendland_c4(L, t, h);
}
const char* gravity_simd_target() { return hwy::TargetName(entry().bit); }

}  // namespace sph::detail
#endif  // HWY_ONCE
