// The far field through local expansions (gravity/local_expansion.hpp) and the tree walk that
// uses them (gravity/tree_gravity.hpp) at 10^5 particles:
// - the Taylor expansion of a point mass's field about a centre z converges as (|y|/|R|)^P in
//   the force and (|y|/|R|)^(P+1) in the potential (the exact field is -m/r, -m r/r^3);
// - that of a node with a quadrupole reproduces the node's multipole field
//   (gravity/multipoles.hpp) as |y|/|R| falls;
// - the tree force of a Plummer sphere of 10^5 particles against direct summation with the same
//   softened law on a sample of 1000 particles (issue 15's bound: p99 <= 2e-3, max <= 2e-2 at
//   theta = 0.5 with quadrupoles).
// ctest-labels: unit gravity
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "gravity_test_support.hpp"
#include "sph/gravity/local_expansion.hpp"
#include "sph/gravity/multipoles.hpp"
#include "sph/gravity/tree_gravity.hpp"
#include "sph/ics/spheres.hpp"
#include "sph/kernels/cubic_spline.hpp"

namespace test_gravity_local {

namespace {

using Kernel = sph::CubicSpline<3>;
using Law = sph::SoftenedGravity<Kernel>;

struct FieldError {
  double force = 0, phi = 0;  ///< largest relative errors over the probes
};

/// The largest relative errors of the order-P local expansion of node `mo` about z, at 64
/// random points y with |y| = ratio |z - c|, against the node's multipole field.
template <int P>
FieldError expansion_error(const sph::NodeMoments<double>& mo, const std::array<double, 3>& z, double ratio,
                           bool quadrupole) {
  sph::LocalExpansion<P, double> L;
  L.z = z;
  const double m = mo.mass, x = mo.com[0] - z[0], y = mo.com[1] - z[1], zc = mo.com[2] - z[2];
  const double* q[6];
  double qs[6];
  for (int k = 0; k < 6; ++k) {
    qs[k] = mo.quad[std::size_t(k)];
    q[k] = &qs[k];
  }
  if (quadrupole) sph::add_nodes_to_local<P, true>(L, 1, &m, &x, &y, &zc, q);
  else sph::add_nodes_to_local<P, false>(L, 1, &m, &x, &y, &zc, q);
  const double R = std::sqrt(x * x + y * y + zc * zc);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  FieldError e;
  for (int t = 0; t < 64; ++t) {
    double d[3] = {g(rng), g(rng), g(rng)};
    const double dn = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& v : d) v *= ratio * R / dn;
    double a[3] = {0, 0, 0}, phi = 0, ae[3] = {0, 0, 0}, phie = 0;
    sph::local_field(L, z[0] + d[0], z[1] + d[1], z[2] + d[2], a, phi);
    const double r[3] = {z[0] + d[0] - mo.com[0], z[1] + d[1] - mo.com[1], z[2] + d[2] - mo.com[2]};
    sph::add_node_field(mo, r, quadrupole, ae, phie);
    const double da = std::hypot(a[0] - ae[0], a[1] - ae[1], a[2] - ae[2]);
    e.force = std::max(e.force, da / std::hypot(ae[0], ae[1], ae[2]));
    e.phi = std::max(e.phi, std::abs(phi - phie) / std::abs(phie));
  }
  return e;
}

sph::NodeMoments<double> point_mass() {
  sph::NodeMoments<double> mo;
  mo.mass = 0.7;
  mo.com = {2.0, -1.5, 0.8};
  return mo;
}

}  // namespace

TEST_CASE("local expansion of a point mass converges as the ratio to the power of the order", "[gravity][local]") {
  const auto mo = point_mass();
  const std::array<double, 3> z = {0.1, 0.2, -0.3};
  const auto check = [&]<int P>() {
    const auto e1 = expansion_error<P>(mo, z, 0.1, false), e2 = expansion_error<P>(mo, z, 0.05, false);
    const double pf = std::log2(e1.force / e2.force), pp = std::log2(e1.phi / e2.phi);
    INFO("P = " << P << ": force error " << e1.force << " -> " << e2.force << " (order " << pf << "), potential "
                << e1.phi << " -> " << e2.phi << " (order " << pp << ")");
    CHECK(pf > P - 0.5);
    CHECK(pp > P + 0.5);
    CHECK(e1.force < 2.0 * (P + 1) * std::pow(0.1, P));
  };
  check.template operator()<2>();
  check.template operator()<3>();
  check.template operator()<5>();
}

TEST_CASE("local expansion of a node with a quadrupole approaches its multipole field", "[gravity][local]") {
  // A node of size about 1 at |R| ~ 3: the quadrupole kept to degree P - 2 of the expansion;
  // both truncations fall with |y|/|R|.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<double> x[3], m(40);
  for (auto& v : x) v.resize(40);
  for (std::size_t j = 0; j < 40; ++j) {
    for (auto& v : x) v[j] = u(rng);
    x[0][j] += 2.5;
    x[1][j] -= 1.0;
    m[j] = 0.01 + 0.02 * (u(rng) + 0.5);
  }
  // the node's moments by the upward pass of one leaf
  std::vector<sph::TreeNode<3>> nodes(1);
  nodes[0].first = 0;
  nodes[0].count = 40;
  nodes[0].skip = 1;
  for (int d = 0; d < 3; ++d) {
    nodes[0].lo[std::size_t(d)] = float(*std::min_element(x[d].begin(), x[d].end()));
    nodes[0].hi[std::size_t(d)] = float(*std::max_element(x[d].begin(), x[d].end()));
  }
  std::vector<sph::NodeMoments<double>> mo;
  sph::upward_pass(nodes, {x[0].data(), x[1].data(), x[2].data()}, m.data(), mo);
  const std::array<double, 3> z = {0, 0, 0};
  const auto e4a = expansion_error<4>(mo[0], z, 0.2, true), e4b = expansion_error<4>(mo[0], z, 0.1, true);
  const auto e5b = expansion_error<5>(mo[0], z, 0.1, true);
  INFO("P = 4: force error " << e4a.force << " at 0.2, " << e4b.force << " at 0.1; P = 5 at 0.1: " << e5b.force);
  CHECK(e4b.force < e4a.force / 4);
  CHECK(e5b.force < e4b.force);
  CHECK(e5b.force < 1e-3);
  CHECK(e5b.phi < 1e-4);
}

TEST_CASE("tree gravity of a 1e5-particle Plummer sphere matches direct summation on a sample", "[gravity][tree]") {
  const std::size_t n = 100000;
  const double eps = 0.01;
  const auto src = sph::test::equally_softened<Kernel>(sph::ics::plummer_sphere(n, 21), eps);
  sph::GravityParams<double> prm;
  prm.theta = 0.5;
  prm.quadrupole = true;
  sph::TreeGravity<Kernel> tg(prm);
  tg.build(src);
  const auto field = tg.compute();
  // direct summation with the same softened law at 1000 random particles, over all n
  std::mt19937_64 rng(4);
  std::vector<std::size_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  std::shuffle(idx.begin(), idx.end(), rng);
  idx.resize(1000);
  std::vector<double> err(idx.size());
#pragma omp parallel for schedule(dynamic, 8)
  for (long long kk = 0; kk < static_cast<long long>(idx.size()); ++kk) {
    const std::size_t i = idx[static_cast<std::size_t>(kk)];
    double a[3] = {0, 0, 0};
    const double hii = 1 / src.h[i];
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      double r[3], r2 = 0;
      for (int d = 0; d < 3; ++d) {
        r[d] = src.x(d, Eigen::Index(i)) - src.x(d, Eigen::Index(j));
        r2 += r[d] * r[d];
      }
      const double rr = std::sqrt(r2);
      double pi, fi, pj, fj;
      Law::pair(r2, rr, hii, pi, fi);
      Law::pair(r2, rr, 1 / src.h[j], pj, fj);
      for (int d = 0; d < 3; ++d) a[d] -= 0.5 * src.m[j] * (fi + fj) * r[d];
    }
    const auto c = Eigen::Index(i);
    err[static_cast<std::size_t>(kk)] =
        std::hypot(field.a(0, c) - a[0], field.a(1, c) - a[1], field.a(2, c) - a[2]) / std::hypot(a[0], a[1], a[2]);
  }
  std::sort(err.begin(), err.end());
  const double p50 = err[500], p99 = err[990], emax = err.back();
  INFO("N = 1e5 Plummer, theta = 0.5, quadrupoles, local expansions (ratio "
       << prm.local_ratio << "): relative force error p50 = " << p50 << ", p99 = " << p99 << ", max = " << emax);
  CHECK(p99 <= 2e-3);
  CHECK(emax <= 2e-2);
}

}  // namespace test_gravity_local
