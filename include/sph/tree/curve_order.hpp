#pragma once
// The engine's ordering of the particle store along the Morton curve (tree/sfc.hpp), which the
// tree requires: after order_along_curve, particle k of the store has the k-th smallest key, so
// that every tree node is a contiguous index range [first, first + count) and neighbours are
// near in memory (Warren & Salmon 1993, Supercomputing '93, 12, section 2). The engine owns this
// step; a neighbour finder only reads positions and h in that order.
//
// Input checks (shared with Octree::build): the box must have finite lo < hi on every axis, and
// every particle a position inside the box (not NaN) and a finite h >= 0. A violation throws
// InputError naming the first bad particle (index, id when the store has ids) and the field,
// before anything is moved.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"
#include "sph/core/page_allocator.hpp"
#include "sph/core/types.hpp"
#include "sph/tree/sfc.hpp"

namespace sph {

namespace detail {

/// Wall time of the phases of order_along_curve, in seconds.
struct CurveOrderTimings {
  double keys_s = 0, sort_s = 0, permute_s = 0;
};

/// " (id N)" for a store with ids, "" otherwise.
template <class P>
std::string id_text(const P& particles, std::size_t i) {
  if constexpr (requires { particles.id[i]; }) return message(" (id ", particles.id[i], ")");
  else return std::string();
}

/// Throws unless every axis of the box has finite lo < hi (and a finite length).
template <int D, class S>
void check_curve_box(const char* who, const Box<D, S>& box) {
  for (int d = 0; d < D; ++d) {
    const S L = box.hi[d] - box.lo[d];
    if (!std::isfinite(box.lo[d]) || !std::isfinite(box.hi[d]) || !(L > 0) || !std::isfinite(L))
      throw InputError(message(who, ": box axis ", d, " is [", box.lo[d], ", ", box.hi[d], "] (needs finite lo < hi)"));
  }
}

/// The error for particle i, the first one that fails the checks (see the header comment).
template <int D, class S>
InputError bad_particle(const char* who, const VecArray<D, S>& x, const std::vector<S>& h, const Box<D, S>& box,
                        std::size_t i, const std::string& id) {
  for (int d = 0; d < D; ++d) {
    const S xd = x(d, static_cast<Eigen::Index>(i));
    if (std::isnan(xd)) return InputError(message(who, ": particle ", i, id, " has coordinate x[", d, "] = NaN"));
    if (!(xd >= box.lo[d] && xd <= box.hi[d]))
      return InputError(message(who, ": particle ", i, id, " has coordinate x[", d, "] = ", xd, ", outside the box [",
                                box.lo[d], ", ", box.hi[d], "]"));
  }
  return InputError(message(who, ": particle ", i, id, " has h = ", h[i], " (must be finite and non-negative)"));
}

/// keys[i] = {Morton key of x_i, i} for every particle, after checking the box and the counts
/// (those throw). Returns the index of the first particle that fails the checks, or n if none
/// does; the keys are then meaningless.
template <int D, class S, class Keys>
std::size_t curve_keys(const char* who, const VecArray<D, S>& x, const std::vector<S>& h, const Box<D, S>& box,
                       Keys& keys) {
  check_curve_box(who, box);
  const std::size_t n = h.size();
  if (static_cast<std::size_t>(x.cols()) != n)
    throw InputError(message(who, ": ", x.cols(), " positions but ", n, " smoothing lengths"));
  if (n > std::numeric_limits<std::uint32_t>::max() - 1)
    throw InputError(message(who, ": ", n, " particles, at most 2^32 - 2 supported"));
  const MortonMap<D, S> map(box);
  keys.resize(n);
  // In parallel; a bad particle is remembered (the lowest index, whatever the thread count) and
  // reported after the loop, since nothing may be thrown out of an OpenMP region.
  long long bad = static_cast<long long>(n);
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (long long ii = 0; ii < static_cast<long long>(n); ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::array<std::uint64_t, D> c;
    bool ok = true;
    for (int d = 0; d < D; ++d) {
      const S xd = x(d, static_cast<Eigen::Index>(i));
      ok = ok && xd >= box.lo[d] && xd <= box.hi[d];
      c[d] = ok ? map.cell_1d(d, xd) : 0;
    }
    const S hi = h[i];
    ok = ok && hi >= 0 && std::isfinite(hi);
    if (!ok) bad = std::min(bad, ii);
    keys[i] = {morton_encode<D>(c), static_cast<std::uint32_t>(i)};
  }
  return static_cast<std::size_t>(bad);
}

/// order_along_curve with the caller's buffers: afterwards keys[k] is the key of the particle now
/// at k and perm the permutation; timings, if given, receives the phase times. `who` prefixes
/// the error messages.
template <class P, int D, class S, class Keys>
void order_along_curve(P& particles, const Box<D, S>& box, const char* who, Keys& keys, Keys& tmp,
                       std::vector<Index>& perm, CurveOrderTimings* timings = nullptr) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const std::size_t bad = curve_keys(who, particles.x, particles.h, box, keys);
  if (bad < keys.size()) throw bad_particle(who, particles.x, particles.h, box, bad, id_text(particles, bad));
  const std::size_t n = keys.size();
  const auto t1 = clock::now();
  radix_sort(keys, tmp, D * morton_bits<D>);
  perm.resize(n);
  bool identity = true;
  for (std::size_t k = 0; k < n; ++k) {
    perm[k] = keys[k].index;
    identity = identity && perm[k] == k;
  }
  const auto t2 = clock::now();
  if (!identity) particles.permute(perm);
  const auto t3 = clock::now();
  if (timings) {
    const auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    *timings = {sec(t0, t1), sec(t1, t2), sec(t2, t3)};
  }
}

}  // namespace detail

/// Reorder the particle store along the Morton curve of `box`: Morton keys (tree/sfc.hpp), the
/// stable radix sort, then particles.permute(perm) unless perm is the identity. Returns perm:
/// perm[k] = index, before the call, of the particle now at k. Equal keys keep their order, so
/// a store already in curve order is left as it is.
/// Throws InputError for a degenerate box, a position that is NaN or outside the box, or an h
/// that is NaN, infinite or negative (naming the particle and the field); the store is then
/// untouched.
template <class P, int D, class S>
std::vector<Index> order_along_curve(P& particles, const Box<D, S>& box) {
  WorkVector<KeyIndex> keys, tmp;
  std::vector<Index> perm;
  detail::order_along_curve(particles, box, "order_along_curve", keys, tmp, perm);
  return perm;
}

}  // namespace sph
