// Self-gravitating runs of the engine, at the smallest size that still tests each claim (the
// issue's full-size runs are the programs plummer_sphere and evrard_collapse):
//   - a Plummer sphere of 3000 collisionless particles (Henon units) stays in equilibrium to
//     t = 2 (about one crossing time): its 10, 50, 90 % Lagrangian radii start at the model's
//     (M(r) = r^3/(r^2+a^2)^(3/2)) and stay at their initial values, both within the sampling
//     error of a radius quantile; the virial ratio 2K/|W| stays at 1 within the sampling error
//     of K; total energy is conserved to 5e-4;
//   - the Evrard collapse of about 1000 gas particles conserves K + U + W to 5e-3 of |E0| to
//     t = 0.8 (the target, there for N >= 1e4);
//   - gas and collisionless particles together: the same run for 1 and 2 threads, and after a
//     restart from a copy of the state, bit for bit.
// ctest-labels: physics gravity
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "gravity_test_support.hpp"
#include "sph/gravity/direct.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/physics/eos.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace test_gravity_physics {

namespace {

using Scene = sph::Scene<3, double, sph::CubicSpline, sph::IdealGas, sph::Fields{.gravity = true}>;
using Sim = sph::Simulation<Scene>;
using sph::test::evrard_gas;
using sph::test::evrard_in_plummer;
using sph::test::lagrangian_radii;
using sph::test::open_box;
using sph::test::plummer_sample;

template <class A, class B>
void require_same_state(const A& a, const B& b) {
  REQUIRE(a.particles().size() == b.particles().size());
  REQUIRE(a.state().step == b.state().step);
  REQUIRE(a.state().time == b.state().time);
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    REQUIRE(a.particles().id[i] == b.particles().id[i]);
    for (int d = 0; d < 3; ++d) {
      REQUIRE(a.particles().x(d, Eigen::Index(i)) == b.particles().x(d, Eigen::Index(i)));
      REQUIRE(a.particles().v(d, Eigen::Index(i)) == b.particles().v(d, Eigen::Index(i)));
    }
    REQUIRE(a.particles().u[i] == b.particles().u[i]);
    REQUIRE(a.particles().phi[i] == b.particles().phi[i]);
  }
  const auto &sa = a.collisionless(), &sb = b.collisionless();
  for (std::size_t i = 0; i < sa.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      REQUIRE(sa.x(d, Eigen::Index(i)) == sb.x(d, Eigen::Index(i)));
      REQUIRE(sa.v(d, Eigen::Index(i)) == sb.v(d, Eigen::Index(i)));
    }
}

sph::Parameters<Scene> mixed_parameters() {
  sph::Parameters<Scene> prm;
  prm.gravity.criterion = sph::OpeningCriterion::relative;
  prm.gravity.epsilon = 0.02;
  return prm;
}

}  // namespace

TEST_CASE("a collisionless Plummer sphere stays in equilibrium", "[gravity][physics]") {
  const std::size_t n = 3000;
  const double eps = 0.02, a = 3 * std::numbers::pi / 16;
  auto stars = plummer_sample(n, 42);
  // A finite sample is not exactly in virial equilibrium: scale its velocities so that
  // 2K = |W| with W of the softened law by direct summation (the oracle, not the run).
  {
    const auto src = sph::test::equally_softened<Scene::Kernel>(stars, eps);
    const auto g = sph::direct_gravity<Scene::Kernel>(src, 1.0);
    double W = 0, K = 0;
    for (std::size_t i = 0; i < n; ++i) {
      W += 0.5 * stars.m[i] * g.phi[i];
      K += 0.5 * stars.m[i] * stars.v.col(Eigen::Index(i)).squaredNorm();
    }
    stars.v *= std::sqrt(-W / (2 * K));
  }
  sph::Parameters<Scene> prm;
  prm.gravity.epsilon = eps;
  Sim sim(Scene::Particles{}, stars, prm, open_box(1));
  const auto c0 = sim.totals();
  // Sampling errors. A radius quantile r_f of N points has standard deviation
  // sigma_f = sqrt(f (1 - f) / N) / (dM/dr)(r_f), dM/dr = 3 a^2 r^2 / (r^2 + a^2)^(5/2) (the
  // mass fractions are of the model truncated at X = 0.999). After about a crossing time the
  // particles' radii are another sample of the same model: r_f(t) - r_f(0) is the difference of
  // two such estimates, of standard deviation sqrt(2) sigma_f. K = sum m v^2/2 of N independent
  // velocities has relative standard deviation sqrt(Var(v^2) / N) / <v^2>, from the initial
  // velocities; so has 2K/|W| about 1.
  const std::vector<double> f = {0.1, 0.5, 0.9};
  std::vector<double> model, sigma_r;
  for (double q : f) {
    const double X = q * 0.999, r = a / std::sqrt(std::pow(X, -2.0 / 3.0) - 1);
    model.push_back(r);
    sigma_r.push_back(std::sqrt(q * (1 - q) / double(n)) / (3 * a * a * r * r / std::pow(r * r + a * a, 2.5)) / 0.999);
  }
  double m1 = 0, m2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double v2 = stars.v.col(Eigen::Index(i)).squaredNorm();
    m1 += v2 / double(n);
    m2 += v2 * v2 / double(n);
  }
  const double sigma_K = std::sqrt((m2 - m1 * m1) / double(n)) / m1;
  const auto r0 = lagrangian_radii(sim.collisionless(), f);
  for (int k = 0; k < 3; ++k) {
    INFO("t = 0: r_f = " << r0[std::size_t(k)] << ", model " << model[std::size_t(k)] << ", sigma "
                         << sigma_r[std::size_t(k)]);
    CHECK(std::abs(r0[std::size_t(k)] - model[std::size_t(k)]) <= 3 * sigma_r[std::size_t(k)]);
  }
  for (double t : {0.5, 1.0, 1.5, 2.0}) {
    sim.advance_to(t);
    const auto c = sim.totals();
    const auto r = lagrangian_radii(sim.collisionless(), f);
    const double dE = std::abs(c.total_energy() - c0.total_energy()) / std::abs(c0.total_energy());
    const double q = 2 * c.kinetic / std::abs(c.potential);
    INFO("t = " << t << " (" << sim.state().step << " steps): |dE/E0| = " << dE << ", 2K/|W| = " << q << " (sigma "
                << sigma_K << "), r_10/50/90 = " << r[0] << " " << r[1] << " " << r[2] << " (t = 0: " << r0[0] << " "
                << r0[1] << " " << r0[2] << ", sigma " << sigma_r[0] << " " << sigma_r[1] << " " << sigma_r[2] << ")");
    CHECK(dE <= 5e-4);
    CHECK(std::abs(q - 1) <= 3 * sigma_K);
    for (int k = 0; k < 3; ++k)
      CHECK(std::abs(r[std::size_t(k)] - r0[std::size_t(k)]) <= 3 * std::sqrt(2.0) * sigma_r[std::size_t(k)]);
  }
}

TEST_CASE("the Evrard collapse conserves total energy to 5e-3 until t = 0.8", "[gravity][physics]") {
  sph::Parameters<Scene> prm;
  prm.physics.energy = sph::EnergyForm::asymmetric;  // as the program evrard_collapse
  Sim sim(evrard_gas<Scene>(1000), prm, open_box(5));
  const auto c0 = sim.totals();
  sim.advance_to(0.8);
  const auto c = sim.totals();
  const double dE = std::abs(c.total_energy() - c0.total_energy()) / std::abs(c0.total_energy());
  INFO(sim.particles().size() << " particles, " << sim.state().step << " steps: E0 = " << c0.total_energy()
                              << ", E(0.8) = " << c.total_energy() << " (K " << c.kinetic << ", U " << c.internal
                              << ", W " << c.potential << "), |dE/E0| = " << dE);
  CHECK(dE <= 5e-3);
  // the collapse has happened: most of the potential energy released went into heat and motion
  CHECK(c.internal > 4 * c0.internal);
  CHECK(c.potential < 1.5 * c0.potential);
}

TEST_CASE("gravity with gas and collisionless particles does not depend on the thread count", "[gravity][threads]") {
#ifdef _OPENMP
  const auto [gas, stars] = evrard_in_plummer<Scene>();
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  Sim one(gas, stars, mixed_parameters(), open_box(5));
  for (int s = 0; s < 8; ++s) one.step();
  omp_set_num_threads(2);
  Sim two(gas, stars, mixed_parameters(), open_box(5));
  for (int s = 0; s < 8; ++s) two.step();
  omp_set_num_threads(saved);
  require_same_state(one, two);
#else
  SUCCEED("built without OpenMP: one thread only");
#endif
}

TEST_CASE("a restart with gravity continues bit-identically", "[gravity][restart]") {
  const auto [gas, stars] = evrard_in_plummer<Scene>();
  Sim through(gas, stars, mixed_parameters(), open_box(5));
  for (int s = 0; s < 5; ++s) through.step();
  Sim resumed(through.particles(), through.collisionless(), mixed_parameters(), open_box(5), through.state());
  for (int s = 0; s < 5; ++s) {
    through.step();
    resumed.step();
  }
  require_same_state(through, resumed);
}

}  // namespace test_gravity_physics
