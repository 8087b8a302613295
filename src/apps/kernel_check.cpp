// kernel_check: prints, for every kernel and dimension, the integral of W over space (midpoint
// rule in r, independent of the kernel's normalisation) and W(0); a quick self-check of an
// installation. Exit status 1 if any integral is off by more than 1e-6.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sph/kernels.hpp"

template <class K>
bool check() {
  const int n = 400000;
  const double R = K::support, dr = R / n;
  const double surface = K::dim == 1 ? 2 : K::dim == 2 ? 2 * std::numbers::pi : 4 * std::numbers::pi;
  double s = 0;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) * dr;
    s += surface * std::pow(r, K::dim - 1) * K::W(r, 1.0) * dr;
  }
  const bool ok = std::abs(s - 1) < 1e-6;
  std::printf("%-12s D=%d  support=%.0fh  integral W dV = %.9f  W(0) = %.6f  %s\n", K::name, K::dim, R, s, K::W(0, 1.0),
              ok ? "ok" : "WRONG");
  return ok;
}

template <template <int, class> class Shape>
bool all_dims() {
  bool a = check<sph::Kernel<Shape, 1>>();
  bool b = check<sph::Kernel<Shape, 2>>();
  bool c = check<sph::Kernel<Shape, 3>>();
  return a && b && c;
}

int main() {
  bool ok = all_dims<sph::CubicSplineShape>();
  ok = all_dims<sph::GaussianShape>() && ok;
  ok = all_dims<sph::WendlandC2Shape>() && ok;
  ok = all_dims<sph::WendlandC4Shape>() && ok;
  return ok ? 0 : 1;
}
