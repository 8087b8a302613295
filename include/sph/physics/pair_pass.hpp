#pragma once
// The force pass: for every particle i and every neighbour j within support * max(h_i, h_j),
// the pair terms a run uses, each adding its contribution into one per-pair sum, then each
// term's per-particle finish. The driver owns the walk, the threading and the stores; a term
// owns one equation.
//
// A term is a small type with any of
//   struct Own { ... };  Own own(std::size_t i) const;      what it reads of i, once per particle
//   void pair(const Own& i, const Pair<D, S>& g, PairSum<D, S>& out) const;
//                                                           the pair equation: adds into out
//   void finish(const Own& i, std::size_t i, ParticleSum<D, S>& sum) const;
//                                                           adds into i's totals after its pairs
//   void geometry(const Own& i, Pair<D, S>& g) const;      fills a part of the pair's geometry
//                                                           (Pair::Ai, Aj: physics/iad.hpp) before
//                                                           any term's pair function runs
//   static constexpr bool non_central = true;             it adds PairSum::fv (a force not along
//                                                           r_ij); without it the pass ignores fv
// and reads j's fields from the store by g.j. A term that reads nothing of i may leave out Own and
// write pair(g, out) and finish(i, sum). Terms that need the store get it from
// `bind(const P& p) const`, which returns the term to use for this pass (the engine's terms are
// built bound; a scene's own terms, Parameters::terms, are bound by the engine when they have it).
// A term without `pair` (an external acceleration, say) costs nothing in the pair loop.
//
// Every pair is evaluated from both sides (i's sum and j's sum), with r_ij and v_ij changing
// sign, so a term whose pair function is antisymmetric in (i, j) conserves momentum by
// construction. Sums follow the finder's fixed order of j, the same whatever the thread, so the
// results do not depend on the thread count.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <tuple>
#include <utility>
#include <vector>

#include "sph/core/page_allocator.hpp"
#include "sph/core/particle_set.hpp"
#include "sph/core/types.hpp"
#include "sph/physics/parallel.hpp"
#include "sph/tree/neighbour_query.hpp"

namespace sph {

/// One neighbour j of particle i, computed once for all the terms of the pass.
template <int D, class S>
struct Pair {
  std::size_t j;
  S r, r2;
  S rhat[D];  ///< (x_i - x_j)/|x_i - x_j| (zero for i itself)
  S vij[D];   ///< v_i - v_j
  S w;        ///< v_ij . rhat
  S hinv_i, hinv_j;
  S dWi, dWj;  ///< dW/dr(r, h_i), dW/dr(r, h_j)
  /// The IAD replacements of grad_i W_ij(h_i) and grad_i W_ij(h_j) (physics/iad.hpp); set only
  /// when a term of the pass has a geometry function that fills them.
  S Ai[D], Aj[D];
};

/// What the terms of one pair add up to: the radial acceleration coefficient (a_i += f rhat),
/// du_i/dt, the pair's signal velocity (the pass keeps the largest), the XSPH drift correction.
template <int D, class S>
struct PairSum {
  S f = 0, du = 0, vsig = 0;
  S drift[D] = {};
  S fv[D] = {};  ///< an acceleration not along r_ij (a term with non_central = true)
};

/// Particle i's totals after its pairs; finish functions add into them before they are stored
/// (a -> Particles::a, du -> du, drift -> vxsph when stored, vsig -> the Courant condition).
template <int D, class S>
struct ParticleSum {
  S a[D];
  S du, vsig;
  S drift[D];
};

/// A term that is not used this run (no pair, no finish).
struct NoTerm {};

namespace detail {
struct NoOwn {};

template <class T>
auto own_of(const T& t, std::size_t i) {
  if constexpr (requires { t.own(i); }) return t.own(i);
  else return NoOwn{};
}
template <class T, class O, class G, class Out>
void pair_of(const T& t, const O& o, const G& g, Out& out) {
  if constexpr (requires { t.pair(o, g, out); }) t.pair(o, g, out);
  else if constexpr (requires { t.pair(g, out); }) t.pair(g, out);  // a term that reads nothing of i
}
template <class T, class O, class G>
void geometry_of(const T& t, const O& o, G& g) {
  if constexpr (requires { t.geometry(o, g); }) t.geometry(o, g);
}
template <class T>
constexpr bool non_central_of() {
  if constexpr (requires { T::non_central; }) return T::non_central;
  else return false;
}
template <class T, class O, class Sum>
void finish_of(const T& t, const O& o, std::size_t i, Sum& s) {
  if constexpr (requires { t.finish(o, i, s); }) t.finish(o, i, s);
  else if constexpr (requires { t.finish(i, s); }) t.finish(i, s);  // a term that reads nothing of i
}
template <class T, class P>
decltype(auto) bound(const T& t, const P& p) {
  if constexpr (requires { t.bind(p); }) return t.bind(p);
  else return (t);
}

/// A callable of fixed type for the finder's walk: the walk is compiled once per finder, not
/// once per combination of terms (the indirect call is made once per particle, not per pair).
template <int D, class S>
struct SpanCallback {
  void (*call)(const void*, const NeighbourSpan<D, S>&);
  const void* body;
  void operator()(int&, const NeighbourSpan<D, S>& s) const { call(body, s); }
};
struct NoContext {
  int operator()() const { return 0; }
};

/// finder.for_spans with f(span), through SpanCallback.
template <int D, class Finder, class S, class F>
void for_spans_erased(const Finder& finder, const ParticleSet& set, S support, Query q, const F& f) {
  const SpanCallback<D, S> cb{[](const void* b, const NeighbourSpan<D, S>& s) { (*static_cast<const F*>(b))(s); }, &f};
  finder.for_spans(set, support, q, NoContext{}, cb);
}
}  // namespace detail

/// A term switched on or off by a run-time choice: its pair and finish functions run only when
/// `on`. One compiled pair loop then serves both choices, at the cost of a branch per pair that
/// goes the same way for the whole pass, instead of one loop per combination of choices. (A term
/// with a geometry function is not wrapped: the pass would read what it did not fill.)
template <class T>
struct Switchable {
  T term;
  bool on;
  static constexpr bool non_central = detail::non_central_of<T>();

  auto own(std::size_t i) const { return detail::own_of(term, i); }
  template <class O, class G, class Out>
  void pair(const O& o, const G& g, Out& out) const {
    if (on) detail::pair_of(term, o, g, out);
  }
  template <class O, class Sum>
  void finish(const O& o, std::size_t i, Sum& s) const {
    if (on) detail::finish_of(term, o, i, s);
  }
};

/// The pass: for every i in `active` (core/particle_set.hpp), a_i, du_i (when the store has u),
/// vxsph_i (when stored) and vsig[i] are set to the sums of the terms over i's neighbours (all
/// particles) and their finishes; the other particles' values are left as they were. `hinv` is
/// work space (1/h_i).
template <class Kernel, class P, class Finder, class... T>
void pair_pass(P& p, const Finder& finder, const ParticleSet& active, WorkVector<typename P::Scalar>& hinv_work,
               std::vector<typename P::Scalar>& vsig, const T&... terms) {
  using S = typename P::Scalar;
  constexpr int D = P::dim;
  using shape = typename Kernel::shape;
  constexpr bool energy = P::fields.energy, xsph = P::fields.xsph;
  constexpr bool non_central = (detail::non_central_of<T>() || ...);
  const std::size_t n = p.size();
  active.check(n, "pair_pass");
  vsig.resize(n);
  hinv_work.resize(n);
#pragma omp parallel for schedule(static) if (n >= min_parallel_particles)
  for (long long ii = 0; ii < static_cast<long long>(n); ++ii)
    hinv_work[static_cast<std::size_t>(ii)] = S(1) / p.h[static_cast<std::size_t>(ii)];
  const S* hinv = hinv_work.data();
  const S* v = p.v.data();  // D x N column-major: v_j[d] = v[D j + d]
  const std::tuple<const T&...> ts{terms...};

  const auto body = [&](const NeighbourSpan<D, S>& s) {
    const Index i = s.i;
    const S hinv_i = hinv[i], dwn_i = Kernel::dW_norm(hinv_i);
    const auto own = std::apply([i](const auto&... t) { return std::tuple{detail::own_of(t, i)...}; }, ts);
    S vi[D];
    for (int d = 0; d < D; ++d) vi[d] = v[D * i + static_cast<std::size_t>(d)];
    S a0 = 0, a1 = 0, a2 = 0, x0 = 0, x1 = 0, x2 = 0, du_i = 0, vs_i = 0;
    const std::size_t count = s.count;
#pragma omp simd reduction(+ : a0, a1, a2, x0, x1, x2, du_i) reduction(max : vs_i)
    for (std::size_t k = 0; k < count; ++k) {
      Pair<D, S> g;
      g.j = s.j[k];
      g.r2 = s.r2[k];
      const bool pair = g.r2 > S(0);  // i itself (and exactly coincident particles): no force
      g.r = std::sqrt(g.r2);
      const S rinv = pair ? S(1) / g.r : S(0);
      g.w = 0;
      for (int d = 0; d < D; ++d) {
        g.rhat[d] = s.rij[d][k] * rinv;
        g.vij[d] = vi[d] - v[D * g.j + static_cast<std::size_t>(d)];
        g.w += g.vij[d] * g.rhat[d];
      }
      g.hinv_i = hinv_i;
      g.hinv_j = hinv[g.j];
      g.dWi = dwn_i * shape::df(g.r * hinv_i);
      g.dWj = Kernel::dW_norm(g.hinv_j) * shape::df(g.r * g.hinv_j);
      PairSum<D, S> o;
      [&]<std::size_t... I>(std::index_sequence<I...>) {
        (detail::geometry_of(std::get<I>(ts), std::get<I>(own), g), ...);
        (detail::pair_of(std::get<I>(ts), std::get<I>(own), g, o), ...);
      }
      (std::index_sequence_for<T...>{});
      const S fa = pair ? o.f : S(0);
      a0 += fa * g.rhat[0];
      if constexpr (D > 1) a1 += fa * g.rhat[1];
      if constexpr (D > 2) a2 += fa * g.rhat[2];
      if constexpr (non_central) {
        a0 += pair ? o.fv[0] : S(0);
        if constexpr (D > 1) a1 += pair ? o.fv[1] : S(0);
        if constexpr (D > 2) a2 += pair ? o.fv[2] : S(0);
      }
      if constexpr (energy) du_i += pair ? o.du : S(0);
      if constexpr (xsph) {
        x0 += pair ? o.drift[0] : S(0);
        if constexpr (D > 1) x1 += pair ? o.drift[1] : S(0);
        if constexpr (D > 2) x2 += pair ? o.drift[2] : S(0);
      }
      vs_i = std::max(vs_i, pair ? o.vsig : S(0));
    }
    ParticleSum<D, S> sum{{}, du_i, vs_i, {}};
    const S as[3] = {a0, a1, a2}, xs[3] = {x0, x1, x2};
    for (int d = 0; d < D; ++d) {
      sum.a[d] = as[d];
      sum.drift[d] = xs[d];
    }
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (detail::finish_of(std::get<I>(ts), std::get<I>(own), i, sum), ...);
    }
    (std::index_sequence_for<T...>{});
    const auto ci = static_cast<Eigen::Index>(i);
    for (int d = 0; d < D; ++d) p.a(d, ci) = sum.a[d];
    if constexpr (energy) p.du[i] = sum.du;
    if constexpr (xsph)
      for (int d = 0; d < D; ++d) p.vxsph(d, ci) = sum.drift[d];
    vsig[i] = sum.vsig;
  };
  detail::for_spans_erased<D>(finder, active, Kernel::support, Query::symmetric, body);
}

}  // namespace sph
