#pragma once
// L1 error of sampled values against an exact solution, the error norm of the shock-tube
// problems (PHYSICS.md, "Sod shock tube"):
//   L1(f) = (1/N) sum_{i : lo <= x_i <= hi} |f_i - f_exact(x_i)|,
// N the number of sample points (particles or cell centres) inside the window [lo, hi].
// It is a mean over points, not a length-weighted integral: for equal-mass SPH particles the
// points are denser where the gas is denser, exactly as the published SPH shock-tube errors do.
#include <cmath>
#include <cstddef>
#include <string_view>

#include "sph/core/errors.hpp"
#include "sph/reference/analytic/riemann.hpp"

namespace sph::analytic {

/// Anything with size() and operator[] returning a number: std::vector, std::span, Eigen vectors
/// and rows (e.g. particles.x.row(0)).
template <class R>
concept SampleRange = requires(const R& r) {
  {r.size()};
  {static_cast<double>(r[0])};
};

namespace detail {
template <SampleRange R>
std::size_t sample_count(const R& r) {
  return static_cast<std::size_t>(r.size());
}
template <SampleRange R>
double sample_at(const R& r, std::size_t i) {
  using I = decltype(r.size());
  return static_cast<double>(r[static_cast<I>(i)]);
}
inline void check_window(double lo, double hi, std::string_view what) {
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi))
    throw InputError(message("l1_error(", what, "): window needs finite lo < hi, got [", lo, ", ", hi, "]"));
}
}  // namespace detail

/// Mean of |f_i - exact(x_i)| over the points with lo <= x_i <= hi. `exact` is a callable
/// double -> double. Throws InputError if the sizes differ, the window is empty or malformed, or
/// a value inside the window is not finite (naming the field `what` and the index).
template <SampleRange XS, SampleRange FS, class Exact>
double l1_error(const XS& x, const FS& f, Exact&& exact, double lo, double hi, std::string_view what = "f") {
  detail::check_window(lo, hi, what);
  const std::size_t n = detail::sample_count(x);
  if (detail::sample_count(f) != n)
    throw InputError(message("l1_error(", what, "): ", n, " positions but ", detail::sample_count(f), " values"));
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = detail::sample_at(x, i);
    if (std::isnan(xi)) throw InputError(message("l1_error(", what, "): position ", i, " is NaN"));
    if (xi < lo || xi > hi) continue;
    const double fi = detail::sample_at(f, i), ei = static_cast<double>(exact(xi));
    if (!std::isfinite(fi)) throw InputError(message("l1_error(", what, "): value ", i, " at x = ", xi, " is ", fi));
    if (!std::isfinite(ei)) throw InputError(message("l1_error(", what, "): exact value at x = ", xi, " is ", ei));
    sum += std::abs(fi - ei);
    ++count;
  }
  if (count == 0) throw InputError(message("l1_error(", what, "): no sample point in the window [", lo, ", ", hi, "]"));
  return sum / static_cast<double>(count);
}

/// L1 errors of density, velocity and pressure against an exact Riemann solution.
struct RiemannL1 {
  double rho, v, p;
  std::size_t n;  ///< points inside the window
};

/// The three L1 errors of a shock-tube result (x_i; rho_i, v_i, p_i) at time t against `exact`
/// with the interface initially at x0, over lo <= x <= hi. Samples the exact solution once per
/// point. Same errors as l1_error.
template <SampleRange XS, SampleRange RS, SampleRange VS, SampleRange PS>
RiemannL1 riemann_l1(const XS& x, const RS& rho, const VS& v, const PS& p, const ExactRiemann& exact, double t,
                     double x0, double lo, double hi) {
  detail::check_window(lo, hi, "rho, v, p");
  const std::size_t n = detail::sample_count(x);
  if (detail::sample_count(rho) != n || detail::sample_count(v) != n || detail::sample_count(p) != n)
    throw InputError(message("riemann_l1: ", n, " positions but ", detail::sample_count(rho), " rho, ",
                             detail::sample_count(v), " v, ", detail::sample_count(p), " p values"));
  RiemannL1 e{0, 0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = detail::sample_at(x, i);
    if (std::isnan(xi)) throw InputError(message("riemann_l1: position ", i, " is NaN"));
    if (xi < lo || xi > hi) continue;
    const double ri = detail::sample_at(rho, i), vi = detail::sample_at(v, i), pi = detail::sample_at(p, i);
    if (!std::isfinite(ri) || !std::isfinite(vi) || !std::isfinite(pi))
      throw InputError(message("riemann_l1: point ", i, " at x = ", xi, " has rho = ", ri, ", v = ", vi, ", p = ", pi));
    const auto s = exact.at(xi, t, x0);
    e.rho += std::abs(ri - s.rho);
    e.v += std::abs(vi - s.v);
    e.p += std::abs(pi - s.p);
    ++e.n;
  }
  if (e.n == 0) throw InputError(message("riemann_l1: no sample point in the window [", lo, ", ", hi, "]"));
  const double inv = 1.0 / static_cast<double>(e.n);
  e.rho *= inv;
  e.v *= inv;
  e.p *= inv;
  return e;
}

}  // namespace sph::analytic
