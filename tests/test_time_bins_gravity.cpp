// Self-gravity on the time bins (integrate/time_bins.hpp, gravity/collisionless_bins.hpp) against
// what must hold whatever the stepping:
//   - the tree walk for a subset of targets gives each of them what the full walk gives it
//     (bit for bit: the oracle is the full computation, a separate code path's result);
//   - the Evrard collapse (about 1000 gas particles, as test_gravity_physics) conserves
//     K + U + W to t = 0.8 within the 5e-3 the global run is held to at this resolution, its
//     error is the integration error of the particles' own steps (halving C_cour and the
//     gravitational eta cuts it by more than 2: second order would be 4), it ends in the same
//     state as the global run (U and W within 2 %), for fewer particle updates;
//   - a collisionless Plummer sphere on bins stays in equilibrium: its Lagrangian radii and
//     virial ratio stay within the sampling errors of the model (derived in
//     test_gravity_physics), as on global steps, energy to a tenth of sigma_K;
//   - gas and collisionless particles together on bins: a restart from a synchronisation point
//     continues bit for bit, and 1 and 2 threads give the same run.
// ctest-labels: physics gravity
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
#include "sph/physics/eos.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace test_time_bins_gravity {

namespace {

using Scene = sph::Scene<3, double, sph::CubicSpline, sph::IdealGas, sph::Fields{.gravity = true}>;
using Sim = sph::Simulation<Scene>;
using sph::TimeStepping;
using sph::test::evrard_gas;
using sph::test::evrard_in_plummer;
using sph::test::lagrangian_radii;
using sph::test::open_box;
using sph::test::plummer_sample;

sph::Parameters<Scene> evrard_parameters(TimeStepping mode, double refine = 1) {
  sph::Parameters<Scene> prm;
  prm.physics.energy = sph::EnergyForm::asymmetric;  // as the program evrard_collapse
  prm.time.stepping = mode;
  prm.time.courant /= refine;
  prm.gravity.eta /= refine;
  return prm;
}

sph::Parameters<Scene> mixed_parameters() {
  sph::Parameters<Scene> prm;
  prm.gravity.criterion = sph::OpeningCriterion::relative;
  prm.gravity.epsilon = 0.02;
  prm.physics.energy = sph::EnergyForm::asymmetric;
  prm.time.stepping = TimeStepping::bins;
  return prm;
}

void require_same_state(const Sim& a, const Sim& b) {
  REQUIRE(a.particles().size() == b.particles().size());
  REQUIRE(a.state().step == b.state().step);
  REQUIRE(a.state().time == b.state().time);
  REQUIRE(a.state().particle_updates == b.state().particle_updates);
  const auto &p = a.particles(), &q = b.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    REQUIRE(p.id[i] == q.id[i]);
    for (int d = 0; d < 3; ++d) {
      REQUIRE(p.x(d, Eigen::Index(i)) == q.x(d, Eigen::Index(i)));
      REQUIRE(p.v(d, Eigen::Index(i)) == q.v(d, Eigen::Index(i)));
      REQUIRE(p.a(d, Eigen::Index(i)) == q.a(d, Eigen::Index(i)));
    }
    REQUIRE(p.u[i] == q.u[i]);
    REQUIRE(p.h[i] == q.h[i]);
    REQUIRE(p.phi[i] == q.phi[i]);
  }
  const auto &sa = a.collisionless(), &sb = b.collisionless();
  REQUIRE(sa.size() == sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      REQUIRE(sa.x(d, Eigen::Index(i)) == sb.x(d, Eigen::Index(i)));
      REQUIRE(sa.v(d, Eigen::Index(i)) == sb.v(d, Eigen::Index(i)));
    }
    REQUIRE(sa.phi[i] == sb.phi[i]);
  }
}

}  // namespace

TEST_CASE("tree gravity for flagged targets gives each what the full walk gives it", "[gravity][bins]") {
  using Kernel = sph::CubicSpline<3>;
  const auto s = sph::ics::plummer_sphere(5000, 7);
  sph::GravitySources<double> src;
  src.resize(s.size());
  src.x = s.x;
  src.m = s.m;
  std::fill(src.h.begin(), src.h.end(), sph::SoftenedGravity<Kernel>::plummer_equivalent_h(0.01));
  for (std::size_t i = 0; i < s.size(); ++i) src.origin[i] = s.size() - 1 - i;  // origins not the identity
  sph::TreeGravity<Kernel> tree;
  tree.build(src);
  sph::GravityWalkCounts all_counts, some_counts;
  const auto full = tree.compute({}, &all_counts);
  std::vector<char> flag(s.size(), 0);
  std::size_t flagged = 0;
  for (std::size_t i = 0; i < s.size(); i += 37) {
    flag[i] = 1;
    ++flagged;
  }
  const auto some = tree.compute({}, &some_counts, &flag);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = Eigen::Index(i);
    if (flag[i]) {
      REQUIRE(some.phi[i] == full.phi[i]);
      for (int d = 0; d < 3; ++d) REQUIRE(some.a(d, c) == full.a(d, c));
    } else {
      REQUIRE(some.phi[i] == 0);
    }
  }
  // the work follows the targets: about flagged/N of the full walk's interactions
  INFO("interactions: full " << all_counts.multipole + all_counts.direct << ", " << flagged << " targets "
                             << some_counts.multipole + some_counts.direct);
  CHECK(double(some_counts.multipole + some_counts.direct) <
        3.0 * double(flagged) / double(s.size()) * double(all_counts.multipole + all_counts.direct));
}

TEST_CASE("the Evrard collapse on bins conserves total energy as the global-step run does", "[gravity][bins]") {
  struct Figures {
    double dE = 0, U = 0, W = 0;
    long long updates = 0, steps = 0;
  };
  const auto run = [](TimeStepping mode, double refine) {
    Sim sim(evrard_gas<Scene>(1000), evrard_parameters(mode, refine), open_box(5));
    const auto c0 = sim.totals();
    sim.advance_to(0.8);
    REQUIRE(sim.synchronised());
    const auto c = sim.totals();
    return Figures{(c.total_energy() - c0.total_energy()) / std::abs(c0.total_energy()), c.internal / c0.internal,
                   c.potential / c0.potential, sim.state().particle_updates, sim.state().step};
  };
  const Figures global = run(TimeStepping::global, 1), bins = run(TimeStepping::bins, 1);
  const Figures finer = run(TimeStepping::bins, 2);
  INFO("global: dE/|E0| " << global.dE << ", U/U0 " << global.U << ", W/W0 " << global.W << ", " << global.steps
                          << " steps, " << global.updates << " updates");
  INFO("bins:   dE/|E0| " << bins.dE << ", U/U0 " << bins.U << ", W/W0 " << bins.W << ", " << bins.steps
                          << " block steps, " << bins.updates << " updates");
  INFO("bins, C_cour and eta halved: dE/|E0| " << finer.dE << ", " << finer.updates << " updates");
  CHECK(std::abs(global.dE) <= 5e-3);
  CHECK(std::abs(bins.dE) <= 5e-3);
  CHECK(std::abs(finer.dE) < 0.5 * std::abs(bins.dE));
  // the same collapse: heat released and potential deepened as on global steps (to 2 %)
  CHECK(bins.U == Approx(global.U).epsilon(0.02));
  CHECK(bins.W == Approx(global.W).epsilon(0.02));
  // the dense centre takes the short steps, the outer shells long ones
  CHECK(double(bins.updates) < 0.8 * double(global.updates));
}

TEST_CASE("a collisionless Plummer sphere on bins stays in equilibrium", "[gravity][bins]") {
  const std::size_t n = 3000;
  const double eps = 0.02, a = 3 * std::numbers::pi / 16;
  auto stars = plummer_sample(n, 42);
  {  // 2K = |W| with W of the softened law by direct summation (the oracle, not the run)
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
  prm.time.stepping = TimeStepping::bins;
  Sim sim(Scene::Particles{}, stars, prm, open_box(1));
  const auto c0 = sim.totals();
  // the sampling errors of test_gravity_physics: a radius quantile sigma_f = sqrt(f (1-f)/N) /
  // (dM/dr)(r_f), the change over a crossing time sqrt(2) sigma_f; K's relative sigma from the
  // initial velocities
  const std::vector<double> f = {0.1, 0.5, 0.9};
  std::vector<double> sigma_r;
  for (double q : f) {
    const double X = q * 0.999, r = a / std::sqrt(std::pow(X, -2.0 / 3.0) - 1);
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
  long long updates = 0;
  for (double t : {0.5, 1.0, 1.5, 2.0}) {
    sim.advance_to(t);
    REQUIRE(sim.synchronised());
    const auto c = sim.totals();
    const auto r = lagrangian_radii(sim.collisionless(), f);
    const double dE = std::abs(c.total_energy() - c0.total_energy()) / std::abs(c0.total_energy());
    const double q = 2 * c.kinetic / std::abs(c.potential);
    updates = sim.state().particle_updates;
    INFO("t = " << t << " (" << sim.state().step << " block steps, " << updates << " updates): |dE/E0| = " << dE
                << ", 2K/|W| = " << q << " (sigma " << sigma_K << "), r_10/50/90 = " << r[0] << " " << r[1] << " "
                << r[2] << " (t = 0: " << r0[0] << " " << r0[1] << " " << r0[2] << ")");
    // Energy: each particle integrates with its own step, up to 8 x the core's, so the error is
    // the leapfrog's at those steps, not the global run's at the smallest one (bench/README.md,
    // individual time steps): held below a tenth of the kinetic energy's sampling error, so
    // that the equilibrium checks above are not blind to it.
    CHECK(dE <= 0.1 * sigma_K);
    CHECK(std::abs(q - 1) <= 3 * sigma_K);
    for (int k = 0; k < 3; ++k)
      CHECK(std::abs(r[std::size_t(k)] - r0[std::size_t(k)]) <= 3 * std::sqrt(2.0) * sigma_r[std::size_t(k)]);
  }
  // the collisionless particles took their own steps: some bins held fewer than all of them
  CHECK(updates < static_cast<long long>(n) * (sim.state().step + 1));
}

TEST_CASE("gas and collisionless particles on bins: a restart continues bit-identically", "[gravity][bins]") {
  const auto [gas, stars] = evrard_in_plummer<Scene>();
  Sim through(gas, stars, mixed_parameters(), open_box(5));
  through.advance_to(0.02);
  REQUIRE(through.synchronised());
  const auto* steps = through.restart_time_steps();
  REQUIRE(steps != nullptr);
  REQUIRE(steps->size() == gas.size() + stars.size());
  Sim resumed(through.particles(), through.collisionless(), mixed_parameters(), open_box(5), through.state());
  resumed.restore_time_steps(*steps);
  const auto s0 = through.state().step;
  through.advance_to(0.05);
  resumed.advance_to(0.05);
  REQUIRE(through.state().step > s0 + 2);  // several block steps after the restart
  require_same_state(through, resumed);
}

TEST_CASE("gas and collisionless particles on bins do not depend on the thread count", "[gravity][bins][threads]") {
#ifdef _OPENMP
  const auto [gas, stars] = evrard_in_plummer<Scene>();
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  Sim one(gas, stars, mixed_parameters(), open_box(5));
  one.advance_to(0.03);
  omp_set_num_threads(2);
  Sim two(gas, stars, mixed_parameters(), open_box(5));
  two.advance_to(0.03);
  omp_set_num_threads(saved);
  require_same_state(one, two);
#else
  SUCCEED("built without OpenMP: one thread only");
#endif
}

}  // namespace test_time_bins_gravity
