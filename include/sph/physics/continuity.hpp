#pragma once
// Density by the continuity equation (lecture notes; Monaghan 1992, ARA&A 30, 543):
//   D rho_i/Dt = sum_j m_j v_ij . grad_i W_ij(h_i)
// A scene option (Physics::density = DensityMethod::continuity): rho is then evolved like u by
// the integrator, h follows from it directly as h_i = eta (m_i/rho_i)^(1/D) (no iteration), and
// Omega_i = 1 (the grad-h terms belong to the summation density). The initial density comes
// from the summation (smoothing_length.hpp).
#include "sph/core/types.hpp"

namespace sph {

/// One neighbour's contribution m_j v_ij . grad_i W_ij(h_i) to D rho_i/Dt.
template <int D, class S>
S continuity_term(S mj, const Vec<D, S>& vij, const Vec<D, S>& gradW) {
  return mj * vij.dot(gradW);
}

}  // namespace sph
