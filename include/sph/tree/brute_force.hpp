#pragma once
// All-pairs neighbour finder: O(N^2), exact by construction. The oracle the octree is tested
// against, and a fine choice below a few hundred particles. It meets NeighbourFinder
// (tree/neighbour_query.hpp) and never reorders anything.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/particle_set.hpp"
#include "sph/tree/neighbour_query.hpp"

namespace sph {

template <int D, class S = double>
class BruteForce {
 public:
  /// Copy positions, smoothing lengths and the box; any order will do.
  void build(const VecArray<D, S>& x, const std::vector<S>& h, const Box<D, S>& box) {
    x_ = x;
    h_ = h;
    box_ = box;
  }
  /// build(particles.x, particles.h, box); the store is not reordered.
  template <class P>
  void build(P& particles, const Box<D, S>& box) {
    build(particles.x, particles.h, box);
  }
  void refit_h(const std::vector<S>& h) { h_ = h; }
  std::size_t size() const { return h_.size(); }

  template <class F>
  void for_each_neighbour(Index i, S radius, F&& f) const {
    visit(
        i, [radius](Index) { return radius; }, f);
  }
  template <class F>
  void for_each_neighbour_symmetric(Index i, S support, F&& f) const {
    visit(
        i, [&](Index j) { return support * std::max(h_[i], h_[j]); }, f);
  }
  template <class F>
  void for_all(S support, Query q, F&& f) const {
    struct None {};
    for_all_spans(
        support, q, [] { return None{}; },
        [&f](None&, const NeighbourSpan<D, S>& s) {
      for (std::size_t k = 0; k < s.count; ++k) f(s.i, Index(s.j[k]), s.r_ij(k), s.r2[k]);
        });
  }
  /// As Octree::for_all_particles: per-thread ctx = make(), f(ctx, i, j, r_ij, r^2) for i's
  /// neighbours, then done(ctx, i), on one thread.
  template <class Make, class F, class Done>
  void for_all_particles(S support, Query q, Make&& make, F&& f, Done&& done) const {
    for_all_spans(support, q, make, [&](auto& ctx, const NeighbourSpan<D, S>& s) {
      for (std::size_t k = 0; k < s.count; ++k) f(ctx, s.i, Index(s.j[k]), s.r_ij(k), s.r2[k]);
      done(ctx, s.i);
    });
  }
  /// As Octree::for_all_spans: per-thread ctx = make(), then f(ctx, span) with all of i's
  /// neighbours, in the order of for_each_neighbour, on one thread. (for_all and
  /// for_all_particles are loops over these spans.)
  template <class Make, class F>
  void for_all_spans(S support, Query q, Make&& make, F&& f) const {
    for_spans(ParticleSet{}, support, q, make, f);
  }
  /// for_all_spans for the members of `set` only (core/particle_set.hpp).
  template <class Make, class F>
  void for_spans(const ParticleSet& set, S support, Query q, Make&& make, F&& f) const {
    set.check(size(), "BruteForce::for_spans");
    const auto n = static_cast<long long>(set.size(size()));
#pragma omp parallel
    {
      auto ctx = make();
      SpanBuffers buf;
#pragma omp for schedule(dynamic, 64)
      for (long long k = 0; k < n; ++k) {
        const Index i = set[static_cast<std::size_t>(k)];
        const bool sym = q == Query::symmetric;
        f(ctx, std::as_const(collect(i, sym ? support : support * h_[i], sym, buf)));
      }
    }
  }

 private:
  struct SpanBuffers {
    std::vector<std::uint32_t> js;
    std::array<std::vector<S>, D> rs;
    std::vector<S> r2s;
    NeighbourSpan<D, S> span;
  };
  /// i's neighbours as a span (into `buf`): within `r`, or with `symmetric` within
  /// r * max(h_i, h_j). Not a template of the caller's callback, so the all-pairs walk of the
  /// span passes is compiled once per finder type, whatever the passes that read it.
  const NeighbourSpan<D, S>& collect(Index i, S r, bool symmetric, SpanBuffers& buf) const {
    buf.js.clear();
    buf.r2s.clear();
    for (auto& rs : buf.rs) rs.clear();
    auto keep = [&buf](Index j, const Vec<D, S>& rij, S r2) {
      buf.js.push_back(static_cast<std::uint32_t>(j));
      for (int d = 0; d < D; ++d) buf.rs[d].push_back(rij[d]);
      buf.r2s.push_back(r2);
    };
    if (symmetric) for_each_neighbour_symmetric(i, r, keep);
    else for_each_neighbour(i, r, keep);
    NeighbourSpan<D, S>& s = buf.span;
    s.i = i;
    s.count = buf.js.size();
    s.j = buf.js.data();
    for (int d = 0; d < D; ++d) s.rij[d] = buf.rs[d].data();
    s.r2 = buf.r2s.data();
    return s;
  }

  // Every image of j within radius(j): along a periodic axis of length L, the images are
  // dx + k L for all integers k with |dx + k L| < radius.
  template <class R, class F>
  void visit(Index i, R&& radius_of, F& f) const {
    const Vec<D, S> L = box_.length();
    for (Index j = 0; j < size(); ++j) {
      const S rad = radius_of(j);
      const S rad2 = rad * rad;
      Vec<D, S> base = x_.col(i) - x_.col(j);
      std::array<int, D> kmin{}, kmax{};
      for (int d = 0; d < D; ++d) {
        if (box_.periodic[d]) {
          kmin[d] = static_cast<int>(std::ceil((-rad - base[d]) / L[d]));
          kmax[d] = static_cast<int>(std::floor((rad - base[d]) / L[d]));
        }
      }
      std::array<int, D> k = kmin;
      while (true) {
        Vec<D, S> rij = base;
        for (int d = 0; d < D; ++d) rij[d] += S(k[d]) * L[d];
        const S r2 = rij.squaredNorm();
        if (r2 < rad2) f(j, rij, r2);
        int d = 0;
        for (; d < D; ++d) {
          if (++k[d] <= kmax[d]) break;
          k[d] = kmin[d];
        }
        if (d == D) break;
      }
    }
  }

  VecArray<D, S> x_;
  std::vector<S> h_;
  Box<D, S> box_;
};

}  // namespace sph
