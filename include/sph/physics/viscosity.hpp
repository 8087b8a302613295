#pragma once
// Artificial viscosity (Monaghan 1992, ARA&A 30, 543; alpha = 1, beta = 2,
// eta^2 = 0.01 h^2):
//   Pi_ij = (-alpha_ij cbar_ij mu_ij + beta mu_ij^2) / rhobar_ij   if v_ij . r_ij < 0, else 0,
//   mu_ij = hbar_ij v_ij . r_ij / (r_ij^2 + eta^2 hbar_ij^2),
// with bars the arithmetic means of i and j. It enters the momentum and energy equations as
//   D v_i/Dt += - sum_j m_j Pi_ij gradbar_i W_ij,
//   D u_i/Dt += 1/2 sum_j m_j Pi_ij v_ij . gradbar_i W_ij,
// gradbar W_ij = (grad W_ij(h_i) + grad W_ij(h_j))/2 (symmetric in i and j, so momentum and
// total energy stay conserved). alpha_ij = (alpha_i + alpha_j)/2 when a switch (switches.hpp)
// evolves per-particle alpha, times the mean Balsara factor for that switch.
// beta is constant, except with the Balsara switch (beta_ij = beta (f_i + f_j)/2) and when
// ViscosityParams::beta_follows_alpha is set: then beta_ij = beta alpha_ij/alpha_max, the quadratic
// term switched off with the linear one (Morris & Monaghan 1997, J. Comput. Phys. 136, 41, take
// beta = 2 alpha; Phantom's v_sig = c + beta |v_ij . r_ij| sits inside the alpha-scaled term,
// Price et al. 2018, PASA 35, e031). In a shear flow v_ij . r_ij < 0 for half the pairs and
// mu_ij ~ h |grad v| / c, so a constant beta keeps a quadratic shear viscosity that no switch
// removes.
//
// Signal velocity of the pair for the time step (Monaghan 1997, J. Comput. Phys. 136, 298,
// with the viscosity's beta):  v_sig,ij = c_i + c_j - beta min(0, v_ij . r_ij/|r_ij|).
//
// With Gradients::iad gradbar_i W_ij is (Pair::Ai + Pair::Aj)/2, the IAD vectors (iad.hpp).
//
// ViscosityTerm (a pair term, physics/pair_pass.hpp) applies Pi_ij; the switch of a run decides
// where alpha_ij comes from (AlphaFrom), each reduced to per-particle values before the pass.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "sph/core/errors.hpp"
#include "sph/physics/options.hpp"
#include "sph/physics/pair_pass.hpp"

namespace sph {

template <class S = double>
struct ViscosityParams {
  S alpha = S(1);                   ///< linear (bulk) coefficient; the maximum alpha when a switch is on
  S beta = S(2);                    ///< quadratic (von Neumann-Richtmyer) coefficient
  S eta2 = S(0.01);                 ///< eta^2 / h^2: keeps mu finite as r -> 0
  bool beta_follows_alpha = false;  ///< beta_ij = beta alpha_ij/alpha (header comment); false: beta

  void validate() const {
    if (!(alpha >= S(0)) || !(beta >= S(0)) || !(eta2 > S(0)) || !std::isfinite(alpha + beta + eta2))
      throw InputError(message("ViscosityParams: alpha = ", alpha, ", beta = ", beta, ", eta2 = ", eta2,
                               " (need alpha, beta >= 0 and eta2 > 0, all finite)"));
  }
};

/// Pi_ij of Monaghan 1992; vr = v_ij . r_ij, r2 = |r_ij|^2.
template <class S>
S monaghan_viscosity(S vr, S r2, S hbar, S cbar, S rhobar, S alpha, S beta, S eta2) {
  // Written as a select, not an early return, so that a loop over neighbours vectorises.
  const S mu = hbar * vr / (r2 + eta2 * hbar * hbar);
  return vr < S(0) ? (-alpha * cbar * mu + beta * mu * mu) / rhobar : S(0);
}

/// v_sig,ij = c_i + c_j - beta min(0, w_ij), w_ij = v_ij . r_ij/|r_ij|.
template <class S>
S signal_velocity(S ci, S cj, S w, S beta) {
  return ci + cj - beta * std::min(S(0), w);
}

/// Where alpha_ij of a pair comes from.
enum class AlphaFrom {
  constant,      ///< alpha_ij = alpha, beta_ij = beta (no switch)
  per_particle,  ///< alpha_ij = s_alpha qbar, beta_ij = beta + s_beta qbar, qbar = (q_i + q_j)/2
                 ///< with a per-particle q: alpha_i of a switch (s_alpha = 1; when beta follows
                 ///< alpha s_beta = beta/alpha_max and the constant beta is 0, else s_beta = 0),
                 ///< or the Balsara factor f_i (s_alpha = alpha, s_beta = beta, constant beta 0)
};

/// Monaghan (1992) viscosity of a pair, in the momentum and the energy equation.
/// Reads m, rho, c, h of both particles, and q_i (per_particle).
template <int D, class S, AlphaFrom A, Gradients G = Gradients::standard>
struct ViscosityTerm {
  static constexpr bool non_central = G == Gradients::iad;
  const S *m, *rho, *cs, *h;
  const S* q = nullptr;  ///< q_i (per_particle): alpha_i, or the Balsara factor f_i
  S alpha0, beta, eta2;
  S alpha_per_q = 1;  ///< s_alpha (per_particle)
  S beta_per_q = 0;   ///< s_beta (per_particle)

  struct Own {
    S rho, c, h, q;
  };
  Own own(std::size_t i) const { return {rho[i], cs[i], h[i], A == AlphaFrom::per_particle ? q[i] : S(0)}; }
  void pair(const Own& i, const Pair<D, S>& g, PairSum<D, S>& out) const {
    const std::size_t j = g.j;
    const S mj = m[j], rhobar = S(0.5) * (i.rho + rho[j]), dWbar = S(0.5) * (g.dWi + g.dWj);
    S al = alpha0, b = beta;
    if constexpr (A == AlphaFrom::per_particle) {
      const S qbar = S(0.5) * (i.q + q[j]);
      al = alpha_per_q * qbar;
      b = beta + beta_per_q * qbar;
    }
    const S Pi =
        monaghan_viscosity(g.w * g.r, g.r2, S(0.5) * (i.h + h[j]), S(0.5) * (i.c + cs[j]), rhobar, al, b, eta2);
    if constexpr (G == Gradients::iad) {
      S wbar = 0;
      for (int d = 0; d < D; ++d) {
        const S Abar = S(0.5) * (g.Ai[d] + g.Aj[d]);
        out.fv[d] -= mj * Pi * Abar;
        wbar += Abar * g.vij[d];
      }
      out.du += S(0.5) * mj * Pi * wbar;
    } else {
      out.f -= mj * Pi * dWbar;
      out.du += S(0.5) * mj * Pi * dWbar * g.w;
    }
  }
};

}  // namespace sph
