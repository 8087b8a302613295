#pragma once
// Two-step (Richtmyer) Lax-Wendroff scheme on the flux-conservative Euler equations
// (PHYSICS.md "Grid schemes"; Richtmyer & Morton 1967, "Difference Methods for Initial-Value
// Problems", section 12.7; Toro 2009, section 5.3.4):
//   u_{j+1/2}^{n+1/2} = (u_j^n + u_{j+1}^n)/2 - dt/(2 dx) (F(u_{j+1}^n) - F(u_j^n)),
//   u_j^{n+1} = u_j^n - dt/dx (F_{j+1/2} - F_{j-1/2}),  F_{j+1/2} = F(u_{j+1/2}^{n+1/2}) + A_{j+1/2}.
// Second order in smooth flow, stable for (|v| + c) dt/dx <= 1, oscillatory at shocks. The
// optional artificial viscosity A is Lapidus's (Lapidus 1967, J. Comput. Phys. 2, 154), written
// as a flux so that conservation is exact:
//   A_{j+1/2} = -nu |v_{j+1} - v_j| (u_{j+1} - u_j),
// a diffusion nu dx^2 |dv/dx| d^2u/dx^2, O(dx^2) in smooth flow (second order is kept) and O(dx)
// across a shock. Its explicit stability needs nu |dv| dt/dx <= 1/2, so the CFL signal speed of
// each cell gets 2 nu |dv| added. nu = 0 is the bare scheme.
#include <algorithm>
#include <cmath>
#include <vector>

#include "sph/reference/grid/boundary.hpp"
#include "sph/reference/grid/scheme.hpp"
#include "sph/reference/grid/state.hpp"

namespace sph::grid {

class LaxWendroff : public Scheme<LaxWendroff> {
 public:
  /// Courant number used when the StepControl leaves cfl at 0.
  static constexpr double default_cfl = 0.8;
  static constexpr Index ghosts = 1;
  /// Lapidus coefficient used unless another is given.
  static constexpr double default_viscosity = 1.0;

  explicit LaxWendroff(State s, Boundaries bc = {}, StepControl control = {}, double viscosity = default_viscosity)
      : Scheme(std::move(s), bc, control, "lax-wendroff", ghosts, default_cfl), nu_(viscosity) {
    if (!std::isfinite(viscosity) || viscosity < 0)
      throw InputError(message("lax-wendroff: viscosity must be finite and >= 0, got ", viscosity));
    ext_.resize(state_.size() + 2 * ghosts);
    flux_.resize(state_.size() + 1);
  }

  double viscosity() const { return nu_; }

  double signal_speed() const {
    const double g = state_.gamma;
    double S = 0;
    for (Index i = 0; i < state_.size(); ++i) {
      const Primitive w = state_.primitive(i);
      double s = std::abs(w.v) + sound_speed(w, g);
      if (nu_ > 0) {
        const double dv = std::max(i > 0 ? std::abs(w.v - state_.primitive(i - 1).v) : 0.0,
                                   i + 1 < state_.size() ? std::abs(state_.primitive(i + 1).v - w.v) : 0.0);
        s += 2 * nu_ * dv;
      }
      S = std::max(S, s);
    }
    return S;
  }

  void advance(double dt) {
    const Index n = state_.size();
    const double g = state_.gamma, r = dt / state_.grid.dx();
    std::copy(state_.u.begin(), state_.u.end(), ext_.begin() + ghosts);
    fill_ghosts(ext_, ghosts, bc_);
    // Face k lies between ext_[k] and ext_[k+1], k = 0..n (face k is the left face of cell k).
    Conserved fl = euler_flux(ext_[0], g);
    for (Index k = 0; k <= n; ++k) {
      const Conserved& a = ext_[k];
      const Conserved& b = ext_[k + 1];
      const Conserved fr = euler_flux(b, g);
      const Conserved half = 0.5 * (a + b) - (0.5 * r) * (fr - fl);
      flux_[k] = euler_flux(half, g);
      if (nu_ > 0) flux_[k] -= (nu_ * std::abs(b.mom / b.rho - a.mom / a.rho)) * (b - a);
      fl = fr;
    }
    for (Index i = 0; i < n; ++i) state_.u[i] -= r * (flux_[i + 1] - flux_[i]);
  }

 private:
  double nu_;
  std::vector<Conserved> ext_, flux_;
};

}  // namespace sph::grid
