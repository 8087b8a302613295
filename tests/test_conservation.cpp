// Conservation laws of the whole engine over many steps: total linear momentum (pairwise
// antisymmetry of every force term), angular momentum (central pair forces of radial kernels),
// and total energy through a 3-D Sedov blast with adaptive h and viscosity; linear momentum and
// energy also with the IAD gradients (physics/iad.hpp), whose forces are antisymmetric but not
// central (so angular momentum is not among their tests).
// ctest-labels: physics
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "sph/integrate/diagnostics.hpp"
#include "sph/kernels.hpp"
#include "sph/simulation.hpp"
#include "sph/tree/brute_force.hpp"

#include "scheme_support.hpp"

namespace test_conservation {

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

/// Random positions in [lo, hi)^D, random velocities, masses and energies: a disordered state
/// with shocks, shear and expansion everywhere.
template <class P>
P disordered(std::size_t n, unsigned seed, double lo, double hi, double vscale) {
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
    p.m[i] = (1 + U(rng)) / double(n);
    p.h[i] = 0.1;
    p.u[i] = 0.5 + U(rng);
  }
  return p;
}

template <class Sc>
Simulation<Sc> run(const typename Sc::Particles& p, const Box<Sc::dim>& box, const Scheme& sc, int steps,
                   double dt_max = 1e30) {
  Parameters<Sc> prm;
  if constexpr (Sc::Eos::needs_energy) prm.eos.gamma = 5.0 / 3.0;
  use_scheme(prm, sc);
  prm.time.dt_max = dt_max;
  Simulation<Sc> sim(p, prm, box);
  for (int s = 0; s < steps; ++s) sim.step();
  return sim;
}
}  // namespace

namespace {
/// 400 random particles in the periodic unit cube, 100 steps: total momentum to 1e-13, mass exact.
template <Scheme sc>
void check_momentum_3d() {
  using Sc = SchemeScene<3, CubicSpline, IdealGas, sc, BruteForce>;
  Box<3> box;
  box.periodic = all<3>(true);
  const auto p0 = disordered<typename Sc::Particles>(400, 1, 0, 1, 1.0);
  const auto c0 = conserved(p0);
  const auto sim = run<Sc>(p0, box, sc, 100);
  const auto c1 = conserved(sim.particles());
  INFO("|dP| / sum m|v| = " << (c1.momentum - c0.momentum).norm() / c0.momentum_scale);
  CHECK((c1.momentum - c0.momentum).norm() / c0.momentum_scale < 1e-13);
  CHECK(c1.mass == Approx(c0.mass).epsilon(1e-15));
}
}  // namespace

TEST_CASE("total linear momentum is conserved to 1e-13 over 100 steps from a random disordered state") {
  SECTION("3-D periodic, Morris-Monaghan viscosity, conductivity, XSPH") {
    constexpr Scheme sc{.physics = {.viscosity_switch = ViscositySwitch::morris_monaghan},
                        .conductivity = true,
                        .xsph = true};
    check_momentum_3d<sc>();
  }
  SECTION("3-D periodic, IAD gradients, Morris-Monaghan viscosity, conductivity, XSPH") {
    constexpr Scheme sc{.physics = {.viscosity_switch = ViscositySwitch::morris_monaghan, .gradients = Gradients::iad},
                        .conductivity = true,
                        .xsph = true};
    check_momentum_3d<sc>();
  }
  SECTION("2-D open, Balsara switch, asymmetric energy, Wendland C4") {
    constexpr Scheme sc{.physics = {.viscosity_switch = ViscositySwitch::balsara, .energy = EnergyForm::asymmetric}};
    using Sc = SchemeScene<2, WendlandC4, IdealGas, sc, BruteForce>;
    Box<2> box;  // open: large enough that nothing leaves it
    box.lo.setConstant(-5);
    box.hi.setConstant(6);
    const auto p0 = disordered<Sc::Particles>(400, 2, 0, 1, 1.0);
    const auto c0 = conserved(p0);
    const auto sim = run<Sc>(p0, box, sc, 100);
    const auto c1 = conserved(sim.particles());
    INFO("|dP| / sum m|v| = " << (c1.momentum - c0.momentum).norm() / c0.momentum_scale);
    CHECK((c1.momentum - c0.momentum).norm() / c0.momentum_scale < 1e-13);
  }
}

namespace {
/// A disordered ball of radius 0.5 about the origin: a cubic lattice (spacing dx) with every
/// particle displaced at random by up to 0.4 dx, rotating rigidly at angular speed 2 about z, with
/// random velocities of size 0.3 on top. (A lattice-based ball rather than uniform random points,
/// so that no particle starts isolated at the free surface.)
template <class P>
P spinning_ball(double dx, unsigned seed) {
  constexpr int D = P::dim;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  const int n = static_cast<int>(std::round(1.0 / dx));
  P p;
  std::array<int, D> c{};
  while (true) {
    Vec<D, double> x;
    for (int d = 0; d < D; ++d) x[d] = (c[d] + 0.5) * dx - 0.5 + 0.8 * dx * U(rng);
    if (x.norm() < 0.5) {
      Vec<D, double> v;
      for (int d = 0; d < D; ++d) v[d] = 0.3 * U(rng);
      v[0] -= 2 * x[1];
      v[1] += 2 * x[0];
      [[maybe_unused]] const auto i = p.append(x, v, std::pow(dx, D), 1.2 * dx);
      if constexpr (P::fields.energy) p.u[i] = 1 + U(rng);
    }
    int d = 0;
    for (; d < D; ++d) {
      if (++c[d] < n) break;
      c[d] = 0;
    }
    if (d == D) break;
  }
  return p;
}

template <template <int, class> class K, template <class> class Eos, Physics ph, int D>
void check_angular(double dx, unsigned seed) {
  constexpr Scheme sc{.physics = ph};
  using Sc = SchemeScene<D, K, Eos, sc, BruteForce>;
  Box<D> box;  // open: large enough that nothing leaves it
  box.lo.setConstant(-5);
  box.hi.setConstant(5);
  const auto p0 = spinning_ball<typename Sc::Particles>(dx, seed);
  const auto c0 = conserved(p0);
  // at most t = 0.1 after 100 steps: the ball keeps its size (its edge expands at about c)
  const auto sim = run<Sc>(p0, box, sc, 100, 1e-3);
  const auto c1 = conserved(sim.particles());
  const double scale = std::max(c0.angular_scale, c1.angular_scale);
  const double err = (c1.angular_momentum - c0.angular_momentum).norm() / scale;
  using Kernel = typename Sc::Kernel;
  INFO(Kernel::name << " D = " << D << " N = " << p0.size() << ": |dL| / sum m |r||v| = " << err
                    << ", L = " << c0.angular_momentum.transpose() << ", t = " << sim.state().time);
  CHECK(err < 1e-13);
  CHECK((c1.momentum - c0.momentum).norm() / c0.momentum_scale < 1e-13);
}
}  // namespace

TEST_CASE("total angular momentum is conserved to 1e-13 over 100 steps for the radial kernels") {
  // The ball's edge expands freely into vacuum. An ideal gas cools towards u = 0 at such an edge
  // within these 100 steps, which stops the run on the cooling time step (a particle at a free
  // surface with few neighbours has a small Omega, so its p/(Omega rho^2) is large); so the gas
  // is isothermal here: the pair forces are central whatever the EOS. The energy-equation terms
  // (pressure work, conductivity) do not enter the angular momentum; their instantaneous balance
  // is checked in test_forces.
  constexpr Physics visc{};
  constexpr Physics bal{.viscosity_switch = ViscositySwitch::balsara};
  constexpr Physics mm{.viscosity_switch = ViscositySwitch::morris_monaghan};
  check_angular<CubicSpline, Isothermal, visc, 2>(1.0 / 20, 3);
  check_angular<WendlandC2, Isothermal, mm, 2>(1.0 / 20, 4);
  check_angular<Gaussian, Isothermal, bal, 3>(1.0 / 8, 5);
  check_angular<WendlandC4, Isothermal, mm, 3>(1.0 / 8, 6);
}

namespace {
/// The worst |E(t) - E0|/E0 of the blast over 0 <= t <= 0.1 (checked every 0.01).
double sedov_energy_error(Gradients gradients, double courant) {
  // Phantom's own regression set-up (its test_sedov, tolerance 2e-4 for global time steps): a
  // uniform lattice rho = 1 in the periodic box [-0.5, 0.5]^3, E = 1 spread evenly over the
  // particles within r < 2 eta dx of the centre, a cold medium elsewhere (here u = 1e-5 instead of
  // 0: the engine needs u > 0), adaptive h with eta = 1.2, viscosity alpha = 1, beta = 2, the
  // entropy-conserving (asymmetric) energy equation Phantom uses, the step 0.1 h/c of Phantom's
  // C_cour = 0.1 (ours counts v_sig = c_i + c_j, so 0.2) and its velocity corrector tolerance 1e-3.
  // (The notes' symmetric form drives the cold particles next to the blast to u < 0 in the first
  // step; the guards stop such a run, see test_guards.)
  constexpr Physics ph{.energy = EnergyForm::asymmetric};
  using Sc = Scene<3, double, CubicSpline, IdealGas, fields_for(ph, true)>;
  const int n = 16;
  const double dx = 1.0 / n, m = dx * dx * dx, u_cold = 1e-5, r_blast = 2 * 1.2 * dx;
  Sc::Particles p(std::size_t(n) * n * n);
  std::size_t hot = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const int a = int(k) % n, b = int(k) / n % n, c = int(k) / (n * n);
    p.x.col(static_cast<Eigen::Index>(k)) =
        Eigen::Vector3d((a + 0.5) * dx - 0.5, (b + 0.5) * dx - 0.5, (c + 0.5) * dx - 0.5);
    p.m[k] = m;
    p.h[k] = 1.2 * dx;
    if (p.x.col(static_cast<Eigen::Index>(k)).norm() < r_blast) ++hot;
  }
  for (std::size_t k = 0; k < p.size(); ++k)
    p.u[k] = u_cold + (p.x.col(static_cast<Eigen::Index>(k)).norm() < r_blast ? 1.0 / (double(hot) * m) : 0.0);
  Box<3> box;
  box.lo.setConstant(-0.5);
  box.hi.setConstant(0.5);
  box.periodic = all<3>(true);
  Parameters<Sc> prm;
  prm.eos.gamma = 5.0 / 3.0;
  prm.physics = ph;
  prm.physics.gradients = gradients;
  prm.time.courant = courant;
  prm.time.velocity_tolerance = 1e-3;
  Simulation<Sc> sim(p, prm, box);
  const double e0 = conserved(sim.particles()).total_energy();
  CHECK(e0 == Approx(1 + u_cold).epsilon(1e-12));
  double worst = 0;
  while (sim.state().time < 0.1) {
    sim.advance_to(std::min(0.1, sim.state().time + 0.01));
    worst = std::max(worst, std::abs(conserved(sim.particles()).total_energy() - e0) / e0);
  }
  // the blast has moved out: Sedov's shock for gamma = 5/3 is at R = 1.15 (E t^2/rho)^(1/5) = 0.46;
  // the densest particles sit just behind it
  double r_dense = 0, rho_max = 0;
  for (std::size_t k = 0; k < sim.particles().size(); ++k)
    if (sim.particles().rho[k] > rho_max) {
      rho_max = sim.particles().rho[k];
      r_dense = sim.particles().x.col(static_cast<Eigen::Index>(k)).norm();
    }
  UNSCOPED_INFO(name_of(gradients) << " gradients, Courant " << courant << ": steps " << sim.state().step << " ("
                                   << sim.corrections() << " corrected), worst |dE|/E = " << worst
                                   << ", densest particle at r = " << r_dense);
  CHECK(r_dense > 0.25);
  return worst;
}
}  // namespace

TEST_CASE("total energy is conserved to 2e-4 through a 3-D Sedov blast on a 16^3 lattice to t = 0.1") {
  CHECK(sedov_energy_error(Gradients::standard, 0.2) <= 2e-4);
}

TEST_CASE("IAD: the same Sedov blast keeps energy to 2e-4 at half the step and the error falls with dt") {
  // The conservative IAD form (physics/iad.hpp) conserves energy exactly in the pair sums
  // (test_iad); what is left is the time integration's error, so it must fall with the step.
  // IAD's forces change more from step to step than the kernel gradient's (the velocity
  // corrector acts on more steps): at Phantom's step the error is not below Phantom's tolerance,
  // at half of it it must be.
  const double e_full = sedov_energy_error(Gradients::iad, 0.2);
  const double e_half = sedov_energy_error(Gradients::iad, 0.1);
  INFO("worst |dE|/E " << e_full << " -> " << e_half << ": order " << std::log2(e_full / e_half));
  CHECK(e_half <= 2e-4);
  CHECK(e_half < e_full);
}

}  // namespace test_conservation
