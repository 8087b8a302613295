#pragma once
// Sedov-Taylor point blast in a cold uniform gas (Sedov 1959, "Similarity and Dimensional
// Methods in Mechanics", ch. IV; in the parametric form of Kamm 2000, LA-UR-00-6055, and Kamm &
// Timmes 2007, LA-UR-07-2849), in planar (D = 1), cylindrical (D = 2) and spherical (D = 3)
// geometry, for an ideal gas of any gamma > 1 (gamma < 7 in 3-D: beyond, the solution has a
// vacuum core, which is not implemented).
//
// Energy E released at r = 0, t = 0 into gas of density rho0 and zero pressure. The shock is at
//   R(t) = xi0 (E t^2 / rho0)^(1/(D+2)),  xi0 = alpha^(-1/(D+2)),
// and behind it, with lambda = r/R, U = dR/dt = 2 R / ((D+2) t) and the strong-shock values
//   rho2 = (g+1)/(g-1) rho0,  u2 = 2 U/(g+1),  p2 = 2 rho0 U^2/(g+1),
// the flow is rho = rho2 g(lambda), u = u2 f(lambda), p = p2 h(lambda). The three functions are
// given parametrically in V in (V0, V2], V0 = 2/((D+2) g), V2 = 4/((D+2)(g+1)) (Kamm 2000,
// eqs. 29-47, density exponent w = 0):
//   x1 = a V, x2 = b (c V - 1), x3 = d (1 - e V), x4 = b (1 - c V / g),
//   a = (D+2)(g+1)/4, b = (g+1)/(g-1), c = (D+2) g/2, e = (2 + D (g-1))/2,
//   d = (D+2)(g+1) / ((D+2)(g+1) - 2 (2 + D (g-1))),
//   lambda = x1^-a0 x2^-a2 x3^-a1,  f = x1 lambda,  g = x2^a3 x3^a4 x4^a5,
//   h = x1^(a0 D) x3^(a4 - 2 a1) x4^(1 + a5),
//   a0 = 2/(D+2), a2 = -(g-1)/(2(g-1) + D), a1 = (D+2) g/(2 + D(g-1)) (2 D (2-g)/(g (D+2)^2) - a2),
//   a3 = D/(2(g-1) + D), a4 = (D+2) a1/(2-g), a5 = -2/(2-g).
// The energy behind the shock (Kamm & Timmes 2007, eq. 2), with the surface S_D = 2, 2 pi, 4 pi
// (D = 1 counts both sides of the plane: E is the energy of the whole line):
//   E = int_0^R (rho u^2/2 + p/(g-1)) S_D r^(D-1) dr
//     = 8 S_D / ((g^2 - 1)(D+2)^2) rho0 R^(D+2)/t^2 int_0^1 (g f^2 + h) lambda^(D-1) dlambda,
// so alpha = 8 S_D I / ((g^2 - 1)(D+2)^2).
//
// Numerics: everything is evaluated in u = ln(V - V0) with V - V0 carried exactly (c V0 = 1, so
// x2 = b c (V - V0) without cancellation), which keeps double precision down to the centre
// where lambda ~ (V - V0)^(-a2) and the density falls as lambda^(D/(g-1)). lambda(u) is
// inverted by a bracketed Newton iteration on ln lambda; the energy integral is Gauss-Legendre
// in u. At g = 2 the exponents a4, a5 are infinite but x3 = x4 there: the combination
//   Phi = a4 ln x3 + a5 ln x4 = kappa ln x3 + 2 ln(x3/x4)/(2 - g)
// with (j+2) a1 = 2 + (2 - g) kappa, kappa = (D-2) d3/(P Q), x3/x4 = 1 + (2 - g) mu,
//   mu = D (eps g (g+1)(D+2) - 2(g-1)) / (d3 (2(g-1) - eps g (D+2))),  eps = V - V0,
//   d3 = D (3-g) + 2 (g-1),  P = 2 + D (g-1),  Q = 2 (g-1) + D
// (algebra checked symbolically) is evaluated as kappa ln x3 + 2 mu log1p(z)/z, z = (2 - g) mu,
// which is regular and free of cancellation for every g, g = 2 included.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "sph/core/errors.hpp"

namespace sph::analytic {

class SedovTaylor {
 public:
  struct Sample {
    double rho, v, p;
  };

  /// dim in {1, 2, 3}; gamma > 1 (and < 7 for dim 3); E > 0; rho0 > 0. InputError otherwise.
  SedovTaylor(int dim, double gamma, double E, double rho0)
      : dim_(dim), gamma_(gamma), E_(E), rho0_(rho0), sim_(checked(dim, gamma, E, rho0)) {}

  int dim() const { return dim_; }
  double gamma() const { return gamma_; }
  double energy() const { return E_; }
  double rho0() const { return rho0_; }
  /// E = alpha rho0 R^(D+2) / t^2.
  double alpha() const { return sim_.alpha(); }
  /// R(t) = xi0 (E t^2/rho0)^(1/(D+2)).
  double xi0() const { return std::pow(sim_.alpha(), -1.0 / (dim_ + 2)); }

  double shock_radius(double t) const {
    check_time(t, "shock_radius");
    return xi0() * std::pow(E_ * t * t / rho0_, 1.0 / (dim_ + 2));
  }
  /// dR/dt = 2 R / ((D+2) t).
  double shock_speed(double t) const { return 2 * shock_radius(t) / ((dim_ + 2) * t); }

  /// rho, radial velocity and pressure at distance r >= 0 from the centre at time t > 0; the
  /// ambient state (rho0, 0, 0) ahead of the shock, the post-shock state at r = R.
  Sample at(double r, double t) const {
    check_time(t, "at");
    if (!std::isfinite(r) || r < 0)
      throw InputError(message("SedovTaylor::at: radius must be finite and >= 0, got ", r));
    const double R = shock_radius(t);
    if (r > R) return {rho0_, 0, 0};
    const double U = 2 * R / ((dim_ + 2) * t), g = gamma_;
    const Shape s = shape(r / R);
    return {rho0_ * (g + 1) / (g - 1) * s.g, 2 * U / (g + 1) * s.f, 2 * rho0_ * U * U / (g + 1) * s.h};
  }

  /// The dimensionless profiles f = u/u2, g = rho/rho2, h = p/p2 at lambda = r/R in [0, 1].
  struct Shape {
    double f, g, h;
  };
  Shape shape(double lambda) const {
    if (!(lambda >= 0 && lambda <= 1))
      throw InputError(message("SedovTaylor::shape: lambda = r/R must be in [0, 1], got ", lambda));
    return sim_.shape(lambda);
  }

 private:
  // Validates the arguments, returns the similarity solution's parameters.
  static std::pair<int, double> checked(int dim, double gamma, double E, double rho0) {
    if (dim < 1 || dim > 3) throw InputError(message("SedovTaylor: dimension must be 1, 2 or 3, got ", dim));
    if (!std::isfinite(gamma) || !(gamma > 1))
      throw InputError(message("SedovTaylor: gamma must be finite and > 1, got ", gamma));
    if (dim == 3 && !(gamma < 7))
      throw InputError(message("SedovTaylor: gamma = ", gamma,
                               " >= 7 in 3-D gives the singular/vacuum-core Sedov solution "
                               "(Kamm & Timmes 2007), which is not implemented"));
    if (!std::isfinite(E) || !(E > 0))
      throw InputError(message("SedovTaylor: blast energy E must be finite and > 0, got ", E));
    if (!std::isfinite(rho0) || !(rho0 > 0))
      throw InputError(message("SedovTaylor: ambient density rho0 must be finite and > 0, got ", rho0));
    return {dim, gamma};
  }
  void check_time(double t, const char* what) const {
    if (!std::isfinite(t) || !(t > 0))
      throw InputError(message("SedovTaylor::", what, ": time must be finite and > 0, got ", t));
  }

  // The similarity solution for one (D, gamma).
  class Similarity {
   public:
    explicit Similarity(std::pair<int, double> Dg) : D_(Dg.first), g_(Dg.second) {
      const double g = g_;
      const double j = D_;
      a0_ = 2 / (j + 2);
      a2_ = -(g - 1) / (2 * (g - 1) + j);
      a1_ = (j + 2) * g / (2 + j * (g - 1)) * (2 * j * (2 - g) / (g * (j + 2) * (j + 2)) - a2_);
      a3_ = j / (2 * (g - 1) + j);
      const double d3 = j * (3 - g) + 2 * (g - 1), P = 2 + j * (g - 1), Q = 2 * (g - 1) + j;
      kappa_ = (j - 2) * d3 / (P * Q);
      d3_ = d3;
      a_ = (j + 2) * (g + 1) / 4;
      b_ = (g + 1) / (g - 1);
      c_ = (j + 2) * g / 2;
      d_ = (j + 2) * (g + 1) / d3;
      e_ = (2 + j * (g - 1)) / 2;
      V0_ = 2 / ((j + 2) * g);
      // V2 - V0 = 4/((j+2)(g+1)) - 2/((j+2) g), written without the cancellation.
      u2_ = std::log(2 * (g - 1) / ((j + 2) * g * (g + 1)));
      one_minus_eV0_ = (2 * (g - 1) + j) / ((j + 2) * g);
      alpha_ = energy_constant();
    }
    double alpha() const { return alpha_; }

    Shape shape(double lambda) const {
      if (lambda == 0) return centre();
      const Point q = at(solve(std::log(lambda)));
      return {std::exp(q.lnf), std::exp(q.lng), std::exp(q.lnh)};
    }

   private:
    struct Point {
      double lnlam, dlnlam_du, lnf, lng, lnh;
    };
    // Everything at u = ln(V - V0).
    Point at(double u) const {
      const double eps = std::exp(u), V = V0_ + eps;
      const double lx1 = std::log(a_ * V);
      const double lx2 = std::log(b_ * c_) + u;
      const double x3 = d_ * (one_minus_eV0_ - e_ * eps);
      const double x4 = b_ * (g_ - 1 - c_ * eps) / g_;
      const double lx3 = std::log(x3), lx4 = std::log(x4);
      Point p;
      p.lnlam = -a0_ * lx1 - a2_ * lx2 - a1_ * lx3;
      p.dlnlam_du = -a0_ * eps / V - a2_ + a1_ * d_ * e_ * eps / x3;
      p.lnf = lx1 + p.lnlam;
      const double phi = Phi(eps, lx3);
      p.lng = a3_ * lx2 + phi;
      p.lnh = a0_ * D_ * lx1 + phi - 2 * a1_ * lx3 + lx4;
      return p;
    }
    // Phi = a4 ln x3 + a5 ln x4 in its regular form (see the header comment).
    double Phi(double eps, double lx3) const {
      const double jp2 = D_ + 2;
      const double mu = D_ * (eps * g_ * (g_ + 1) * jp2 - 2 * (g_ - 1)) / (d3_ * (2 * (g_ - 1) - eps * g_ * jp2));
      const double z = (2 - g_) * mu;
      const double log1p_over_z = z == 0 ? 1.0 : std::log1p(z) / z;
      return kappa_ * lx3 + 2 * mu * log1p_over_z;
    }
    // lambda -> 0 is V -> V0: f, g -> 0 and h to its finite central value.
    Shape centre() const {
      const double lx1 = std::log(a_ * V0_), lx3 = std::log(d_ * one_minus_eV0_), lx4 = std::log(b_ * (g_ - 1) / g_);
      return {0, 0, std::exp(a0_ * D_ * lx1 + Phi(0, lx3) - 2 * a1_ * lx3 + lx4)};
    }
    // The u with ln lambda(u) = target <= 0: Newton on ln lambda, kept in a bracket. Near the
    // centre ln lambda ~ -a2 u, so the first guess is already close.
    double solve(double target) const {
      double hi = u2_;
      if (target >= 0) return hi;
      const double beta = -a2_;
      double lo = u2_ + target / beta - 1;
      while (at(lo).lnlam > target) lo -= 10 / beta;
      double u = std::min(std::max(u2_ + target / beta, lo), hi);
      for (int it = 0; it < 100; ++it) {
        const Point p = at(u);
        const double F = p.lnlam - target;
        if (F == 0) return u;
        (F < 0 ? lo : hi) = u;
        double next = u - F / p.dlnlam_du;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        const double step = std::abs(next - u);
        u = next;
        if (step <= 1e-15 * std::max(1.0, std::abs(u))) return u;
      }
      throw Error(message("SedovTaylor: could not invert lambda(V) at ln lambda = ", target));
    }
    // alpha = 8 S_D I/((g^2 - 1)(D+2)^2), I = int (g f^2 + h) lambda^D dln(lambda)/du du,
    // integrated in u from where lambda^D < 1e-22 to u2 by 8-point Gauss-Legendre panels.
    double energy_constant() const {
      static constexpr std::array<double, 4> x = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                                  0.9602898564975363};
      static constexpr std::array<double, 4> w = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                                  0.1012285362903763};
      const double beta = -a2_;
      const double umin = u2_ - 22 * std::log(10.0) / (beta * D_) - 1;
      const int panels = 400;
      const double hw = 0.5 * (u2_ - umin) / panels;
      double I = 0;
      auto integrand = [&](double u) {
        const Point p = at(u);
        return (std::exp(p.lng + 2 * p.lnf) + std::exp(p.lnh)) * std::exp(D_ * p.lnlam) * p.dlnlam_du;
      };
      for (int k = 0; k < panels; ++k) {
        const double mid = umin + (2 * k + 1) * hw;
        for (std::size_t i = 0; i < x.size(); ++i)
          I += w[i] * hw * (integrand(mid - hw * x[i]) + integrand(mid + hw * x[i]));
      }
      const double S = D_ == 1 ? 2.0 : D_ == 2 ? 2 * std::numbers::pi : 4 * std::numbers::pi;
      return 8 * S * I / ((g_ * g_ - 1) * (D_ + 2) * (D_ + 2));
    }

    int D_;
    double g_;
    double a0_, a1_, a2_, a3_, kappa_, d3_, a_, b_, c_, d_, e_, V0_, u2_, one_minus_eV0_, alpha_;
  };

  int dim_;
  double gamma_, E_, rho0_;
  Similarity sim_;
};

}  // namespace sph::analytic
