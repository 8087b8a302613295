#pragma once
// Operator-split staggered-mesh scheme (von Neumann & Richtmyer 1950, J. Appl. Phys. 21, 232;
// in the Eulerian form of Stone & Norman 1992, ApJS 80, 753, "ZEUS-2D", sections 3-4):
// v lives at the cell edges, rho and the internal energy density e = rho eps at the centres.
// Each step is an advection (transport) step followed by a source step.
//
// Advection (Stone & Norman 1992, section 4.3; consistent transport of Norman & Winkler 1986):
// second-order upwind interpolation with van Leer's monotone slopes (van Leer 1977, J. Comput.
// Phys. 23, 276), at edge k (velocity v_k, nu_k = v_k dt/dx):
//   q*_k = q_{k-1} + (1 - nu_k)/2 D_{k-1}   (v_k > 0),   q_k - (1 + nu_k)/2 D_k   (v_k <= 0),
// mass flux M_k = rho*_k v_k, energy flux h*_k M_k with h the transported energy per mass, so
//   rho_i -= dt/dx (M_{i+1} - M_i),  (rho h)_i -= dt/dx (h*_{i+1} M_{i+1} - h*_i M_i).
// The notes transport (rho, rho v, e) with e the total energy: h = eps + vbar^2/2 (vbar the
// cell-centred velocity), and after the step e = (rho h) - rho vbar^2/2 with the new rho, v.
// Kinetic energy that the upwind momentum transport dissipates at a shock so becomes heat, and
// the shock's jump conditions converge. EnergyTransport::internal (h = eps, as in ZEUS) loses
// it: on Sod the post-shock density then sits 1.3 % high at every resolution (C = 2).
// edge momentum s_k = (rho_{k-1} + rho_k)/2 v_k moves with the centred mass flux
// Mbar_i = (M_i + M_{i+1})/2 carrying v*_i (v interpolated to the centre, upwind by the centre
// velocity): s_k -= dt/dx (v*_k Mbar_k - v*_{k-1} Mbar_{k-1}); v_k = s_k / ((rho_{k-1} + rho_k)/2).
//
// Source (the lecture notes' difference equations, PHYSICS.md), with the von Neumann-Richtmyer
// artificial viscosity q_i = C rho_i (v_{i+1} - v_i)^2 in compression (v_{i+1} < v_i), else 0
// (Stone & Norman 1992, eq. 33; C = 2 there):
//   v_k -= dt ((p + q)_k - (p + q)_{k-1}) / ((rho_k + rho_{k-1})/2 dx),
//   e_i -= dt (p_i + q_i) (v_{i+1} - v_i) / dx,
// with p at the half step (predictor e_i - dt/2 (p_i + q_i) dv_i/dx) in both, and the
// time-centred velocities (v^n + v^{n+1})/2 in the work term (the compatible form of Caramana,
// Burton, Shashkov & Whalen 1998, J. Comput. Phys. 146, 227). The same p + q then does the work
// on the edges that the cells lose: sum_i e_i + sum_k rhobar_k v_k^2 / 2 is conserved exactly.
// Von Neumann analysis of the sound-wave part (a = c k dt) gives an amplification matrix of
// determinant 1 and trace 2 - a^2: neutrally stable for a <= 2. (The literal forms are not both
// good: with p^n and v^{n+1} the scheme is stable but loses energy at shocks; with p^n and
// time-centred v the determinant is 1 + a^2/2 and sound waves grow.)
// With total-energy transport, mass, momentum and that total energy are conserved exactly; the
// reported cell-centred total energy (with rho_i vbar_i^2/2) differs from it by O(dx) at shocks.
// Where kinetic energy dominates, e = E - K loses its precision and can turn negative (a strong
// shock into cold gas): as in the dual-energy formalism of Bryan et al. 1995 (Comput. Phys.
// Commun. 89, 149), a cell with e < 1e-3 E after transport takes the internal energy transported
// alongside instead (and energy is then not conserved exactly in that cell).
//
// Stability (measured here, not a published bound): each step alone is stable, but their product
// is weakly unstable in flowing gas. The advection step contains the compression terms
// rho dv/dx, e dv/dx with the upwind transport's complex amplification factor, which unbalances
// the neutral sound-wave eigenvalues of the source step. The spectral radius of the linearised
// step (unlimited slopes, uniform flow at Mach 0.42, N = 32) is 1.0009 at Courant 0.3, 1.007 at
// 0.5, 1.039 at 0.8; first-order (zero-slope) advection is stable. With the van Leer limiter,
// 1e-8 noise in flow at Mach 0.2-3.4 stays bounded over 3000 steps at Courant 0.4 (20000 steps:
// growth x3 at Courant 0.25, x1.6e4 at 0.4, Mach 0.2). Hence default_cfl = 0.4 (ZEUS uses 0.5),
// and long runs of this scheme in flowing gas should watch max_growth(). The viscosity is a diffusion of
// coefficient C |dv| dx, explicit-stable for 2 C |dv| dt/dx <= 1, so 2 C |dv| joins each cell's
// CFL signal speed. The reported cell-centred state has v = (v_k + v_{k+1})/2.
#include <algorithm>
#include <cmath>
#include <vector>

#include "sph/reference/grid/boundary.hpp"
#include "sph/reference/grid/limiter.hpp"
#include "sph/reference/grid/scheme.hpp"
#include "sph/reference/grid/state.hpp"

namespace sph::grid {

/// What the advection step transports besides mass and momentum (see the header comment).
enum class EnergyTransport { total, internal };

class OperatorSplit : public Scheme<OperatorSplit> {
 public:
  /// Courant number used when the StepControl leaves cfl at 0.
  static constexpr double default_cfl = 0.4;
  static constexpr Index ghosts = 3;
  /// von Neumann-Richtmyer coefficient used unless another is given (ZEUS's default).
  static constexpr double default_viscosity = 2.0;
  /// Dual energy: a cell whose internal energy from total-energy transport falls below this
  /// fraction of its total takes the separately transported internal energy instead.
  static constexpr double dual_energy_eta = 1e-3;

  explicit OperatorSplit(State s, Boundaries bc = {}, StepControl control = {}, double viscosity = default_viscosity,
                         EnergyTransport transport = EnergyTransport::total)
      : Scheme(std::move(s), bc, control, "operator-split", ghosts, default_cfl), C_(viscosity), transport_(transport) {
    if (!std::isfinite(viscosity) || viscosity < 0)
      throw InputError(message("operator-split: viscosity must be finite and >= 0, got ", viscosity));
    const Index n = state_.size(), m = n + 2 * ghosts;
    rho_.assign(m, 0);
    e_.assign(m, 0);
    v_.assign(m + 1, 0);
    for (Index i = 0; i < n; ++i) {
      const Primitive w = state_.primitive(i);
      rho_[ghosts + i] = w.rho;
      e_[ghosts + i] = w.p / (state_.gamma - 1);
    }
    // Edge velocities: the mean of the two cells; boundary edges from the boundary condition.
    for (Index k = 1; k < n; ++k) v_[ghosts + k] = 0.5 * (state_.primitive(k - 1).v + state_.primitive(k).v);
    const double v_first = state_.primitive(0).v, v_last = state_.primitive(n - 1).v;
    v_[ghosts] = bc_.left == Boundary::reflective ? 0.0
                 : bc_.left == Boundary::periodic ? 0.5 * (v_first + v_last)
                                                  : v_first;
    v_[ghosts + n] = bc_.right == Boundary::reflective ? 0.0 : bc_.right == Boundary::periodic ? v_[ghosts] : v_last;
    fill_all_ghosts();
    sync_state();
  }

  double viscosity() const { return C_; }
  EnergyTransport energy_transport() const { return transport_; }
  /// Velocity at edge k = 0..N (edge k is the left edge of cell k).
  double edge_velocity(Index k) const { return v_[ghosts + k]; }

  double signal_speed() const {
    double S = 0;
    for (Index i = ghosts; i < ghosts + state_.size(); ++i) {
      const double dv = v_[i + 1] - v_[i], c = std::sqrt(state_.gamma * (state_.gamma - 1) * e_[i] / rho_[i]);
      S = std::max(S, std::abs(0.5 * (v_[i] + v_[i + 1])) + c + 2 * C_ * std::max(0.0, -dv));
    }
    return S;
  }

  void advance(double dt) {
    advect(dt);
    source(dt);
    sync_state();
  }

 private:
  Index first_edge() const { return bc_.left == Boundary::reflective ? ghosts + 1 : ghosts; }
  // One past the last evolved edge: a reflective wall's edge stays at v = 0, a periodic right
  // edge is a copy of the left one.
  Index end_edge() const {
    return bc_.right == Boundary::transmissive ? ghosts + state_.size() + 1 : ghosts + state_.size();
  }

  void fill_cell_ghosts(std::vector<double>& q) const {
    fill_ghosts(q, ghosts, bc_, [](double x) { return x; });
  }
  void fill_edge_ghosts() {
    const Index G = ghosts, E = ghosts + state_.size();
    for (Index k = 1; k <= G; ++k) {
      switch (bc_.left) {
        case Boundary::reflective: v_[G] = 0, v_[G - k] = -v_[G + k]; break;
        case Boundary::transmissive: v_[G - k] = v_[G]; break;
        case Boundary::periodic: v_[G - k] = v_[E - k]; break;
      }
      switch (bc_.right) {
        case Boundary::reflective: v_[E] = 0, v_[E + k] = -v_[E - k]; break;
        case Boundary::transmissive: v_[E + k] = v_[E]; break;
        case Boundary::periodic: v_[E] = v_[G], v_[E + k] = v_[G + k]; break;
      }
    }
  }
  void fill_all_ghosts() {
    fill_cell_ghosts(rho_);
    fill_cell_ghosts(e_);
    fill_edge_ghosts();
  }

  // Upwind-interpolated value of cell quantity q at edge k, slopes D of q.
  static double at_edge(const std::vector<double>& q, const std::vector<double>& D, Index k, double nu) {
    return nu > 0 ? q[k - 1] + 0.5 * (1 - nu) * D[k - 1] : q[k] - 0.5 * (1 + nu) * D[k];
  }
  static void slopes(const std::vector<double>& q, std::vector<double>& D) {
    D.assign(q.size(), 0);
    for (Index i = 1; i + 1 < q.size(); ++i) D[i] = limited_slope(Limiter::van_leer, q[i] - q[i - 1], q[i + 1] - q[i]);
  }

  void advect(double dt) {
    const Index n = state_.size(), m = n + 2 * ghosts, G = ghosts;
    const double r = dt / state_.grid.dx();
    fill_all_ghosts();
    // The transported energy per mass: eps (internal), or eps + vbar^2/2 (total).
    eps_.resize(m);
    for (Index i = G; i < G + n; ++i) eps_[i] = (e_[i] + kinetic(i)) / rho_[i];
    fill_cell_ghosts(eps_);
    const bool dual = transport_ == EnergyTransport::total;
    if (dual) {
      int_.resize(m);
      for (Index i = 0; i < m; ++i) int_[i] = e_[i] / rho_[i];
      slopes(int_, Dint_);
    }
    slopes(rho_, Drho_);
    slopes(eps_, Deps_);
    slopes(v_, Dv_);  // edge slopes
    // Mass and energy fluxes at edges G-1 .. G+n+1.
    mass_.assign(m + 1, 0);
    energy_.assign(m + 1, 0);
    internal_.assign(m + 1, 0);
    for (Index k = G - 1; k <= G + n + 1; ++k) {
      const double nu = v_[k] * r;
      mass_[k] = at_edge(rho_, Drho_, k, nu) * v_[k];
      energy_[k] = at_edge(eps_, Deps_, k, nu) * mass_[k];
      if (dual) internal_[k] = at_edge(int_, Dint_, k, nu) * mass_[k];
    }
    // Momentum fluxes at centres G-1 .. G+n: the centred mass flux times v upwinded to the centre.
    mom_.assign(m, 0);
    for (Index i = G - 1; i <= G + n; ++i) {
      const double vbar = 0.5 * (v_[i] + v_[i + 1]), nu = vbar * r;
      const double vs = nu > 0 ? v_[i] + 0.5 * (1 - nu) * Dv_[i] : v_[i + 1] - 0.5 * (1 + nu) * Dv_[i + 1];
      mom_[i] = vs * 0.5 * (mass_[i] + mass_[i + 1]);
    }
    // Edge momenta with the old densities, then the new densities and energies.
    s_.assign(m + 1, 0);
    for (Index k = first_edge(); k < end_edge(); ++k)
      s_[k] = 0.5 * (rho_[k - 1] + rho_[k]) * v_[k] - r * (mom_[k] - mom_[k - 1]);
    // e_ holds the transported energy density until the new kinetic energy is known; int_ the
    // transported internal energy density (dual energy).
    for (Index i = G; i < G + n; ++i) {
      if (dual) int_[i] = e_[i] - r * (internal_[i + 1] - internal_[i]);
      e_[i] += kinetic(i) - r * (energy_[i + 1] - energy_[i]);
    }
    for (Index i = G; i < G + n; ++i) rho_[i] -= r * (mass_[i + 1] - mass_[i]);
    fill_cell_ghosts(rho_);
    for (Index k = first_edge(); k < end_edge(); ++k) v_[k] = s_[k] / (0.5 * (rho_[k - 1] + rho_[k]));
    fill_edge_ghosts();
    for (Index i = G; i < G + n; ++i) {  // back to internal energy, with the new rho and v
      const double total = e_[i];
      e_[i] -= kinetic(i);
      if (dual && e_[i] < dual_energy_eta * total) e_[i] = int_[i];
    }
    fill_cell_ghosts(e_);
  }

  // Kinetic energy density given to cell i when total energy is transported (0 when internal
  // energy is): half of each of its edges' rhobar_k v_k^2 / 2, so that the sum over cells is
  // the edge kinetic energy the source step exchanges with e.
  double kinetic(Index i) const {
    if (transport_ == EnergyTransport::internal) return 0;
    return 0.125 * ((rho_[i - 1] + rho_[i]) * v_[i] * v_[i] + (rho_[i] + rho_[i + 1]) * v_[i + 1] * v_[i + 1]);
  }

  void source(double dt) {
    const Index n = state_.size(), m = n + 2 * ghosts, G = ghosts;
    const double dx = state_.grid.dx(), g = state_.gamma;
    // q from the velocities at the start of the step; p at the half step (predictor).
    pq_.resize(m);
    for (Index i = 0; i < m; ++i) {
      const double dv = v_[i + 1] - v_[i];
      const double q = dv < 0 ? C_ * rho_[i] * dv * dv : 0.0;
      const double e_half = e_[i] - 0.5 * dt * ((g - 1) * e_[i] + q) * dv / dx;
      pq_[i] = (g - 1) * e_half + q;
    }
    v_old_ = v_;
    for (Index k = first_edge(); k < end_edge(); ++k)
      v_[k] -= dt * (pq_[k] - pq_[k - 1]) / (0.5 * (rho_[k] + rho_[k - 1]) * dx);
    fill_edge_ghosts();
    for (Index i = G; i < G + n; ++i) {
      const double dv = 0.5 * (v_[i + 1] - v_[i] + v_old_[i + 1] - v_old_[i]);
      e_[i] -= dt * pq_[i] * dv / dx;
    }
    fill_cell_ghosts(e_);
  }

  void sync_state() {
    for (Index i = 0; i < state_.size(); ++i) {
      const Index c = ghosts + i;
      const double v = 0.5 * (v_[c] + v_[c + 1]);
      state_.u[i] = {rho_[c], rho_[c] * v, e_[c] + 0.5 * rho_[c] * v * v};
    }
  }

  double C_;
  EnergyTransport transport_;
  std::vector<double> rho_, e_, v_;  // the scheme's variables
  std::vector<double> v_old_, eps_, int_, Drho_, Deps_, Dint_, Dv_, mass_, energy_, internal_, mom_, s_,
      pq_;  // work arrays
};

}  // namespace sph::grid
