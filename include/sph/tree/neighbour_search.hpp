#pragma once
// The neighbour queries of the tree (tree/octree.hpp), written on its one walk, traverse()
// (tree/traversal.hpp). Octree's query members call these; they read the tree's public data only.
//
// A pair (i, j, image k) is a neighbour when r_ij = (x_i - x_j) + k L has
//   |r_ij| < support h_i                   (gather, Query::gather)
//   |r_ij| < support max(h_i, h_j)          (symmetric, Query::symmetric)
// with k = 0 along open axes and every integer k along periodic ones (minimum image when the
// radius is below L/2; several images of one j when it is not, exactly as BruteForce). The
// decision is taken on r_ij^2 computed in S from the S coordinates, the same formula as the
// brute force; the float node boxes only prune, with the tree's tolerance, so they never drop a
// pair. The pruning rule: the walk opens a node (image shift s) when the gap between the query
// box and the node's image box is within reach(node) + tol, where reach is the radius
// (for_each_neighbour), support max(h_i, hmax_node) (for_each_neighbour_symmetric), or, for a
// group, support hmax_group (gather) and max(support hmax_group, support hmax_node) (symmetric).
//
// for_all and neighbour_lists walk the tree once per group, the largest node of at most
// `group_size` particles (Barnes 1990, J. Comput. Phys. 87, 161: one walk serves a group of
// nearby particles). The walk lists the candidate leaves' particles as chunks of 8 consecutive
// particles (curve order), each with a precomputed bounding box; every particle of the group
// then culls those chunks against its own sphere and tests the survivors' particles exactly,
// eight at a time (tree/candidate_filter.hpp: AVX-512 when available, scalar otherwise), and
// f receives its hits (a NeighbourSpan) in candidate order, which depends on the tree alone.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/core/particle_set.hpp"
#include "sph/core/types.hpp"
#include "sph/tree/candidate_filter.hpp"
#include "sph/tree/neighbour_lists.hpp"
#include "sph/tree/neighbour_query.hpp"
#include "sph/tree/traversal.hpp"

namespace sph {

namespace detail {

// Per-thread buffers of the grouped walk: the candidate chunks of one group (structure of
// arrays, see tree/candidate_filter.hpp) and the hits of one particle (j, r_ij, r^2).
template <int D, class S>
struct GroupScratch {
  std::array<std::vector<S>, D> lo, hi, shift, rij;
  std::vector<S> reach, r2;
  std::vector<std::uint32_t> chunk, kept, j;
  void clear() {
    for (int d = 0; d < D; ++d) {
      lo[d].clear();
      hi[d].clear();
      shift[d].clear();
    }
    reach.clear();
    chunk.clear();
  }
  ChunkList<D, S> list() {
    const std::size_t m = chunk.size();
    // Whole vectors of boxes for the cull: padding boxes lie beyond every reach.
    for (std::size_t k = m; k % chunk_size != 0; ++k) {
      for (int d = 0; d < D; ++d) {
        lo[d].push_back(std::numeric_limits<S>::max());
        hi[d].push_back(std::numeric_limits<S>::lowest());
        shift[d].push_back(S(0));
      }
      if (!reach.empty()) reach.push_back(S(0));  // only the symmetric query fills reach
      chunk.push_back(0);
    }
    if (kept.size() < m + 16) kept.resize(2 * m + 16);
    if (j.size() < chunk_size * m + 16) {
      j.resize(2 * chunk_size * m + 16);
      r2.resize(j.size());
      for (int d = 0; d < D; ++d) rij[d].resize(j.size());
    }
    ChunkList<D, S> c;
    for (int d = 0; d < D; ++d) {
      c.lo[d] = lo[d].data();
      c.hi[d] = hi[d].data();
      c.shift[d] = shift[d].data();
    }
    c.reach = reach.data();
    c.chunk = chunk.data();
    c.count = m;
    return c;
  }
  Hits<D, S> hits() {
    Hits<D, S> h;
    h.j = j.data();
    for (int d = 0; d < D; ++d) h.rij[d] = rij[d].data();
    h.r2 = r2.data();
    return h;
  }
  NeighbourSpan<D, S> span(Index i, std::size_t count) const {
    NeighbourSpan<D, S> s;
    s.i = i;
    s.count = count;
    s.j = j.data();
    for (int d = 0; d < D; ++d) s.rij[d] = rij[d].data();
    s.r2 = r2.data();
    return s;
  }
};

/// A reference to a callable f(span) of any type, called through a pointer: the grouped walk
/// (visit_group) is compiled once per tree and query kind instead of once per pass. The call is
/// made once per particle, not per pair.
template <int D, class S>
struct SpanRef {
  void (*call)(void*, const NeighbourSpan<D, S>&);
  void* f;
  template <class F>
  static SpanRef to(F& f) {
    return {[](void* p, const NeighbourSpan<D, S>& s) { (*static_cast<F*>(p))(s); }, &f};
  }
  void operator()(const NeighbourSpan<D, S>& s) const { call(f, s); }
};

}  // namespace detail

namespace neighbour_search {

// ---- argument checks ---------------------------------------------------------------------------

// A search radius must be a number >= 0; along periodic axes it must also be finite and at most
// max_images box lengths: every image within it is visited, as the brute force does, and there
// are (2 r / L)^D of them per particle.
template <class S>
inline constexpr S max_images = 8;

template <class Tree, class S = typename Tree::Scalar>
void check_reach(const Tree& t, S r, const char* what, const char* name) {
  if (!(r >= 0)) throw InputError(message("Octree::", what, ": ", name, " = ", r, " (must be a number >= 0)"));
  for (int d = 0; d < Tree::dim; ++d)
    if (t.box().periodic[d] && !(r <= max_images<S> * t.length()[d]))
      throw InputError(message("Octree::", what, ": ", name, " = ", r, " is more than ", max_images<S>,
                               " periodic box lengths along axis ", d, " (L = ", t.length()[d], ")"));
}
template <class S>
void check_support(S support, const char* what) {
  if (!(support >= 0) || !std::isfinite(support))
    throw InputError(message("Octree::", what, ": support = ", support, " (must be finite and >= 0)"));
}
template <class Tree>
void check_index(const Tree& t, Index i, const char* what) {
  if (i >= t.size())
    throw InputError(message("Octree::", what, ": particle ", i, " out of range (", t.size(), " particles)"));
}

// ---- the walk with the neighbour pruning rule -----------------------------------------------------

// Call leaf(node, s) for every leaf and image shift s such that the leaf's image, its box moved
// by -s, lies within reach(node) + tol of the query box [qlo, qhi]; rmax bounds reach over all
// nodes (tol = t.tolerance(rmax)).
template <class Tree, class S, class Reach, class Leaf>
void walk(const Tree& t, const Vec<Tree::dim, S>& qlo, const Vec<Tree::dim, S>& qhi, S rmax, Reach&& reach,
          Leaf&& leaf) {
  constexpr int D = Tree::dim;
  if (t.nodes().empty() || !(rmax >= 0)) return;  // callers have checked the radius (check_reach)
  const S tol = t.tolerance(rmax);
  traverse(
      t.nodes(), t.box(), qlo, qhi, rmax + tol,
      [&](const TreeNode<D>& nd, const Vec<D, S>& s) {
    const S r = reach(nd) + tol;
    return box_gap2(nd, s, qlo, qhi) <= r * r;
      },
      leaf);
}

// One particle's neighbours: a walk with the point x_i as query box, testing leaf particles
// directly (no buffers, so concurrent calls are safe). Skipping chunks by their boxes here
// measured slower: the scalar box tests cost more than the particle tests they save.
template <class Tree, class S, class Reach, class Radius, class F>
void visit_one(const Tree& t, Index i, S rmax, Reach&& reach, Radius&& radius_of, F& f) {
  constexpr int D = Tree::dim;
  std::array<const S*, D> x;
  for (int d = 0; d < D; ++d) x[d] = t.coordinates(d).data();
  Vec<D, S> xi;
  for (int d = 0; d < D; ++d) xi[d] = x[d][i];
  walk(t, xi, xi, rmax, reach, [&](const TreeNode<D>& nd, const Vec<D, S>& s) {
    for (std::uint32_t j = nd.first; j < nd.first + nd.count; ++j) {
      Vec<D, S> rij;
      for (int d = 0; d < D; ++d) rij[d] = (xi[d] - x[d][j]) + s[d];
      const S r2 = rij.squaredNorm();
      const S rad = radius_of(j);
      if (r2 < rad * rad) f(Index(j), std::as_const(rij), r2);
    }
  });
}

/// f(j, r_ij, r^2) for every j and periodic image with |r_ij| < radius (i included).
template <class Tree, class F>
void for_each_neighbour(const Tree& t, Index i, typename Tree::Scalar radius, F& f) {
  check_index(t, i, "for_each_neighbour");
  check_reach(t, radius, "for_each_neighbour", "radius");
  const auto same = [radius](auto) { return radius; };
  visit_one(t, i, radius, same, same, f);
}

/// f(j, r_ij, r^2) for every j and periodic image with |r_ij| < support max(h_i, h_j).
template <class Tree, class F>
void for_each_neighbour_symmetric(const Tree& t, Index i, typename Tree::Scalar support, F& f) {
  using S = typename Tree::Scalar;
  check_index(t, i, "for_each_neighbour_symmetric");
  check_support(support, "for_each_neighbour_symmetric");
  check_reach(t, support * S(t.root_hmax()), "for_each_neighbour_symmetric", "support * max h");
  const std::vector<S>& h = t.smoothing_lengths();
  const S ri = support * h[i];
  visit_one(
      t, i, std::max(ri, support * S(t.root_hmax())),
      [ri, support](const TreeNode<Tree::dim>& nd) { return std::max(ri, support * S(nd.hmax)); },
      [&h, support, hi = h[i]](std::uint32_t j) { return support * std::max(hi, h[j]); }, f);
}

// ---- the grouped walk ---------------------------------------------------------------------------

// g(sym, periodic) with both as std::integral_constant, so that the loops are compiled per case.
template <class Tree, class G>
void dispatch(const Tree& t, Query q, G&& g) {
  using T = std::true_type;
  using F = std::false_type;
  const bool sym = q == Query::symmetric;
  if (sym && t.periodic()) g(T{}, T{});
  else if (sym) g(T{}, F{});
  else if (t.periodic()) g(F{}, T{});
  else g(F{}, F{});
}

// One tree walk for the group node g (reach: the largest support * h in it, or in the candidate
// node for the symmetric query) lists the chunks of 8 particles of every candidate leaf with
// their image shift; each particle of the group then culls and tests them
// (tree/candidate_filter.hpp), and f(span) receives its hits in candidate order. Only the
// group's members of `set` are visited (the caller skips a group without any).
template <bool Sym, bool Periodic, class Tree, class S>
void visit_group(const Tree& t, std::uint32_t g, S support, const ParticleSet& set,
                 detail::GroupScratch<Tree::dim, S>& sc, detail::SpanRef<Tree::dim, S> f) {
  constexpr int D = Tree::dim;
  constexpr std::uint32_t cs = detail::chunk_size;
  const TreeNode<D>& grp = t.nodes()[g];
  Vec<D, S> qlo, qhi;
  for (int d = 0; d < D; ++d) {
    qlo[d] = S(grp.lo[d]);
    qhi[d] = S(grp.hi[d]);
  }
  const S rg = support * S(grp.hmax);  // bounds support * h_i over the group
  const S rmax = Sym ? std::max(rg, support * S(t.root_hmax())) : rg;
  sc.clear();
  std::array<const float*, D> clo, chi;
  for (int d = 0; d < D; ++d) {
    clo[d] = t.chunk_lo(d).data();
    chi[d] = t.chunk_hi(d).data();
  }
  const float* const chmax = t.chunk_hmax().data();
  std::uint32_t last = std::numeric_limits<std::uint32_t>::max();
  Vec<D, S> last_s = Vec<D, S>::Zero();
  walk(
      t, qlo, qhi, rmax, [rg, support](const TreeNode<D>& nd) { return Sym ? std::max(rg, support * S(nd.hmax)) : rg; },
      [&](const TreeNode<D>& nd, const Vec<D, S>& s) {
    // Leaves come in particle order for each image, so a chunk shared with the previous
    // candidate leaf is the first one of this leaf.
    std::uint32_t c0 = nd.first / cs;
    const std::uint32_t c1 = (nd.first + nd.count - 1) / cs;
    if (c0 == last && s == last_s) ++c0;
    for (std::uint32_t c = c0; c <= c1; ++c) {
      for (int d = 0; d < D; ++d) {
        sc.lo[d].push_back(S(clo[d][c]) - s[d]);
        sc.hi[d].push_back(S(chi[d][c]) - s[d]);
        sc.shift[d].push_back(s[d]);
      }
      if constexpr (Sym) sc.reach.push_back(support * S(chmax[c]));
      sc.chunk.push_back(c);
    }
    last = c1;
    last_s = s;
      });
  const detail::ChunkList<D, S> list = sc.list();
  detail::Positions<D, S> pos;
  for (int d = 0; d < D; ++d) pos.x[d] = t.coordinates(d).data();
  pos.h = t.smoothing_lengths().data();
  pos.n = t.size();
  const S tol = t.tolerance(rmax);
  const detail::Hits<D, S> hits = sc.hits();
  set.for_each_in(grp.first, grp.first + grp.count, [&](Index i) {
    std::array<S, D> xi;
    for (int d = 0; d < D; ++d) xi[d] = pos.x[d][i];
    const std::size_t nh =
        detail::select_candidates<D, S, Sym, Periodic>(xi, pos.h[i], support, tol, list, pos, sc.kept.data(), hits);
    f(std::as_const(sc).span(i, nh));
  });
}

// Every query group with a member of `set`, in parallel, per-thread scratch and ctx = make(),
// f(ctx, span) per member.
template <class Tree, class Make, class F>
void grouped_walk(const Tree& t, const char* name, typename Tree::Scalar support, Query q, const ParticleSet& set,
                  Make&& make, F&& f) {
  using S = typename Tree::Scalar;
  set.check(t.size(), name);
  check_support(support, name);
  check_reach(t, support * S(t.root_hmax()), name, "support * max h");
  dispatch(t, q, [&](auto sym, auto periodic) {
    const std::vector<std::uint32_t>& groups = t.groups();
    const long long nl = static_cast<long long>(groups.size());
    auto& fn = f;  // clang (16) cannot name the enclosing function's f inside the parallel region
#pragma omp parallel
    {
      detail::GroupScratch<Tree::dim, S> sc;
      auto ctx = make();
      auto each = [&](const NeighbourSpan<Tree::dim, S>& s) { fn(ctx, s); };
      const auto each_ref = detail::SpanRef<Tree::dim, S>::to(each);
#pragma omp for schedule(dynamic, 2)
      for (long long g = 0; g < nl; ++g) {
        const std::uint32_t gi = groups[static_cast<std::size_t>(g)];
        const TreeNode<Tree::dim>& grp = t.nodes()[gi];
        if (set.any_in(grp.first, grp.first + grp.count))
          visit_group<decltype(sym)::value, decltype(periodic)::value>(t, gi, support, set, sc, each_ref);
      }
    }
  });
}

/// f(ctx, span) for every member of `set`, ctx = make() per thread (Octree::for_spans).
template <class Tree, class Make, class F>
void for_spans(const Tree& t, const ParticleSet& set, typename Tree::Scalar support, Query q, Make&& make, F&& f) {
  grouped_walk(t, "for_spans", support, q, set, make, f);
}

/// f(i, j, r_ij, r^2) for every particle i and neighbour j (Octree::for_all).
template <class Tree, class F>
void for_all(const Tree& t, typename Tree::Scalar support, Query q, F&& f) {
  using S = typename Tree::Scalar;
  struct None {};
  grouped_walk(
      t, "for_all", support, q, ParticleSet{}, [] { return None{}; },
      [&f](None&, const NeighbourSpan<Tree::dim, S>& s) {
    for (std::size_t k = 0; k < s.count; ++k) f(s.i, Index(s.j[k]), s.r_ij(k), s.r2[k]);
      });
}

/// f(ctx, i, j, r_ij, r^2) for i's neighbours, then done(ctx, i) (Octree::for_all_particles).
template <class Tree, class Make, class F, class Done>
void for_all_particles(const Tree& t, typename Tree::Scalar support, Query q, Make&& make, F&& f, Done&& done) {
  using S = typename Tree::Scalar;
  grouped_walk(t, "for_all_particles", support, q, ParticleSet{}, make,
               [&](auto& ctx, const NeighbourSpan<Tree::dim, S>& s) {
    for (std::size_t k = 0; k < s.count; ++k) f(ctx, s.i, Index(s.j[k]), s.r_ij(k), s.r2[k]);
    done(ctx, s.i);
  });
}

/// Compact neighbour lists for query q, in the order of i and the order for_all visits
/// (Octree::neighbour_lists).
template <class Tree>
NeighbourLists<Tree::dim, typename Tree::Scalar> neighbour_lists(const Tree& t, typename Tree::Scalar support, Query q,
                                                                 bool with_rij) {
  constexpr int D = Tree::dim;
  using S = typename Tree::Scalar;
  check_support(support, "neighbour_lists");
  check_reach(t, support * S(t.root_hmax()), "neighbour_lists", "support * max h");
  const std::size_t n = t.size();
  const std::vector<std::uint32_t>& groups = t.groups();
  NeighbourLists<D, S> out;
  out.offsets.assign(n + 1, 0);
  constexpr std::size_t per_item = 16;  // groups per work item: fixed, so the fill is deterministic
  const std::size_t nl = groups.size(), nch = (nl + per_item - 1) / per_item;
  struct Part {
    std::vector<Index> j;
    std::vector<S> r2, rij;
  };
  std::vector<Part> parts(nch);
  dispatch(t, q, [&](auto sym, auto periodic) {
    // Locals of this lambda, not of the function, for the lambda inside the parallel region:
    // clang refuses the latter ("reference to local variable declared in enclosing function").
    const bool rij_too = with_rij;
    std::vector<std::size_t>& offsets = out.offsets;
#pragma omp parallel
    {
      detail::GroupScratch<D, S> sc;
#pragma omp for schedule(dynamic, 1)
      for (long long c = 0; c < static_cast<long long>(nch); ++c) {
        Part& part = parts[static_cast<std::size_t>(c)];
        const std::size_t l1 = std::min(nl, (static_cast<std::size_t>(c) + 1) * per_item);
        auto keep = [&](const NeighbourSpan<D, S>& s) {
          for (std::size_t k = 0; k < s.count; ++k) {
            part.j.push_back(s.j[k]);
            part.r2.push_back(s.r2[k]);
            if (rij_too)
              for (int d = 0; d < D; ++d) part.rij.push_back(s.rij[d][k]);
          }
          offsets[s.i + 1] += s.count;
        };
        for (std::size_t l = static_cast<std::size_t>(c) * per_item; l < l1; ++l)
          visit_group<decltype(sym)::value, decltype(periodic)::value>(t, groups[l], support, ParticleSet{}, sc,
                                                                       detail::SpanRef<D, S>::to(keep));
      }
    }
  });
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  const std::size_t m = out.offsets[n];
  out.neighbours.resize(m);
  out.r2.resize(m);
  if (with_rij) out.rij.resize(D, static_cast<Eigen::Index>(m));
#pragma omp parallel for schedule(dynamic, 1)
  for (long long c = 0; c < static_cast<long long>(nch); ++c) {
    const Part& part = parts[static_cast<std::size_t>(c)];
    const std::size_t at = out.offsets[t.nodes()[groups[static_cast<std::size_t>(c) * per_item]].first];
    std::copy(part.j.begin(), part.j.end(), out.neighbours.begin() + static_cast<std::ptrdiff_t>(at));
    std::copy(part.r2.begin(), part.r2.end(), out.r2.begin() + static_cast<std::ptrdiff_t>(at));
    if (with_rij) std::copy(part.rij.begin(), part.rij.end(), out.rij.data() + D * at);
  }
  return out;
}

}  // namespace neighbour_search

}  // namespace sph
