#pragma once
// The interface every neighbour finder provides (BruteForce in tree/brute_force.hpp, Octree in
// tree/octree.hpp), so physics loops are written once against it.
//
//   template <class P> void build(P& particles, const Box<D,S>& box);
//        Index the particles' positions and smoothing lengths. May reorder the store
//        (P::permute) so that neighbours are near in memory; BruteForce does not.
//   void refit_h(const std::vector<S>& h);
//        h changed, positions did not: refresh what the symmetric query needs.
//   template <class F> void for_each_neighbour(Index i, S radius, F&& f) const;
//        f(Index j, const Vec<D,S>& rij, S r2) for every j, i itself included (r = 0), and for
//        every periodic image of j, with |r_ij| < radius; r_ij = r_i - r_j(image).
//   template <class F> void for_each_neighbour_symmetric(Index i, S support, F&& f) const;
//        the same for |r_ij| < support * max(h_i, h_j).
//   template <class F> void for_all(S support, Query q, F&& f) const;
//        for every particle i (in parallel with OpenMP), every neighbour as above for query q,
//        calling f(Index i, Index j, const Vec<D,S>& rij, S r2). All calls for one i come from
//        one thread, in an order that does not depend on the number of threads, so per-particle
//        sums accumulated in f are bit-identical whatever the thread count.
//   template <class Make, class F, class Done>
//   void for_all_particles(S support, Query q, Make&& make, F&& f, Done&& done) const;
//        the same walk with per-thread state ctx = make() (once per thread): f(ctx, i, j, rij, r2)
//        for each neighbour of i, then done(ctx, i), all on one thread.
//   template <class Make, class F>
//   void for_all_spans(S support, Query q, Make&& make, F&& f) const;
//        the same walk, handing over all of i's neighbours at once: f(ctx, span) with a
//        NeighbourSpan (structure of arrays, in for_all's order), so that a loop over them can
//        be vectorised. The span's arrays belong to the finder and last until f returns.
#include <array>
#include <cstddef>
#include <cstdint>

#include "sph/core/types.hpp"

namespace sph {

enum class Query {
  gather,     ///< |r_ij| < support * h_i
  symmetric,  ///< |r_ij| < support * max(h_i, h_j)
};

/// The neighbours of one particle i: for k < count, particle j[k] (periodic image included) at
/// r_ij = (rij[0][k], ..., rij[D-1][k]) = r_i - r_j, with |r_ij|^2 = r2[k].
template <int D, class S>
struct NeighbourSpan {
  Index i;
  std::size_t count;
  const std::uint32_t* j;
  std::array<const S*, D> rij;
  const S* r2;

  Vec<D, S> r_ij(std::size_t k) const {
    Vec<D, S> r;
    for (int d = 0; d < D; ++d) r[d] = rij[d][k];
    return r;
  }
};

}  // namespace sph
