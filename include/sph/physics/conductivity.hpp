#pragma once
// Artificial conductivity for contact discontinuities (Price 2008, J. Comput. Phys. 227, 10040):
//   D u_i/Dt += sum_j m_j alpha_u v_sig,ij^u (u_i - u_j) / rhobar_ij  dWbar/dr_ij,
//   v_sig,ij^u = sqrt(|p_i - p_j| / rhobar_ij),
// dWbar/dr = (dW/dr(h_i) + dW/dr(h_j))/2 <= 0, so heat flows from hot to cold; the term is
// antisymmetric in (i, j), so sum_i m_i du_i is unchanged (total energy conserved). It vanishes
// where the pressure is uniform, i.e. across a contact once pressure has equilibrated: it smooths
// the start-up "blip" of u there without smearing the pressure.
#include <cmath>

#include "sph/core/errors.hpp"

namespace sph {

template <class S = double>
struct ConductivityParams {
  S alpha_u = S(1);  ///< conductivity coefficient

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

}  // namespace sph
