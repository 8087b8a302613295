#pragma once
// Wendland C2 and C4 kernels (Wendland 1995; normalisations from Dehnen & Aly 2012, MNRAS 425,
// 1068, table 1), written in s = r/H with support H. We keep support H = 2h like the cubic
// spline, so q = r/h = 2s and sigma_h = sigma_H / 2^D.
//   D = 2, 3:  C2: w(s) = (1-s)^4 (1+4s),              sigma_H = 7/pi,   21/(2 pi)
//              C4: w(s) = (1-s)^6 (1+6s+35/3 s^2),     sigma_H = 9/pi,   495/(32 pi)
//   D = 1:     C2: w(s) = (1-s)^3 (1+3s),              sigma_H = 5/4
//              C4: w(s) = (1-s)^5 (1+5s+8s^2),         sigma_H = 3/2
// Unlike M4 these have non-negative Fourier transforms in 3-D and do not suffer the pairing
// instability at large neighbour numbers (Dehnen & Aly 2012, section 3).
#include <algorithm>
#include <numbers>

#include "sph/kernels/kernel.hpp"

namespace sph {

template <int D, class S>
struct WendlandC2Shape {
  static constexpr S support = 2;
  static constexpr const char* name = "wendland-c2";
  static constexpr S sigma = (D == 1   ? S(5) / S(4)
                              : D == 2 ? S(7) / std::numbers::pi_v<S>
                                       : S(21) / (S(2) * std::numbers::pi_v<S>)) /
                             S(1 << D);
  static S f(S q) {
    const S s = S(0.5) * q, t = std::max(S(0), S(1) - s);
    if constexpr (D == 1) return t * t * t * (S(1) + S(3) * s);
    else return t * t * t * t * (S(1) + S(4) * s);
  }
  static S df(S q) {  // d/dq = 1/2 d/ds
    const S s = S(0.5) * q, t = std::max(S(0), S(1) - s);
    if constexpr (D == 1) return S(0.5) * S(-12) * s * t * t;
    else return S(0.5) * S(-20) * s * t * t * t;
  }
};

template <int D, class S>
struct WendlandC4Shape {
  static constexpr S support = 2;
  static constexpr const char* name = "wendland-c4";
  static constexpr S sigma = (D == 1   ? S(3) / S(2)
                              : D == 2 ? S(9) / std::numbers::pi_v<S>
                                       : S(495) / (S(32) * std::numbers::pi_v<S>)) /
                             S(1 << D);
  static S f(S q) {
    const S s = S(0.5) * q, t = std::max(S(0), S(1) - s);
    if constexpr (D == 1) {
      const S t5 = t * t * t * t * t;
      return t5 * (S(1) + S(5) * s + S(8) * s * s);
    } else {
      const S t3 = t * t * t;
      return t3 * t3 * (S(1) + S(6) * s + S(35) / S(3) * s * s);
    }
  }
  static S df(S q) {
    const S s = S(0.5) * q, t = std::max(S(0), S(1) - s);
    if constexpr (D == 1) {
      const S t4 = t * t * t * t;
      return S(0.5) * S(-14) * s * t4 * (S(1) + S(4) * s);
    } else {
      const S t5 = t * t * t * t * t;
      return S(0.5) * S(-56) / S(3) * s * t5 * (S(1) + S(5) * s);
    }
  }
};

template <int D, class S = double>
using WendlandC2 = Kernel<WendlandC2Shape, D, S>;
template <int D, class S = double>
using WendlandC4 = Kernel<WendlandC4Shape, D, S>;

}  // namespace sph
