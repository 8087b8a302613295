#pragma once
// The tree walk: the one traversal of the 2^D-tree (tree/octree.hpp) that every query is written
// on (the neighbour queries of tree/neighbour_search.hpp, and a gravity walk with a multipole
// acceptance criterion).
//
// The tree is a flat array of nodes in depth-first order; a node covers the particles
// [first, first + count) of the curve order, and `skip` is the index just past its subtree, so
// the walk needs no stack: open a node -> go to index + 1, prune it -> go to skip (a leaf has
// skip = index + 1).
//
// Periodic images. Along a periodic axis of length L the tree is seen through its images, the
// node boxes moved by -s with s = k L (s_d = 0 on open axes), so that a particle j of the image
// is at x_j - s and r_ij = (x_i - x_j) + s. traverse() walks the tree once per image shift whose
// root box image can lie within `reach` of the query box: for each periodic axis d,
//   k from ceil((root.lo_d - qhi_d - reach) / L_d) - 1  to  floor((root.hi_d - qlo_d + reach) / L_d) + 1
// (one image more on each side than the bound, for round-off), the first axis varying fastest.
// A descend criterion that accepts a node only within `reach` of the query box then sees every
// image that matters, each image once.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/types.hpp"

namespace sph {

/// One node of the tree; particles [first, first + count) in curve (= store) order.
template <int D>
struct TreeNode {
  std::array<float, D> lo, hi;  ///< bounding box of the node's particles, rounded outwards
  float hmax;                   ///< largest h of the node's particles, rounded up
  std::uint32_t first, count;
  std::uint32_t skip;  ///< index of the first node after this subtree; a leaf has skip = self + 1
};

/// Squared distance between the query box [qlo, qhi] and the image of the node's box moved by -s:
///   g2 = sum_d max(lo_d - s_d - qhi_d, qlo_d - (hi_d - s_d), 0)^2.
template <int D, class S>
S box_gap2(const TreeNode<D>& nd, const Vec<D, S>& s, const Vec<D, S>& qlo, const Vec<D, S>& qhi) {
  S g2 = 0;
  for (int d = 0; d < D; ++d) {
    const S g = std::max({(S(nd.lo[d]) - s[d]) - qhi[d], qlo[d] - (S(nd.hi[d]) - s[d]), S(0)});
    g2 += g * g;
  }
  return g2;
}

/// Walk the tree `nodes` (depth-first, with skip indices; nodes[0] is the root) in the domain
/// `box`, once per periodic image shift s within `reach` of the query box [qlo, qhi] (see the
/// header comment; a single pass with s = 0 when no axis is periodic). For every node reached,
/// in depth-first order:
///   descend(node, s) -> bool   true: open it (for a leaf, call leaf(node, s)); false: skip its
///                              subtree. A criterion that acts on accepted nodes (a multipole
///                              term, say) does so here and returns false.
///   leaf(node, s)              a leaf that was opened.
/// Nothing is visited when the tree is empty or reach is not a number >= 0. `reach` must bound
/// the distance from the query box at which descend can return true (it limits the images).
template <int D, class S, class Descend, class Leaf>
void traverse(const std::vector<TreeNode<D>>& nodes, const Box<D, S>& box, const Vec<D, S>& qlo, const Vec<D, S>& qhi,
              S reach, Descend&& descend, Leaf&& leaf) {
  if (nodes.empty() || !(reach >= 0)) return;
  const TreeNode<D>& root = nodes[0];
  Vec<D, S> L;
  std::array<long long, D> kmin{}, kmax{};
  for (int d = 0; d < D; ++d) {
    L[d] = box.hi[d] - box.lo[d];
    if (!box.periodic[d]) continue;
    kmin[d] = static_cast<long long>(std::ceil((S(root.lo[d]) - qhi[d] - reach) / L[d])) - 1;
    kmax[d] = static_cast<long long>(std::floor((S(root.hi[d]) - qlo[d] + reach) / L[d])) + 1;
  }
  const auto nn = static_cast<std::uint32_t>(nodes.size());
  std::array<long long, D> k = kmin;
  while (true) {
    Vec<D, S> s;
    for (int d = 0; d < D; ++d) s[d] = S(k[d]) * L[d];
    for (std::uint32_t c = 0; c < nn;) {
      const TreeNode<D>& nd = nodes[c];
      if (descend(nd, std::as_const(s))) {
        if (nd.skip == c + 1) leaf(nd, std::as_const(s));
        ++c;
      } else {
        c = nd.skip;
      }
    }
    int d = 0;
    for (; d < D; ++d) {
      if (++k[d] <= kmax[d]) break;
      k[d] = kmin[d];
    }
    if (d == D) break;
  }
}

/// The same walk over the subtree of node `top` alone, without periodic images: descend(node)
/// and leaf(node) as above, for a walk that resumes from nodes an earlier walk left open.
template <int D, class Descend, class Leaf>
void traverse_subtree(const std::vector<TreeNode<D>>& nodes, std::uint32_t top, Descend&& descend, Leaf&& leaf) {
  for (std::uint32_t c = top; c < nodes[top].skip;) {
    const TreeNode<D>& nd = nodes[c];
    if (descend(nd)) {
      if (nd.skip == c + 1) leaf(nd);
      ++c;
    } else {
      c = nd.skip;
    }
  }
}

}  // namespace sph
