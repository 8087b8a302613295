#pragma once
// XSPH drift (Monaghan 1989, J. Comput. Phys. 82, 1; lecture notes):
//   D r_i/Dt = v_i + epsilon sum_j m_j (v_j - v_i) / rhobar_ij  Wbar_ij,   0 <= epsilon <= 1,
// rhobar = (rho_i + rho_j)/2, Wbar = (W(h_i) + W(h_j))/2. epsilon = 0 is plain D r/Dt = v.
// The particles move with a locally smoothed velocity; momentum (sum m v) is untouched.
// The force driver stores the correction (the sum) in Particles::vxsph; the drift adds it.
#include <cmath>

#include "sph/core/errors.hpp"

namespace sph {

template <class S = double>
struct XsphParams {
  S epsilon = S(0.5);

  void validate() const {
    if (!(epsilon >= S(0) && epsilon <= S(1)))
      throw InputError(message("XsphParams: epsilon = ", epsilon, " (must lie in [0, 1])"));
  }
};

/// The weight of v_ij = v_i - v_j in j's contribution to the XSPH correction of i:
/// epsilon m_j (v_j - v_i) Wbar / rhobar = xsph_weight(...) * v_ij.
template <class S>
S xsph_weight(S mj, S rhobar, S Wbar, S epsilon) {
  return -(epsilon * mj * Wbar / rhobar);
}

}  // namespace sph
