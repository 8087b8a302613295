// Tutorial: a 3-D Sedov-Taylor blast, and where its shock is against the self-similar solution.
// Read it top to bottom:
//
//   1. the scene: 3-D, the cubic spline, an ideal gas, the fields of the Cullen-Dehnen switch
//   2. the particles: a cubic lattice in the periodic unit cube, cold gas, the energy E = 1 put
//      into the particles nearest the centre
//   3. the parameters: the switch and the entropy-conserving energy equation, chosen at run time
//   4. the run: to t = 0.05 with the library's run loop
//   5. the answer: the shock radius (the mean radius of the densest particles) against
//      R(t) = xi_0 (E t^2 / rho_0)^(1/5) (Sedov 1959; analytic/sedov.hpp)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "sph/ics/lattice.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/physics/eos.hpp"
#include "sph/reference/analytic/sedov.hpp"
#include "sph/run/run_loop.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

// 1. The scene.
constexpr sph::Physics physics{.viscosity_switch = sph::ViscositySwitch::cullen_dehnen,
                               .energy = sph::EnergyForm::asymmetric};
using Blast = sph::Scene<3, double, sph::CubicSpline, sph::IdealGas, sph::fields_for(physics, true)>;

constexpr int n_side = 24;
constexpr double gamma_gas = 5.0 / 3.0, E_blast = 1.0, rho0 = 1.0, t_end = 0.05;

// 2. The particles: equal masses on the lattice, u tiny everywhere but in the particles within
//    1.5 spacings of the centre, which share E between them.
Blast::Particles make_particles(const sph::Box<3>& box) {
  const auto x = sph::ics::cubic_lattice<3, double>(box, {n_side, n_side, n_side});
  Blast::Particles p(static_cast<std::size_t>(x.cols()));
  const double dx = 1.0 / n_side, m = rho0 / double(p.size());
  std::vector<std::size_t> hot;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    p.x.col(c) = x.col(c);
    p.m[i] = m;
    p.h[i] = 1.2 * dx;
    p.u[i] = 1e-6;
    if ((x.col(c).array() - 0.5).matrix().norm() < 1.5 * dx) hot.push_back(i);
  }
  for (const std::size_t i : hot) p.u[i] = E_blast / (m * double(hot.size()));
  return p;
}

// 3. The parameters.
sph::Parameters<Blast> make_parameters() {
  sph::Parameters<Blast> prm;
  prm.physics = physics;
  prm.eos.gamma = gamma_gas;
  prm.h.eta = 1.2;
  prm.time.courant = 0.3;
  return prm;
}

int main() {
  sph::Box<3> box;
  box.periodic = {true, true, true};
  sph::Simulation<Blast> sim(make_particles(box), make_parameters(), box);

  // 4. The run.
  sph::run::RunOptions<Blast> opt;
  opt.t_end = t_end;
  sph::run::run(sim, opt);

  // 5. The answer: the mean distance from the centre of the 1 % densest particles.
  const auto& p = sim.particles();
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  const std::size_t k = p.size() / 100;
  std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(k), order.end(),
                    [&](std::size_t a, std::size_t b) { return p.rho[a] > p.rho[b]; });
  double R = 0;
  for (std::size_t q = 0; q < k; ++q) {
    const auto c = static_cast<Eigen::Index>(order[q]);
    R += box.min_image(p.x.col(c) - sph::Vec<3, double>::Constant(0.5)).norm() / double(k);
  }
  const double R_exact = sph::analytic::SedovTaylor(3, gamma_gas, E_blast, rho0).shock_radius(t_end);
  std::printf("%s\n%lld steps: shock radius %.4f against %.4f (%+.1f %%), peak density %.2f (exact %.2f)\n",
              sph::describe_viscosity(sim.parameters()).c_str(), static_cast<long long>(sim.state().step), R, R_exact,
              100 * (R / R_exact - 1), p.rho[order[0]], rho0 * (gamma_gas + 1) / (gamma_gas - 1));
  // The exit status says whether the shock is within 10 % of the exact radius (ctest runs this).
  return std::abs(R / R_exact - 1) < 0.1 ? 0 : 1;
}
