#pragma once
// Adaptive smoothing lengths solved together with the density (Price 2012, J. Comput. Phys.
// 231, 759; Springel & Hernquist 2002, MNRAS 333, 649):
//   h_i = eta (m_i / rho_i)^(1/D),   rho_i = sum_j m_j W(|r_ij|, h_i),
// i.e. the root of f(h) = rho(h) - rho_h(h) with rho_h(h) = m_i (eta/h)^D and
//   f'(h) = drho/dh + D rho_h(h) / h.
// Newton-Raphson, h <- h - f/f', with a bracket [h_lo, h_hi] on the sign of f (f < 0: h too
// small) and bisection whenever a Newton step leaves it; so any positive starting h converges
// (far-off starts double or halve h until the root is bracketed). Converged when
//   |eta (m_i/rho(h))^(1/D) - h| <= tolerance * h,
// and rho_i, Omega_i are then the sums at that very h (density.hpp), so h and rho agree exactly.
//
// Neighbours are gathered once per particle, by the finder's grouped walk within
// cache_margin * support * h (h as the tree was built), into a small per-thread cache that keeps
// those within keep_margin * support * h_start (no full neighbour lists are stored; the entries
// beyond the support add nothing to the sums but cost as much as the others). The iterations run
// over the cache, which is refilled by a walk of the particle's own only when h grows past it.
// After convergence the caller's `then(i, cache, h_i)` sees the cached neighbours (used for
// velocity gradients and the continuity rate).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/core/particle_set.hpp"
#include "sph/core/types.hpp"
#include "sph/physics/density.hpp"
#include "sph/physics/parallel.hpp"
#include "sph/tree/neighbour_query.hpp"

namespace sph {

template <class S = double>
struct SmoothingLengthParams {
  S eta = S(1.2);            ///< h = eta (m/rho)^(1/D)
  S tolerance = S(1e-8);     ///< relative tolerance on h
  int max_iterations = 100;  ///< Newton + bisection iterations per particle before giving up
  S cache_margin = S(1.1);   ///< the gathering walk's radius, in units of support * h (the tree's h)
  S keep_margin = S(1.02);   ///< the cache keeps those within keep_margin * support * h_start

  void validate() const {
    if (!(eta > S(0)) || !std::isfinite(eta))
      throw InputError(message("SmoothingLengthParams: eta = ", eta, " (must be positive)"));
    if (!(tolerance > S(0)) || !(tolerance < S(0.1)))
      throw InputError(message("SmoothingLengthParams: tolerance = ", tolerance, " (must lie in (0, 0.1))"));
    if (max_iterations < 1) throw InputError(message("SmoothingLengthParams: max_iterations = ", max_iterations));
    if (!(cache_margin >= S(1)))
      throw InputError(message("SmoothingLengthParams: cache_margin = ", cache_margin, " (must be >= 1)"));
    if (!(keep_margin >= S(1)) || !std::isfinite(keep_margin))
      throw InputError(message("SmoothingLengthParams: keep_margin = ", keep_margin, " (must be >= 1)"));
  }
};

/// One neighbour in a per-particle cache: index, separation r_ij = r_i - r_j (image), |r_ij|^2
/// and |r_ij|, and m_j.
template <int D, class S>
struct NeighbourEntry {
  Index j;
  Vec<D, S> rij;
  S r2, r, m;
};

/// The neighbours of one particle, structure of arrays (j, r_ij per axis, |r_ij|^2, |r_ij|,
/// m_j), so that the loops over them vectorise; also iterable as NeighbourEntry.
template <int D, class S>
class NeighbourCache {
 public:
  void clear() {
    j_.clear();
    for (auto& r : rij_) r.clear();
    r2_.clear();
    r_.clear();
    m_.clear();
  }
  void push(Index j, const Vec<D, S>& rij, S r2, S m) {
    j_.push_back(static_cast<std::uint32_t>(j));
    for (int d = 0; d < D; ++d) rij_[d].push_back(rij[d]);
    r2_.push_back(r2);
    r_.push_back(std::sqrt(r2));
    m_.push_back(m);
  }
  /// The neighbours of a finder's span closer than sqrt(r2_max), in the span's order, with the
  /// masses m[j].
  void assign(const NeighbourSpan<D, S>& s, const S* m, S r2_max) {
    const std::size_t n = s.count;
    j_.resize(n);
    for (auto& r : rij_) r.resize(n);
    r2_.resize(n);
    std::size_t c = 0;
    for (std::size_t k = 0; k < n; ++k) {  // every entry is written, the kept ones advance c
      const S r2 = s.r2[k];
      j_[c] = s.j[k];
      for (int d = 0; d < D; ++d) rij_[static_cast<std::size_t>(d)][c] = s.rij[d][k];
      r2_[c] = r2;
      c += r2 < r2_max ? 1 : 0;
    }
    j_.resize(c);
    for (auto& r : rij_) r.resize(c);
    r2_.resize(c);
    r_.resize(c);
    m_.resize(c);
    S* r = r_.data();
    S* mm = m_.data();
    const S* r2 = r2_.data();
    const std::uint32_t* j = j_.data();
#pragma omp simd
    for (std::size_t k = 0; k < c; ++k) {
      r[k] = std::sqrt(r2[k]);
      mm[k] = m[j[k]];
    }
  }
  std::size_t size() const { return j_.size(); }
  const std::uint32_t* j() const { return j_.data(); }
  const S* rij(int d) const { return rij_[static_cast<std::size_t>(d)].data(); }
  const S* r2() const { return r2_.data(); }
  const S* r() const { return r_.data(); }
  const S* m() const { return m_.data(); }
  NeighbourEntry<D, S> operator[](std::size_t k) const {
    Vec<D, S> rij;
    for (int d = 0; d < D; ++d) rij[d] = rij_[static_cast<std::size_t>(d)][k];
    return {Index(j_[k]), rij, r2_[k], r_[k], m_[k]};
  }

  class iterator {
   public:
    iterator(const NeighbourCache* c, std::size_t k) : c_(c), k_(k) {}
    NeighbourEntry<D, S> operator*() const { return (*c_)[k_]; }
    iterator& operator++() {
      ++k_;
      return *this;
    }
    bool operator!=(const iterator& o) const { return k_ != o.k_; }

   private:
    const NeighbourCache* c_;
    std::size_t k_;
  };
  iterator begin() const { return {this, 0}; }
  iterator end() const { return {this, size()}; }

 private:
  std::vector<std::uint32_t> j_;
  std::array<std::vector<S>, D> rij_;
  std::vector<S> r2_, r_, m_;
};

/// The density target rho_h = m (eta/h)^D.
template <int D, class S>
S rho_of_h(S m, S h, S eta) {
  const S q = eta / h;
  if constexpr (D == 1) return m * q;
  else if constexpr (D == 2) return m * q * q;
  else return m * q * q * q;
}

/// h = eta (m/rho)^(1/D).
template <int D, class S>
S h_of_rho(S m, S rho, S eta) {
  const S x = m / rho;
  if constexpr (D == 1) return eta * x;
  else if constexpr (D == 2) return eta * std::sqrt(x);
  else return eta * std::cbrt(x);
}

/// rho(h) and drho/dh over a neighbour cache (entries beyond the support contribute zero).
template <class Kernel, class Cache, class S>
DensitySum<Kernel, S> density_sum(const Cache& cache, S h) {
  using shape = typename Kernel::shape;
  constexpr int D = Kernel::dim;
  const S hinv = S(1) / h;
  const S* r = cache.r();
  const S* m = cache.m();
  const std::size_t n = cache.size();
  S w = 0, dw = 0;
#pragma omp simd reduction(+ : w, dw)
  for (std::size_t k = 0; k < n; ++k) {
    const S q = r[k] * hinv;
    const S f = shape::f(q);
    w += m[k] * f;
    dw += m[k] * (S(D) * f + q * shape::df(q));
  }
  // W = sigma/h^D f(q),  dW/dh = -sigma/h^(D+1) (D f + q f')  (kernels/kernel.hpp)
  const S norm = Kernel::sigma * ipow_dim<D>(hinv);
  return {norm * w, -norm * hinv * dw};
}

namespace detail {
/// Records the failing particle with the smallest index (deterministic whatever the threads).
struct FirstFailure {
  long long index = -1;
  std::string what;
  void record(long long i, std::string msg) {
#pragma omp critical(sph_first_failure)
    if (index < 0 || i < index) {
      index = i;
      what = std::move(msg);
    }
  }
};
}  // namespace detail

namespace detail {
/// Newton-Raphson with bisection for particle i over its neighbour cache (gathered within
/// `radius`; refilled by a walk of its own if h grows past it), starting from h_start > 0. On
/// success sets h_i, rho_i, Omega_i and returns true; otherwise records the failure.
template <class Kernel, class P, class Finder, class Cache>
bool solve_one_h(P& p, const Finder& finder, const SmoothingLengthParams<typename P::Scalar>& prm, Index i,
                 Cache& cache, typename P::Scalar radius, typename P::Scalar h_start, FirstFailure& fail) {
  using S = typename P::Scalar;
  constexpr int D = P::dim;
  constexpr S support = Kernel::support;
  const S mi = p.m[i];
  S h = h_start;
  S lo = 0, hi = std::numeric_limits<S>::infinity();
  DensitySum<Kernel, S> sum;
  int it = 0;
  for (; it < prm.max_iterations; ++it) {
    if (!(h > S(0)) || !std::isfinite(h)) break;
    if (support * h > radius) {
      radius = prm.cache_margin * support * h;
      cache.clear();
      finder.for_each_neighbour(i, radius,
                                [&](Index j, const Vec<D, S>& rij, S r2) { cache.push(j, rij, r2, p.m[j]); });
    }
    sum = density_sum<Kernel>(cache, h);
    const S target = h_of_rho<D>(mi, sum.rho, prm.eta);
    if (std::abs(target - h) <= prm.tolerance * h) {
      p.h[i] = h;
      p.rho[i] = sum.rho;
      p.omega[i] = grad_h_omega<D>(h, sum.rho, sum.drho_dh);
      return true;
    }
    const S rh = rho_of_h<D>(mi, h, prm.eta);
    const S f = sum.rho - rh;
    const S fp = sum.drho_dh + S(D) * rh / h;
    if (f < S(0)) lo = std::max(lo, h);
    else hi = std::min(hi, h);
    S hn = fp > S(0) ? h - f / fp : S(-1);
    if (!(hn > lo && hn < hi)) {  // Newton left the bracket: bisect, or widen the search
      if (lo > S(0) && std::isfinite(hi)) hn = S(0.5) * (lo + hi);
      else if (std::isfinite(hi)) hn = S(0.5) * hi;
      else hn = S(2) * h;
    }
    h = hn;
  }
  fail.record(static_cast<long long>(i),
              message("smoothing length did not converge for particle ", i, " (id ", p.id[i], ") at x = (",
                      p.x.col(static_cast<Eigen::Index>(i)).transpose(), ") after ", it, " iterations: h = ", h,
                      ", rho(h) = ", sum.rho, ", bracket [", lo, ", ", hi, "]"));
  return false;
}

}  // namespace detail

/// Solve h_i and rho_i together for every particle (starting from the stored h_i, which must be
/// positive and be the h the finder was built or refitted with), set Omega_i, then call
/// then(i, cache, h_i) with the neighbours within the cache radius (a superset of those within
/// support * h_i). Throws InstabilityError if a particle does not converge.
///
/// The neighbours are gathered by the finder's grouped walk, for_spans(active, cache_margin *
/// support, gather); a cache per thread keeps those within keep_margin * support * start(i), and
/// i is solved on that thread. A particle whose h outgrows the cache gathers its neighbours again
/// by a walk of its own. Each i's result depends only on its neighbours in the finder's fixed
/// order, not on the thread.
///
/// start(i) gives the first h of particle i's iteration (any positive value; the finder's
/// gather radius stays margin * support * p.h[i], the h it was built with). A good guess saves
/// an iteration: the engine passes h_i (1 + dt (div v)_i / D), the change of h that the
/// continuity equation predicts over the step.
///
/// Only the particles of `active` (core/particle_set.hpp; all by default) are solved; the others
/// keep h, rho and Omega, and their neighbours are all the particles.
template <class Kernel, class P, class Finder, class Then, class Start>
void solve_density_h(P& p, const Finder& finder, const SmoothingLengthParams<typename P::Scalar>& prm, Then&& then,
                     Start&& start, const ParticleSet& active = {}) {
  using S = typename P::Scalar;
  constexpr int D = P::dim;
  using Cache = NeighbourCache<D, S>;
  detail::FirstFailure fail;
  const S margin_support = prm.cache_margin * Kernel::support, keep_support = prm.keep_margin * Kernel::support;
  finder.for_spans(
      active, margin_support, Query::gather, [] { return Cache{}; },
      [&](Cache& cache, const NeighbourSpan<D, S>& s) {
    const Index i = s.i;
    const S h0 = start(i);
    const S radius = std::min(margin_support * p.h[i], keep_support * h0);
    cache.assign(s, p.m.data(), radius * radius);
    if (detail::solve_one_h<Kernel>(p, finder, prm, i, cache, radius, h0, fail)) then(i, cache, p.h[i]);
      });
  if (fail.index >= 0) throw InstabilityError(fail.what);
}

/// The same, starting every particle from its stored h.
template <class Kernel, class P, class Finder, class Then>
void solve_density_h(P& p, const Finder& finder, const SmoothingLengthParams<typename P::Scalar>& prm, Then&& then) {
  solve_density_h<Kernel>(p, finder, prm, then, [&p](Index i) { return p.h[i]; });
}

/// The same neighbour pass with h_i given (fixed h, or h from a density evolved by the
/// continuity equation): calls then(i, cache, h_i) with the neighbours within support * h_i,
/// for the particles i of `active` (all by default).
template <class Kernel, class P, class Finder, class Then>
void gather_pass(const P& p, const Finder& finder, Then&& then, const ParticleSet& active = {}) {
  using S = typename P::Scalar;
  constexpr int D = P::dim;
  active.check(p.size(), "gather_pass");
  const auto n = static_cast<long long>(active.size(p.size()));
#pragma omp parallel if (p.size() >= min_parallel_particles)
  {
    NeighbourCache<D, S> cache;
#pragma omp for schedule(dynamic, 64)
    for (long long k = 0; k < n; ++k) {
      const Index i = active[static_cast<std::size_t>(k)];
      cache.clear();
      finder.for_each_neighbour(i, Kernel::support * p.h[i],
                                [&](Index j, const Vec<D, S>& rij, S r2) { cache.push(j, rij, r2, p.m[j]); });
      then(i, cache, p.h[i]);
    }
  }
}

}  // namespace sph
