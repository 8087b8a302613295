// The gravity tree walk (gravity/tree_gravity.hpp) against the all-pairs oracle with the same
// softened law (gravity/direct.hpp), on 10^4 particles of three kinds: a Plummer sphere, a
// uniform sphere and two clustered spheres of very different density. The uniform sphere's
// total potential is also compared with -3/5 G M^2 / R, within the sampling error derived in
// that case. The thread count does not change the result.
// ctest-labels: unit gravity
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "gravity_test_support.hpp"
#include "sph/gravity/direct.hpp"
#include "sph/gravity/tree_gravity.hpp"
#include "sph/ics/spheres.hpp"
#include "sph/kernels/cubic_spline.hpp"

namespace test_gravity_tree {

namespace {

using Kernel = sph::CubicSpline<3>;
using Law = sph::SoftenedGravity<Kernel>;

sph::GravitySources<double> sources_of(const sph::ics::SpherePoints& s, double epsilon) {
  return sph::test::equally_softened<Kernel>(s, epsilon);
}

/// Plummer sphere, 10^4 particles, epsilon = 0.01 (Henon units).
sph::GravitySources<double> plummer() { return sources_of(sph::ics::plummer_sphere(10000, 11), 0.01); }

/// Uniform sphere R = M = 1, 10^4 particles, epsilon = 0.01.
sph::GravitySources<double> uniform() { return sources_of(sph::ics::uniform_sphere(10000, 1.0, 1.0, 12), 0.01); }

/// Two clustered spheres of very different density (gravity_test_support.hpp), epsilon = 0.005.
sph::GravitySources<double> clustered() { return sph::test::two_clustered_spheres<Kernel>(13, 14); }

struct Errors {
  double p50, p99, max;
};

Errors force_errors(const sph::GravityField<double>& tree, const sph::GravityField<double>& exact) {
  const auto n = exact.a.cols();
  std::vector<double> e(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    e[std::size_t(i)] = (tree.a.col(i) - exact.a.col(i)).norm() / exact.a.col(i).norm();
  std::sort(e.begin(), e.end());
  const auto at = [&](double q) { return e[std::min(e.size() - 1, std::size_t(q * double(e.size())))]; };
  return {at(0.5), at(0.99), e.back()};
}

sph::GravityField<double> tree_field(const sph::GravitySources<double>& src, double theta, bool quadrupole = true) {
  sph::GravityParams<double> prm;
  prm.theta = theta;
  prm.quadrupole = quadrupole;
  sph::TreeGravity<Kernel> tg(prm);
  tg.build(src);
  return tg.compute();
}

double total_potential(const sph::GravityField<double>& f, const sph::GravitySources<double>& src) {
  long double w = 0;
  for (std::size_t i = 0; i < src.size(); ++i) w += 0.5L * src.m[i] * f.phi[i];
  return double(w);
}

void check_accuracy(const char* name, const sph::GravitySources<double>& src) {
  const auto exact = sph::direct_gravity<Kernel>(src, 1.0);
  const auto e = force_errors(tree_field(src, 0.5), exact);
  INFO(name << ", theta = 0.5, quadrupoles: relative force error p50 = " << e.p50 << ", p99 = " << e.p99
            << ", max = " << e.max);
  CHECK(e.p99 <= 2e-3);
  CHECK(e.max <= 2e-2);
}

}  // namespace

TEST_CASE("tree gravity of a Plummer sphere matches direct summation at theta 0.5", "[gravity][tree]") {
  check_accuracy("Plummer", plummer());
}

TEST_CASE("tree gravity of a uniform sphere matches direct summation at theta 0.5", "[gravity][tree]") {
  check_accuracy("uniform sphere", uniform());
}

TEST_CASE("tree gravity of two clustered spheres matches direct summation at theta 0.5", "[gravity][tree]") {
  check_accuracy("two clustered spheres", clustered());
}

TEST_CASE("tree force error falls as a power of theta, faster with quadrupoles", "[gravity][tree]") {
  // Truncating the expansion after the quadrupole leaves the octupole, of relative size
  // (l/d)^3 <~ theta^3; after the monopole, the quadrupole, (l/d)^2 (the dipole about the
  // centre of mass vanishes). The fitted exponents of the p99 error must show that order.
  const auto src = plummer();
  const auto exact = sph::direct_gravity<Kernel>(src, 1.0);
  const std::vector<double> thetas = {0.3, 0.4, 0.5, 0.7, 1.0};
  const auto fit = [&](bool quadrupole) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    std::vector<double> p99;
    for (double th : thetas) {
      const double e = force_errors(tree_field(src, th, quadrupole), exact).p99;
      p99.push_back(e);
      const double x = std::log(th), y = std::log(e);
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    const double n = double(thetas.size());
    for (std::size_t k = 1; k < p99.size(); ++k) CHECK(p99[k] > p99[k - 1]);
    return std::pair{(n * sxy - sx * sy) / (n * sxx - sx * sx), p99};
  };
  const auto [pq, eq] = fit(true);
  const auto [pm, em] = fit(false);
  INFO("p99 error ~ theta^p: quadrupole p = " << pq << " (p99 at theta 0.3 ... 1: " << eq[0] << " " << eq[1] << " "
                                              << eq[2] << " " << eq[3] << " " << eq[4] << "), monopole p = " << pm
                                              << " (" << em[0] << " ... " << em[4] << ")");
  CHECK(pq > 2.5);
  CHECK(pm > 1.5);
  CHECK(pq > pm + 0.5);
  CHECK(eq[2] < 0.5 * em[2]);  // at theta 0.5, the quadrupole more than halves the error
}

TEST_CASE("the relative opening criterion meets the same targets and its error falls with alpha", "[gravity][tree]") {
  // GADGET-2's criterion accepts a node when its monopole's share of the force, G M l^2 / d^4,
  // is below alpha |a_old|; with |a_old| the exact |a| (as after a first evaluation), the
  // error is then bounded relative to each particle's own acceleration, and falls with alpha.
  const auto run = [](const char* name, const sph::GravitySources<double>& src) {
    const auto exact = sph::direct_gravity<Kernel>(src, 1.0);
    std::vector<double> a_old(src.size());
    for (std::size_t i = 0; i < src.size(); ++i) a_old[i] = exact.a.col(Eigen::Index(i)).norm();
    double previous = 0;
    for (double alpha : {0.01, 0.0025, 0.0005}) {
      sph::GravityParams<double> prm;
      prm.criterion = sph::OpeningCriterion::relative;
      prm.alpha = alpha;
      sph::TreeGravity<Kernel> tg(prm);
      tg.build(src);
      const auto e = force_errors(tg.compute(a_old), exact);
      INFO(name << ", alpha = " << alpha << ": p50 = " << e.p50 << ", p99 = " << e.p99 << ", max = " << e.max);
      if (alpha == 0.0025) {
        CHECK(e.p99 <= 2e-3);
        CHECK(e.max <= 2e-2);
      }
      if (previous > 0) CHECK(e.p99 < 0.5 * previous);
      previous = e.p99;
    }
  };
  run("Plummer", plummer());
  run("uniform sphere", uniform());
  run("two clustered spheres", clustered());
}

TEST_CASE("uniform sphere potential energy matches direct summation and -3/5 G M^2 / R", "[gravity][tree]") {
  // N independent uniform points in a sphere: W = -(G m^2) sum_{i<j} phi_ij is a U-statistic.
  // Newtonian part: E[1/r_ij] = 6/(5R) gives E[W] = -(3/5) G M^2 (1 - 1/N) / R. Its variance
  // (Hoeffding 1948) is (4/N) zeta_1 (N(N-1)/2)^2 (G m^2)^2 to leading order, with
  // zeta_1 = Var_x[g(x)], g(x) = E_y[1/|x - y|] = (3R^2 - |x|^2)/(2R^3):
  // E[g] = 6/(5R), E[g^2] = 51/(35 R^2), so zeta_1 = 3/(175 R^2) and the relative standard
  // deviation of W is sigma = (5/6) sqrt(12/(175 N)) (2.2e-3 at N = 10^4).
  // Softening: pairs closer than the support interact less strongly; for a kernel of second
  // moment <r^2> = int r^2 W d^3r, int (phi_s + 1/r) d^3r = (2 pi/3) <r^2> (the k -> 0 limit of
  // the transform of phi_s + 1/r, -4 pi (W~(k) - 1)/k^2), so E[W] rises by
  // (G m^2/2) N (N-1) (2 pi/3) <r^2> / V (edge effects are of relative order H/R smaller).
  const auto src = uniform();
  const std::size_t n = src.size();
  const double R = 1, M = 1, V = 4 * std::numbers::pi / 3, m = M / double(n);
  const auto exact = sph::direct_gravity<Kernel>(src, 1.0);
  const auto tree = tree_field(src, 0.5);
  const double Wd = total_potential(exact, src), Wt = total_potential(tree, src);
  // <r^2> of the kernel, integrated here from Kernel::W
  const double h = src.h[0];
  double r2W = 0;
  for (int k = 0; k < 20000; ++k) {
    const double r = (k + 0.5) * 2 * h / 20000;
    r2W += 4 * std::numbers::pi * r * r * r * r * Kernel::W(r, h) * (2 * h / 20000);
  }
  const double expected = -0.6 * M * M * (1 - 1.0 / double(n)) / R +
                          0.5 * m * m * double(n) * double(n - 1) * (2 * std::numbers::pi / 3) * r2W / V;
  const double sigma = (5.0 / 6.0) * std::sqrt(12.0 / (175.0 * double(n)));
  INFO("W tree = " << Wt << ", W direct = " << Wd << ", expected " << expected << " (-3/5 = -0.6), sampling sigma "
                   << sigma
                   << " relative; (W_direct - expected)/|expected| = " << (Wd - expected) / std::abs(expected));
  CHECK(std::abs(Wt - Wd) <= 5e-4 * std::abs(Wd));
  CHECK(std::abs(Wd - expected) <= 3 * sigma * std::abs(expected));
}

TEST_CASE("tree gravity does not depend on the thread count", "[gravity][tree][threads]") {
#ifdef _OPENMP
  const auto src = clustered();
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = tree_field(src, 0.6);
  omp_set_num_threads(std::max(2, saved));
  const auto many = tree_field(src, 0.6);
  omp_set_num_threads(saved);
  for (Eigen::Index i = 0; i < one.a.cols(); ++i) {
    for (int d = 0; d < 3; ++d) REQUIRE(one.a(d, i) == many.a(d, i));
    REQUIRE(one.phi[std::size_t(i)] == many.phi[std::size_t(i)]);
  }
#else
  SUCCEED("built without OpenMP: one thread only");
#endif
}

}  // namespace test_gravity_tree
