#pragma once
// Linear stability of a compressible, inviscid, plane-parallel shear layer: the growth rate of
// the Kelvin-Helmholtz mode that the kelvin_helmholtz example measures, from the linearised
// Euler equations (Blumen 1970, J. Fluid Mech. 40, 769, for the compressible form; Drazin & Reid
// 2004, "Hydrodynamic Stability", 2nd ed., chapter 4, for the incompressible one).
//
// Base state: U(y) along x, density rho(y), uniform pressure P0, ideal gas gamma. Perturbations
// proportional to exp(i (k x - omega t)), with the Doppler-shifted frequency Omega = omega - k U(y)
// and c^2 = gamma P0 / rho(y). With Dp/Dt = -gamma p div v (adiabatic, P0 uniform) the
// y-velocity v' and the pressure p' obey
//   dv'/dy = -k U' v' / Omega + i (Omega / (gamma P0) - k^2 / (Omega rho)) p',
//   dp'/dy = i Omega rho v',
// (x-momentum  rho (-i Omega u' + U' v') = -i k p',  y-momentum  -i Omega rho v' = -dp'/dy,
//  energy  -i Omega p' = -gamma P0 (i k u' + dv'/dy)). Outside [y_lo, y_hi] the state is uniform
// and the solutions are exp(+-lambda y), lambda^2 = k^2 - Omega^2 / c^2, Re lambda > 0. The mode
// decays on both sides: start at y_lo with (v', p') = (lambda/(i Omega rho), 1) and at y_hi with
// (-lambda/(i Omega rho), 1), integrate both (classical RK4) to a matching point y_m inside the
// layer, and ask for equal admittances there (shooting from one end only is ill-conditioned: the
// growing solution swamps the decaying one by exp(2 lambda (y_hi - y_lo))),
//   F(omega) = (v'/p')_below - (v'/p')_above  at y_m  = 0,
// solved for complex omega by the secant method. Im omega is the growth rate of the amplitude,
// Re omega / k the phase speed.
//
// The same linearised equations as an initial-value problem (ShearFlowEvolution below): one
// Fourier mode exp(i k x) of a perturbation of a flow periodic in y, stepped in time, so that a
// seed which is not the eigenmode (the Kelvin-Helmholtz example's v_y = A sin(k x)) is followed
// through its transient into exponential growth. Variables u', v', p' (the density perturbation
// decouples when P0 is uniform):
//   du'/dt = -i k U u' - U' v' - i k p' / rho,
//   dv'/dt = -i k U v' - (dp'/dy) / rho,
//   dp'/dt = -i k U p' - gamma P0 (i k u' + dv'/dy),
// on a uniform periodic grid, fourth-order central differences in y, classical RK4 in time with
// dt <= courant dy / max(c + |U|) (the central scheme adds no dissipation; the grid must resolve
// the profile and, at late times, the sheared continuum whose y-wavenumber grows as k U' t).
//
// Checks (tests/test_shear_layer_stability.cpp): a thin layer in the incompressible limit is the vortex
// sheet, Im omega = k |U1 - U2| sqrt(rho1 rho2) / (rho1 + rho2) (Chandrasekhar 1961,
// "Hydrodynamic and Hydromagnetic Stability", chapter XI); U = tanh y, rho = 1, incompressible,
// k = 0.4446 gives the most unstable mode Im omega = 0.1897 (Michalke 1964, J. Fluid Mech. 19,
// 543).
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <vector>

#include "sph/core/errors.hpp"

namespace sph::scenes {

struct ShearLayer {
  std::function<double(double)> rho;  ///< base density
  std::function<double(double)> U;    ///< base velocity along x
  std::function<double(double)> dU;   ///< dU/dy
  double P0 = 1;                      ///< uniform base pressure
  double gamma = 5.0 / 3.0;
  double y_lo = -1, y_hi = 1;  ///< the state is uniform outside [y_lo, y_hi]
  double y_match = 0;          ///< matching point inside (y_lo, y_hi), e.g. the layer's centre
};

struct ShearMode {
  std::complex<double> omega;  ///< the eigenfrequency
  double k = 0;
  int iterations = 0;
  double growth_rate() const { return omega.imag(); }
  double phase_speed() const { return omega.real() / k; }
};

namespace detail {

/// The admittance v'/p' at y_match of the solution that decays beyond `from` (y_lo or y_hi),
/// integrated by `steps` RK4 steps.
inline std::complex<double> shear_admittance(const ShearLayer& s, double k, std::complex<double> omega, double from,
                                             double to, int steps) {
  using C = std::complex<double>;
  const C I(0, 1);
  const double gP = s.gamma * s.P0;
  auto rhs = [&](double y, const C& v, const C& p, C& dv, C& dp) {
    const double r = s.rho(y);
    const C Om = omega - k * s.U(y);
    dv = -k * s.dU(y) * v / Om + I * (Om / gP - k * k / (Om * r)) * p;
    dp = I * Om * r * v;
  };
  const C Om0 = omega - k * s.U(from);
  const C lambda = std::sqrt(C(k * k) - Om0 * Om0 * s.rho(from) / gP);
  // decaying away from the layer: exp(+lambda y) below it, exp(-lambda y) above it
  const double side = to > from ? 1.0 : -1.0;
  C v = side * lambda / (I * Om0 * s.rho(from)), p = 1.0;
  const double h = (to - from) / steps;
  for (int n = 0; n < steps; ++n) {
    const double y = from + n * h;
    C k1v, k1p, k2v, k2p, k3v, k3p, k4v, k4p;
    rhs(y, v, p, k1v, k1p);
    rhs(y + 0.5 * h, v + 0.5 * h * k1v, p + 0.5 * h * k1p, k2v, k2p);
    rhs(y + 0.5 * h, v + 0.5 * h * k2v, p + 0.5 * h * k2p, k3v, k3p);
    rhs(y + h, v + h * k3v, p + h * k3p, k4v, k4p);
    v += h / 6 * (k1v + 2. * k2v + 2. * k3v + k4v);
    p += h / 6 * (k1p + 2. * k2p + 2. * k3p + k4p);
    const double norm = std::abs(p) + std::abs(v);  // only the ratio matters: rescale freely
    if (norm > 1e100 || norm < 1e-100) {
      v /= norm;
      p /= norm;
    }
  }
  return v / p;
}

/// F(omega) = (v'/p')_below - (v'/p')_above at y_match: zero for an eigenmode.
inline std::complex<double> shear_mismatch(const ShearLayer& s, double k, std::complex<double> omega, double y_match,
                                           int steps) {
  const double frac = (y_match - s.y_lo) / (s.y_hi - s.y_lo);
  const int below = std::max(1, int(std::lround(steps * frac))), above = std::max(1, steps - below);
  return shear_admittance(s, k, omega, s.y_lo, y_match, below) - shear_admittance(s, k, omega, s.y_hi, y_match, above);
}

}  // namespace detail

/// The unstable mode of wavenumber k nearest the starting guess (Im guess > 0).
inline ShearMode shear_layer_mode(const ShearLayer& s, double k, std::complex<double> guess, int steps = 8000,
                                  double tolerance = 1e-11) {
  if (!(k > 0) || !std::isfinite(k)) throw InputError(message("shear_layer_mode: k = ", k, " (must be > 0)"));
  if (!(s.y_hi > s.y_lo)) throw InputError(message("shear_layer_mode: [y_lo, y_hi] = [", s.y_lo, ", ", s.y_hi, "]"));
  if (!(s.y_match > s.y_lo && s.y_match < s.y_hi))
    throw InputError(message("shear_layer_mode: y_match = ", s.y_match, " is not inside (", s.y_lo, ", ", s.y_hi, ")"));
  if (!(s.P0 > 0) || !(s.gamma > 1)) throw InputError(message("shear_layer_mode: P0 = ", s.P0, ", gamma = ", s.gamma));
  if (!(guess.imag() > 0)) throw InputError(message("shear_layer_mode: the guess must have Im omega > 0"));
  if (steps < 1) throw InputError(message("shear_layer_mode: steps = ", steps));
  using C = std::complex<double>;
  C w0 = guess, w1 = guess * C(1.001, 0.001);
  C f0 = detail::shear_mismatch(s, k, w0, s.y_match, steps), f1 = detail::shear_mismatch(s, k, w1, s.y_match, steps);
  ShearMode mode;
  mode.k = k;
  for (int it = 1; it <= 100; ++it) {
    if (f1 == f0) break;
    const C w2 = w1 - f1 * (w1 - w0) / (f1 - f0);
    w0 = w1;
    f0 = f1;
    w1 = w2;
    f1 = detail::shear_mismatch(s, k, w1, s.y_match, steps);
    mode.iterations = it;
    if (std::abs(w1 - w0) <= tolerance * std::abs(w1)) {
      if (!(w1.imag() > 0))
        throw Error(message("shear_layer_mode: converged to a neutral or decaying root omega = ", w1.real(), " + ",
                            w1.imag(), " i (no unstable mode near the guess)"));
      mode.omega = w1;
      return mode;
    }
  }
  throw Error(message("shear_layer_mode: the secant iteration did not converge (last omega = ", w1.real(), " + ",
                      w1.imag(), " i)"));
}

/// The linear initial-value problem of one Fourier mode on a flow periodic in y over [0, Ly).
class ShearFlowEvolution {
 public:
  using C = std::complex<double>;

  /// The base state (rho, U, dU/dy as functions of y in [0, Ly)), the mode k, `cells` grid cells.
  ShearFlowEvolution(const std::function<double(double)>& rho, const std::function<double(double)>& U,
                     const std::function<double(double)>& dU, double P0, double gamma, double k, double Ly, int cells,
                     double courant = 0.5)
      : k_(k), gP_(gamma * P0), n_(cells), dy_(Ly / cells) {
    if (cells < 16) throw InputError(message("ShearFlowEvolution: ", cells, " cells (need at least 16)"));
    if (!(k > 0) || !(Ly > 0) || !(P0 > 0) || !(gamma > 1) || !(courant > 0 && courant <= 1))
      throw InputError(message("ShearFlowEvolution: k = ", k, ", Ly = ", Ly, ", P0 = ", P0, ", gamma = ", gamma,
                               ", courant = ", courant));
    y_.resize(std::size_t(n_));
    rho_.resize(y_.size());
    U_.resize(y_.size());
    dU_.resize(y_.size());
    double speed = 0;
    for (int j = 0; j < n_; ++j) {
      const auto q = std::size_t(j);
      y_[q] = (j + 0.5) * dy_;
      rho_[q] = rho(y_[q]);
      U_[q] = U(y_[q]);
      dU_[q] = dU(y_[q]);
      if (!(rho_[q] > 0) || !std::isfinite(U_[q]) || !std::isfinite(dU_[q]))
        throw InputError(
            message("ShearFlowEvolution: base state at y = ", y_[q], ": rho = ", rho_[q], ", U = ", U_[q]));
      speed = std::max(speed, std::sqrt(gP_ / rho_[q]) + std::abs(U_[q]));
    }
    dt_max_ = courant * dy_ / speed;
    u_.assign(y_.size(), 0.0);
    v_.assign(y_.size(), 0.0);
    p_.assign(y_.size(), 0.0);
  }

  const std::vector<double>& y() const { return y_; }
  /// The complex amplitude v'(y) of v_y = Re(v'(y) exp(i k x)); u' = p' = 0 at the start.
  void set_v(const std::function<C(double)>& v0) {
    for (std::size_t q = 0; q < y_.size(); ++q) {
      v_[q] = v0(y_[q]);
      u_[q] = p_[q] = 0.0;
    }
    t_ = 0;
  }
  const std::vector<C>& v() const { return v_; }
  double time() const { return t_; }

  /// Step to time t (>= time()), the last step shortened to land on it.
  void advance_to(double t) {
    if (!(t >= t_)) throw InputError(message("ShearFlowEvolution::advance_to(", t, "): already at t = ", t_));
    while (t_ < t) {
      const double dt = std::min(dt_max_, t - t_);
      rk4(dt);
      t_ = (dt == t - t_) ? t : t_ + dt;
    }
  }

 private:
  void rates(const std::vector<C>& u, const std::vector<C>& v, const std::vector<C>& p, std::vector<C>& du,
             std::vector<C>& dv, std::vector<C>& dp) const {
    const C ik(0, k_);
    const double c12 = 1.0 / (12 * dy_);
    auto wrap = [&](int i) { return std::size_t(i < 0 ? i + n_ : i >= n_ ? i - n_ : i); };
    auto d = [&](const std::vector<C>& f, int j) {
      return (-f[wrap(j + 2)] + 8.0 * f[wrap(j + 1)] - 8.0 * f[wrap(j - 1)] + f[wrap(j - 2)]) * c12;
    };
    for (int j = 0; j < n_; ++j) {
      const auto q = std::size_t(j);
      const C adv = -ik * U_[q];
      du[q] = adv * u[q] - dU_[q] * v[q] - ik * p[q] / rho_[q];
      dv[q] = adv * v[q] - d(p, j) / rho_[q];
      dp[q] = adv * p[q] - gP_ * (ik * u[q] + d(v, j));
    }
  }
  void rk4(double dt) {
    const std::size_t n = y_.size();
    // Plain references, not a structured binding: clang refuses a lambda that captures a
    // structured binding when OpenMP is on ("not yet supported in OpenMP").
    Work& w = work_;
    auto &k1u = w.k1u, &k1v = w.k1v, &k1p = w.k1p, &k2u = w.k2u, &k2v = w.k2v, &k2p = w.k2p;
    auto &k3u = w.k3u, &k3v = w.k3v, &k3p = w.k3p, &k4u = w.k4u, &k4v = w.k4v, &k4p = w.k4p;
    auto &tu = w.tu, &tv = w.tv, &tp = w.tp;
    for (auto* stage_buffer : {&k1u, &k1v, &k1p, &k2u, &k2v, &k2p, &k3u, &k3v, &k3p, &k4u, &k4v, &k4p, &tu, &tv, &tp})
      stage_buffer->resize(n);
    auto stage = [&](double a, const std::vector<C>& ku, const std::vector<C>& kv, const std::vector<C>& kp) {
      for (std::size_t q = 0; q < n; ++q) {
        tu[q] = u_[q] + a * ku[q];
        tv[q] = v_[q] + a * kv[q];
        tp[q] = p_[q] + a * kp[q];
      }
    };
    rates(u_, v_, p_, k1u, k1v, k1p);
    stage(0.5 * dt, k1u, k1v, k1p);
    rates(tu, tv, tp, k2u, k2v, k2p);
    stage(0.5 * dt, k2u, k2v, k2p);
    rates(tu, tv, tp, k3u, k3v, k3p);
    stage(dt, k3u, k3v, k3p);
    rates(tu, tv, tp, k4u, k4v, k4p);
    for (std::size_t q = 0; q < n; ++q) {
      u_[q] += dt / 6 * (k1u[q] + 2.0 * k2u[q] + 2.0 * k3u[q] + k4u[q]);
      v_[q] += dt / 6 * (k1v[q] + 2.0 * k2v[q] + 2.0 * k3v[q] + k4v[q]);
      p_[q] += dt / 6 * (k1p[q] + 2.0 * k2p[q] + 2.0 * k3p[q] + k4p[q]);
    }
  }

  double k_, gP_;
  int n_;
  double dy_, dt_max_ = 0, t_ = 0;
  std::vector<double> y_, rho_, U_, dU_;
  std::vector<C> u_, v_, p_;
  struct Work {
    std::vector<C> k1u, k1v, k1p, k2u, k2v, k2p, k3u, k3v, k3p, k4u, k4v, k4p, tu, tv, tp;
  } work_;  ///< RK4 stages, kept between steps
};

}  // namespace sph::scenes
