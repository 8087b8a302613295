// Failure is loud: every guard is triggered on purpose, by a run that really goes wrong where
// possible, and must name the step, the particle (index and id), its position, the quantity and
// its value; after the failure the engine holds the last good state. Bad input is refused with
// the field and particle named.
// ctest-labels: unit
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "sph/integrate/guards.hpp"
#include "sph/kernels.hpp"
#include "sph/simulation.hpp"
#include "sph/tree/brute_force.hpp"

namespace test_guards {

using namespace sph;
using Catch::Contains;

namespace {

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

/// Advance until the engine throws; return the message, after checking that the engine then
/// holds exactly the state before the failing step (the runs here ask for it: keep_last_good).
template <class Sim>
std::string run_until_failure(Sim& sim, int max_steps) {
  REQUIRE(sim.parameters().keep_last_good);
  for (int s = 0; s < max_steps; ++s) {
    const auto before = sim.particles();
    const RunState state = sim.state();
    try {
      sim.step();
    } catch (const InstabilityError& e) {
      CHECK(sim.state().step == state.step);
      CHECK(sim.state().time == state.time);
      CHECK(bit_identical(sim.particles(), before));
      return e.what();
    }
  }
  FAIL("no instability within " << max_steps << " steps");
  return {};
}

using Gas1 = Scene<1, double, CubicSpline, IdealGas, Fields{}, BruteForce>;

Gas1::Particles uniform_gas(int n, double u) {
  Gas1::Particles p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    p.x(0, i) = (i + 0.5) / n;
    p.m[static_cast<std::size_t>(i)] = 1.0 / n;
    p.h[static_cast<std::size_t>(i)] = 1.2 / n;
    p.u[static_cast<std::size_t>(i)] = u;
    p.id[static_cast<std::size_t>(i)] = 1000 + i;
  }
  return p;
}

Box<1> unit_periodic() {
  Box<1> b;
  b.periodic = {true};
  return b;
}

Parameters<Gas1> gas_params() {
  Parameters<Gas1> prm;
  prm.eos.gamma = 1.4;
  prm.keep_last_good = true;
  return prm;
}
}  // namespace

TEST_CASE("negative internal energy: the notes' energy equation next to a strong blast") {
  // a hot slab in a cold gas: the symmetric form cools the cold particles beside it below zero
  auto p = uniform_gas(100, 1e-6);
  for (int i = 45; i < 55; ++i) p.u[static_cast<std::size_t>(i)] = 10;
  Simulation<Gas1> sim(p, gas_params(), unit_periodic());
  const std::string w = run_until_failure(sim, 20);
  INFO(w);
  CHECK(w.find("step 1 (t = ") == 0);
  CHECK_THAT(w, Contains("particle ") && Contains("(id 10") && Contains("at x = (") &&
                    Contains("internal energy u = -") && Contains("is not positive"));
}

TEST_CASE("non-positive density: the continuity equation under an expansion faster than the step resolves") {
  constexpr Physics ph{.density = DensityMethod::continuity, .viscosity = false};
  using Cont = Scene<1, double, CubicSpline, IdealGas, fields_for(ph, true), BruteForce>;
  Cont::Particles p(60);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = (double(i) + 0.5) / 60 - 0.5;
    p.x(0, static_cast<Eigen::Index>(i)) = x;
    p.v(0, static_cast<Eigen::Index>(i)) = 2000 * x;  // div v = 2000, while the Courant step ~ h/c
    p.m[i] = 1.0 / 60;
    p.h[i] = 1.2 / 60;
    p.u[i] = 1;
  }
  Parameters<Cont> prm;
  prm.eos.gamma = 1.4;
  prm.physics = ph;
  prm.keep_last_good = true;
  Simulation<Cont> sim(p, prm, Box<1>{Vec<1>(-100.0), Vec<1>(100.0), {false}});
  const std::string w = run_until_failure(sim, 100);
  INFO(w);
  CHECK(w.find("step ") == 0);
  CHECK_THAT(w, Contains("(id ") && Contains("at x = (") && Contains("density rho = -") && Contains("continuity") &&
                    Contains("not positive"));
}

TEST_CASE("NaN: a non-finite velocity is caught after the step with the particle named") {
  Simulation<Gas1> sim(uniform_gas(50, 1), gas_params(), unit_periodic());
  sim.step();
  sim.particles().a(0, 17) = std::numeric_limits<double>::quiet_NaN();  // a corrupted force
  const std::string w = run_until_failure(sim, 1);
  INFO(w);
  CHECK(w.find("step 2 (t = ") == 0);
  CHECK_THAT(w, Contains("particle 17 (id 1017)") && Contains("velocity v component 0 = ") && Contains("nan") &&
                    Contains("is not finite"));
}

TEST_CASE("a particle leaving the box along an open axis is caught after the drift") {
  using Open = Scene<1, double, CubicSpline, IdealGas, Fields{}, BruteForce>;
  Open::Particles p(20);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x(0, static_cast<Eigen::Index>(i)) = (double(i) + 0.5) / 20;
    p.m[i] = 0.05;
    p.h[i] = 0.06;
    p.u[i] = 1;
  }
  p.v(0, 19) = 100;  // runs out through x = 1 within a step
  Parameters<Open> prm;
  prm.eos.gamma = 1.4;
  prm.keep_last_good = true;
  Simulation<Open> sim(p, prm, Box<1>{});
  const std::string w = run_until_failure(sim, 5);
  INFO(w);
  CHECK_THAT(w, Contains("particle 19 (id 19)") && Contains("left the box [0, 1]"));
}

TEST_CASE("time step below its floor: the engine says which condition and particle set it") {
  auto prm = gas_params();
  prm.time.dt_min = 1.0;  // larger than any Courant step here
  CHECK_THROWS_MATCHES(Simulation<Gas1>(uniform_gas(50, 1), prm, unit_periodic()), InstabilityError,
                       Catch::Matchers::Predicate<InstabilityError>(
                           [](const InstabilityError& e) {
    const std::string w = e.what();
    return w.find("step 0") == 0 && w.find("time step dt = ") != std::string::npos &&
           w.find("below the floor dt_min = 1") != std::string::npos &&
           w.find("Courant condition") != std::string::npos && w.find("(id 10") != std::string::npos;
                           },
                           "names the step, dt, the floor, the condition and the particle"));
}

TEST_CASE("a smoothing length that does not converge stops the run with the particle named") {
  auto prm = gas_params();
  prm.h.max_iterations = 1;
  auto p = uniform_gas(50, 1);
  for (auto& h : p.h) h = 1e-5;
  CHECK_THROWS_WITH(Simulation<Gas1>(p, prm, unit_periodic()),
                    Contains("smoothing length did not converge for particle 0 (id 1000)"));
}

TEST_CASE("check_state names each offending quantity") {
  auto base = uniform_gas(10, 1);
  for (auto& r : base.rho) r = 1;
  for (auto& c : base.cs) c = 1;
  for (auto& pr : base.p) pr = 0.4;
  CHECK_NOTHROW(check_state(base, 5, 0.5));
  auto expect = [&](auto corrupt, const char* what) {
    auto p = base;
    corrupt(p);
    CHECK_THROWS_WITH(check_state(p, 5, 0.5),
                      Contains("step 5 (t = 0.5): particle 3 (id 1003) at x = (") && Contains(what));
  };
  expect([](auto& p) { p.rho[3] = 0; }, "density rho = 0 is not positive");
  expect([](auto& p) { p.h[3] = -1e-3; }, "smoothing length h = -0.001 is not positive");
  expect([](auto& p) { p.u[3] = 0; }, "internal energy u = 0 is not positive");
  expect([](auto& p) { p.omega[3] = -0.5; }, "grad-h factor omega = -0.5 is not positive");
  expect([](auto& p) { p.p[3] = std::numeric_limits<double>::infinity(); }, "pressure p = inf is not finite");
  expect([](auto& p) { p.du[3] = std::numeric_limits<double>::quiet_NaN(); }, "energy rate du = nan is not finite");
  expect([](auto& p) { p.x(0, 3) += std::numeric_limits<double>::quiet_NaN(); }, "position x component 0");
}

TEST_CASE("bad input is refused at construction with the field and particle named") {
  auto p = uniform_gas(20, 1);
  SECTION("a cold particle") {
    p.u[7] = 0;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, gas_params(), unit_periodic()),
                      Contains("particle 7 (id 1007) field 'u' is 0") && Contains("u > 0"));
  }
  SECTION("a particle outside the periodic box") {
    p.x(0, 4) = 1.5;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, gas_params(), unit_periodic()),
                      Contains("particle 4 (id 1004) x[0] = 1.5 lies outside the periodic box"));
  }
  SECTION("a non-positive mass") {
    p.m[2] = -1;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, gas_params(), unit_periodic()), Contains("particle 2 (id 1002) field 'm'"));
  }
  SECTION("parameters out of range") {
    auto prm = gas_params();
    prm.eos.gamma = 0.9;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, prm, unit_periodic()), Contains("gamma = 0.9"));
    prm = gas_params();
    prm.time.courant = 2;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, prm, unit_periodic()), Contains("courant = 2"));
    prm = gas_params();
    prm.force.xsph.epsilon = 1.5;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, prm, unit_periodic()), Contains("epsilon = 1.5"));
    prm = gas_params();
    prm.force.viscosity.alpha = -1;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, prm, unit_periodic()), Contains("alpha = -1"));
  }
  SECTION("a scheme whose fields the scene does not store") {
    auto prm = gas_params();  // Gas1 stores u only: no switch fields, no vxsph, no drho
    prm.physics.viscosity_switch = ViscositySwitch::balsara;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, prm, unit_periodic()),
                      Contains("physics.viscosity_switch = balsara") && Contains("Fields::velocity_gradients"));
    prm = gas_params();
    prm.physics.viscosity_switch = ViscositySwitch::morris_monaghan;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, prm, unit_periodic()),
                      Contains("physics.viscosity_switch = morris-monaghan") && Contains("Fields::alpha"));
    prm = gas_params();
    prm.physics.density = DensityMethod::continuity;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, prm, unit_periodic()),
                      Contains("physics.density = continuity") && Contains("Fields::continuity"));
    prm = gas_params();
    prm.force.xsph.epsilon = 0.5;
    CHECK_THROWS_WITH(Simulation<Gas1>(p, prm, unit_periodic()),
                      Contains("force.xsph.epsilon = 0.5") && Contains("Fields::xsph"));
    prm = gas_params();
    prm.physics.viscosity = false;  // no viscosity: the switch is not in effect and needs nothing
    prm.physics.viscosity_switch = ViscositySwitch::cullen_dehnen;
    CHECK_NOTHROW(Simulation<Gas1>(p, prm, unit_periodic()));
  }
  SECTION("no particles") {
    CHECK_THROWS_WITH(Simulation<Gas1>(Gas1::Particles{}, gas_params(), unit_periodic()), Contains("no particles"));
  }
}

}  // namespace test_guards
