// Adaptive smoothing lengths: h_i = eta (m_i/rho_i)^(1/D) solved with the summation density,
// checked against a density summed here over all pairs (and their periodic images), from
// starting guesses far too small and far too large.
// ctest-labels: unit
#include <catch2/catch.hpp>

#include <atomic>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/particles.hpp"
#include "sph/kernels.hpp"
#include "sph/physics/smoothing_length.hpp"
#include "sph/tree/brute_force.hpp"
#include "sph/tree/octree.hpp"

namespace test_smoothing_length {

using namespace sph;

namespace {

/// rho_i(h) = sum_j m_j W(|r_ij|, h) over all j and images k in {-1, 0, 1}^D along periodic
/// axes (enough when support * h < L).
template <class K, int D>
double all_pairs_density(const Particles<D>& p, const Box<D>& box, std::size_t i, double h) {
  const Vec<D, double> L = box.length();
  double rho = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    std::array<int, D> k;
    for (int d = 0; d < D; ++d) k[d] = box.periodic[d] ? -1 : 0;
    while (true) {
      Vec<D, double> r = p.x.col(static_cast<Eigen::Index>(i)) - p.x.col(static_cast<Eigen::Index>(j));
      for (int d = 0; d < D; ++d) r[d] += k[d] * L[d];
      rho += p.m[j] * K::W(r.norm(), h);
      int d = 0;
      for (; d < D; ++d) {
        if (box.periodic[d] && ++k[d] <= 1) break;
        if (box.periodic[d]) k[d] = -1;
      }
      if (d == D) break;
    }
  }
  return rho;
}

template <class K, int D>
void check_converged(Particles<D> p, const Box<D>& box, double h0, double eta) {
  for (auto& h : p.h) h = h0;
  BruteForce<D> bf;
  bf.build(p, box);
  SmoothingLengthParams<double> prm;
  prm.eta = eta;
  // The callback runs on the OpenMP threads of the solver: count atomically.
  std::atomic<std::size_t> calls{0};
  solve_density_h<K>(p, bf, prm, [&](Index, const auto&, double) { ++calls; });
  CHECK(calls.load() == p.size());
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = all_pairs_density<K, D>(p, box, i, p.h[i]);
    const double target = eta * std::pow(p.m[i] / rho, 1.0 / D);
    worst = std::max(worst, std::abs(target - p.h[i]) / p.h[i]);
    REQUIRE(p.rho[i] == Approx(rho).epsilon(1e-12));
  }
  INFO(K::name << " D = " << D << " N = " << p.size() << " start h = " << h0
               << ": worst |h - eta (m/rho)^(1/D)|/h = " << worst);
  CHECK(worst <= 1e-5);
}

template <int D>
Particles<D> random_set(std::size_t n, unsigned seed, double lo, double hi) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(lo, hi);
  Particles<D> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) p.x(d, static_cast<Eigen::Index>(i)) = U(rng);
    p.m[i] = 1.0 / double(n) * (1 + 0.5 * (U(rng) - lo) / (hi - lo));  // unequal masses
    p.h[i] = 1;
  }
  return p;
}

template <int D>
Particles<D> lattice_set(int n) {
  long long total = 1;
  for (int d = 0; d < D; ++d) total *= n;
  Particles<D> p(static_cast<std::size_t>(total));
  std::array<int, D> c{};
  for (long long k = 0; k < total; ++k) {
    for (int d = 0; d < D; ++d) p.x(d, k) = (c[d] + 0.5) / n;
    for (int d = 0; d < D; ++d) {
      if (++c[d] < n) break;
      c[d] = 0;
    }
    p.m[static_cast<std::size_t>(k)] = 1.0 / double(total);
    p.h[static_cast<std::size_t>(k)] = 1;
  }
  return p;
}

template <int D>
Box<D> unit_box(bool periodic) {
  Box<D> b;
  b.periodic.fill(periodic);
  return b;
}

}  // namespace

TEST_CASE(
    "h converges to 1e-5 relative on periodic lattices from starts 100 times too small or up to 16 times too large") {
  check_converged<CubicSpline<1>, 1>(lattice_set<1>(64), unit_box<1>(true), 1e-4, 1.2);
  check_converged<CubicSpline<1>, 1>(lattice_set<1>(64), unit_box<1>(true), 0.3, 1.2);
  check_converged<CubicSpline<2>, 2>(lattice_set<2>(16), unit_box<2>(true), 1e-3, 1.2);
  check_converged<WendlandC2<2>, 2>(lattice_set<2>(16), unit_box<2>(true), 0.2, 1.5);
  check_converged<CubicSpline<3>, 3>(lattice_set<3>(8), unit_box<3>(true), 1e-3, 1.2);
  check_converged<Gaussian<3>, 3>(lattice_set<3>(8), unit_box<3>(true), 0.25, 1.2);
}

TEST_CASE("h converges to 1e-5 relative on random sets with unequal masses in open and periodic boxes") {
  for (bool periodic : {false, true}) {
    check_converged<CubicSpline<1>, 1>(random_set<1>(200, 1, 0, 1), unit_box<1>(periodic), 1e-5, 1.2);
    check_converged<CubicSpline<2>, 2>(random_set<2>(400, 2, 0, 1), unit_box<2>(periodic), 0.3, 1.2);
    check_converged<WendlandC4<3>, 3>(random_set<3>(500, 3, 0, 1), unit_box<3>(periodic), 1e-3, 1.6);
    check_converged<CubicSpline<3>, 3>(random_set<3>(500, 4, 0, 1), unit_box<3>(periodic), 0.3, 1.2);
  }
}

TEST_CASE("the neighbour cache holds every neighbour inside the support from starts near and off the solution") {
  // The octree gathers within cache_margin * support * h (the h it was built with); the cache keeps
  // those within keep_margin * support * h_start, and a particle whose h outgrows that is gathered
  // again. Starts 3 % and 10 % too small need the second gather; either way the density the caller
  // sums over the cache at the converged h is the all-pairs one, and h solves h = eta (m/rho)^(1/3).
  using K = CubicSpline<3>;
  const auto box = unit_box<3>(true);
  Particles<3> solved = random_set<3>(400, 5, 0, 1);
  {
    BruteForce<3> bf;
    bf.build(solved, box);
    solve_density_h<K>(solved, bf, SmoothingLengthParams<double>{}, [](Index, const auto&, double) {});
  }
  for (double keep : {1.0, 1.02})
    for (double f : {1.0, 0.99, 0.97, 0.9, 1.05}) {
      Particles<3> q = solved;
      Octree<3> tree;
      tree.build(q, box);  // reorders q, with the solved h
      SmoothingLengthParams<double> prm;
      prm.keep_margin = keep;
      std::vector<double> cache_rho(q.size(), -1);
      solve_density_h<K>(
          q, tree, prm,
          [&](Index i, const auto& cache, double h) {
        double rho = 0;
        for (const auto& e : cache) rho += e.m * K::W(e.r, h);
        cache_rho[i] = rho;
          },
          [&](Index i) { return f * q.h[i]; });
      double worst = 0;
      for (std::size_t i = 0; i < q.size(); ++i) {
        INFO("keep_margin " << keep << ", start " << f << " h, particle " << i);
        const double rho = all_pairs_density<K, 3>(q, box, i, q.h[i]);
        REQUIRE(cache_rho[i] == Approx(rho).epsilon(1e-12));
        REQUIRE(q.rho[i] == Approx(rho).epsilon(1e-12));
        worst = std::max(worst, std::abs(prm.eta * std::cbrt(q.m[i] / rho) - q.h[i]) / q.h[i]);
      }
      INFO("keep_margin " << keep << ", start " << f << " h: worst |h - eta (m/rho)^(1/3)|/h = " << worst);
      CHECK(worst <= 1e-7);
    }
}

TEST_CASE("eta = 1.2 gives about 58 neighbours inside 2h for M4 on a 3-D lattice") {
  auto p = lattice_set<3>(10);
  const auto box = unit_box<3>(true);
  BruteForce<3> bf;
  bf.build(p, box);
  SmoothingLengthParams<double> prm;
  solve_density_h<CubicSpline<3>>(p, bf, prm, [](Index, const auto&, double) {});
  double total = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    bf.for_each_neighbour(i, 2 * p.h[i], [&](Index, const auto&, double) { total += 1; });
  // 4/3 pi (2 eta)^3 = 57.9 on average (PHYSICS.md); a lattice counts whole shells
  CHECK(total / double(p.size()) == Approx(4.0 / 3.0 * M_PI * std::pow(2.4, 3)).epsilon(0.1));
}

TEST_CASE("a particle whose h cannot converge is reported with its index, id and position") {
  auto p = random_set<3>(100, 5, 0, 1);
  p.id[0] = 4242;
  const auto box = unit_box<3>(true);
  BruteForce<3> bf;
  bf.build(p, box);
  SmoothingLengthParams<double> prm;
  prm.max_iterations = 2;
  for (auto& h : p.h) h = 1e-4;  // far too small: two iterations cannot reach the root
  CHECK_THROWS_MATCHES(solve_density_h<CubicSpline<3>>(p, bf, prm, [](Index, const auto&, double) {}), InstabilityError,
                       Catch::Matchers::Predicate<InstabilityError>(
                           [](const InstabilityError& e) {
    const std::string w = e.what();
    return w.find("did not converge for particle 0 (id 4242) at x = (") != std::string::npos &&
           w.find("after 2 iterations") != std::string::npos;
                           },
                           "names particle 0, id 4242, position and iterations"));
}

TEST_CASE("smoothing-length parameters out of range are refused") {
  SmoothingLengthParams<double> prm;
  prm.eta = -1;
  CHECK_THROWS_WITH(prm.validate(), Catch::Contains("eta = -1"));
  prm = {};
  prm.tolerance = 0;
  CHECK_THROWS_WITH(prm.validate(), Catch::Contains("tolerance"));
  prm = {};
  prm.cache_margin = 0.5;
  CHECK_THROWS_WITH(prm.validate(), Catch::Contains("cache_margin"));
  prm = {};
  prm.keep_margin = 0.5;
  CHECK_THROWS_WITH(prm.validate(), Catch::Contains("keep_margin = 0.5"));
}

}  // namespace test_smoothing_length
