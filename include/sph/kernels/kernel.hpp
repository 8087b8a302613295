#pragma once
// What every SPH kernel provides, built once from its dimensionless shape.
//
// A shape supplies f(q) and f'(q) in q = r/h, its normalisation sigma_D and its support radius
// in units of h. Then (e.g. Price 2012, J. Comput. Phys. 231, 759, eqs. 8 and 32):
//   W(r, h)     = sigma_D / h^D f(q)
//   dW/dr       = sigma_D / h^(D+1) f'(q)
//   grad_i W_ij = dW/dr (r_ij / |r_ij|)
//   dW/dh       = -sigma_D / h^(D+1) (D f(q) + q f'(q))
#include "sph/core/types.hpp"

namespace sph {

template <int D, class S>
constexpr S ipow_dim(S h) {
  if constexpr (D == 1) return h;
  else if constexpr (D == 2) return h * h;
  else return h * h * h;
}

template <template <int, class> class Shape, int D, class S = double>
  requires ValidDim<D>
struct Kernel {
  using shape = Shape<D, S>;
  using Scalar = S;
  using VecD = Vec<D, S>;
  static constexpr int dim = D;
  /// Support radius in units of h: W = 0 for r >= support * h.
  static constexpr S support = shape::support;
  static constexpr const char* name = shape::name;
  static constexpr S sigma = shape::sigma;

  static S W(S r, S h) {
    const S hinv = S(1) / h;
    return sigma * ipow_dim<D>(hinv) * shape::f(r * hinv);
  }
  /// The factor of f'(q) in dW/dr: sigma_D / h^(D+1), from 1/h (loops that keep 1/h use it).
  static S dW_norm(S hinv) { return sigma * ipow_dim<D>(hinv) * hinv; }
  static S dWdr(S r, S h) {
    const S hinv = S(1) / h;
    return dW_norm(hinv) * shape::df(r * hinv);
  }
  /// grad_i W(|r_i - r_j|, h) for r_ij = r_i - r_j of length r (zero at r = 0).
  static VecD gradW(const VecD& rij, S r, S h) { return r > S(0) ? VecD(rij * (dWdr(r, h) / r)) : VecD::Zero(); }
  static S dWdh(S r, S h) {
    const S hinv = S(1) / h;
    const S q = r * hinv;
    return -sigma * ipow_dim<D>(hinv) * hinv * (S(D) * shape::f(q) + q * shape::df(q));
  }
};

}  // namespace sph
