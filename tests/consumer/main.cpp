// Links against the installed sph::sph and checks two physical facts, header-only:
//   - the 3-D cubic spline integrates to one (midpoint rule in r, an answer independent of the
//     kernel's sigma);
//   - the tree gravity of two unit masses a distance 1 apart, beyond the softening's support, is
//     Newton's: |a| = 1 and phi = -1 at each (the static, compile-time-SIMD form of the walk's
//     sums, gravity/group_sums.hpp).
#include <cmath>
#include <cstdio>
#include <numbers>

#include <sph/gravity/tree_gravity.hpp>
#include <sph/kernels/cubic_spline.hpp>

int main() {
  const int n = 200000;
  double s = 0;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) * 2.0 / n;
    s += 4 * std::numbers::pi * r * r * sph::CubicSpline<3>::W(r, 1.0) * (2.0 / n);
  }
  std::printf("integral of W = %.9f\n", s);

  sph::GravitySources<double> src;
  src.resize(2);
  src.x.setZero();
  src.x(0, 1) = 1;
  for (std::size_t k = 0; k < 2; ++k) {
    src.m[k] = 1;
    src.h[k] = 0.01;
    src.origin[k] = k;
  }
  sph::TreeGravity<sph::CubicSpline<3>> tree;
  tree.build(src);
  const auto f = tree.compute();
  std::printf("two masses: a_x = %.15g, %.15g, phi = %.15g, %.15g\n", f.a(0, 0), f.a(0, 1), f.phi[0], f.phi[1]);
  const bool newton = std::abs(f.a(0, 0) - 1) < 1e-12 && std::abs(f.a(0, 1) + 1) < 1e-12 &&
                      std::abs(f.phi[0] + 1) < 1e-12 && std::abs(f.phi[1] + 1) < 1e-12;
  return std::abs(s - 1) < 1e-6 && newton ? 0 : 1;
}
