#pragma once
// Velocity divergence and curl at particle i, the difference form of the SPH derivative with the
// grad-h factor (Monaghan 1992, ARA&A 30, 543; Price 2012, J. Comput. Phys. 231,
// 759):
//   (div v)_i  = -1/(Omega_i rho_i) sum_j m_j v_ij . grad_i W_ij(h_i)
//   (curl v)_i = -1/(Omega_i rho_i) sum_j m_j v_ij x grad_i W_ij(h_i)
// The switches (switches.hpp) use div v and |curl v|; curl is zero in 1-D.
#include <Eigen/Geometry>
#include <cmath>

#include "sph/core/types.hpp"

namespace sph {

template <int D, class S>
struct VelocityGradient {
  S div = 0;
  Vec<3, S> curl = Vec<3, S>::Zero();  // z component only in 2-D, unused in 1-D

  /// Add neighbour j: mj, v_ij, grad_i W_ij(h_i).
  void add(S mj, const Vec<D, S>& vij, const Vec<D, S>& gradW) {
    div += mj * vij.dot(gradW);
    if constexpr (D == 2) curl[2] += mj * (vij[0] * gradW[1] - vij[1] * gradW[0]);
    if constexpr (D == 3) curl += mj * vij.cross(gradW);
  }
  /// Finish with the normalisation -1/(Omega_i rho_i): returns div v_i; |curl v_i| in curl_norm.
  S divergence(S omega, S rho) const { return -div / (omega * rho); }
  S curl_norm(S omega, S rho) const { return curl.norm() / (omega * rho); }
};

}  // namespace sph
