#pragma once
// Compact (CSR) neighbour lists, for callers that want the pairs stored rather than visited:
// the neighbours of particle i are neighbours[offsets[i] .. offsets[i+1]), in the order the
// finder visits them, each with its separation r_ij (when asked for) and r_ij^2.
//
// Octree::neighbour_lists fills them fast; collect_neighbour_lists fills them from any finder
// that implements tree/neighbour_query.hpp (BruteForce included), through its for_all.
#include <cstddef>
#include <span>
#include <vector>

#include "sph/core/types.hpp"
#include "sph/tree/neighbour_query.hpp"

namespace sph {

template <int D, class S = double>
struct NeighbourLists {
  std::vector<std::size_t> offsets;  ///< n + 1 entries, offsets[0] = 0
  std::vector<Index> neighbours;     ///< j of every pair, grouped by i
  std::vector<S> r2;                 ///< |r_ij|^2 of every pair
  VecArray<D, S> rij;                ///< r_ij = r_i - r_j(image) per pair; 0 columns unless asked

  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t pairs() const { return neighbours.size(); }
  std::size_t count(Index i) const { return offsets[i + 1] - offsets[i]; }
  std::span<const Index> of(Index i) const { return {neighbours.data() + offsets[i], offsets[i + 1] - offsets[i]}; }
  bool has_rij() const { return rij.cols() > 0 || pairs() == 0; }
};

/// Neighbour lists from any finder's for_all (each i's calls come from one thread, so every i
/// fills its own list without locks). Simple, not fast: the octree has its own fill.
template <int D, class S, class Finder>
NeighbourLists<D, S> collect_neighbour_lists(const Finder& finder, S support, Query q, bool with_rij = false) {
  struct Pair {
    Index j;
    S r2;
    Vec<D, S> rij;
  };
  const std::size_t n = finder.size();
  std::vector<std::vector<Pair>> per(n);
  finder.for_all(support, q, [&](Index i, Index j, const Vec<D, S>& rij, S r2) { per[i].push_back({j, r2, rij}); });
  NeighbourLists<D, S> out;
  out.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] = out.offsets[i] + per[i].size();
  const std::size_t m = out.offsets[n];
  out.neighbours.resize(m);
  out.r2.resize(m);
  if (with_rij) out.rij.resize(D, static_cast<Eigen::Index>(m));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < per[i].size(); ++k) {
      const std::size_t p = out.offsets[i] + k;
      out.neighbours[p] = per[i][k].j;
      out.r2[p] = per[i][k].r2;
      if (with_rij) out.rij.col(static_cast<Eigen::Index>(p)) = per[i][k].rij;
    }
  return out;
}

}  // namespace sph
