#pragma once
// The sums of one query group of the gravity walk (gravity/tree_gravity.hpp) at its targets. For
// each target i of the group, from the group's local expansion E (gravity/local_expansion.hpp)
// and its lists L (gravity/interaction_lists.hpp), per unit G and in this order,
//   (a_i, phi_i) = L2P(E, x_i) + cells(L) + far particles(L) + near particles(L, Newtonian),
// then (near_sums) the near particles' softening correction, which depends on the kernel's law.
// These sums and the gathering of nodes into an expansion (M2L) are most of the walk's time,
// and they vectorise. So, as for the neighbour filter (tree/candidate_filter.hpp), there are two
// ways to compile them:
//   - static (a header-only user): for the instruction set of the compiler flags;
//   - run-time dispatch (SPH_SIMD_DISPATCH, the project's own programs): once per instruction
//     set in src/simd/gravity_targets.cpp, for the walk's expansion order, double precision and
//     the kernels that have a softened law (any other instantiation takes the static form);
//     each call runs the best set this CPU has that is no better than the neighbour filter's
//     choice (so detail::use_simd_target steers both).
// The vector width changes the order of the sums over a list, so the results of two CPUs agree
// to rounding, not bit for bit; on one CPU they are fixed (thread counts, restarts).
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "sph/core/inline.hpp"
#include "sph/gravity/interaction_lists.hpp"
#include "sph/gravity/local_expansion.hpp"
#include "sph/gravity/softening.hpp"

namespace sph {

/// The targets of one group's sums: their tree indices, the tree-ordered coordinates, and per
/// target k < n the outputs (acceleration and potential per unit G, overwritten).
template <class S>
struct GroupTargets {
  const S* x[3] = {nullptr, nullptr, nullptr};
  const std::uint32_t* index = nullptr;
  std::size_t n = 0;
  S* a[3] = {nullptr, nullptr, nullptr};
  S* phi = nullptr;
};

/// The header's sums at every target (the loops, compiled in the caller).
template <int P, bool Quadrupole, class S, class F>
SPH_ALWAYS_INLINE void group_sums_inline(const LocalExpansion<P, S>& E, const GravityLists<S, F>& L,
                                         const GroupTargets<S>& t) {
  for (std::size_t k = 0; k < t.n; ++k) {
    const std::uint32_t i = t.index[k];
    const S xi = t.x[0][i], yi = t.x[1][i], zi = t.x[2][i];
    S a[3] = {0, 0, 0}, ph = 0;
    local_field(E, xi, yi, zi, a, ph);
    const F yx = F(xi - E.z[0]), yy = F(yi - E.z[1]), yz = F(zi - E.z[2]);
    cells_field<Quadrupole>(L.cells, yx, yy, yz, a, ph);
    newtonian_field(L.fm.size(), L.fx.data(), L.fy.data(), L.fz.data(), L.fm.data(), yx, yy, yz, a, ph);
    newtonian_field(L.nm.size(), L.nx.data(), L.ny.data(), L.nz.data(), L.nm.data(), xi, yi, zi, a, ph);
    for (int d = 0; d < 3; ++d) t.a[d][k] = a[d];
    t.phi[k] = ph;
  }
}

/// Add the near particles' softening correction (interaction_lists.hpp) to every target's
/// sums; h: the softenings in the tree's order.
template <class Law, class S>
SPH_ALWAYS_INLINE void near_sums_inline(const NearParticles<S>& L, const GroupTargets<S>& t, const S* h) {
  for (std::size_t k = 0; k < t.n; ++k) {
    const std::uint32_t i = t.index[k];
    S a[3] = {t.a[0][k], t.a[1][k], t.a[2][k]}, ph = t.phi[k];
    near_correction<Law>(L, i, t.x[0][i], t.x[1][i], t.x[2][i], h[i], S(1) / h[i], a, ph);
    for (int d = 0; d < 3; ++d) t.a[d][k] = a[d];
    t.phi[k] = ph;
  }
}

/// Add the nodes of `list` (centres relative to L.z) to the expansion L, in list order.
template <int P, bool Quadrupole, class S>
SPH_ALWAYS_INLINE void list_to_local_inline(LocalExpansion<P, S>& L, const NodeList<S>& list) {
  const auto q = list.quad();
  add_nodes_to_local<P, Quadrupole>(L, list.size(), list.m.data(), list.x.data(), list.y.data(), list.z.data(),
                                    q.data());
}

namespace detail {

/// Whether this build dispatches at run time (SPH_SIMD_DISPATCH: the project's own programs).
#if defined(SPH_SIMD_DISPATCH)
inline constexpr bool gravity_dispatch = true;
#else
inline constexpr bool gravity_dispatch = false;
#endif
/// The expansion order and scalar type src/simd/gravity_targets.cpp compiles per instruction set.
inline constexpr int dispatched_gravity_order = 5;
template <int P, class S>
inline constexpr bool gravity_dispatched = gravity_dispatch &&
                                           (P == dispatched_gravity_order) && std::is_same_v<S, double>;

// Defined in src/simd/gravity_targets.cpp, and called only when gravity_dispatch is true; the
// declarations stand in every build so that the fronts below compile in both.
void group_sums(const LocalExpansion<dispatched_gravity_order, double>& E, const GravityLists<double, double>& L,
                const GroupTargets<double>& t, bool quadrupole);
void group_sums(const LocalExpansion<dispatched_gravity_order, double>& E, const GravityLists<double, float>& L,
                const GroupTargets<double>& t, bool quadrupole);
void list_to_local(LocalExpansion<dispatched_gravity_order, double>& L, const NodeList<double>& list, bool quadrupole);
void near_sums(const NearParticles<double>& L, const GroupTargets<double>& t, const double* h,
               std::type_identity<SoftenedGravity<CubicSpline<3, double>>>);
void near_sums(const NearParticles<double>& L, const GroupTargets<double>& t, const double* h,
               std::type_identity<SoftenedGravity<WendlandC2<3, double>>>);
void near_sums(const NearParticles<double>& L, const GroupTargets<double>& t, const double* h,
               std::type_identity<SoftenedGravity<WendlandC4<3, double>>>);
/// The instruction set the gravity sums run now ("AVX2", "AVX3", ...; dispatching builds only).
const char* gravity_simd_target();

}  // namespace detail

/// The header's sums at the targets t of a group (quadrupole terms of the cells if `quadrupole`).
template <int P, class S, class F>
void group_sums(const LocalExpansion<P, S>& E, const GravityLists<S, F>& L, const GroupTargets<S>& t, bool quadrupole) {
  if constexpr (detail::gravity_dispatched<P, S>) detail::group_sums(E, L, t, quadrupole);
  else if (quadrupole) group_sums_inline<P, true>(E, L, t);
  else group_sums_inline<P, false>(E, L, t);
}

/// Add the near particles' softening correction of law Law to the targets' sums.
template <class Law, class S>
void near_sums(const NearParticles<S>& L, const GroupTargets<S>& t, const S* h) {
  if constexpr (detail::gravity_dispatch && requires { detail::near_sums(L, t, h, std::type_identity<Law>{}); })
    detail::near_sums(L, t, h, std::type_identity<Law>{});
  else near_sums_inline<Law>(L, t, h);
}

/// Add the nodes of `list` to the expansion L (M2L; quadrupoles if `quadrupole`).
template <int P, class S>
void list_to_local(LocalExpansion<P, S>& L, const NodeList<S>& list, bool quadrupole) {
  if constexpr (detail::gravity_dispatched<P, S>) detail::list_to_local(L, list, quadrupole);
  else if (quadrupole) list_to_local_inline<P, true>(L, list);
  else list_to_local_inline<P, false>(L, list);
}

}  // namespace sph
