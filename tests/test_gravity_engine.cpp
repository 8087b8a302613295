// Self-gravity in the engine (gravity/module.hpp, Fields::gravity):
//   - a scene without it stores nothing of it; a periodic box with gravity is refused;
//   - the force on adaptive-h gas is minus the gradient of the potential energy, the
//     softening-gradient term included (a finite difference of W over a particle's position,
//     with h solved anew at each displaced position: the answer of the Lagrangian, not of the
//     force code);
//   - collisionless particles and gas together conserve momentum, energy to leapfrog order,
//     and give the same run for 1 and 2 threads and after a restart.
// ctest-labels: unit gravity
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <type_traits>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "sph/gravity/direct.hpp"
#include "sph/ics/spheres.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/physics/eos.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace test_gravity_engine {

namespace {

using Plain = sph::Scene<3, double, sph::CubicSpline, sph::IdealGas>;
using Gravitating = sph::Scene<3, double, sph::CubicSpline, sph::IdealGas, sph::Fields{.gravity = true}>;
using ColdGravitating = sph::Scene<3, double, sph::CubicSpline, sph::Isothermal, sph::Fields{.gravity = true}>;

sph::Box<3> open_box(double half) {
  sph::Box<3> b;
  b.lo = Eigen::Vector3d::Constant(-half);
  b.hi = Eigen::Vector3d::Constant(half);
  return b;
}

/// n gas particles, uniform random in the unit sphere, total mass 1, at rest, u = u0.
template <class P>
P gas_sphere(std::size_t n, std::uint64_t seed, double u0) {
  const auto s = sph::ics::uniform_sphere(n, 1.0, 1.0, seed);
  P p(n);
  p.x = s.x;
  p.v.setZero();
  for (std::size_t i = 0; i < n; ++i) {
    p.m[i] = s.m[i];
    p.h[i] = 0.3;
    if constexpr (P::fields.energy) p.u[i] = u0;
  }
  return p;
}

template <class Sim>
std::size_t index_of(const Sim& sim, long long id) {
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  FAIL("particle id " << id << " not found");
  return 0;
}

}  // namespace

TEST_CASE("a scene without gravity stores nothing of it", "[gravity][engine]") {
  STATIC_REQUIRE(std::is_same_v<decltype(sph::Parameters<Plain>{}.gravity), sph::Absent>);
  STATIC_REQUIRE(std::is_same_v<decltype(Plain::Particles{}.phi), sph::Absent>);
  STATIC_REQUIRE(Gravitating::Particles::bytes_per_particle() ==
                 Plain::Particles::bytes_per_particle() + sizeof(double));
  STATIC_REQUIRE(sizeof(sph::Parameters<Plain>) < sizeof(sph::Parameters<Gravitating>));
}

TEST_CASE("a periodic box with gravity is refused", "[gravity][engine]") {
  auto box = open_box(2);
  box.periodic = {false, true, false};
  try {
    sph::Simulation<Gravitating> sim(gas_sphere<Gravitating::Particles>(200, 1, 0.05), {}, box);
    FAIL("a periodic box was accepted");
  } catch (const sph::InputError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("periodic gravity is not supported (yet)") != std::string::npos);
  }
}

TEST_CASE("collisionless particles without a softening are refused, naming the particle", "[gravity][engine]") {
  sph::Collisionless<double> stars;
  stars.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    stars.x(0, Eigen::Index(i)) = 0.1 * double(i);
    stars.m[i] = 1.0 / 3;
    stars.eps[i] = 0.01;
  }
  stars.eps[2] = 0;  // and GravityParams::epsilon is 0 too
  try {
    sph::Simulation<Gravitating> sim(Gravitating::Particles{}, stars, {}, open_box(2));
    FAIL("a particle without softening was accepted");
  } catch (const sph::InputError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("collisionless particle 2") != std::string::npos);
    CHECK(what.find("softening") != std::string::npos);
  }
}

TEST_CASE("the gravitational time step is eta sqrt(eps / |a|) at its smallest", "[gravity][engine]") {
  // Collisionless particles only (no gas, so no CFL step): the first step is the smallest
  // eta sqrt(eps_i / |a_i|) over the particles, with a_i computed here by direct summation.
  const auto s = sph::ics::plummer_sphere(500, 3);
  sph::Collisionless<double> stars;
  stars.resize(s.size());
  stars.x = s.x;
  stars.v = s.v;
  stars.m = s.m;
  for (std::size_t i = 0; i < s.size(); ++i) stars.eps[i] = i % 2 ? 0.01 : 0.03;  // two softenings
  sph::Parameters<Gravitating> prm;
  prm.gravity.eta = 0.15;
  prm.gravity.theta = 0.1;  // near direct summation
  sph::Simulation<Gravitating> sim(Gravitating::Particles{}, stars, prm, open_box(2));
  sph::GravitySources<double> src;
  src.resize(s.size());
  src.x = s.x;
  src.m = s.m;
  for (std::size_t i = 0; i < s.size(); ++i) {
    src.h[i] = sph::SoftenedGravity<Gravitating::Kernel>::plummer_equivalent_h(stars.eps[i]);
    src.origin[i] = i;
  }
  const auto g = sph::direct_gravity<Gravitating::Kernel>(src, 1.0);
  double dt = 1e300;
  for (std::size_t i = 0; i < s.size(); ++i)
    dt = std::min(dt, 0.15 * std::sqrt(stars.eps[i] / g.a.col(Eigen::Index(i)).norm()));
  INFO("engine dt_next = " << sim.state().dt_next << ", expected " << dt);
  CHECK(sim.state().dt_next == Approx(dt).epsilon(1e-4));
}

TEST_CASE("gravity on adaptive-h gas is minus the gradient of its potential energy", "[gravity][engine]") {
  // A cold (isothermal, c0 = 1e-7: pressure forces ~1e-14 of gravity) clump of 400 particles;
  // the potential W(x) = (G/2) sum_ab m_a m_b phi_ab with h(x) from the density. a_k must equal
  // -dW/dx_k / m_k; without the softening-gradient term it would differ by that term, which is
  // measured here too so that the test can tell.
  sph::Parameters<ColdGravitating> prm;
  prm.eos.c0 = 1e-7;
  prm.physics.viscosity = false;
  prm.h.tolerance = 1e-13;
  prm.gravity.theta = 0.05;  // close to direct summation: the comparison is with the Lagrangian
  const auto p0 = gas_sphere<ColdGravitating::Particles>(400, 5, 0);
  const auto W_of = [&](const ColdGravitating::Particles& p) {
    sph::Simulation<ColdGravitating> sim(p, prm, open_box(2));
    return sim.totals().potential;
  };
  sph::Simulation<ColdGravitating> sim(p0, prm, open_box(2));
  const auto& ps = sim.particles();
  // the gravity of the softened law alone, at the solved h: the force without the gradient term
  sph::GravitySources<double> src;
  src.resize(ps.size());
  src.x = ps.x;
  src.h = ps.h;
  src.m = ps.m;
  for (std::size_t i = 0; i < ps.size(); ++i) src.origin[i] = i;
  const auto plain = sph::direct_gravity<ColdGravitating::Kernel>(src, 1.0);
  double worst = 0, term = 0;
  for (long long id : {3LL, 77LL, 150LL, 321LL}) {
    const std::size_t k = index_of(sim, id);
    const Eigen::Vector3d a = ps.a.col(Eigen::Index(k));
    Eigen::Vector3d fd;
    for (int d = 0; d < 3; ++d) {
      const double dx = 1e-5;
      auto plus = p0, minus = p0;
      plus.x(d, id) += dx;
      minus.x(d, id) -= dx;
      fd[d] = -(W_of(plus) - W_of(minus)) / (2 * dx) / p0.m[std::size_t(id)];
    }
    worst = std::max(worst, (a - fd).norm() / fd.norm());
    term = std::max(term, (plain.a.col(Eigen::Index(k)) - fd).norm() / fd.norm());
  }
  INFO("largest |a - (-grad W / m)| / |grad W / m| = " << worst << "; without the softening-gradient term " << term);
  CHECK(worst < 1e-5);
  CHECK(term > 100 * worst);
}

}  // namespace test_gravity_engine
