#pragma once
// Artificial conductivity for contact discontinuities (Price 2008, J. Comput. Phys. 227, 10040):
//   D u_i/Dt += sum_j m_j alpha_u v_sig,ij^u (u_i - u_j) / rhobar_ij  dWbar/dr_ij,
//   v_sig,ij^u = sqrt(|p_i - p_j| / rhobar_ij),
// dWbar/dr = (dW/dr(h_i) + dW/dr(h_j))/2 <= 0, so heat flows from hot to cold; the term is
// antisymmetric in (i, j), so sum_i m_i du_i is unchanged (total energy conserved). It vanishes
// where the pressure is uniform, i.e. across a contact once pressure has equilibrated: it smooths
// the start-up "blip" of u there without smearing the pressure.
//
// ConductivityTerm is the pair term (physics/pair_pass.hpp) that applies it.
#include <cmath>
#include <cstddef>

#include "sph/core/errors.hpp"
#include "sph/physics/pair_pass.hpp"

namespace sph {

template <class S = double>
struct ConductivityParams {
  S alpha_u = S(0);  ///< conductivity coefficient (0: off)

  void validate() const {
    if (!(alpha_u >= S(0)) || !std::isfinite(alpha_u))
      throw InputError(message("ConductivityParams: alpha_u = ", alpha_u, " (must be >= 0)"));
  }
};

/// The contribution of j to D u_i/Dt.
template <class S>
S price_conductivity(S mj, S alpha_u, S ui, S uj, S pi, S pj, S rhobar, S dWbar) {
  const S vsig = std::sqrt(std::abs(pi - pj) / rhobar);
  return mj * alpha_u * vsig * (ui - uj) / rhobar * dWbar;
}

/// Price (2008) conductivity of a pair in the energy equation. Reads m, rho, u, p.
template <int D, class S>
struct ConductivityTerm {
  const S *m, *rho, *u, *p;
  S alpha_u;

  struct Own {
    S rho, u, p;
  };
  Own own(std::size_t i) const { return {rho[i], u[i], p[i]}; }
  void pair(const Own& i, const Pair<D, S>& g, PairSum<D, S>& out) const {
    const std::size_t j = g.j;
    const S rhobar = S(0.5) * (i.rho + rho[j]), dWbar = S(0.5) * (g.dWi + g.dWj);
    out.du += price_conductivity(m[j], alpha_u, i.u, u[j], i.p, p[j], rhobar, dWbar);
  }
};

}  // namespace sph
