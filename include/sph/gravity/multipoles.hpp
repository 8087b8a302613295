#pragma once
// Multipole moments of the nodes of a 3-D tree (tree/octree.hpp), monopole and quadrupole,
// about each node's centre of mass (e.g. Hernquist 1987, ApJS 64, 715, section 2.2):
//   M = sum_j m_j,   c = sum_j m_j x_j / M,
//   Q_ab = sum_j m_j (3 d_a d_b - |d|^2 delta_ab),   d = x_j - c   (traceless, symmetric),
// so that far from the node (|r| = |x - c| >> its size), per unit G,
//   phi(x) = -M/|r| - (r . Q . r) / (2 |r|^5),
//   a(x)   = -M r/|r|^3 + Q . r/|r|^5 - (5/2) (r . Q . r) r/|r|^7.
// The dipole about the centre of mass vanishes. The upward pass computes leaves from their
// particles and a parent from its children by the parallel-axis shift
//   Q = sum_k [ Q_k + M_k (3 s_a s_b - |s|^2 delta_ab) ],   s = c_k - c,
// in the tree's depth-first order backwards (children come after their parent). It is redone
// after every build (positions move) and is O(N).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sph/tree/traversal.hpp"

namespace sph {

template <class S>
struct NodeMoments {
  S mass = 0;
  std::array<S, 3> com{};
  std::array<S, 6> quad{};  ///< Q_xx, Q_xy, Q_xz, Q_yy, Q_yz, Q_zz
  S size = 0;               ///< largest side of the node's bounding box
};

/// The moments of every node of `nodes` over particles whose coordinates, in the tree's order,
/// are x[0..2] and whose masses are m (all positive: the caller checks them). Parallel over the
/// leaves, serial up the tree.
template <class S>
void upward_pass(const std::vector<TreeNode<3>>& nodes, const std::array<const S*, 3>& x, const S* m,
                 std::vector<NodeMoments<S>>& out) {
  out.resize(nodes.size());
  const auto nn = static_cast<long long>(nodes.size());
  const auto finish = [&](const TreeNode<3>& nd, NodeMoments<S>& mo) {
    mo.size = 0;
    for (int d = 0; d < 3; ++d) mo.size = std::max(mo.size, S(nd.hi[d]) - S(nd.lo[d]));
  };
#pragma omp parallel for schedule(static)
  for (long long kk = 0; kk < nn; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    const TreeNode<3>& nd = nodes[k];
    if (nd.skip != k + 1) continue;
    NodeMoments<S> mo;
    for (std::uint32_t i = nd.first; i < nd.first + nd.count; ++i) {
      mo.mass += m[i];
      for (int d = 0; d < 3; ++d) mo.com[d] += m[i] * x[d][i];
    }
    for (int d = 0; d < 3; ++d) mo.com[d] /= mo.mass;
    for (std::uint32_t i = nd.first; i < nd.first + nd.count; ++i) {
      const S dx[3] = {x[0][i] - mo.com[0], x[1][i] - mo.com[1], x[2][i] - mo.com[2]};
      const S d2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
      mo.quad[0] += m[i] * (S(3) * dx[0] * dx[0] - d2);
      mo.quad[1] += m[i] * (S(3) * dx[0] * dx[1]);
      mo.quad[2] += m[i] * (S(3) * dx[0] * dx[2]);
      mo.quad[3] += m[i] * (S(3) * dx[1] * dx[1] - d2);
      mo.quad[4] += m[i] * (S(3) * dx[1] * dx[2]);
      mo.quad[5] += m[i] * (S(3) * dx[2] * dx[2] - d2);
    }
    finish(nd, mo);
    out[k] = mo;
  }
  for (auto k = static_cast<std::size_t>(nn); k-- > 0;) {
    const TreeNode<3>& nd = nodes[k];
    if (nd.skip == k + 1) continue;
    NodeMoments<S> mo;
    for (std::uint32_t c = static_cast<std::uint32_t>(k) + 1; c < nd.skip; c = nodes[c].skip) {
      mo.mass += out[c].mass;
      for (int d = 0; d < 3; ++d) mo.com[d] += out[c].mass * out[c].com[d];
    }
    for (int d = 0; d < 3; ++d) mo.com[d] /= mo.mass;
    for (std::uint32_t c = static_cast<std::uint32_t>(k) + 1; c < nd.skip; c = nodes[c].skip) {
      const NodeMoments<S>& ch = out[c];
      const S s[3] = {ch.com[0] - mo.com[0], ch.com[1] - mo.com[1], ch.com[2] - mo.com[2]};
      const S s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
      mo.quad[0] += ch.quad[0] + ch.mass * (S(3) * s[0] * s[0] - s2);
      mo.quad[1] += ch.quad[1] + ch.mass * (S(3) * s[0] * s[1]);
      mo.quad[2] += ch.quad[2] + ch.mass * (S(3) * s[0] * s[2]);
      mo.quad[3] += ch.quad[3] + ch.mass * (S(3) * s[1] * s[1] - s2);
      mo.quad[4] += ch.quad[4] + ch.mass * (S(3) * s[1] * s[2]);
      mo.quad[5] += ch.quad[5] + ch.mass * (S(3) * s[2] * s[2] - s2);
    }
    finish(nd, mo);
    out[k] = mo;
  }
}

/// Add the field of node moments `mo` at a point r = x - c from its centre of mass (|r| > 0),
/// per unit G, to acceleration a and potential phi (the header's far-field formulae; the
/// quadrupole terms only when `quadrupole`).
template <class S>
inline void add_node_field(const NodeMoments<S>& mo, const S r[3], bool quadrupole, S a[3], S& phi) {
  const S r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  const S ri = S(1) / std::sqrt(r2), ri2 = ri * ri, ri3 = ri * ri2;
  phi -= mo.mass * ri;
  for (int d = 0; d < 3; ++d) a[d] -= mo.mass * ri3 * r[d];
  if (!quadrupole) return;
  const auto& Q = mo.quad;
  const S Qr[3] = {Q[0] * r[0] + Q[1] * r[1] + Q[2] * r[2], Q[1] * r[0] + Q[3] * r[1] + Q[4] * r[2],
                   Q[2] * r[0] + Q[4] * r[1] + Q[5] * r[2]};
  const S rQr = r[0] * Qr[0] + r[1] * Qr[1] + r[2] * Qr[2];
  const S ri5 = ri3 * ri2, ri7 = ri5 * ri2;
  phi -= S(0.5) * rQr * ri5;
  for (int d = 0; d < 3; ++d) a[d] += Qr[d] * ri5 - S(2.5) * rQr * ri7 * r[d];
}

}  // namespace sph
