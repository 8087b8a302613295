// The far field through local expansions (gravity/local_expansion.hpp) and the tree walk that
// uses them (gravity/tree_gravity.hpp) at 10^5 particles:
// - the Taylor expansion of a point mass's field about a centre z converges as (|y|/|R|)^P in
//   the force and (|y|/|R|)^(P+1) in the potential (the exact field is -m/r, -m r/r^3);
// - that of a node with a quadrupole reproduces the node's multipole field
//   (gravity/multipoles.hpp) as |y|/|R| falls;
// - the tree force of a Plummer sphere of 10^5 particles against direct summation with the same
//   softened law on a sample of 1000 particles (issue 15's bound: p99 <= 2e-3, max <= 2e-2 at
//   theta = 0.5 with quadrupoles), with the default walk and with one walk down every box of the
//   tree;
// - moving an expansion to a new centre (L2L) keeps its field.
// ctest-labels: unit gravity
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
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

TEST_CASE("moving a local expansion to a new centre leaves its field unchanged", "[gravity][local]") {
  // L2L re-expands the same polynomial about the new centre: both give the same field at any
  // point, to rounding, and two moves equal one.
  constexpr int P = 5;
  sph::LocalExpansion<P, double> A, B, C, AC;
  A.z = {0.1, -0.2, 0.3};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> m(20), x(20), y(20), z(20), qs[6];
  const double* q[6];
  for (int k = 0; k < 6; ++k) {
    qs[k].resize(20);
    q[k] = qs[k].data();
  }
  for (std::size_t j = 0; j < 20; ++j) {  // nodes 4 to 6 away from A.z
    const double r = 4 + u(rng);
    double d[3] = {u(rng), u(rng), u(rng)};
    const double dn = std::hypot(d[0], d[1], d[2]);
    x[j] = r * d[0] / dn;
    y[j] = r * d[1] / dn;
    z[j] = r * d[2] / dn;
    m[j] = 0.5 + 0.5 * u(rng);
    for (int k = 0; k < 6; ++k) qs[k][j] = 0.05 * u(rng);
  }
  sph::add_nodes_to_local<P, true>(A, 20, m.data(), x.data(), y.data(), z.data(), q);
  B.z = {0.4, -0.1, 0.1};
  C.z = {0.3, 0.15, 0.2};
  AC.z = C.z;
  sph::shift_local(A, B);
  sph::shift_local(B, C);
  sph::shift_local(A, AC);
  double worst = 0;
  for (int t = 0; t < 50; ++t) {
    const double px = C.z[0] + 0.3 * u(rng), py = C.z[1] + 0.3 * u(rng), pz = C.z[2] + 0.3 * u(rng);
    double a0[3] = {0, 0, 0}, p0 = 0, a1[3] = {0, 0, 0}, p1 = 0, a2[3] = {0, 0, 0}, p2 = 0;
    sph::local_field(A, px, py, pz, a0, p0);
    sph::local_field(C, px, py, pz, a1, p1);
    sph::local_field(AC, px, py, pz, a2, p2);
    const double an = std::hypot(a0[0], a0[1], a0[2]);
    worst = std::max({worst, std::hypot(a1[0] - a0[0], a1[1] - a0[1], a1[2] - a0[2]) / an,
                      std::hypot(a2[0] - a0[0], a2[1] - a0[1], a2[2] - a0[2]) / an, std::abs(p1 - p0) / std::abs(p0),
                      std::abs(p2 - p0) / std::abs(p0)});
  }
  INFO("largest relative difference of force or potential after the moves: " << worst);
  CHECK(worst < 1e-12);
}

namespace {

/// Accelerations at the sample `idx` by direct summation over all sources with the same
/// softened law.
std::vector<std::array<double, 3>> direct_accelerations(const sph::GravitySources<double>& src,
                                                        const std::vector<std::size_t>& idx) {
  const std::size_t n = src.size();
  std::vector<std::array<double, 3>> acc(idx.size());
#pragma omp parallel for schedule(dynamic, 8)
  for (long long kk = 0; kk < static_cast<long long>(idx.size()); ++kk) {
    const std::size_t i = idx[static_cast<std::size_t>(kk)];
    std::array<double, 3> a = {0, 0, 0};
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
      for (int d = 0; d < 3; ++d) a[std::size_t(d)] -= 0.5 * src.m[j] * (fi + fj) * r[d];
    }
    acc[static_cast<std::size_t>(kk)] = a;
  }
  return acc;
}

/// The relative force errors of `field` at the sample, sorted.
std::vector<double> force_errors(const sph::GravityField<double>& field, const std::vector<std::size_t>& idx,
                                 const std::vector<std::array<double, 3>>& exact) {
  std::vector<double> err(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const auto c = Eigen::Index(idx[k]);
    const auto& a = exact[k];
    err[k] =
        std::hypot(field.a(0, c) - a[0], field.a(1, c) - a[1], field.a(2, c) - a[2]) / std::hypot(a[0], a[1], a[2]);
  }
  std::sort(err.begin(), err.end());
  return err;
}

}  // namespace

TEST_CASE("tree gravity of a 1e5-particle Plummer sphere matches direct summation on a sample", "[gravity][tree]") {
  const std::size_t n = 100000;
  const double eps = 0.01;
  const auto src = sph::test::equally_softened<Kernel>(sph::ics::plummer_sphere(n, 21), eps);
  std::mt19937_64 rng(4);
  std::vector<std::size_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  std::shuffle(idx.begin(), idx.end(), rng);
  idx.resize(1000);
  const auto exact = direct_accelerations(src, idx);
  // the default walk, and one task for the whole tree (the walk goes down every box from the
  // root, each moving its expansion to its children) with smaller groups
  for (const std::size_t outer : {std::size_t(1024), n}) {
    sph::GravityParams<double> prm;
    prm.theta = 0.5;
    prm.quadrupole = true;
    if (outer == n) {
      prm.local_group_size = n;
      prm.group_size = 64;
    }
    sph::TreeGravity<Kernel> tg(prm);
    tg.build(src);
    const auto err = force_errors(tg.compute(), idx, exact);
    const double p50 = err[500], p99 = err[990], emax = err.back();
    INFO("N = 1e5 Plummer, theta = 0.5, quadrupoles, local expansions (ratio "
         << prm.local_ratio << "), outer nodes of " << prm.local_group_size << ", groups of " << prm.group_size
         << ": relative force error p50 = " << p50 << ", p99 = " << p99 << ", max = " << emax);
    CHECK(p99 <= 2e-3);
    CHECK(emax <= 2e-2);
  }
}

}  // namespace test_gravity_local
