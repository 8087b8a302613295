#pragma once
// MUSCL-Hancock Godunov-type scheme (van Leer 1984, SIAM J. Sci. Stat. Comput. 5, 1; Toro 2009,
// section 14.4), second order in smooth flow, monotone at discontinuities:
//   1. slopes of the primitive variables W = (rho, v, p), limited (limiter.hpp):
//      D_i = limited_slope(W_i - W_{i-1}, W_{i+1} - W_i);
//   2. boundary-extrapolated values W^L_i = W_i - D_i/2, W^R_i = W_i + D_i/2, as conserved U^L,R;
//   3. evolution by dt/2 (Toro eq. 14.44): Ubar^{L,R}_i = U^{L,R}_i + dt/(2 dx) (F(U^L_i) - F(U^R_i));
//   4. the Riemann problem (Ubar^R_i, Ubar^L_{i+1}) at each face gives the flux F_{i+1/2}
//      (HLLC or exact, riemann_flux.hpp);
//   5. u_i^{n+1} = u_i^n - dt/dx (F_{i+1/2} - F_{i-1/2}).
// If step 2 or 3 leaves a non-positive density or pressure in a cell, that cell falls back to
// zero slope (first-order Godunov) for the step; the first-order scheme with exact or HLLC
// fluxes keeps rho, p > 0 under the CFL condition (Einfeldt et al. 1991, J. Comput. Phys. 92,
// 273; Batten et al. 1997, SIAM J. Sci. Comput. 18, 1553).
#include <algorithm>
#include <cmath>
#include <vector>

#include "sph/reference/grid/boundary.hpp"
#include "sph/reference/grid/limiter.hpp"
#include "sph/reference/grid/riemann_flux.hpp"
#include "sph/reference/grid/scheme.hpp"
#include "sph/reference/grid/state.hpp"

namespace sph::grid {

class Godunov : public Scheme<Godunov> {
 public:
  /// Courant number used when the StepControl leaves cfl at 0.
  static constexpr double default_cfl = 0.8;
  static constexpr Index ghosts = 2;

  explicit Godunov(State s, Boundaries bc = {}, StepControl control = {}, RiemannFlux flux = RiemannFlux::hllc,
                   Limiter limiter = Limiter::van_leer)
      : Scheme(std::move(s), bc, control, "godunov", ghosts, default_cfl), flux_kind_(flux), limiter_(limiter) {
    const Index m = state_.size() + 2 * ghosts;
    ext_.resize(m);
    left_.resize(m);
    right_.resize(m);
    flux_.resize(state_.size() + 1);
  }

  RiemannFlux riemann_flux_kind() const { return flux_kind_; }
  Limiter limiter() const { return limiter_; }

  double signal_speed() const {
    double S = 0;
    for (Index i = 0; i < state_.size(); ++i) {
      const Primitive w = state_.primitive(i);
      S = std::max(S, std::abs(w.v) + sound_speed(w, state_.gamma));
    }
    return S;
  }

  void advance(double dt) {
    const Index n = state_.size(), m = n + 2 * ghosts;
    const double g = state_.gamma, r = dt / state_.grid.dx();
    std::copy(state_.u.begin(), state_.u.end(), ext_.begin() + ghosts);
    fill_ghosts(ext_, ghosts, bc_);
    // Steps 1-3 for ext cells 1..m-2 (the faces of the interior need cells ghosts-1..ghosts+n).
    for (Index k = 1; k + 1 < m; ++k) {
      const Primitive a = to_primitive(ext_[k - 1], g), w = to_primitive(ext_[k], g), b = to_primitive(ext_[k + 1], g);
      const Primitive d{limited_slope(limiter_, w.rho - a.rho, b.rho - w.rho),
                        limited_slope(limiter_, w.v - a.v, b.v - w.v), limited_slope(limiter_, w.p - a.p, b.p - w.p)};
      const Primitive wl{w.rho - 0.5 * d.rho, w.v - 0.5 * d.v, w.p - 0.5 * d.p};
      const Primitive wr{w.rho + 0.5 * d.rho, w.v + 0.5 * d.v, w.p + 0.5 * d.p};
      bool ok = wl.rho > 0 && wl.p > 0 && wr.rho > 0 && wr.p > 0;
      if (ok) {
        const Conserved half = (0.5 * r) * (euler_flux(wl, g) - euler_flux(wr, g));
        left_[k] = to_primitive(to_conserved(wl, g) + half, g);
        right_[k] = to_primitive(to_conserved(wr, g) + half, g);
        ok = left_[k].rho > 0 && left_[k].p > 0 && right_[k].rho > 0 && right_[k].p > 0;
      }
      if (!ok) left_[k] = right_[k] = w;  // first order in this cell for this step
    }
    // Face f (left face of interior cell f) lies between ext cells ghosts-1+f and ghosts+f.
    for (Index f = 0; f <= n; ++f) flux_[f] = riemann_flux(flux_kind_, right_[ghosts - 1 + f], left_[ghosts + f], g);
    for (Index i = 0; i < n; ++i) state_.u[i] -= r * (flux_[i + 1] - flux_[i]);
  }

 private:
  RiemannFlux flux_kind_;
  Limiter limiter_;
  std::vector<Conserved> ext_, flux_;
  std::vector<Primitive> left_, right_;  // evolved boundary-extrapolated states per ext cell
};

}  // namespace sph::grid
