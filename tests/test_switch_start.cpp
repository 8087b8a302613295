// The start value of an evolving viscosity switch (physics/switches.hpp, SwitchParams): unset,
// the switch starts at rest (alpha_min with Morris-Monaghan, 0 with Cullen-Dehnen) and must
// still find a shock by itself. Oracles: the exact Riemann solution of Sod's tube (Toro 2009),
// its shock position and its undisturbed right state.
// ctest-labels: physics
#include <catch2/catch.hpp>

#include <cmath>

#include "problems/shock_tube.hpp"
#include "sph/reference/analytic/l1.hpp"
#include "sph/reference/analytic/riemann.hpp"

namespace test_switch_start {

using namespace sph;
using scenes::ShockTubeDefaults;
using TubeScene = ShockTubeDefaults::Scene;

namespace {

/// Sod's tube with the shock-tube settings, the switch replaced by `sw` and its start left unset.
Parameters<TubeScene> at_rest(ViscositySwitch sw) {
  auto prm = ShockTubeDefaults::parameters(scenes::sod_gamma);
  prm.physics.viscosity_switch = sw;
  prm.switches.alpha_initial.reset();
  return prm;
}

}  // namespace

TEST_CASE("an unset alpha_initial starts a switch at its floor, a given one wins") {
  SwitchParams<double> sp;
  CHECK(sp.initial_alpha(true) == 0.0);
  CHECK(sp.initial_alpha(false) == sp.alpha_min);
  sp.alpha_initial = 0.7;
  CHECK(sp.initial_alpha(true) == 0.7);
  CHECK(sp.initial_alpha(false) == 0.7);
  sp.alpha_initial = -0.1;
  CHECK_THROWS_WITH(sp.validate(1.0), Catch::Contains("alpha_initial = -0.1"));

  auto tube = ShockTubeDefaults::tube(scenes::sod_left, scenes::sod_right, 360, scenes::sod_gamma);
  for (const auto sw : {ViscositySwitch::cullen_dehnen, ViscositySwitch::morris_monaghan}) {
    const Simulation<TubeScene> sim(tube.particles, at_rest(sw), tube.box);
    const double expect = sw == ViscositySwitch::cullen_dehnen ? 0.0 : 0.1;
    INFO(name_of(sw));
    for (std::size_t i = 0; i < sim.particles().size(); ++i) REQUIRE(sim.particles().alpha[i] == expect);
  }
}

TEST_CASE("the Cullen-Dehnen switch started at rest finds Sod's shock, the gas far ahead stays near zero") {
  constexpr double t = 0.15;
  auto tube = ShockTubeDefaults::tube(scenes::sod_left, scenes::sod_right, 720, scenes::sod_gamma);
  Simulation<TubeScene> sim(tube.particles, at_rest(ViscositySwitch::cullen_dehnen), tube.box);
  sim.advance_to(t);
  const analytic::ExactRiemann exact(tube.left, tube.right, scenes::sod_gamma);
  const double x_shock = exact.shock_speed_R() * t;
  const auto& p = sim.particles();
  double alpha_at_shock = 0, alpha_ahead = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x = p.x(0, static_cast<Eigen::Index>(i)), h = p.h[i];
    if (std::abs(x - x_shock) < 3 * h) alpha_at_shock = std::max(alpha_at_shock, double(p.alpha[i]));
    if (x > x_shock + 0.05 && x < 0.45) alpha_ahead = std::max(alpha_ahead, double(p.alpha[i]));
  }
  const auto e = analytic::riemann_l1(p.x.row(0), p.rho, p.v.row(0), p.p, exact, t, 0.0, -0.4, 0.4);
  INFO("shock at x = " << x_shock << ": max alpha " << alpha_at_shock << ", ahead " << alpha_ahead << "; L1 rho "
                       << e.rho << ", v " << e.v << ", p " << e.p);
  // The switch rises towards alpha_max = 1 in the shock. Cullen & Dehnen's detector sees the
  // compression a little before it arrives (its aim), but more than 0.05 ahead of the shock,
  // eight smoothing lengths of the right state, alpha stays within 1e-4 of its start at 0.
  CHECK(alpha_at_shock > 0.5);
  CHECK(alpha_ahead < 1e-4);
  // Shock capturing is not lost: the errors are those of the tube's default settings, whose
  // L1(rho) at 720 particles is 1.1e-3 (test_sod_accuracy.cpp bounds them at 1440).
  CHECK(e.rho <= 1.4e-3);
  CHECK(e.v <= 3e-3);
  CHECK(e.p <= 2e-3);
}

}  // namespace test_switch_start
