#pragma once
// Gaussian kernel, W = (pi h^2)^(-D/2) exp(-q^2) (Gingold & Monaghan 1977; lecture notes),
// truncated at q = 3 so that neighbour search is finite.
//
// Plain truncation would leave W and dW/dq discontinuous at q = 3. We subtract the quadratic
// that makes both vanish there:
//   f(q) = exp(-q^2) - e^-9 (10 - q^2)   (q < 3),   0 beyond,
// so f(3) = f'(3) = 0, and renormalise exactly over the ball q < 3:
//   1/sigma_1 = sqrt(pi) erf(3) - 42 e^-9
//   1/sigma_2 = pi (1 - 50.5 e^-9)
//   1/sigma_3 = pi^(3/2) erf(3) - 171.6 pi e^-9.
// What truncation costs: sigma exceeds the untruncated (pi)^(-D/2) by 0.30 %, 0.63 % and 1.21 %
// in 1, 2, 3 dimensions (the kernel is slightly narrower than the true Gaussian), and the support
// radius 3h holds (3/2)^D times the volume of the cubic spline's 2h support: a Gaussian costs
// 3.4 times the neighbour visits of M4 at the same h in 3-D.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "sph/kernels/kernel.hpp"

namespace sph {

template <int D, class S>
struct GaussianShape {
  static constexpr S support = 3;
  static constexpr const char* name = "gaussian";
  static constexpr double e9 = 1.2340980408667956e-4;  // exp(-9)
  static constexpr double erf3 = 0.99997790950300141;  // erf(3)
  static constexpr double pi = std::numbers::pi;
  static constexpr S sigma = D == 1   ? S(1.0 / (1.7724538509055160 * erf3 - 42.0 * e9))
                             : D == 2 ? S(1.0 / (pi * (1.0 - 50.5 * e9)))
                                      : S(1.0 / (5.5683279968317078 * erf3 - 171.6 * pi * e9));
  static S f(S q) {
    // f > 0 for q < 3 in exact arithmetic; near q = 3 the difference cancels to round-off.
    return q < S(3) ? std::max(S(0), std::exp(-q * q) - S(e9) * (S(10) - q * q)) : S(0);
  }
  static S df(S q) { return q < S(3) ? S(-2) * q * (std::exp(-q * q) - S(e9)) : S(0); }
};

template <int D, class S = double>
using Gaussian = Kernel<GaussianShape, D, S>;

}  // namespace sph
