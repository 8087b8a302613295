#pragma once
// XSPH drift (Monaghan 1989, J. Comput. Phys. 82, 1; lecture notes):
//   D r_i/Dt = v_i + epsilon sum_j m_j (v_j - v_i) / rhobar_ij  Wbar_ij,   0 <= epsilon <= 1,
// rhobar = (rho_i + rho_j)/2, Wbar = (W(h_i) + W(h_j))/2. epsilon = 0 is plain D r/Dt = v.
// The particles move with a locally smoothed velocity; momentum (sum m v) is untouched.
// The force driver stores the correction (the sum) in Particles::vxsph; the drift adds it.
// XsphTerm is the pair term (physics/pair_pass.hpp) that sums it.
#include <cmath>
#include <cstddef>

#include "sph/core/errors.hpp"
#include "sph/kernels/kernel.hpp"
#include "sph/physics/pair_pass.hpp"

namespace sph {

template <class S = double>
struct XsphParams {
  S epsilon = S(0);  ///< 0: off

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

/// The XSPH correction of a pair, into PairSum::drift. Reads m, rho.
template <class Kernel>
struct XsphTerm {
  static constexpr int D = Kernel::dim;
  using S = typename Kernel::Scalar;
  using shape = typename Kernel::shape;
  const S *m, *rho;
  S epsilon;

  struct Own {
    S rho;
  };
  Own own(std::size_t i) const { return {rho[i]}; }
  void pair(const Own& i, const Pair<D, S>& g, PairSum<D, S>& out) const {
    const std::size_t j = g.j;
    const S rhobar = S(0.5) * (i.rho + rho[j]);
    const S Wbar =
        S(0.5) * Kernel::sigma *
        (ipow_dim<D>(g.hinv_i) * shape::f(g.r * g.hinv_i) + ipow_dim<D>(g.hinv_j) * shape::f(g.r * g.hinv_j));
    const S wx = xsph_weight(m[j], rhobar, Wbar, epsilon);
    for (int d = 0; d < D; ++d) out.drift[d] += wx * g.vij[d];
  }
};

}  // namespace sph
