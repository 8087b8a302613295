#pragma once
// Self-gravity by a tree walk (Barnes & Hut 1986, Nature 324, 446) on the library's octree and
// its public traversal (tree/octree.hpp, tree/traversal.hpp), for open boundaries. For every
// source i (gravity/sources.hpp), per unit G,
//   a_i   = -sum_{j != i} m_j (d phi_ij/dr) r_ij / r,   phi_i = sum_{j != i} m_j phi_ij,
//   phi_ij = (phi(r, h_i) + phi(r, h_j)) / 2                     (gravity/softening.hpp),
// where a node accepted by the opening criterion (gravity/opening.hpp) stands for its particles
// through its monopole and quadrupole (gravity/multipoles.hpp). The walk goes down the tree box
// by box, from each outer node (the largest nodes of at most local_group_size particles, one
// task each) through the boxes inside it to the query groups (the octree's groups: the largest
// nodes of at most group_size particles), deciding acceptance for each box as a whole:
//   box    a box walks the subtrees its parent left pending (for an outer node, the whole
//          tree): an accepted node whose centre of mass lies beyond max_i |x_i - z| /
//          local_ratio of the box centre z goes into the box's local expansion
//          (gravity/local_expansion.hpp), added to its parent's moved to z (L2L); the other
//          accepted nodes, the leaves and the rejected nodes smaller than the box are left
//          pending to its children;
//   group  the walk over its parent's pending list is finished: accepted nodes far enough go
//          into its expansion, the others into its cell list; opened leaves give particles
//          (gravity/interaction_lists.hpp).
// This is the downward half of a fast multipole method (Greengard & Rokhlin 1987; in Cartesian
// form Dehnen 2002, J. Comput. Phys. 179, 27): a far node enters the expansion of the largest
// box it is far from, once, instead of every group's. A node accepted for a box is accepted for
// every box inside it (the criterion's distances only grow), so each pair is counted once and no
// node stands for particles closer than the criterion allows. Each target adds its group's
// expansion, its cells, and its particles. Each outer node is summed by one thread in the
// walk's fixed order, so the result does not depend on the thread count.
//
// build() copies the sources, orders the copy along the Morton curve of their bounding box,
// builds the tree and runs the upward pass; compute() walks it. The results are handed back in
// the caller's order (by origin).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"
#include "sph/gravity/group_sums.hpp"
#include "sph/gravity/interaction_lists.hpp"
#include "sph/gravity/local_expansion.hpp"
#include "sph/gravity/multipoles.hpp"
#include "sph/gravity/opening.hpp"
#include "sph/gravity/softening.hpp"
#include "sph/gravity/sources.hpp"
#include "sph/tree/curve_order.hpp"
#include "sph/tree/octree.hpp"
#include "sph/tree/traversal.hpp"

namespace sph {

/// Work counted by one compute(): node-particle (multipole) and particle-particle interactions,
/// and the nodes and particles gathered into local expansions (once per group: `local`).
struct GravityWalkCounts {
  long long multipole = 0, direct = 0, local = 0;
};

template <class Kernel>
class TreeGravity {
 public:
  using S = typename Kernel::Scalar;
  using Law = SoftenedGravity<Kernel>;

  explicit TreeGravity(const GravityParams<S>& prm = {}) : prm_(prm), tree_(prm.bucket_size, prm.group_size) {
    prm_.validate();
  }

  const GravityParams<S>& parameters() const { return prm_; }
  void set_parameters(const GravityParams<S>& prm) {
    prm.validate();
    prm_ = prm;
    tree_.set_bucket_size(prm.bucket_size);
    tree_.set_group_size(prm.group_size);
  }

  /// Index the sources (validated; origins must be a permutation of 0..n-1).
  void build(GravitySources<S> src) {
    src.validate("TreeGravity::build");
    const std::size_t n = src.size();
    {
      std::vector<char> seen(n, 0);
      for (std::size_t k = 0; k < n; ++k) {
        if (src.origin[k] >= n || seen[src.origin[k]])
          throw InputError(message("TreeGravity::build: origin ", src.origin[k], " of source ", k,
                                   " is out of range or repeated (origins must be a permutation of 0..", n, "-1)"));
        seen[src.origin[k]] = 1;
      }
    }
    src_ = std::move(src);
    moments_.clear();
    if (n == 0) {
      tree_ = Octree<3, S>(prm_.bucket_size, prm_.group_size);
      return;
    }
    // The bounding box of the sources, widened by a margin so that no source lies on its edge.
    Box<3, S> box;
    for (int d = 0; d < 3; ++d) {
      const S lo = src_.x.row(d).minCoeff(), hi = src_.x.row(d).maxCoeff();
      const S pad =
          std::max(S(1e-6) * (hi - lo), S(1e-6) * std::max(std::abs(lo), std::abs(hi))) + std::numeric_limits<S>::min();
      box.lo[d] = lo - pad;
      box.hi[d] = hi + pad;
    }
    tree_.build(src_, box);
    const std::array<const S*, 3> x = {tree_.coordinates(0).data(), tree_.coordinates(1).data(),
                                       tree_.coordinates(2).data()};
    upward_pass(tree_.nodes(), x, src_.m.data(), moments_);
  }

  std::size_t size() const { return src_.size(); }
  const Octree<3, S>& tree() const { return tree_; }
  const std::vector<NodeMoments<S>>& moments() const { return moments_; }
  /// The sources in the tree's order.
  const GravitySources<S>& sources() const { return src_; }

  /// Accelerations and potentials of every source, by origin. a_old: |a| of each source (by
  /// origin) at the previous evaluation, for the relative criterion (empty or zero: geometric).
  /// With `targets` (one flag per source, by origin): only the flagged sources' fields are
  /// computed (the others are left zero), every source still attracting them. A group without
  /// a flagged member is not walked; a flagged source gets what the full computation gives it
  /// (the walk is decided per group box, whoever in the group is flagged).
  GravityField<S> compute(const std::vector<S>& a_old = {}, GravityWalkCounts* counts = nullptr,
                          const std::vector<char>* targets = nullptr) const {
    const std::size_t n = src_.size();
    if (!a_old.empty() && a_old.size() != n)
      throw InputError(message("TreeGravity::compute: ", a_old.size(), " previous accelerations for ", n, " sources"));
    if (targets && targets->size() != n)
      throw InputError(message("TreeGravity::compute: ", targets->size(), " target flags for ", n, " sources"));
    GravityField<S> out;
    out.a.setZero(3, static_cast<Eigen::Index>(n));
    out.phi.assign(n, S(0));
    if (n == 0) return out;
    const auto& nodes = tree_.nodes();
    const S* xs[3] = {tree_.coordinates(0).data(), tree_.coordinates(1).data(), tree_.coordinates(2).data()};
    const S* h = tree_.smoothing_lengths().data();
    const S* m = src_.m.data();
    const S support = Law::support;
    const bool relative = prm_.criterion == OpeningCriterion::relative && !a_old.empty();
    long long n_multi = 0, n_direct = 0, n_local = 0;
    const std::size_t outer_size = std::max(prm_.local_group_size, prm_.group_size);
    // The outer nodes: the largest nodes of at most local_group_size particles (each holds
    // whole query groups).
    std::vector<std::uint32_t> outer;
    for (std::uint32_t k = 0; k < nodes.size();) {
      if (nodes[k].skip == k + 1 || nodes[k].count <= outer_size) {
        outer.push_back(k);
        k = nodes[k].skip;
      } else ++k;
    }
    const auto no = static_cast<long long>(outer.size());
    // The walk and sums with the far field (cells, far particles) in type F.
    const auto run = [&]<class F>() {
      long long c_multi = 0, c_direct = 0, c_local = 0;
#pragma omp parallel reduction(+ : c_multi, c_direct, c_local)
      {
        GravityLists<S, F> lists;
        NodeList<S> box_list;
        TargetScratch scratch;
        // per depth below the outer node: what the box left open, and its expansion
        std::vector<std::vector<std::uint32_t>> pend(max_depth);
        std::vector<LocalExpansion<local_order, S>> exps(max_depth);
        // The group at depth dg: the walk over what its parent box left, its expansion (the
        // parent's moved to its centre plus its own far field) and the sums at its targets.
        const auto finish_group = [&](std::uint32_t gk, std::size_t dg) {
          const TreeNode<3>& grp = nodes[gk];
          const std::uint32_t g0 = grp.first, gn = grp.count;
          std::uint32_t flagged = gn;
          if (targets) {
            flagged = 0;
            for (std::uint32_t i = g0; i < g0 + gn; ++i) flagged += (*targets)[src_.origin[i]] ? 1 : 0;
            if (flagged == 0) return;
          }
          LocalExpansion<local_order, S>& expansion = exps[dg];
          const Frame gf = frame_of(grp, xs, expansion.z, a_old, relative);
          shift_local(exps[dg - 1], expansion);
          // The group walk over the pending subtrees: accepted nodes go to the group's local
          // expansion or its cell list, opened leaves to the particle lists.
          lists.clear();
          const auto descend = [&](const TreeNode<3>& nd) {
            const auto& mo = moments_[static_cast<std::size_t>(&nd - nodes.data())];
            if (!accepted(nd, mo, grp, gf)) return true;
            if (gf.far(mo.com[0], mo.com[1], mo.com[2], expansion.z)) lists.local.add(mo, expansion.z);
            else lists.cells.add(mo, expansion.z);
            return false;
          };
          const auto leaf = [&](const TreeNode<3>& nd) {
            const S hm = support * S(std::max(nd.hmax, grp.hmax));
            if (box_gap2(nd, Vec<3, S>::Zero().eval(), gf.lo, gf.hi) < hm * hm)
              lists.add_near(xs, m, h, nd.first, nd.first + nd.count);
            else
              for (std::uint32_t j = nd.first; j < nd.first + nd.count; ++j) {
                if (gf.far(xs[0][j], xs[1][j], xs[2][j], expansion.z))
                  lists.local.add_point(m[j], xs[0][j], xs[1][j], xs[2][j], expansion.z);
                else lists.add_far(xs, m, j, expansion.z);
              }
          };
          for (const std::uint32_t p : pend[dg - 1]) traverse_subtree(nodes, p, descend, leaf);
          list_to_local(expansion, lists.local, prm_.quadrupole);
          // The sums over the whole lists at every target, then the near particles' softening
          // (gravity/group_sums.hpp).
          scratch.resize(gn);
          std::size_t nt = 0;
          for (std::uint32_t i = g0; i < g0 + gn; ++i)
            if (!targets || (*targets)[src_.origin[i]]) scratch.index[nt++] = i;
          const GroupTargets<S> tg = scratch.targets(xs, nt);
          group_sums(expansion, lists, tg, prm_.quadrupole);
          near_sums<Law>(lists.near(), tg, h);
          for (std::size_t k = 0; k < nt; ++k) {
            const auto o = static_cast<Eigen::Index>(src_.origin[scratch.index[k]]);
            out.a(0, o) = prm_.G * scratch.ax[k];
            out.a(1, o) = prm_.G * scratch.ay[k];
            out.a(2, o) = prm_.G * scratch.az[k];
            out.phi[static_cast<std::size_t>(o)] = prm_.G * scratch.phi[k];
          }
          c_multi += static_cast<long long>(flagged) * static_cast<long long>(lists.cells.size());
          c_direct += static_cast<long long>(flagged) * static_cast<long long>(lists.particles());
          c_local += static_cast<long long>(lists.local.size());
        };
        // The box k at depth d (above the groups): the nodes of its parent's pending list that
        // are accepted for its box and far from its centre join its expansion (the parent's
        // moved to its centre); the rest is left to its children.
        const auto refine = [&](const auto& self, std::uint32_t k, std::size_t d) -> void {
          const TreeNode<3>& q = nodes[k];
          if (q.skip == k + 1 || q.count <= prm_.group_size) return finish_group(k, d);
          LocalExpansion<local_order, S>& E = exps[d];
          const Frame f = frame_of(q, xs, E.z, a_old, relative);
          shift_local(exps[d - 1], E);
          std::vector<std::uint32_t>& left = pend[d];
          left.clear();
          box_list.clear();
          const auto split = [&](const TreeNode<3>& nd) {
            const auto j = static_cast<std::uint32_t>(&nd - nodes.data());
            const auto& mo = moments_[j];
            if (!accepted(nd, mo, q, f)) {
              // a node smaller than the box (or a leaf) is left whole to its children, a larger
              // one opened
              if (nd.skip == j + 1 || nd.count < q.count) left.push_back(j);
              else return true;
            } else if (f.far(mo.com[0], mo.com[1], mo.com[2], E.z)) box_list.add(mo, E.z);
            else left.push_back(j);
            return false;
          };
          for (const std::uint32_t p : pend[d - 1]) traverse_subtree(nodes, p, split, [](const TreeNode<3>&) {});
          list_to_local(E, box_list, prm_.quadrupole);
          c_local += static_cast<long long>(box_list.size());
          for (std::uint32_t c = k + 1; c < q.skip; c = nodes[c].skip) self(self, c, d + 1);
        };
#pragma omp for schedule(dynamic, 1)
        for (long long oo = 0; oo < no; ++oo) {
          const auto ok = static_cast<std::size_t>(oo);
          const TreeNode<3>& top = nodes[outer[ok]];
          if (targets) {
            bool any = false;
            for (std::uint32_t i = top.first; i < top.first + top.count && !any; ++i) any = (*targets)[src_.origin[i]];
            if (!any) continue;
          }
          // The outer node's walk starts from the whole tree, left open by a parent with no
          // far field; it goes down its boxes to its groups (it may itself be a group).
          pend[0].assign(1, 0);
          exps[0].F.fill(S(0));
          refine(refine, outer[ok], 1);
        }
      }
      n_multi += c_multi;
      n_direct += c_direct;
      n_local += c_local;
    };
    if (prm_.single_precision_far_field) run.template operator()<float>();
    else run.template operator()<S>();
    if (counts) *counts = {n_multi, n_direct, n_local};
    return out;
  }

  /// Bytes held: the tree, its copies of x and h, the sources and the node moments.
  std::size_t bytes() const {
    return tree_.bytes_total() + moments_.capacity() * sizeof(NodeMoments<S>) +
           src_.size() * (3 * sizeof(S) + 2 * sizeof(S) + sizeof(Index));
  }

 private:
  /// Order P of the local expansions (gravity/local_expansion.hpp): with local_ratio 0.2 its
  /// truncation leaves the errors of the multipoles unchanged (bench/README.md, "Self-gravity").
  /// A larger ratio is faster at the same alpha, but its truncation error then sets a floor
  /// that theta or alpha no longer lower; orders 4, 6 and 7 cost more at equal error.
  static constexpr int local_order = 5;
  static_assert(local_order == detail::dispatched_gravity_order,
                "src/simd/gravity_targets.cpp compiles the group sums for the walk's expansion order");
  /// Levels the walk keeps below an outer node: more than the octree's depth (its keys hold
  /// 21 levels in 3-D, tree/octree.hpp).
  static constexpr std::size_t max_depth = 64;

  /// A query box (a group or an outer node): its bounds, the squared distance beyond which a
  /// node goes into its local expansion, and its smallest previous |a| (relative criterion).
  struct Frame {
    Vec<3, S> lo, hi;
    S far2 = 0, amin = 0;
    bool far(S px, S py, S pz, const std::array<S, 3>& z) const {
      const S dx = px - z[0], dy = py - z[1], dz = pz - z[2];
      return dx * dx + dy * dy + dz * dz > far2;
    }
  };

  /// The frame of node q; z is set to the centre of its box.
  Frame frame_of(const TreeNode<3>& q, const S* const xs[3], std::array<S, 3>& z, const std::vector<S>& a_old,
                 bool relative) const {
    Frame f;
    for (int d = 0; d < 3; ++d) {
      f.lo[d] = S(q.lo[d]);
      f.hi[d] = S(q.hi[d]);
      z[static_cast<std::size_t>(d)] = S(0.5) * (f.lo[d] + f.hi[d]);
    }
    // a node at |R| > max |x_i - z| / local_ratio from the centre goes into the expansion
    S r2 = 0;
    for (std::uint32_t i = q.first; i < q.first + q.count; ++i) {
      S y2 = 0;
      for (int d = 0; d < 3; ++d) {
        const S y = xs[d][i] - z[static_cast<std::size_t>(d)];
        y2 += y * y;
      }
      r2 = std::max(r2, y2);
    }
    const S rho = prm_.local_ratio;
    f.far2 = rho > S(0) ? r2 / (rho * rho) : std::numeric_limits<S>::infinity();
    if (relative) {
      f.amin = std::numeric_limits<S>::infinity();
      for (std::uint32_t i = q.first; i < q.first + q.count; ++i) f.amin = std::min(f.amin, a_old[src_.origin[i]]);
      if (!(f.amin < std::numeric_limits<S>::infinity())) f.amin = 0;
    }
    return f;
  }

  /// The opening criterion (gravity/opening.hpp) of node nd (moments mo) for query node q.
  bool accepted(const TreeNode<3>& nd, const NodeMoments<S>& mo, const TreeNode<3>& q, const Frame& f) const {
    const S gap2 = box_gap2(nd, Vec<3, S>::Zero().eval(), f.lo, f.hi);
    const S hm = Law::support * S(std::max(nd.hmax, q.hmax));
    S d2 = 0;
    for (int d = 0; d < 3; ++d) {
      const S c = mo.com[d];
      const S e = std::max({f.lo[d] - c, c - f.hi[d], S(0)});
      d2 += e * e;
    }
    return accept_node(prm_, gap2, hm * hm, d2, mo.size, mo.mass, f.amin);
  }

  /// One thread's targets of a group and their sums (gravity/group_sums.hpp); the arrays keep
  /// their size across groups.
  struct TargetScratch {
    std::vector<std::uint32_t> index;
    std::vector<S> ax, ay, az, phi;
    void resize(std::size_t n) {
      if (index.size() >= n) return;
      index.resize(n);
      for (auto* v : {&ax, &ay, &az, &phi}) v->resize(n);
    }
    GroupTargets<S> targets(const S* const x[3], std::size_t n) {
      return {{x[0], x[1], x[2]}, index.data(), n, {ax.data(), ay.data(), az.data()}, phi.data()};
    }
  };

  GravityParams<S> prm_;
  Octree<3, S> tree_;
  GravitySources<S> src_;
  std::vector<NodeMoments<S>> moments_;
};

}  // namespace sph
