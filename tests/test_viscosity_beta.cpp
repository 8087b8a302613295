// The quadratic term of the artificial viscosity under a switch (physics/viscosity.hpp): fixed,
// beta_ij = beta; or following the switch, beta_ij = beta alpha_ij/alpha_max (Morris & Monaghan
// 1997: beta = 2 alpha). Oracles: Monaghan's (1992) Pi_ij evaluated by hand for one approaching
// pair, and the force pass, where a switch that has turned alpha off must leave exactly the
// inviscid forces when beta follows alpha (and not when it is fixed).
// ctest-labels: unit
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "sph/kernels/cubic_spline.hpp"
#include "sph/physics/eos.hpp"
#include "sph/physics/forces.hpp"
#include "sph/physics/viscosity.hpp"
#include "sph/scene.hpp"
#include "sph/tree/brute_force.hpp"

namespace test_viscosity_beta {

namespace {

constexpr sph::Fields fields{.energy = true, .alpha = true};
using Store = sph::Particles<1, double, fields>;
using Kernel = sph::CubicSpline<1, double>;

/// Pi_ij of Monaghan (1992) by hand: (-alpha cbar mu + beta mu^2)/rhobar, mu = h v.r/(r^2 + eta2 h^2).
double monaghan_by_hand(double vr, double r2, double h, double c, double rho, double alpha, double beta) {
  const double mu = h * vr / (r2 + 0.01 * h * h);
  return (-alpha * c * mu + beta * mu * mu) / rho;
}

/// Two particles at x = 0 and 0.1 closing at speed 1; alpha of both = `alpha`.
struct TwoParticles {
  Store p{2};
  sph::BruteForce<1, double> finder;
  explicit TwoParticles(double alpha) {
    for (std::size_t i = 0; i < 2; ++i) {
      p.x(0, Eigen::Index(i)) = 0.1 * double(i);
      p.v(0, Eigen::Index(i)) = i == 0 ? 0.5 : -0.5;
      p.m[i] = 0.1;
      p.h[i] = 0.12;
      p.rho[i] = 1;
      p.omega[i] = 1;
      p.u[i] = 1;
      p.alpha[i] = alpha;
    }
    sph::apply_eos(sph::IdealGas<double>{}, p);
    sph::Box<1> box;
    box.lo.setConstant(-1);
    box.hi.setConstant(2);
    finder.build(p.x, p.h, box);
  }
  double a0(const sph::Physics& ph, const sph::ForceParams<double>& fp) {
    std::vector<double> vsig;
    sph::ForceScratch<double> sc;
    sph::compute_forces<Kernel>(p, finder, ph, fp, vsig, sc);
    return p.a(0, 0);
  }
};

}  // namespace

TEST_CASE("the viscosity's beta follows the switch's alpha when asked, and is fixed otherwise") {
  // one pair, by hand: r_ij = x_0 - x_1 = -0.1, v_ij = 1, so v_ij . r_ij = -0.1 < 0 (approaching)
  const double m[2] = {0.1, 0.1}, rho[2] = {1, 1}, cs[2] = {1.3, 1.3}, h[2] = {0.12, 0.12};
  sph::Pair<1, double> g{};
  g.j = 1;
  g.r = 0.1;
  g.r2 = 0.01;
  g.rhat[0] = -1;
  g.vij[0] = 1;
  g.w = -1;
  g.dWi = g.dWj = Kernel::dWdr(0.1, 0.12);
  for (double alpha : {0.0, 0.3, 1.0}) {
    const double al[2] = {alpha, alpha};
    const sph::ViscosityTerm<1, double, sph::AlphaFrom::per_particle> fixed{m, rho, cs, h, al, 1.0, 2.0, 0.01};
    const sph::ViscosityTerm<1, double, sph::AlphaFrom::per_particle> follows{m,   rho, cs,   h,   al,
                                                                              1.0, 0.0, 0.01, 1.0, 2.0};
    sph::PairSum<1, double> a, b;
    fixed.pair(fixed.own(0), g, a);
    follows.pair(follows.own(0), g, b);
    const double Pi_fixed = monaghan_by_hand(-0.1, 0.01, 0.12, 1.3, 1, alpha, 2.0);
    const double Pi_follows = monaghan_by_hand(-0.1, 0.01, 0.12, 1.3, 1, alpha, 2.0 * alpha);
    INFO("alpha = " << alpha);
    CHECK(a.f == Approx(-0.1 * Pi_fixed * g.dWi).epsilon(1e-14));
    CHECK(b.f == Approx(-0.1 * Pi_follows * g.dWi).epsilon(1e-14).margin(1e-300));
  }
}

TEST_CASE("in the force pass a switch at alpha = 0 leaves the inviscid force only when beta follows alpha") {
  const sph::Physics inviscid{.viscosity = false};
  const sph::Physics mm{.viscosity_switch = sph::ViscositySwitch::morris_monaghan};
  sph::ForceParams<double> fixed, follows;
  follows.viscosity.beta_follows_alpha = true;
  TwoParticles off(0.0);
  const double a_inviscid = off.a0(inviscid, fixed);
  CHECK(off.a0(mm, follows) == a_inviscid);
  CHECK(off.a0(mm, fixed) != Approx(a_inviscid).epsilon(1e-3));  // the beta mu^2 term alone
  // at alpha = alpha_max the two are the same viscosity
  TwoParticles full(1.0);
  CHECK(full.a0(mm, follows) == Approx(full.a0(mm, fixed)).epsilon(1e-14));
  CHECK(full.a0(mm, fixed) != Approx(full.a0(inviscid, fixed)).epsilon(1e-3));
}

}  // namespace test_viscosity_beta
