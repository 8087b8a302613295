// ctest-labels: unit
// The neighbour filter (tree/candidate_filter-inl.hpp) on every instruction set compiled into
// this binary that this CPU runs (run-time dispatch, src/simd/candidate_filter_targets.cpp):
// each finds exactly the neighbours of the all-pairs oracle (tree/brute_force.hpp), and all of
// them give the same hits in the same order with the same bits of r_ij and r^2, for D = 1, 2, 3,
// double and float, open and periodic boxes, the gather and the symmetric query, and particle
// counts that leave the last chunk of 8 partly filled.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "simd_test_support.hpp"
#include "sph/core/particles.hpp"
#include "sph/tree/brute_force.hpp"
#include "sph/tree/candidate_filter.hpp"
#include "sph/tree/octree.hpp"

#if defined(SPH_SIMD_DISPATCH)
#include <hwy/targets.h>  // HWY_TARGETS, HWY_STATIC_TARGET, SupportedTargets
#endif

namespace test_simd_targets {

#if defined(SPH_SIMD_DISPATCH)
namespace {

using sph::Index;
using sph::Query;

template <int D, class S>
using Store = sph::Particles<D, S, sph::Fields{.energy = false}>;

// One particle's hits: j and the bit patterns of r_ij and r^2, in the filter's order.
template <int D, class S>
using Hit = std::array<std::uint64_t, D + 2>;

template <class S>
std::uint64_t bits_of(S v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof(S));
  return b;
}

template <int D, class S, class Finder>
std::vector<std::vector<Hit<D, S>>> hits(const Finder& finder, std::size_t n, S support, Query q) {
  std::vector<std::vector<Hit<D, S>>> out(n);
  finder.for_all_spans(
      support, q, [] { return 0; },
      [&](int&, const sph::NeighbourSpan<D, S>& s) {
    for (std::size_t k = 0; k < s.count; ++k) {
      Hit<D, S> h;
      h[0] = s.j[k];
      for (int d = 0; d < D; ++d) h[1 + d] = bits_of(s.rij[d][k]);
      h[D + 1] = bits_of(s.r2[k]);
      out[s.i].push_back(h);
    }
      });
  return out;
}

template <int D, class S>
Store<D, S> random_set(std::size_t n, S ngb, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Store<D, S> p;
  const double unit_ball = D == 1 ? 2.0 : D == 2 ? 3.141592653589793 : 4.18879020478639;
  for (std::size_t i = 0; i < n; ++i) {
    sph::Vec<D, S> x;
    for (int d = 0; d < D; ++d) x[d] = S(u(rng));
    // h spread by a factor 4 about the value that gives ngb neighbours within 2 h
    const double h = 0.5 * std::pow(double(ngb) / (unit_ball * double(n)), 1.0 / D) * (0.5 + 1.5 * u(rng));
    p.append(x, sph::Vec<D, S>::Zero(), S(1), S(h));
  }
  return p;
}

template <int D, class S>
void same_on_every_target(std::size_t n, bool periodic, std::uint64_t seed) {
  const S support = 2;
  sph::Box<D, S> box;
  box.lo = sph::Vec<D, S>::Zero();
  box.hi = sph::Vec<D, S>::Ones();
  box.periodic.fill(periodic);
  auto p = random_set<D, S>(n, S(12 * D), seed);
  sph::Octree<D, S> tree;
  tree.build(p, box);  // reorders p into the tree's order
  sph::BruteForce<D, S> bf;
  bf.build(p, box);
  const std::vector<std::string> targets = sph::test::runnable_simd_targets();
  REQUIRE(!targets.empty());
  for (const Query q : {Query::gather, Query::symmetric}) {
    INFO("D = " << D << ", " << (sizeof(S) == 8 ? "double" : "float") << ", n = " << n << ", periodic " << periodic
                << ", " << (q == Query::gather ? "gather" : "symmetric"));
    const auto oracle = hits<D, S>(bf, p.size(), support, q);
    std::vector<std::vector<Hit<D, S>>> first;
    for (const std::string& t : targets) {
      INFO("instruction set " << t);
      REQUIRE(sph::detail::use_simd_target(t));
      REQUIRE(std::string(sph::detail::simd_target()) == t);
      const auto ours = hits<D, S>(tree, p.size(), support, q);
      std::size_t pairs = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        std::vector<std::uint64_t> a, b;
        for (const auto& h : ours[i]) a.push_back(h[0]);
        for (const auto& h : oracle[i]) b.push_back(h[0]);
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        if (a != b) FAIL("particle " << i << ": " << a.size() << " neighbours, the oracle " << b.size());
        pairs += a.size();
      }
      CHECK(pairs > 4 * p.size());  // not a vacuous comparison
      if (first.empty()) first = ours;
      else REQUIRE(ours == first);  // same order, same bits
    }
  }
  REQUIRE(sph::detail::use_simd_target(targets.front()));  // back to the default
}

}  // namespace

TEST_CASE("the neighbour filter gives the oracle's neighbours, with the same bits, on every SIMD target", "[simd]") {
  const auto targets = sph::test::runnable_simd_targets();
  std::string list;
  for (const auto& t : targets) list += t + " ";
  INFO("runnable instruction sets: " << list);
  // The binary runs its baseline (HWY_STATIC_TARGET) and any compiled target better than it that
  // the CPU has (Highway numbers better targets with lower bits). A portable build on any x86-64
  // or aarch64 CPU with vectors beyond the baseline has at least two; a build for one CPU
  // (-march=native: the native preset) may have its baseline alone, with nothing to compare.
  const long long better = static_cast<long long>(hwy::SupportedTargets()) & static_cast<long long>(HWY_TARGETS) &
                           (static_cast<long long>(HWY_STATIC_TARGET) - 1);
  if (better != 0) CHECK(targets.size() >= 2);
  else WARN("the CPU runs no compiled target beyond this build's baseline (-march=native?): nothing to compare");
  for (const bool periodic : {false, true}) {
    same_on_every_target<1, double>(301, periodic, 1);
    same_on_every_target<2, double>(997, periodic, 2);
    same_on_every_target<3, double>(1499, periodic, 3);
    same_on_every_target<3, float>(1203, periodic, 4);
  }
}

TEST_CASE("an instruction set the binary lacks is refused and the filter keeps its target", "[simd]") {
  const std::string before = sph::detail::simd_target();
  CHECK_FALSE(sph::detail::use_simd_target("no-such-target"));
  CHECK(std::string(sph::detail::simd_target()) == before);
}
#endif

}  // namespace test_simd_targets
