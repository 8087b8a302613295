// Tutorial: Sod's shock tube in one dimension, from particles to the error against the exact
// solution. Read it top to bottom; each step of run() is one idea of the engine.
//
//   1. the scene: what is fixed at compile time (dimension, kernel, EOS, the stored fields)
//   2. the particles: equal masses, spacing 1/8 on the dense side (rho = 1 | 0.125)
//   3. the parameters: the run-time choices (viscosity switch, XSPH, energy form, Courant)
//   4. the run: sph::run::run to t = 0.2 (include/sph/run/run_loop.hpp)
//   5. the answer: L1 errors against the exact Riemann solution (Toro 2009, ch. 4)
//
// The tube is periodic on [-1, 1): the interface at x = 0 is Sod's, the one at x = +-1 its
// mirror; waves from the far interface stay outside -0.4 <= x <= 0.4 until t = 0.2.
#include <cstdio>

#include "sph/kernels/cubic_spline.hpp"
#include "sph/physics/eos.hpp"
#include "sph/reference/analytic/l1.hpp"
#include "sph/reference/analytic/riemann.hpp"
#include "sph/run/run_loop.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

// 1. The scene: 1-D, double, the M4 cubic spline, an ideal gas, and the fields that the
//    Morris-Monaghan switch (alpha, its rate, div v) and XSPH (the drift velocity) need.
constexpr sph::Physics physics{.viscosity_switch = sph::ViscositySwitch::morris_monaghan,
                               .energy = sph::EnergyForm::asymmetric};
using Tube = sph::Scene<1, double, sph::CubicSpline, sph::IdealGas, sph::fields_for(physics, true, true)>;

constexpr double gamma_sod = 1.4;
constexpr sph::analytic::Primitive left{1.0, 0.0, 1.0}, right{0.125, 0.0, 0.1};

// 2. The particles: n_left of them in [-1, 0) and n_left / 8 in [0, 1), all of one mass, at rest,
//    u = p / ((gamma - 1) rho). h is a first guess: the engine solves h with the density.
Tube::Particles make_particles(int n_left) {
  const int n_right = n_left / 8;
  Tube::Particles p(static_cast<std::size_t>(n_left + n_right));
  const double m = 1.0 / n_left;  // rho_left * length / n_left
  for (int k = 0; k < n_left + n_right; ++k) {
    const bool l = k < n_left;
    const double dx = l ? 1.0 / n_left : 1.0 / n_right;
    const double x = l ? -1.0 + (k + 0.5) * dx : (k - n_left + 0.5) * dx;
    const auto& s = l ? left : right;
    const auto i = static_cast<std::size_t>(k);
    p.x(0, k) = x;
    p.m[i] = m;
    p.h[i] = dx;
    p.u[i] = s.p / ((gamma_sod - 1) * s.rho);
  }
  return p;
}

// 3. The parameters: everything here is a run-time value; one compiled scene serves all of them.
sph::Parameters<Tube> make_parameters() {
  sph::Parameters<Tube> prm;
  prm.physics = physics;
  prm.eos.gamma = gamma_sod;
  prm.h.eta = 1.0;               // h = eta m / rho in 1-D
  prm.force.xsph.epsilon = 1.0;  // XSPH drift (0 would switch it off)
  prm.switches.alpha_min = 0.1;  // the Morris-Monaghan floor
  prm.time.courant = 0.3;
  return prm;
}

int main() {
  sph::Box<1> box;
  box.lo[0] = -1;
  box.hi[0] = 1;
  box.periodic[0] = true;
  sph::Simulation<Tube> sim(make_particles(1600), make_parameters(), box);

  // 4. The run: to t = 0.2, with a progress line every 500 steps.
  sph::run::RunOptions<Tube> opt;
  opt.t_end = 0.2;
  opt.on_step = [](const sph::Simulation<Tube>& s) {
    if (s.state().step % 500 == 0)
      std::printf("step %lld, t = %.4f\n", static_cast<long long>(s.state().step), s.state().time);
  };
  sph::run::run(sim, opt);

  // 5. The answer: L1 of rho, v, p over -0.4 <= x <= 0.4 against the exact solution.
  const auto& p = sim.particles();
  const sph::analytic::ExactRiemann exact(left, right, gamma_sod);
  const auto e = sph::analytic::riemann_l1(p.x.row(0), p.rho, p.v.row(0), p.p, exact, 0.2, 0.0, -0.4, 0.4);
  std::printf("%s: %lld steps, L1(rho) = %.3e, L1(v) = %.3e, L1(p) = %.3e\n",
              sph::describe_viscosity(sim.parameters()).c_str(), static_cast<long long>(sim.state().step), e.rho, e.v,
              e.p);
  // The exit status says whether the density error is below 2e-3 (a first-order scheme at this
  // resolution; ctest runs this tutorial as a test).
  return e.rho < 2e-3 ? 0 : 1;
}
