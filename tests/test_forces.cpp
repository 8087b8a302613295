// The force loop: against exact answers (a uniform state feels no force; the rates of total
// momentum, angular momentum and energy vanish pairwise), an analytic pressure gradient with its
// second-order convergence, the brute-force finder, and hand-evaluated pair terms.
// ctest-labels: unit
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "sph/integrate/diagnostics.hpp"
#include "sph/kernels.hpp"
#include "sph/physics/conductivity.hpp"
#include "sph/physics/viscosity.hpp"
#include "sph/simulation.hpp"
#include "sph/tree/brute_force.hpp"
#include "sph/tree/octree.hpp"

#include "scheme_support.hpp"

namespace test_forces {

using namespace sph;
using sph::test::Scheme;
using sph::test::SchemeScene;

namespace {

template <int D>
constexpr std::array<bool, D> all(bool b) {
  std::array<bool, D> a{};
  a.fill(b);
  return a;
}

/// A random, disordered set in the unit box: positions, velocities of size vscale, u in [0.5, 1.5].
template <class P>
P disordered(std::size_t n, unsigned seed, double vscale = 0.3, double lo = 0.0, double hi = 1.0) {
  constexpr int D = P::dim;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  P p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    for (int d = 0; d < D; ++d) {
      p.x(d, c) = lo + (hi - lo) * U(rng);
      p.v(d, c) = vscale * (U(rng) - 0.5);
    }
    p.m[i] = (1 + 0.3 * U(rng)) / double(n);
    p.h[i] = 0.1;
    if constexpr (P::fields.energy) p.u[i] = 0.5 + U(rng);
  }
  return p;
}

/// An ideal-gas scene storing exactly the fields the scheme needs.
template <int D, template <int, class> class K, Scheme sc, template <int, class> class Finder = BruteForce>
using GasScene = SchemeScene<D, K, IdealGas, sc, Finder>;

template <class Scene>
Parameters<Scene> params(const Scheme& sc) {
  Parameters<Scene> prm;
  prm.eos.gamma = 5.0 / 3.0;
  use_scheme(prm, sc);
  return prm;
}

template <int D>
Box<D> unit_box(bool periodic) {
  Box<D> b;
  b.periodic = all<D>(periodic);
  return b;
}

/// Compare two runs of the same particles (one store possibly reordered) field by field by id.
template <class PA, class PB>
void require_same_by_id(const PA& a, const PB& b, double tol) {
  REQUIRE(a.size() == b.size());
  std::vector<std::size_t> where(a.size());
  for (std::size_t k = 0; k < b.size(); ++k) where[static_cast<std::size_t>(b.id[k])] = k;
  double ascale = 0, duscale = 0, xscale = 1e-300;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ascale = std::max(ascale, a.a.col(static_cast<Eigen::Index>(i)).norm());
    if constexpr (PA::fields.energy) duscale = std::max(duscale, std::abs(a.du[i]));
    if constexpr (PA::fields.xsph) xscale = std::max(xscale, a.vxsph.col(static_cast<Eigen::Index>(i)).norm());
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t k = where[static_cast<std::size_t>(a.id[i])];
    const auto ci = static_cast<Eigen::Index>(i), ck = static_cast<Eigen::Index>(k);
    REQUIRE(b.rho[k] == Approx(a.rho[i]).epsilon(tol));
    REQUIRE(b.h[k] == Approx(a.h[i]).epsilon(tol));
    REQUIRE((b.a.col(ck) - a.a.col(ci)).norm() <= tol * ascale);
    if constexpr (PA::fields.energy) REQUIRE(std::abs(b.du[k] - a.du[i]) <= tol * duscale);
    if constexpr (PA::fields.xsph) REQUIRE((b.vxsph.col(ck) - a.vxsph.col(ci)).norm() <= tol * xscale);
    if constexpr (PA::fields.velocity_gradients) REQUIRE(b.divv[k] == Approx(a.divv[i]).epsilon(tol).margin(tol));
  }
}
}  // namespace

TEST_CASE("a uniform periodic lattice at rest stays at rest") {
  constexpr Scheme sc{.physics = {.viscosity_switch = ViscositySwitch::balsara}, .conductivity = true, .xsph = true};
  using Sc = GasScene<3, CubicSpline, sc>;
  const int n = 8;
  Sc::Particles p(n * n * n);
  for (int k = 0; k < n * n * n; ++k) {
    p.x.col(k) = Eigen::Vector3d((k % n + 0.5) / n, (k / n % n + 0.5) / n, (k / (n * n) + 0.5) / n);
    p.m[static_cast<std::size_t>(k)] = 1.0 / (n * n * n);
    p.h[static_cast<std::size_t>(k)] = 0.15;
    p.u[static_cast<std::size_t>(k)] = 1.5;
  }
  Simulation<Sc> sim(p, params<Sc>(sc), unit_box<3>(true));
  const double scale = sim.particles().p[0] / (sim.particles().rho[0] * sim.particles().h[0]);  // p/(rho h)
  for (std::size_t i = 0; i < p.size(); ++i) {
    REQUIRE(sim.particles().a.col(static_cast<Eigen::Index>(i)).norm() <= 1e-12 * scale);
    REQUIRE(sim.particles().du[i] == 0);
  }
  for (int s = 0; s < 10; ++s) sim.step();
  const double c = sim.particles().cs[0];
  for (std::size_t i = 0; i < p.size(); ++i) {
    REQUIRE(sim.particles().v.col(static_cast<Eigen::Index>(i)).norm() <= 1e-12 * c);
    REQUIRE(sim.particles().u[i] == Approx(1.5).epsilon(1e-12));
  }
}

TEST_CASE("density and forces from the octree loop equal the brute-force loop to 1e-12") {
  SECTION("3-D periodic with Balsara switch, conductivity and XSPH") {
    constexpr Scheme sc{.physics = {.viscosity_switch = ViscositySwitch::balsara}, .conductivity = true, .xsph = true};
    using A = GasScene<3, CubicSpline, sc, BruteForce>;
    using B = GasScene<3, CubicSpline, sc, Octree>;
    const auto p = disordered<A::Particles>(1500, 1);
    Simulation<A> a(p, params<A>(sc), unit_box<3>(true));
    Simulation<B> b(p, params<B>(sc), unit_box<3>(true));
    require_same_by_id(a.particles(), b.particles(), 1e-12);
  }
  SECTION("2-D open with Morris-Monaghan switch and the asymmetric energy equation") {
    constexpr Scheme sc{
        .physics = {.viscosity_switch = ViscositySwitch::morris_monaghan, .energy = EnergyForm::asymmetric}};
    using A = GasScene<2, WendlandC2, sc, BruteForce>;
    using B = GasScene<2, WendlandC2, sc, Octree>;
    const auto p = disordered<A::Particles>(1200, 2);
    Simulation<A> a(p, params<A>(sc), unit_box<2>(false));
    Simulation<B> b(p, params<B>(sc), unit_box<2>(false));
    require_same_by_id(a.particles(), b.particles(), 1e-12);
  }
}

namespace {
/// d/dt of total momentum, angular momentum and energy from the rates alone, each relative to the
/// sum of the magnitudes of its terms (round-off level if the pair terms cancel exactly).
template <class P>
void check_rates_vanish(const P& p, bool angular) {
  constexpr int D = P::dim;
  Vec<D, long double> dP = Vec<D, long double>::Zero();
  long double dE = 0, sP = 0, sE = 0, dL = 0, sL = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    const long double m = p.m[i];
    for (int d = 0; d < D; ++d) dP[d] += m * p.a(d, c);
    sP += m * p.a.col(c).norm();
    const long double work = m * p.v.col(c).dot(p.a.col(c)), heat = m * p.du[i];
    dE += work + heat;
    sE += std::abs(work) + std::abs(heat);
    if constexpr (D == 2) {
      const long double t = m * (p.x(0, c) * p.a(1, c) - p.x(1, c) * p.a(0, c));
      dL += t;
      sL += std::abs(t);
    }
  }
  INFO("momentum rate " << double(dP.norm() / sP) << ", energy rate " << double(dE / sE));
  CHECK(double(dP.norm() / sP) < 1e-14);
  CHECK(double(std::abs(dE) / sE) < 1e-13);
  if (angular) {
    INFO("angular momentum rate " << double(dL / sL));
    CHECK(double(std::abs(dL) / sL) < 1e-14);
  }
}

template <Scheme sc, template <int, class> class K>
void rates_for() {
  using Sc = GasScene<2, K, sc>;
  // a blob with converging and diverging motion so that viscosity and conductivity act
  auto p = disordered<typename Sc::Particles>(600, 9, 2.0);
  Simulation<Sc> sim(p, params<Sc>(sc), unit_box<2>(false));
  check_rates_vanish(sim.particles(), true);
}
}  // namespace

TEST_CASE("pair terms cancel: the rates of total momentum, angular momentum and energy vanish") {
  // every combination of energy form, viscosity (with switches) and conductivity, adaptive h
  rates_for<Scheme{}, CubicSpline>();
  rates_for<Scheme{.physics = {.energy = EnergyForm::asymmetric}}, CubicSpline>();
  rates_for<Scheme{.conductivity = true}, WendlandC4>();
  rates_for<Scheme{.physics = {.viscosity_switch = ViscositySwitch::balsara}, .conductivity = true}, Gaussian>();
  rates_for<Scheme{.physics = {.viscosity_switch = ViscositySwitch::morris_monaghan}, .xsph = true}, CubicSpline>();
  rates_for<Scheme{.physics = {.viscosity = false, .energy = EnergyForm::asymmetric}}, WendlandC2>();
}

namespace {
/// Max error of the SPH acceleration against -grad p / rho for p = p0 (1 + eps sin 2 pi x) on a
/// uniform 1-D lattice (u carries the pressure wave). The truncated Gaussian at eta = 1.2 has a
/// lattice discretisation error below 1e-6 (test_density), which leaves the kernel's O(h^2)
/// smoothing error; a kernel with a larger lattice error adds an N-independent floor instead.
double pressure_gradient_error(int n) {
  constexpr Scheme sc{.physics = {.viscosity = false}};
  using Sc = GasScene<1, Gaussian, sc>;
  Sc::Particles p(static_cast<std::size_t>(n));
  const double gamma = 5.0 / 3.0, eps = 0.01, p0 = 1;
  for (int k = 0; k < n; ++k) {
    const double x = (k + 0.5) / n;
    p.x(0, k) = x;
    p.m[static_cast<std::size_t>(k)] = 1.0 / n;
    p.h[static_cast<std::size_t>(k)] = 1.0 / n;
    p.u[static_cast<std::size_t>(k)] = p0 * (1 + eps * std::sin(2 * M_PI * x)) / (gamma - 1);
  }
  auto prm = params<Sc>(sc);
  prm.h.eta = 1.2;
  Simulation<Sc> sim(p, prm, unit_box<1>(true));
  double err = 0;
  for (int k = 0; k < n; ++k) {
    const double x = sim.particles().x(0, k), rho = sim.particles().rho[static_cast<std::size_t>(k)];
    const double exact = -p0 * eps * 2 * M_PI * std::cos(2 * M_PI * x) / rho;
    err = std::max(err, std::abs(sim.particles().a(0, k) - exact));
  }
  return err / (p0 * eps * 2 * M_PI);
}
}  // namespace

TEST_CASE("the pressure force converges to -grad p / rho at second order") {
  const double e1 = pressure_gradient_error(32), e2 = pressure_gradient_error(64), e3 = pressure_gradient_error(128);
  INFO("relative max errors " << e1 << " " << e2 << " " << e3);
  CHECK(e2 < 0.01);
  CHECK(e1 / e2 == Approx(4).epsilon(0.15));
  CHECK(e2 / e3 == Approx(4).epsilon(0.15));
}

TEST_CASE("Monaghan viscosity acts only on approaching pairs and matches its formula") {
  const double hbar = 0.1, cbar = 1.3, rhobar = 2.0, alpha = 1, beta = 2, eta2 = 0.01;
  CHECK(monaghan_viscosity(0.2, 0.01, hbar, cbar, rhobar, alpha, beta, eta2) == 0);  // receding
  CHECK(monaghan_viscosity(0.0, 0.01, hbar, cbar, rhobar, alpha, beta, eta2) == 0);
  const double vr = -0.05, r2 = 0.04;
  const double mu = hbar * vr / (r2 + 0.01 * hbar * hbar);
  CHECK(monaghan_viscosity(vr, r2, hbar, cbar, rhobar, alpha, beta, eta2) ==
        Approx((-alpha * cbar * mu + beta * mu * mu) / rhobar).epsilon(1e-15));
  CHECK(monaghan_viscosity(vr, r2, hbar, cbar, rhobar, alpha, beta, eta2) > 0);
  CHECK(signal_velocity(1.0, 2.0, -0.5, 2.0) == Approx(4.0));
  CHECK(signal_velocity(1.0, 2.0, +0.5, 2.0) == Approx(3.0));
}

TEST_CASE("conductivity carries heat from hot to cold and vanishes at uniform pressure") {
  const double dW = -3.0;                                                // dW/dr < 0
  CHECK(price_conductivity(1.0, 1.0, 2.0, 1.0, 1.5, 1.0, 1.0, dW) < 0);  // i hotter: loses heat
  CHECK(price_conductivity(1.0, 1.0, 1.0, 2.0, 1.5, 1.0, 1.0, dW) > 0);
  CHECK(price_conductivity(1.0, 1.0, 2.0, 1.0, 1.0, 1.0, 1.0, dW) == 0);  // equal pressures
  CHECK(price_conductivity(0.5, 1.0, 2.0, 1.0, 1.5, 1.0, 1.0, dW) ==
        Approx(0.5 * std::sqrt(0.5) * 1.0 * dW).epsilon(1e-15));
}

}  // namespace test_forces
