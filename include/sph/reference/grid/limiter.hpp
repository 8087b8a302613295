#pragma once
// Slope limiters for piecewise-linear reconstruction: the limited slope of a cell from its
// backward and forward differences a = q_i - q_{i-1}, b = q_{i+1} - q_i (van Leer 1979,
// J. Comput. Phys. 32, 101; Toro 2009, section 13.8 and eq. 14.44 ff.):
//   minmod:   0 if a b <= 0, else the one of a, b smaller in magnitude
//   van Leer: 0 if a b <= 0, else 2 a b / (a + b)          (harmonic mean)
//   MC:       0 if a b <= 0, else sign(a) min(2|a|, 2|b|, |a + b|/2)   (monotonised central)
//   none:     (a + b)/2, the unlimited central (Fromm) slope: second order, not monotone.
#include <algorithm>
#include <cmath>
#include <string>

#include "sph/core/errors.hpp"

namespace sph::grid {

enum class Limiter { minmod, van_leer, mc, none };

inline const char* to_string(Limiter l) {
  switch (l) {
    case Limiter::minmod: return "minmod";
    case Limiter::mc: return "mc";
    case Limiter::none: return "none";
    default: return "van-leer";
  }
}

inline Limiter limiter_from_string(const std::string& s) {
  if (s == "minmod") return Limiter::minmod;
  if (s == "van-leer") return Limiter::van_leer;
  if (s == "mc") return Limiter::mc;
  if (s == "none") return Limiter::none;
  throw InputError("limiter '" + s + "' is not one of minmod, van-leer, mc, none");
}

inline double limited_slope(Limiter l, double a, double b) {
  if (l == Limiter::none) return 0.5 * (a + b);
  if (a * b <= 0) return 0;
  switch (l) {
    case Limiter::minmod: return std::abs(a) < std::abs(b) ? a : b;
    case Limiter::mc: return std::copysign(std::min({2 * std::abs(a), 2 * std::abs(b), 0.5 * std::abs(a + b)}), a);
    default: return 2 * a * b / (a + b);
  }
}

}  // namespace sph::grid
