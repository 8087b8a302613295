#pragma once
// Cubic spline M4 (Monaghan & Lattanzio 1985; Monaghan 1992, ARA&A 30, 543), support 2h:
//   f(q) = 1 - 3/2 q^2 + 3/4 q^3   (0 <= q < 1)
//        = 1/4 (2 - q)^3          (1 <= q < 2),   0 beyond;
//   sigma = 2/3, 10/(7 pi), 1/pi in 1, 2, 3 dimensions.
// Written branch-free as f = 1/4 (2-q)_+^3 - (1-q)_+^3, which is the same polynomial.
#include <algorithm>
#include <numbers>

#include "sph/kernels/kernel.hpp"

namespace sph {

template <int D, class S>
struct CubicSplineShape {
  static constexpr S support = 2;
  static constexpr const char* name = "cubic-spline";
  static constexpr S sigma = D == 1   ? S(2) / S(3)
                             : D == 2 ? S(10) / (S(7) * std::numbers::pi_v<S>)
                                      : S(1) / std::numbers::pi_v<S>;
  static S f(S q) {
    const S t2 = std::max(S(0), S(2) - q), t1 = std::max(S(0), S(1) - q);
    return S(0.25) * t2 * t2 * t2 - t1 * t1 * t1;
  }
  static S df(S q) {
    const S t2 = std::max(S(0), S(2) - q), t1 = std::max(S(0), S(1) - q);
    return S(-0.75) * t2 * t2 + S(3) * t1 * t1;
  }
};

template <int D, class S = double>
using CubicSpline = Kernel<CubicSplineShape, D, S>;

}  // namespace sph
