#pragma once
// The engine's neighbour finder: a 2^D-tree (binary tree, quadtree, octree for D = 1, 2, 3)
// over Morton-sorted particles, exact, open or periodic along any subset of axes. It implements
// tree/neighbour_query.hpp, the interface BruteForce implements, and is tested against it.
//
// Build (every step, so it is O(N) apart from the sort):
//   1. check the box and every particle (NaN or outside the box: InputError naming it);
//   2. Morton keys (tree/sfc.hpp), stable radix sort, and reorder the particle store itself
//      along the curve with P::permute, so that tree nodes are contiguous index ranges
//      [first, first + count) and neighbours are near in memory (Warren & Salmon 1993,
//      Supercomputing '93, 12, section 2);
//   3. split key ranges top down at the highest differing key digit (so chains of one-child
//      nodes never exist and the depth is bounded by the key's 63 / D digits, whatever the
//      clustering); a range of at most `bucket_size` particles, or of identical keys, is a leaf.
//   Nodes are stored flat in depth-first order; `skip` is the index just past a node's subtree,
//   so a walk needs no stack: open a node -> go to index + 1, prune it -> go to skip.
//   Each node keeps the tight bounding box of its particles (float, rounded outwards) and the
//   largest h inside it (rounded up), which is what the symmetric query prunes with.
//
// Queries. A pair (i, j, image k) is a neighbour when r_ij = (x_i - x_j) + k L has
//   |r_ij| < support h_i                   (gather, Query::gather)
//   |r_ij| < support max(h_i, h_j)          (symmetric, Query::symmetric)
// with k = 0 along open axes and every integer k along periodic ones (minimum image when the
// radius is below L/2; several images of one j when it is not, exactly as BruteForce). The
// decision is taken on r_ij^2 computed in S from the S coordinates, the same formula as the
// brute force; the float node boxes only prune, with a tolerance of a few ulps of the box
// coordinates, so they never drop a pair.
// for_all and neighbour_lists walk the tree once per group, the largest node of at most
// `group_size` particles (Barnes 1990, J. Comput. Phys. 87, 161: one walk serves a group of
// nearby particles). The walk lists the candidate leaves' particles as chunks of 8 consecutive
// particles (tree order), each with a precomputed bounding box; every particle of the group
// then culls those chunks against its own sphere and tests the survivors' particles exactly,
// eight at a time (tree/candidate_filter.hpp: AVX-512 when available, scalar otherwise), and
// f receives its hits (a NeighbourSpan) in candidate order, which depends on the tree alone.
#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"
#include "sph/core/page_allocator.hpp"
#include "sph/core/types.hpp"
#include "sph/tree/candidate_filter.hpp"
#include "sph/tree/neighbour_lists.hpp"
#include "sph/tree/neighbour_query.hpp"
#include "sph/tree/sfc.hpp"

namespace sph {

template <int D, class S = double>
  requires ValidDim<D> && std::is_floating_point_v<S>
class Octree {
 public:
  /// One node of the tree; particles [first, first + count) in tree (= store) order.
  struct Node {
    std::array<float, D> lo, hi;  ///< bounding box of the node's particles, rounded outwards
    float hmax;                   ///< largest h of the node's particles, rounded up
    std::uint32_t first, count;
    std::uint32_t skip;  ///< index of the first node after this subtree; a leaf has skip = self + 1
  };
  /// Wall time of the phases of the last build, in seconds.
  struct BuildTimings {
    double keys_s = 0, sort_s = 0, permute_s = 0, tree_s = 0;
    double total() const { return keys_s + sort_s + permute_s + tree_s; }
  };

  static constexpr std::size_t default_bucket_size = 64;
  static constexpr std::size_t default_group_size = 128;

  explicit Octree(std::size_t bucket_size = default_bucket_size, std::size_t group_size = default_group_size) {
    set_bucket_size(bucket_size);
    set_group_size(group_size);
  }

  /// Largest number of particles in a leaf (more only when they share one Morton cell).
  /// Takes effect at the next build.
  void set_bucket_size(std::size_t b) {
    if (b == 0 || b > (1u << 20))
      throw InputError(message("Octree: bucket size ", b, " must be in [1, 2^20]"));
    bucket_ = b;
  }
  std::size_t bucket_size() const { return bucket_; }
  /// for_all and neighbour_lists walk the tree once per group: the largest nodes of at most
  /// group_size particles (or a leaf, if larger). Takes effect at the next build.
  void set_group_size(std::size_t g) {
    if (g == 0 || g > (1u << 20))
      throw InputError(message("Octree: group size ", g, " must be in [1, 2^20]"));
    group_ = g;
  }
  std::size_t group_size() const { return group_; }

  /// Index the particles and reorder the store along the Morton curve: afterwards particle k
  /// of the store is the particle permutation()[k] of the store before the call.
  /// Throws InputError for a degenerate box, a position that is NaN or outside the box, or a
  /// smoothing length that is NaN, infinite or negative; the store is then left untouched and
  /// the tree empty.
  template <class P>
  void build(P& particles, const Box<D, S>& box) {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    clear();
    set_box(box);
    const std::size_t n = particles.h.size();
    if (static_cast<std::size_t>(particles.x.cols()) != n)
      throw InputError(message("Octree::build: ", particles.x.cols(), " positions but ", n, " smoothing lengths"));
    if (n > std::numeric_limits<std::uint32_t>::max() - 1)
      throw InputError(message("Octree::build: ", n, " particles, at most 2^32 - 2 supported"));
    const MortonMap<D, S> map(box);
    keys_.resize(n);
    // Keys in parallel; a bad particle is remembered (the lowest index, whatever the thread
    // count) and reported after the loop, since nothing may be thrown out of an OpenMP region.
    long long bad = static_cast<long long>(n);
#pragma omp parallel for schedule(static) reduction(min : bad)
    for (long long ii = 0; ii < static_cast<long long>(n); ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      std::array<std::uint64_t, D> c;
      bool ok = true;
      for (int d = 0; d < D; ++d) {
        const S xd = particles.x(d, static_cast<Eigen::Index>(i));
        ok = ok && xd >= box.lo[d] && xd <= box.hi[d];
        c[d] = ok ? map.cell_1d(d, xd) : 0;
      }
      const S hi = particles.h[i];
      ok = ok && hi >= 0 && std::isfinite(hi);
      if (!ok) bad = std::min(bad, ii);
      keys_[i] = {morton_encode<D>(c), static_cast<std::uint32_t>(i)};
    }
    if (bad < static_cast<long long>(n)) throw bad_particle(particles, static_cast<std::size_t>(bad));
    n_ = n;
    const auto t1 = clock::now();
    radix_sort(keys_, tmp_, D * morton_bits<D>);
    perm_.resize(n);
    bool identity = true;
    for (std::size_t k = 0; k < n; ++k) {
      perm_[k] = keys_[k].index;
      identity = identity && perm_[k] == k;
    }
    const auto t2 = clock::now();
    if (!identity) particles.permute(perm_);
    const auto t3 = clock::now();
    for (int d = 0; d < D; ++d) x_[d].resize(n);
    h_.resize(n);
#pragma omp parallel for schedule(static)
    for (long long k = 0; k < static_cast<long long>(n); ++k) {
      for (int d = 0; d < D; ++d) x_[d][static_cast<std::size_t>(k)] = particles.x(d, static_cast<Eigen::Index>(k));
      h_[static_cast<std::size_t>(k)] = particles.h[static_cast<std::size_t>(k)];
    }
    nodes_.clear();
    nodes_.reserve(4 * n / bucket_ + 16);
    groups_.clear();
    if (n > 0) build_node(0, static_cast<std::uint32_t>(n));
    build_chunks();
    leaf_count_ = 0;
    for (std::uint32_t k = 0; k < nodes_.size(); ++k) leaf_count_ += is_leaf(k);
    make_groups();
    // The keys are needed by the build alone: give their memory back (2 x 16 bytes a particle)
    // rather than keep it for the next build, so that it is not held during the walks.
    release(keys_);
    release(tmp_);
    const auto t4 = clock::now();
    const auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    timings_ = {sec(t0, t1), sec(t1, t2), sec(t2, t3), sec(t3, t4)};
  }

  /// The smoothing lengths changed, the positions did not: refresh the copy of h and every
  /// node's largest h. h is in store order, which after build() is the tree order.
  void refit_h(const std::vector<S>& h) {
    if (h.size() != n_)
      throw InputError(message("Octree::refit_h: ", h.size(), " smoothing lengths for ", n_, " particles"));
    for (std::size_t i = 0; i < n_; ++i)
      if (!(h[i] >= 0) || !std::isfinite(h[i]))
        throw InputError(message("Octree::refit_h: particle ", i, " has h = ", h[i],
                                 " (must be finite and non-negative)"));
    h_ = h;
    refit_chunk_h();
    for (std::size_t k = nodes_.size(); k-- > 0;) {
      Node& nd = nodes_[k];
      float hm = 0;
      if (is_leaf(static_cast<std::uint32_t>(k))) {
        S m = 0;
        for (std::uint32_t i = nd.first; i < nd.first + nd.count; ++i) m = std::max(m, h_[i]);
        hm = round_up(m);
      } else {
        for (std::uint32_t c = static_cast<std::uint32_t>(k) + 1; c < nd.skip; c = nodes_[c].skip)
          hm = std::max(hm, nodes_[c].hmax);
      }
      nd.hmax = hm;
    }
  }

  std::size_t size() const { return n_; }
  /// perm[k] = index, before the last build, of the particle now at k.
  const std::vector<Index>& permutation() const { return perm_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  std::size_t leaf_count() const { return leaf_count_; }
  /// The query groups of for_all: node indices, in particle order.
  const std::vector<std::uint32_t>& groups() const { return groups_; }
  const BuildTimings& timings() const { return timings_; }
  const Box<D, S>& box() const { return box_; }

  /// Bytes of the tree proper: nodes, group list, chunk boxes and the permutation of the last build.
  std::size_t bytes_of_tree() const {
    std::size_t b = nodes_.capacity() * sizeof(Node) + groups_.capacity() * sizeof(std::uint32_t) +
                    perm_.capacity() * sizeof(Index) + chunk_hmax_.capacity() * sizeof(float);
    for (int d = 0; d < D; ++d) b += (chunk_lo_[d].capacity() + chunk_hi_[d].capacity()) * sizeof(float);
    return b;
  }
  /// Everything the object holds: the tree and its sorted copies of x and h (the candidate loops
  /// read these); the key buffers of a build are released at its end.
  std::size_t bytes_total() const {
    std::size_t b = bytes_of_tree() + h_.capacity() * sizeof(S) +
                    (keys_.capacity() + tmp_.capacity()) * sizeof(KeyIndex);
    for (const auto& xd : x_) b += xd.capacity() * sizeof(S);
    return b;
  }

  /// f(j, r_ij, r^2) for every j and periodic image with |r_ij| < radius (i included).
  template <class F>
  void for_each_neighbour(Index i, S radius, F&& f) const {
    check_index(i, "for_each_neighbour");
    check_reach(radius, "for_each_neighbour", "radius");
    const auto same = [radius](auto) { return radius; };
    visit_one(i, radius, same, same, f);
  }
  /// f(j, r_ij, r^2) for every j and periodic image with |r_ij| < support max(h_i, h_j).
  template <class F>
  void for_each_neighbour_symmetric(Index i, S support, F&& f) const {
    check_index(i, "for_each_neighbour_symmetric");
    check_support(support, "for_each_neighbour_symmetric");
    check_reach(support * S(root_hmax()), "for_each_neighbour_symmetric", "support * max h");
    const S ri = support * h_[i];
    visit_one(
        i, std::max(ri, support * S(root_hmax())),
        [ri, support](const Node& nd) { return std::max(ri, support * S(nd.hmax)); },
        [this, support, hi = h_[i]](std::uint32_t j) { return support * std::max(hi, h_[j]); }, f);
  }

  /// f(i, j, r_ij, r^2) for every particle i and its neighbours under query q, in parallel
  /// (OpenMP) over query groups. All calls for one i come from one thread, in an order fixed by
  /// the tree alone, so per-particle sums in f do not depend on the thread count. f runs inside
  /// an OpenMP region and must not throw.
  template <class F>
  void for_all(S support, Query q, F&& f) const {
    struct None {};
    grouped_walk("for_all", support, q, [] { return None{}; }, [&f](None&, const NeighbourSpan<D, S>& s) {
      for (std::size_t k = 0; k < s.count; ++k) f(s.i, Index(s.j[k]), s.r_ij(k), s.r2[k]);
    });
  }

  /// The walk of for_all with per-thread state and a close per particle: ctx = make() once per
  /// thread, then for every particle i, on one thread, f(ctx, i, j, r_ij, r^2) for each of its
  /// neighbours in for_all's order followed by done(ctx, i). A loop that sums over i's
  /// neighbours keeps its sums in ctx and stores them in done, instead of updating arrays per
  /// pair. f and done run inside an OpenMP region and must not throw.
  template <class Make, class F, class Done>
  void for_all_particles(S support, Query q, Make&& make, F&& f, Done&& done) const {
    grouped_walk("for_all_particles", support, q, make, [&](auto& ctx, const NeighbourSpan<D, S>& s) {
      for (std::size_t k = 0; k < s.count; ++k) f(ctx, s.i, Index(s.j[k]), s.r_ij(k), s.r2[k]);
      done(ctx, s.i);
    });
  }

  /// The walk of for_all with per-thread state, all of a particle's neighbours at once:
  /// ctx = make() once per thread, then for every particle i, on one thread, f(ctx, span) with
  /// its neighbours in for_all's order (tree/neighbour_query.hpp). f runs inside an OpenMP
  /// region and must not throw.
  template <class Make, class F>
  void for_all_spans(S support, Query q, Make&& make, F&& f) const {
    grouped_walk("for_all_spans", support, q, make, f);
  }

  /// Compact neighbour lists for query q, in tree order of i and the order for_all visits;
  /// r_ij is stored too when with_rij (D more scalars per pair).
  NeighbourLists<D, S> neighbour_lists(S support, Query q, bool with_rij = false) const {
    check_support(support, "neighbour_lists");
    check_reach(support * S(root_hmax()), "neighbour_lists", "support * max h");
    NeighbourLists<D, S> out;
    out.offsets.assign(n_ + 1, 0);
    constexpr std::size_t per_item = 16;  // groups per work item: fixed, so the fill is deterministic
    const std::size_t nl = groups_.size(), nch = (nl + per_item - 1) / per_item;
    struct Part {
      std::vector<Index> j;
      std::vector<S> r2, rij;
    };
    std::vector<Part> parts(nch);
    dispatch(q, [&](auto sym, auto periodic) {
#pragma omp parallel
      {
        Scratch sc;
#pragma omp for schedule(dynamic, 1)
        for (long long c = 0; c < static_cast<long long>(nch); ++c) {
          Part& part = parts[static_cast<std::size_t>(c)];
          const std::size_t l1 = std::min(nl, (static_cast<std::size_t>(c) + 1) * per_item);
          for (std::size_t l = static_cast<std::size_t>(c) * per_item; l < l1; ++l)
            visit_group<decltype(sym)::value, decltype(periodic)::value>(
                groups_[l], support, sc, [&](const NeighbourSpan<D, S>& s) {
                  for (std::size_t k = 0; k < s.count; ++k) {
                    part.j.push_back(s.j[k]);
                    part.r2.push_back(s.r2[k]);
                    if (with_rij)
                      for (int d = 0; d < D; ++d) part.rij.push_back(s.rij[d][k]);
                  }
                  out.offsets[s.i + 1] += s.count;
                });
        }
      }
    });
    for (std::size_t i = 0; i < n_; ++i) out.offsets[i + 1] += out.offsets[i];
    const std::size_t m = out.offsets[n_];
    out.neighbours.resize(m);
    out.r2.resize(m);
    if (with_rij) out.rij.resize(D, static_cast<Eigen::Index>(m));
#pragma omp parallel for schedule(dynamic, 1)
    for (long long c = 0; c < static_cast<long long>(nch); ++c) {
      const Part& part = parts[static_cast<std::size_t>(c)];
      const std::size_t at = out.offsets[nodes_[groups_[static_cast<std::size_t>(c) * per_item]].first];
      std::copy(part.j.begin(), part.j.end(), out.neighbours.begin() + static_cast<std::ptrdiff_t>(at));
      std::copy(part.r2.begin(), part.r2.end(), out.r2.begin() + static_cast<std::ptrdiff_t>(at));
      if (with_rij) std::copy(part.rij.begin(), part.rij.end(), out.rij.data() + D * at);
    }
    return out;
  }

 private:
  // Per-thread buffers of the grouped walk: the candidate chunks of one group (structure of
  // arrays, see tree/candidate_filter.hpp) and the hits of one particle (j, r_ij, r^2).
  struct Scratch {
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
    detail::ChunkList<D, S> list() {
      const std::size_t m = chunk.size();
      if (kept.size() < m + 16) kept.resize(2 * m + 16);
      if (j.size() < detail::chunk_size * m + 16) {
        j.resize(2 * detail::chunk_size * m + 16);
        r2.resize(j.size());
        for (int d = 0; d < D; ++d) rij[d].resize(j.size());
      }
      detail::ChunkList<D, S> c;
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
    detail::Hits<D, S> hits() {
      detail::Hits<D, S> h;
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

  bool is_leaf(std::uint32_t k) const { return nodes_[k].skip == k + 1; }
  float root_hmax() const { return nodes_.empty() ? 0.f : nodes_[0].hmax; }

  // Query groups: the largest nodes of at most group_ particles, else leaves.
  void make_groups() {
    groups_.clear();
    for (std::uint32_t k = 0; k < nodes_.size();) {
      if (is_leaf(k) || nodes_[k].count <= group_) {
        groups_.push_back(k);
        k = nodes_[k].skip;
      } else {
        ++k;
      }
    }
  }

  // The empty tree (also what a failed build leaves).
  void clear() {
    n_ = leaf_count_ = 0;
    perm_.clear();
    nodes_.clear();
    groups_.clear();
    h_.clear();
    for (int d = 0; d < D; ++d) {
      x_[d].clear();
      chunk_lo_[d].clear();
      chunk_hi_[d].clear();
    }
    chunk_hmax_.clear();
  }

  void set_box(const Box<D, S>& box) {
    coord_scale_ = 0;
    for (int d = 0; d < D; ++d) {
      const S L = box.hi[d] - box.lo[d];
      if (!std::isfinite(box.lo[d]) || !std::isfinite(box.hi[d]) || !(L > 0) || !std::isfinite(L))
        throw InputError(message("Octree::build: box axis ", d, " is [", box.lo[d], ", ", box.hi[d],
                                 "] (needs finite lo < hi)"));
      L_[d] = L;
      coord_scale_ = std::max({coord_scale_, std::abs(box.lo[d]), std::abs(box.hi[d]), L});
    }
    box_ = box;
    periodic_ = box.any_periodic();
  }

  template <class P>
  static auto id_of(const P& particles, std::size_t i) {
    if constexpr (requires { particles.id[i]; }) return message(" (id ", particles.id[i], ")");
    else return std::string();
  }
  template <class P>
  InputError bad_particle(const P& particles, std::size_t i) const {
    for (int d = 0; d < D; ++d) {
      const S xd = particles.x(d, static_cast<Eigen::Index>(i));
      if (std::isnan(xd))
        return InputError(message("Octree::build: particle ", i, id_of(particles, i), " has coordinate x[", d,
                                  "] = NaN"));
      if (!(xd >= box_.lo[d] && xd <= box_.hi[d]))
        return InputError(message("Octree::build: particle ", i, id_of(particles, i), " has coordinate x[", d,
                                  "] = ", xd, ", outside the box [", box_.lo[d], ", ", box_.hi[d], "]"));
    }
    return InputError(message("Octree::build: particle ", i, id_of(particles, i), " has h = ", particles.h[i],
                              " (must be finite and non-negative)"));
  }
  // A search radius must be a number >= 0; along periodic axes it must also be finite and at most
  // max_images box lengths: every image within it is visited, as the brute force does, and there
  // are (2 r / L)^D of them per particle.
  static constexpr S max_images = 8;
  void check_reach(S r, const char* what, const char* name) const {
    if (!(r >= 0))
      throw InputError(message("Octree::", what, ": ", name, " = ", r, " (must be a number >= 0)"));
    for (int d = 0; d < D; ++d)
      if (box_.periodic[d] && !(r <= max_images * L_[d]))
        throw InputError(message("Octree::", what, ": ", name, " = ", r, " is more than ", max_images,
                                 " periodic box lengths along axis ", d, " (L = ", L_[d], ")"));
  }
  static void check_support(S support, const char* what) {
    if (!(support >= 0) || !std::isfinite(support))
      throw InputError(message("Octree::", what, ": support = ", support, " (must be finite and >= 0)"));
  }
  void check_index(Index i, const char* what) const {
    if (i >= n_) throw InputError(message("Octree::", what, ": particle ", i, " out of range (", n_, " particles)"));
  }

  // Float bounds that contain the S value (float(v) rounds to nearest; step outwards if needed).
  static float round_down(S v) {
    if (v < -S(std::numeric_limits<float>::max())) return -std::numeric_limits<float>::infinity();
    if (v > S(std::numeric_limits<float>::max())) return std::numeric_limits<float>::max();
    float f = static_cast<float>(v);
    if (S(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return f;
  }
  static float round_up(S v) {
    if (v > S(std::numeric_limits<float>::max())) return std::numeric_limits<float>::infinity();
    if (v < -S(std::numeric_limits<float>::max())) return -std::numeric_limits<float>::max();
    float f = static_cast<float>(v);
    if (S(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
  }

  // Node over keys_[first, first + count): leaf, or split at the highest key digit in which the
  // first and last keys differ (every child then is a non-empty contiguous range). Recursion depth
  // is at most the number of key digits, 63 / D.
  std::uint32_t build_node(std::uint32_t first, std::uint32_t count) {
    const auto self = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    const std::uint64_t k0 = keys_[first].key, k1 = keys_[first + count - 1].key;
    if (count <= bucket_ || k0 == k1) {
      std::array<S, D> lo, hi;
      S hm = 0;
      for (int d = 0; d < D; ++d) lo[d] = hi[d] = x_[d][first];
      for (std::uint32_t i = first; i < first + count; ++i) {
        for (int d = 0; d < D; ++d) {
          lo[d] = std::min(lo[d], x_[d][i]);
          hi[d] = std::max(hi[d], x_[d][i]);
        }
        hm = std::max(hm, h_[i]);
      }
      Node& nd = nodes_[self];
      for (int d = 0; d < D; ++d) {
        nd.lo[d] = round_down(lo[d]);
        nd.hi[d] = round_up(hi[d]);
      }
      nd.hmax = round_up(hm);
      nd.first = first;
      nd.count = count;
      nd.skip = self + 1;
      return self;
    }
    const int top = 63 - std::countl_zero(k0 ^ k1);
    const int shift = (top / D) * D;
    const std::uint32_t end = first + count;
    for (std::uint32_t b = first; b < end;) {
      const std::uint64_t prefix = keys_[b].key >> shift;
      const auto it = std::partition_point(keys_.begin() + b, keys_.begin() + end,
                                           [&](const KeyIndex& r) { return (r.key >> shift) == prefix; });
      const auto e = static_cast<std::uint32_t>(it - keys_.begin());
      build_node(b, e - b);
      b = e;
    }
    Node nd;
    nd.first = first;
    nd.count = count;
    nd.skip = static_cast<std::uint32_t>(nodes_.size());
    nd.lo = nodes_[self + 1].lo;
    nd.hi = nodes_[self + 1].hi;
    nd.hmax = 0;
    for (std::uint32_t c = self + 1; c < nd.skip; c = nodes_[c].skip) {
      for (int d = 0; d < D; ++d) {
        nd.lo[d] = std::min(nd.lo[d], nodes_[c].lo[d]);
        nd.hi[d] = std::max(nd.hi[d], nodes_[c].hi[d]);
      }
      nd.hmax = std::max(nd.hmax, nodes_[c].hmax);
    }
    nodes_[self] = nd;
    return self;
  }

  // Round-off allowance for pruning with reach up to rmax: the decision is made on r^2 in S; the
  // boxes only have to be conservative against errors of a few ulps of the coordinates, the
  // images and the radius.
  S tolerance(S rmax) const { return S(32) * std::numeric_limits<S>::epsilon() * (coord_scale_ + S(2) * rmax); }

  // Squared distance between the query box [qlo, qhi] and the image of node nd moved by -s.
  static S box_gap2(const Node& nd, const Vec<D, S>& s, const Vec<D, S>& qlo, const Vec<D, S>& qhi) {
    S g2 = 0;
    for (int d = 0; d < D; ++d) {
      const S g = std::max({(S(nd.lo[d]) - s[d]) - qhi[d], qlo[d] - (S(nd.hi[d]) - s[d]), S(0)});
      g2 += g * g;
    }
    return g2;
  }
  static void box_of(const Node& nd, Vec<D, S>& lo, Vec<D, S>& hi) {
    for (int d = 0; d < D; ++d) {
      lo[d] = S(nd.lo[d]);
      hi[d] = S(nd.hi[d]);
    }
  }

  // Call leaf(node, s) for every leaf and image shift s = k L (s_d = 0 on open axes) such that the
  // leaf's image, its box moved by -s, lies within reach(node) of the query box [qlo, qhi]; rmax
  // bounds reach over all nodes. Images of x_j are x_j - s, so that r_ij = (x_i - x_j) + s.
  template <class Reach, class Leaf>
  void walk(const Vec<D, S>& qlo, const Vec<D, S>& qhi, S rmax, Reach&& reach, Leaf&& leaf) const {
    if (nodes_.empty() || !(rmax >= 0)) return;  // callers have checked the radius (check_reach)
    const S tol = tolerance(rmax);
    const Node& root = nodes_[0];
    std::array<long long, D> kmin{}, kmax{};
    for (int d = 0; d < D; ++d) {
      if (!box_.periodic[d]) continue;
      const S r = rmax + tol, L = L_[d];
      kmin[d] = static_cast<long long>(std::ceil((S(root.lo[d]) - qhi[d] - r) / L)) - 1;
      kmax[d] = static_cast<long long>(std::floor((S(root.hi[d]) - qlo[d] + r) / L)) + 1;
    }
    const auto nn = static_cast<std::uint32_t>(nodes_.size());
    std::array<long long, D> k = kmin;
    while (true) {
      Vec<D, S> s;
      for (int d = 0; d < D; ++d) s[d] = S(k[d]) * L_[d];
      for (std::uint32_t c = 0; c < nn;) {
        const Node& nd = nodes_[c];
        const S r = reach(nd) + tol;
        if (box_gap2(nd, s, qlo, qhi) <= r * r) {
          if (nd.skip == c + 1) leaf(nd, s);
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

  // One particle's neighbours: a walk with the point x_i as query box, testing leaf particles
  // directly (no buffers, so concurrent calls are safe). Skipping chunks by their boxes here
  // measured slower: the scalar box tests cost more than the particle tests they save.
  template <class Reach, class Radius, class F>
  void visit_one(Index i, S rmax, Reach&& reach, Radius&& radius_of, F& f) const {
    Vec<D, S> xi;
    for (int d = 0; d < D; ++d) xi[d] = x_[d][i];
    walk(xi, xi, rmax, reach, [&](const Node& nd, const Vec<D, S>& s) {
      for (std::uint32_t j = nd.first; j < nd.first + nd.count; ++j) {
        Vec<D, S> rij;
        for (int d = 0; d < D; ++d) rij[d] = (xi[d] - x_[d][j]) + s[d];
        const S r2 = rij.squaredNorm();
        const S rad = radius_of(j);
        if (r2 < rad * rad) f(Index(j), std::as_const(rij), r2);
      }
    });
  }

  template <class G>
  void dispatch(Query q, G&& g) const {
    using T = std::true_type;
    using F = std::false_type;
    const bool sym = q == Query::symmetric;
    if (sym && periodic_) g(T{}, T{});
    else if (sym) g(T{}, F{});
    else if (periodic_) g(F{}, T{});
    else g(F{}, F{});
  }

  // for_all, for_all_particles and for_all_spans: every query group in parallel, per-thread
  // scratch and ctx, f(ctx, span) for each particle.
  template <class Make, class F>
  void grouped_walk(const char* name, S support, Query q, Make&& make, F&& f) const {
    check_support(support, name);
    check_reach(support * S(root_hmax()), name, "support * max h");
    dispatch(q, [&](auto sym, auto periodic) {
      const long long nl = static_cast<long long>(groups_.size());
#pragma omp parallel
      {
        Scratch sc;
        auto ctx = make();
        auto each = [&](const NeighbourSpan<D, S>& s) { f(ctx, s); };
#pragma omp for schedule(dynamic, 2)
        for (long long g = 0; g < nl; ++g)
          visit_group<decltype(sym)::value, decltype(periodic)::value>(groups_[static_cast<std::size_t>(g)], support,
                                                                       sc, each);
      }
    });
  }

  // The grouped walk. One tree walk for the group node g (reach: the largest support * h in it,
  // or in the candidate node for the symmetric query) lists the chunks of 8 particles of every
  // candidate leaf with their image shift; each particle of the group then culls and tests them
  // (tree/candidate_filter.hpp), and f(span) receives its hits in candidate order.
  template <bool Sym, bool Periodic, class F>
  void visit_group(std::uint32_t g, S support, Scratch& sc, F&& f) const {
    constexpr std::uint32_t cs = detail::chunk_size;
    const Node& grp = nodes_[g];
    Vec<D, S> qlo, qhi;
    box_of(grp, qlo, qhi);
    const S rg = support * S(grp.hmax);  // bounds support * h_i over the group
    const S rmax = Sym ? std::max(rg, support * S(root_hmax())) : rg;
    sc.clear();
    std::uint32_t last = std::numeric_limits<std::uint32_t>::max();
    Vec<D, S> last_s = Vec<D, S>::Zero();
    walk(
        qlo, qhi, rmax,
        [rg, support](const Node& nd) { return Sym ? std::max(rg, support * S(nd.hmax)) : rg; },
        [&](const Node& nd, const Vec<D, S>& s) {
          // Leaves come in particle order for each image, so a chunk shared with the previous
          // candidate leaf is the first one of this leaf.
          std::uint32_t c0 = nd.first / cs;
          const std::uint32_t c1 = (nd.first + nd.count - 1) / cs;
          if (c0 == last && s == last_s) ++c0;
          for (std::uint32_t c = c0; c <= c1; ++c) {
            for (int d = 0; d < D; ++d) {
              sc.lo[d].push_back(S(chunk_lo_[d][c]) - s[d]);
              sc.hi[d].push_back(S(chunk_hi_[d][c]) - s[d]);
              sc.shift[d].push_back(s[d]);
            }
            if constexpr (Sym) sc.reach.push_back(support * S(chunk_hmax_[c]));
            sc.chunk.push_back(c);
          }
          last = c1;
          last_s = s;
        });
    const detail::ChunkList<D, S> list = sc.list();
    detail::Positions<D, S> pos;
    for (int d = 0; d < D; ++d) pos.x[d] = x_[d].data();
    pos.h = h_.data();
    pos.n = n_;
    const S tol = tolerance(rmax);
    const detail::Hits<D, S> hits = sc.hits();
    for (std::uint32_t i = grp.first; i < grp.first + grp.count; ++i) {
      std::array<S, D> xi;
      for (int d = 0; d < D; ++d) xi[d] = x_[d][i];
      const std::size_t nh = detail::select_candidates<D, S, Sym, Periodic>(xi, h_[i], support, tol, list, pos,
                                                                             sc.kept.data(), hits);
      f(std::as_const(sc).span(Index(i), nh));
    }
  }

  // Bounding box and largest h of every chunk of 8 particles in tree order (float, rounded
  // outwards / up, like the node boxes).
  void build_chunks() {
    constexpr std::size_t cs = detail::chunk_size;
    const std::size_t nc = (n_ + cs - 1) / cs;
    for (int d = 0; d < D; ++d) {
      chunk_lo_[d].resize(nc);
      chunk_hi_[d].resize(nc);
    }
#pragma omp parallel for schedule(static)
    for (long long cc = 0; cc < static_cast<long long>(nc); ++cc) {
      const auto c = static_cast<std::size_t>(cc);
      const std::size_t e = std::min(n_, cs * c + cs);
      for (int d = 0; d < D; ++d) {
        S lo = x_[d][cs * c], hi = lo;
        for (std::size_t j = cs * c + 1; j < e; ++j) {
          lo = std::min(lo, x_[d][j]);
          hi = std::max(hi, x_[d][j]);
        }
        chunk_lo_[d][c] = round_down(lo);
        chunk_hi_[d][c] = round_up(hi);
      }
    }
    refit_chunk_h();
  }
  void refit_chunk_h() {
    constexpr std::size_t cs = detail::chunk_size;
    const std::size_t nc = (n_ + cs - 1) / cs;
    chunk_hmax_.resize(nc);
#pragma omp parallel for schedule(static)
    for (long long cc = 0; cc < static_cast<long long>(nc); ++cc) {
      const auto c = static_cast<std::size_t>(cc);
      const std::size_t e = std::min(n_, cs * c + cs);
      S hm = 0;
      for (std::size_t j = cs * c; j < e; ++j) hm = std::max(hm, h_[j]);
      chunk_hmax_[c] = round_up(hm);
    }
  }

  std::size_t n_ = 0, bucket_ = default_bucket_size, group_ = default_group_size, leaf_count_ = 0;
  Box<D, S> box_;
  Vec<D, S> L_ = Vec<D, S>::Ones();
  S coord_scale_ = 1;
  bool periodic_ = false;
  std::array<std::vector<S>, D> x_;  // positions in tree order, one array per axis
  std::vector<S> h_;
  std::vector<Index> perm_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> groups_;
  std::array<std::vector<float>, D> chunk_lo_, chunk_hi_;  // per chunk of 8 particles
  std::vector<float> chunk_hmax_;
  WorkVector<KeyIndex> keys_, tmp_;
  BuildTimings timings_;
};

}  // namespace sph
