// Leapfrog KDK and the CFL time step: landing on output times, the Courant step against its
// formula, the growth limit, bit-identical restarts, second-order convergence in dt, and the
// speed of sound of a linear wave.
// ctest-labels: unit
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "problems/shock_tube.hpp"
#include "sph/kernels.hpp"
#include "sph/simulation.hpp"
#include "sph/tree/brute_force.hpp"

namespace test_integrator {

using namespace sph;
using scenes::ShockTubeDefaults;

namespace {
using Sod = ShockTubeDefaults::Scene;

Simulation<Sod> small_sod(std::size_t n) {
  auto tube = ShockTubeDefaults::tube(scenes::sod_left, scenes::sod_right, n, 1.4);
  return Simulation<Sod>(tube.particles, ShockTubeDefaults::parameters(1.4), tube.box);
}

template <class P>
bool bit_identical(const P& a, const P& b) {
  bool same = a.size() == b.size();
  P::zip_fields(
      [&](std::string_view, const auto& fa, const auto& fb) {
    if constexpr (requires {
                    fa.data();
                    fa.size();
                  })
      same = same && fa.size() == fb.size() &&
             std::memcmp(fa.data(), fb.data(), sizeof(*fa.data()) * static_cast<std::size_t>(fa.size())) == 0;
      },
      a, b);
  return same;
}

/// 1-D periodic linear sound wave: rho = 1 + A sin(kx), v = c A sin(kx), entropy uniform.
template <class Sc>
typename Sc::Particles sound_wave(int n, double amp, double gamma) {
  typename Sc::Particles p(static_cast<std::size_t>(n));
  const double c = 1, p0 = c * c / gamma, k = 2 * M_PI;
  // equal masses placed at the mass coordinate of rho = 1 + A sin(kx): x + A(1 - cos kx)/k = (i+1/2)/n
  for (int i = 0; i < n; ++i) {
    const double target = (i + 0.5) / n;
    double x = target;
    for (int it = 0; it < 50; ++it) x -= (x + amp * (1 - std::cos(k * x)) / k - target) / (1 + amp * std::sin(k * x));
    const double rho = 1 + amp * std::sin(k * x);
    p.x(0, i) = x;
    p.v(0, i) = c * amp * std::sin(k * x);
    p.m[static_cast<std::size_t>(i)] = 1.0 / n;
    p.h[static_cast<std::size_t>(i)] = 1.2 / n;
    p.u[static_cast<std::size_t>(i)] = p0 * std::pow(rho, gamma - 1) / (gamma - 1);
  }
  return p;
}

constexpr Physics wave_physics{.viscosity = false, .energy = EnergyForm::asymmetric};
using Wave = Scene<1, double, CubicSpline, IdealGas, fields_for(wave_physics, true), BruteForce>;

Box<1> unit_periodic() {
  Box<1> b;
  b.periodic = {true};
  return b;
}
}  // namespace

TEST_CASE("advance_to lands exactly on the requested times without sliver steps") {
  auto sim = small_sod(180);
  double last_full = 0;
  for (double t : {0.01, 0.0234567, 0.05}) {
    sim.advance_to(t);
    CHECK(sim.state().time == t);
    last_full = sim.state().dt_next;
    CHECK(sim.state().dt > 0.25 * last_full);  // the step before landing was halved at most once
  }
  CHECK_THROWS_AS(sim.advance_to(0.01), InputError);  // going back in time
}

TEST_CASE("the first step is the Courant step C h / v_sig with v_sig = 2c for a gas at rest") {
  using Sc = Scene<3, double, CubicSpline, IdealGas, Fields{}, BruteForce>;
  const int n = 6;
  Sc::Particles p(n * n * n);
  for (int k = 0; k < n * n * n; ++k) {
    p.x.col(k) = Eigen::Vector3d((k % n + 0.5) / n, (k / n % n + 0.5) / n, (k / (n * n) + 0.5) / n);
    p.m[static_cast<std::size_t>(k)] = 1.0 / (n * n * n);
    p.h[static_cast<std::size_t>(k)] = 0.2;
    p.u[static_cast<std::size_t>(k)] = 2.0;
  }
  Box<3> box;
  box.periodic = {true, true, true};
  Parameters<Sc> prm;
  prm.eos.gamma = 1.4;
  prm.time.courant = 0.25;
  Simulation<Sc> sim(p, prm, box);
  const auto& q = sim.particles();
  const double c = std::sqrt(1.4 * 0.4 * q.rho[0] * 2.0 / q.rho[0]);
  CHECK(q.cs[0] == Approx(c).epsilon(1e-14));
  CHECK(sim.state().dt_next == Approx(0.25 * q.h[0] / (2 * c)).epsilon(1e-12));
}

TEST_CASE("a step never exceeds the growth limit times the previous one") {
  auto sim = small_sod(360);
  double prev = sim.state().dt_next;
  for (int s = 0; s < 200; ++s) {
    sim.step();
    CHECK(sim.state().dt_next <= 1.1 * prev * (1 + 1e-15));
    prev = sim.state().dt_next;
  }
}

TEST_CASE("a run restarted from its particles and RunState continues bit-identically") {
  auto a = small_sod(270);
  for (int s = 0; s < 30; ++s) a.step();
  const auto saved = a.particles();
  const RunState state = a.state();
  for (int s = 0; s < 30; ++s) a.step();
  Simulation<Sod> b(saved, ShockTubeDefaults::parameters(1.4), a.box(), state);
  for (int s = 0; s < 30; ++s) b.step();
  CHECK(b.state().step == a.state().step);
  CHECK(b.state().time == a.state().time);
  CHECK(b.state().dt_next == a.state().dt_next);
  CHECK(bit_identical(a.particles(), b.particles()));
}

TEST_CASE("a restart without a running engine's RunState is refused") {
  auto tube = ShockTubeDefaults::tube(scenes::sod_left, scenes::sod_right, 90, 1.4);
  CHECK_THROWS_WITH(Simulation<Sod>(tube.particles, ShockTubeDefaults::parameters(1.4), tube.box, RunState{}),
                    Catch::Contains("dt_next"));
}

TEST_CASE("leapfrog KDK converges at second order in dt") {
  // the same sound wave to t = 0.25 with fixed steps dt, dt/2, dt/4; errors against dt/16
  auto run = [](double dt) {
    Parameters<Wave> prm;
    prm.eos.gamma = 5.0 / 3.0;
    prm.physics = wave_physics;
    prm.time.dt_max = dt;
    prm.time.growth = 2;
    Simulation<Wave> sim(sound_wave<Wave>(64, 0.05, 5.0 / 3.0), prm, unit_periodic());
    sim.advance_to(0.25);
    return sim.particles();
  };
  const double dt = 2e-3;  // below the Courant step 0.3 h/(2c) ~ 2.8e-3
  const auto ref = run(dt / 16), p1 = run(dt), p2 = run(dt / 2), p3 = run(dt / 4);
  auto err = [&](const Wave::Particles& p) {
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      e = std::max(e, std::abs(p.x(0, static_cast<Eigen::Index>(i)) - ref.x(0, static_cast<Eigen::Index>(i))));
    return e;
  };
  const double e1 = err(p1), e2 = err(p2), e3 = err(p3);
  INFO("position errors " << e1 << " " << e2 << " " << e3);
  CHECK(e1 / e2 == Approx(4).epsilon(0.1));
  CHECK(e2 / e3 == Approx(4).epsilon(0.1));
}

TEST_CASE("a linear sound wave travels at the speed of sound") {
  // after one period lambda/c = 1 the wave is back where it started: compare v
  const double amp = 1e-4, gamma = 5.0 / 3.0;
  Parameters<Wave> prm;
  prm.eos.gamma = gamma;
  prm.physics = wave_physics;
  const auto p0 = sound_wave<Wave>(128, amp, gamma);
  Simulation<Wave> sim(p0, prm, unit_periodic());
  sim.advance_to(1.0);
  const auto& p = sim.particles();
  double err = 0, err_shifted = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x(0, static_cast<Eigen::Index>(i));
    err = std::max(err, std::abs(p.v(0, static_cast<Eigen::Index>(i)) - amp * std::sin(2 * M_PI * x)));
    // a wave at 0.99 c would be 0.01 behind: the test can tell the difference
    err_shifted =
        std::max(err_shifted, std::abs(p.v(0, static_cast<Eigen::Index>(i)) - amp * std::sin(2 * M_PI * (x + 0.01))));
  }
  INFO("max |v - v_exact| / A = " << err / amp << " (0.99 c would give " << err_shifted / amp << ")");
  CHECK(err / amp < 0.02);
  CHECK(err_shifted > 2 * err);
}

}  // namespace test_integrator
