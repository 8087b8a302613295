#pragma once
// The state every 1-D grid scheme reads and reports: N cells of equal width on [lo, hi], each
// with the conserved variables of the Euler equations of an ideal gas (PHYSICS.md, "Grid
// schemes"; Toro 2009, section 3.1):
//   u = (rho, rho v, e),  F(u) = (rho v, rho v^2 + p, (e + p) v),  e = rho (eps + v^2/2),
//   p = (gamma - 1) (e - (rho v)^2 / (2 rho)),  c^2 = gamma p / rho.
// Cell i covers [lo + i dx, lo + (i+1) dx]; its centre is lo + (i + 1/2) dx.
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/core/types.hpp"
#include "sph/reference/analytic/riemann.hpp"

namespace sph::grid {

using analytic::Primitive;

/// Conserved variables of one cell (or a flux of them).
struct Conserved {
  double rho = 0, mom = 0, e = 0;

  Conserved& operator+=(const Conserved& o) {
    rho += o.rho, mom += o.mom, e += o.e;
    return *this;
  }
  Conserved& operator-=(const Conserved& o) {
    rho -= o.rho, mom -= o.mom, e -= o.e;
    return *this;
  }
  Conserved& operator*=(double s) {
    rho *= s, mom *= s, e *= s;
    return *this;
  }
  friend Conserved operator+(Conserved a, const Conserved& b) { return a += b; }
  friend Conserved operator-(Conserved a, const Conserved& b) { return a -= b; }
  friend Conserved operator*(Conserved a, double s) { return a *= s; }
  friend Conserved operator*(double s, Conserved a) { return a *= s; }
};

inline Conserved to_conserved(const Primitive& w, double gamma) {
  return {w.rho, w.rho * w.v, w.p / (gamma - 1) + 0.5 * w.rho * w.v * w.v};
}
inline Primitive to_primitive(const Conserved& u, double gamma) {
  const double v = u.mom / u.rho;
  return {u.rho, v, (gamma - 1) * (u.e - 0.5 * u.mom * v)};
}
inline double sound_speed(const Primitive& w, double gamma) { return std::sqrt(gamma * w.p / w.rho); }

/// The Euler flux F(u) of a state given by its primitive variables.
inline Conserved euler_flux(const Primitive& w, double gamma) {
  const double e = w.p / (gamma - 1) + 0.5 * w.rho * w.v * w.v;
  return {w.rho * w.v, w.rho * w.v * w.v + w.p, (e + w.p) * w.v};
}
inline Conserved euler_flux(const Conserved& u, double gamma) { return euler_flux(to_primitive(u, gamma), gamma); }

/// N equal cells on [lo, hi].
struct Grid {
  double lo = 0, hi = 1;
  Index cells = 0;

  double dx() const { return (hi - lo) / static_cast<double>(cells); }
  double centre(Index i) const { return lo + (static_cast<double>(i) + 0.5) * dx(); }
  void validate() const {
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
      throw InputError(message("grid: domain needs finite lo < hi, got [", lo, ", ", hi, "]"));
    if (cells < 1) throw InputError("grid: number of cells must be >= 1, got 0");
  }
};

/// Cell-centred conserved state of a 1-D ideal gas.
struct State {
  Grid grid;
  double gamma = 1.4;
  std::vector<Conserved> u;  ///< one per cell

  Index size() const { return u.size(); }
  Primitive primitive(Index i) const { return to_primitive(u[i], gamma); }

  std::vector<double> centres() const {
    std::vector<double> x(size());
    for (Index i = 0; i < size(); ++i) x[i] = grid.centre(i);
    return x;
  }
  std::vector<double> density() const {
    return column([](const Primitive& w) { return w.rho; });
  }
  std::vector<double> velocity() const {
    return column([](const Primitive& w) { return w.v; });
  }
  std::vector<double> pressure() const {
    return column([](const Primitive& w) { return w.p; });
  }
  /// Specific internal energy eps = p / ((gamma - 1) rho).
  std::vector<double> internal_energy() const {
    const double g = gamma;
    return column([g](const Primitive& w) { return w.p / ((g - 1) * w.rho); });
  }

  /// sum_i u_i dx: total mass, momentum and energy on the grid.
  Conserved totals() const {
    Conserved s;
    for (const Conserved& c : u) s += c;
    return s * grid.dx();
  }

  /// Throws InputError naming the first cell whose state is not finite or has rho <= 0, p <= 0.
  void validate(const char* who = "grid state") const {
    grid.validate();
    if (!std::isfinite(gamma) || !(gamma > 1))
      throw InputError(message(who, ": gamma must be finite and > 1, got ", gamma));
    if (u.size() != grid.cells)
      throw InputError(message(who, ": ", u.size(), " cells of data for a grid of ", grid.cells));
    for (Index i = 0; i < size(); ++i) {
      const Primitive w = primitive(i);
      if (!std::isfinite(w.rho) || !std::isfinite(w.v) || !std::isfinite(w.p) || !(w.rho > 0) || !(w.p > 0))
        throw InputError(message(who, ": cell ", i, " (x = ", grid.centre(i), ") has rho = ", w.rho, ", v = ", w.v,
                                 ", p = ", w.p, " (need finite values, rho > 0, p > 0)"));
    }
  }

 private:
  template <class F>
  std::vector<double> column(F&& f) const {
    std::vector<double> out(size());
    for (Index i = 0; i < size(); ++i) out[i] = f(primitive(i));
    return out;
  }
};

/// The state w(x) sampled at the cell centres.
inline State state_from(const Grid& grid, double gamma, const std::function<Primitive(double)>& w) {
  grid.validate();
  State s{grid, gamma, std::vector<Conserved>(grid.cells)};
  for (Index i = 0; i < grid.cells; ++i) s.u[i] = to_conserved(w(grid.centre(i)), gamma);
  s.validate("state_from");
  return s;
}

/// A Riemann problem: cells whose centre lies left of x0 hold `left`, the others `right`.
inline State riemann_state(const Primitive& left, const Primitive& right, double x0, const Grid& grid, double gamma) {
  if (!std::isfinite(x0)) throw InputError(message("riemann_state: interface x0 = ", x0));
  return state_from(grid, gamma, [&](double x) { return x < x0 ? left : right; });
}

}  // namespace sph::grid
