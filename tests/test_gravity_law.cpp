// The softened law of gravity (gravity/softening.hpp) against answers it does not produce:
//   - the potential and force of the kernel's own mass distribution, integrated here numerically
//     from Kernel::W (kernels/): d phi/dr = M(r)/r^2 and phi(r) = -M(r)/r - 4 pi int_r^H W r' dr'
//     (the inner mass as a point, the outer shells each at its own radius);
//   - force = -d phi/dr and d phi/dh against finite differences of phi;
//   - continuity at the kernel's edge, Newtonian beyond it, Plummer-equivalent softening;
//   - energy conservation of a softened two-body orbit under leapfrog, which converges to zero
//     at second order in dt only if the force is the gradient of the potential.
// ctest-labels: unit gravity
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "sph/gravity/direct.hpp"
#include "sph/gravity/softening.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/kernels/wendland.hpp"

namespace test_gravity_law {

namespace {

/// int_a^b f by composite Gauss-Legendre (5 points, `pieces` panels): exact to round-off for the
/// kernels' polynomial pieces when the panels do not straddle a break (q = 1 is a panel edge for
/// even pieces on [0, 2h]).
template <class F>
double gauss(F&& f, double a, double b, int pieces = 64) {
  static const double xg[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640, 0.9061798459386640};
  static const double wg[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                               0.2369268850561891};
  double s = 0;
  const double w = (b - a) / pieces;
  for (int p = 0; p < pieces; ++p) {
    const double c = a + (p + 0.5) * w;
    for (int k = 0; k < 5; ++k) s += wg[k] * f(c + 0.5 * w * xg[k]);
  }
  return 0.5 * w * s;
}

/// The potential and d phi/dr of a unit mass spread as Kernel::W(., h), from the kernel alone.
/// The integrals are split at r = h so that each panel holds one polynomial piece.
template <class Kernel>
void numerical_law(double r, double h, double& phi, double& dphi) {
  const double H = Kernel::support * h;
  const auto shell = [&](double s) { return 4 * std::numbers::pi * Kernel::W(s, h) * s * s; };
  const auto outer = [&](double s) { return 4 * std::numbers::pi * Kernel::W(s, h) * s; };
  const auto integrate = [&](auto&& f, double a, double b) {
    if (a >= b) return 0.0;
    if (a < h && b > h) return gauss(f, a, h) + gauss(f, h, b);
    return gauss(f, a, b);
  };
  const double M = integrate(shell, 0.0, std::min(r, H));
  phi = -M / r - integrate(outer, std::min(r, H), H);
  dphi = M / (r * r);
}

template <class Kernel>
void check_against_kernel(const char* name) {
  using Law = sph::SoftenedGravity<Kernel>;
  const double h = 0.37;
  double worst_phi = 0, worst_f = 0;
  for (int k = 1; k <= 300; ++k) {
    const double r = 2.6 * h * k / 300.0;
    double phi, dphi;
    numerical_law<Kernel>(r, h, phi, dphi);
    worst_phi = std::max(worst_phi, std::abs(Law::phi(r, h) - phi) * h);
    worst_f = std::max(worst_f, std::abs(Law::dphi_dr(r, h) - dphi) * h * h);
  }
  INFO(name << ": largest |phi - phi_kernel| h = " << worst_phi << ", |dphi/dr - M/r^2| h^2 = " << worst_f);
  CHECK(worst_phi < 1e-12);
  CHECK(worst_f < 1e-12);
}

/// Five-point central difference of f at x with step d: error O(d^4).
template <class F>
double derivative(F&& f, double x, double d) {
  return (f(x - 2 * d) - 8 * f(x - d) + 8 * f(x + d) - f(x + 2 * d)) / (12 * d);
}

template <class Kernel>
void check_gradients(const char* name) {
  using Law = sph::SoftenedGravity<Kernel>;
  const double h = 0.8;
  double worst_r = 0, worst_h = 0;
  for (int k = 1; k <= 200; ++k) {
    const double r = 3.0 * h * k / 200.0 + 1e-3;
    // the acceleration magnitude from the inner-loop form, (d phi/dr / r) r
    double p, f_over_r;
    Law::pair(r * r, r, 1 / h, p, f_over_r);
    const double fd_r = derivative([&](double s) { return Law::phi(s, h); }, r, 1e-3 * h);
    const double fd_h = derivative([&](double s) { return Law::phi(r, s); }, h, 1e-3 * h);
    const double scale = 1 / (h * h);
    worst_r = std::max(worst_r, std::abs(f_over_r * r - fd_r) / scale);
    worst_h = std::max(worst_h, std::abs(Law::dphi_dh(r, h) - fd_h) / scale);
    REQUIRE(std::abs(p - Law::phi(r, h)) * h < 1e-13);  // the inner-loop form, up to round-off
  }
  INFO(name << ": largest |force + (-d phi/dr)| h^2 = " << worst_r << ", |d phi/dh - FD| h^2 = " << worst_h);
  CHECK(worst_r < 1e-8);
  CHECK(worst_h < 1e-8);
}

template <class Kernel>
void check_edge_and_beyond(const char* name) {
  using Law = sph::SoftenedGravity<Kernel>;
  const double h = 1.3, H = Kernel::support * h;
  INFO(name);
  // continuity of phi and d phi/dr at r = H: just inside, the softened law meets the Newtonian
  // one it joins (M(H) = 1; 1 - M(r) vanishes there faster than H - r)
  const double e = 1e-6 * H, r = H - e;
  CHECK(std::abs(Law::phi(r, h) + 1 / r) * H < 1e-12);
  CHECK(std::abs(Law::dphi_dr(r, h) - 1 / (r * r)) * H * H < 1e-12);
  CHECK(std::abs(Law::dphi_dh(r, h)) * h * h < 1e-12);
  // Newtonian beyond: phi = -1/r, d phi/dr = 1/r^2, no h dependence
  for (double r = H; r < 20 * H; r *= 1.37) {
    CHECK(Law::phi(r, h) == Approx(-1 / r).epsilon(1e-15));
    CHECK(Law::dphi_dr(r, h) == Approx(1 / (r * r)).epsilon(1e-15));
    CHECK(Law::dphi_dh(r, h) == 0);
  }
  // Plummer-equivalent softening: the potential at the centre is -1/epsilon
  for (double eps : {1e-3, 0.05, 2.0}) CHECK(Law::phi(0, Law::plummer_equivalent_h(eps)) == Approx(-1 / eps));
}

using Cubic = sph::CubicSpline<3>;
using C2 = sph::WendlandC2<3>;
using C4 = sph::WendlandC4<3>;

}  // namespace

TEST_CASE("softened potential and force are those of the kernel's mass distribution", "[gravity][softening]") {
  check_against_kernel<Cubic>("cubic spline");
  check_against_kernel<C2>("Wendland C2");
  check_against_kernel<C4>("Wendland C4");
}

TEST_CASE("softened force is minus the gradient of the potential to 1e-8", "[gravity][softening]") {
  check_gradients<Cubic>("cubic spline");
  check_gradients<C2>("Wendland C2");
  check_gradients<C4>("Wendland C4");
}

TEST_CASE("softened law is continuous at the kernel edge and Newtonian beyond it", "[gravity][softening]") {
  check_edge_and_beyond<Cubic>("cubic spline");
  check_edge_and_beyond<C2>("Wendland C2");
  check_edge_and_beyond<C4>("Wendland C4");
}

TEST_CASE("a softened two-body orbit conserves energy at second order in dt", "[gravity][softening]") {
  // Masses 1 and 0.5 on an eccentric orbit whose pericentre (about 0.05) lies deep inside the
  // softening support 2 h = 0.4: the orbit crosses the softened, the joining and the Newtonian
  // parts of the law. Leapfrog (KDK) conserves a shadow energy: the error of E = K + W oscillates
  // with amplitude O(dt^2) and does not drift, so halving dt divides it by 4. A force that were
  // not -grad phi would leave an error that does not fall with dt.
  using Law = sph::SoftenedGravity<Cubic>;
  sph::GravitySources<double> src;
  src.resize(2);
  src.m = {1.0, 0.5};
  src.h = {0.2, 0.2};
  src.origin = {0, 1};
  const auto run = [&](int steps_per_unit, double t_end) {
    Eigen::Matrix<double, 3, 2> x, v;
    x << 1.0, 0.0, 0.0, 0.0, 0.0, 0.0;
    v << 0.0, 0.0, 0.1, -0.2, 0.0, 0.0;  // momentum zero: 1 * 0.1 = 0.5 * 0.2
    const auto accel = [&](const Eigen::Matrix<double, 3, 2>& pos) {
      src.x = pos;
      return sph::direct_gravity<Cubic>(src, 1.0);
    };
    const auto energy = [&](const Eigen::Matrix<double, 3, 2>& pos, const Eigen::Matrix<double, 3, 2>& vel) {
      const double r = (pos.col(0) - pos.col(1)).norm();
      return 0.5 * (src.m[0] * vel.col(0).squaredNorm() + src.m[1] * vel.col(1).squaredNorm()) +
             src.m[0] * src.m[1] * Law::phi(r, 0.2);
    };
    const double dt = 1.0 / steps_per_unit, E0 = energy(x, v);
    auto g = accel(x);
    double worst = 0, rmin = 1e9;
    const int n = int(std::lround(t_end * steps_per_unit));
    for (int s = 0; s < n; ++s) {
      v += 0.5 * dt * g.a;
      x += dt * v;
      g = accel(x);
      v += 0.5 * dt * g.a;
      worst = std::max(worst, std::abs(energy(x, v) - E0) / std::abs(E0));
      rmin = std::min(rmin, (x.col(0) - x.col(1)).norm());
    }
    return std::pair{worst, rmin};
  };
  const auto [e1, rmin] = run(2000, 20.0);
  const auto [e2, rmin2] = run(4000, 20.0);
  INFO("max |dE/E|: " << e1 << " (dt = 1/2000), " << e2 << " (dt = 1/4000); closest approach " << rmin);
  REQUIRE(rmin < 0.1);  // the orbit does reach deep into the softened core
  CHECK(e1 / e2 == Approx(4).epsilon(0.15));
  (void)rmin2;
}

}  // namespace test_gravity_law
