#pragma once
// Velocity divergence and curl at particle i, the difference form of the SPH derivative with the
// grad-h factor (Monaghan 1992, ARA&A 30, 543; Price 2012, J. Comput. Phys. 231,
// 759):
//   (div v)_i  = -1/(Omega_i rho_i) sum_j m_j v_ij . grad_i W_ij(h_i)
//   (curl v)_i = -1/(Omega_i rho_i) sum_j m_j v_ij x grad_i W_ij(h_i)
// The switches (switches.hpp) use div v and |curl v|; curl is zero in 1-D.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "sph/core/types.hpp"
#include "sph/kernels/kernel.hpp"

namespace sph {

template <int D, class S>
struct VelocityGradient {
  S div = 0;
  Vec<3, S> curl = Vec<3, S>::Zero();  // z component only in 2-D, unused in 1-D

  /// Finish with the normalisation -1/(Omega_i rho_i): returns div v_i; |curl v_i| in curl_norm.
  S divergence(S omega, S rho) const { return -div / (omega * rho); }
  S curl_norm(S omega, S rho) const { return curl.norm() / (omega * rho); }
};

/// The sums sum_j m_j v_ij . grad_i W_ij(h_i) (div) and sum_j m_j v_ij x grad_i W_ij(h_i) (curl)
/// over particle i's neighbours in a cache (smoothing_length.hpp's NeighbourCache: j, r_ij, r^2,
/// r, m_j) that lie within support * h_i, i itself excluded, with v_ij = v_i - v_j from v (D x N,
/// column-major). One loop over the cache, written out per component so that it vectorises.
/// With_curl = false: the divergence sum only (curl left zero), for a caller that needs div v alone.
template <class Kernel, bool With_curl = true, class Cache, class S>
VelocityGradient<Kernel::dim, S> velocity_gradient_sums(const Cache& c, const S* v, Index i, S h) {
  constexpr int D = Kernel::dim;
  using shape = typename Kernel::shape;
  const S rmax2 = (Kernel::support * h) * (Kernel::support * h);
  const S hinv = S(1) / h, dwnorm = Kernel::dW_norm(hinv);  // dW/dr = dwnorm f'(q)
  S vi[D];
  for (int d = 0; d < D; ++d) vi[d] = v[D * i + static_cast<std::size_t>(d)];
  const std::uint32_t* js = c.j();
  const S *r2s = c.r2(), *rs = c.r(), *ms = c.m();
  const S* rij[D];
  for (int d = 0; d < D; ++d) rij[d] = c.rij(d);
  const std::size_t n = c.size();
  S dv = 0, c0 = 0, c1 = 0, c2 = 0;
#pragma omp simd reduction(+ : dv, c0, c1, c2)
  for (std::size_t k = 0; k < n; ++k) {
    const S r2 = r2s[k], r = rs[k];
    const bool in = r2 < rmax2 && r2 > S(0);
    const S g = in ? dwnorm * shape::df(r * hinv) / r : S(0);  // grad W = r_ij dW/dr / r
    const std::size_t j = js[k];
    S gw[D], vij[D];
    for (int d = 0; d < D; ++d) {
      gw[d] = rij[d][k] * g;
      vij[d] = vi[d] - v[D * j + static_cast<std::size_t>(d)];
    }
    const S mj = ms[k];
    S dot = 0;
    for (int d = 0; d < D; ++d) dot += vij[d] * gw[d];
    dv += mj * dot;
    if constexpr (With_curl && D == 2) c2 += mj * (vij[0] * gw[1] - vij[1] * gw[0]);
    if constexpr (With_curl && D == 3) {
      c0 += mj * (vij[1] * gw[2] - vij[2] * gw[1]);
      c1 += mj * (vij[2] * gw[0] - vij[0] * gw[2]);
      c2 += mj * (vij[0] * gw[1] - vij[1] * gw[0]);
    }
  }
  VelocityGradient<D, S> vg;
  vg.div = dv;
  vg.curl = Vec<3, S>(c0, c1, c2);
  return vg;
}

}  // namespace sph
