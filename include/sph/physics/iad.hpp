#pragma once
// The integral approach to derivatives (IAD; Garcia-Senz, Cabezon & Escartin 2012, A&A 538, A9),
// in the conservative form SPH-EXA uses (Cabezon, Garcia-Senz & Figueira 2017, A&A 606, A78). The kernel gradient
// grad_i W_ij(h_i) is replaced by
//   A_ij(h_i) = C_i (r_j - r_i) W_ij(h_i),   C_i = tau_i^-1,
//   tau_i^kl  = sum_j (m_j/rho_j) (r_j - r_i)^k (r_j - r_i)^l W_ij(h_i),
// so that sum_j (m_j/rho_j) (f_j - f_i) A_ij = grad f exactly for a linear f (the moment
// matrix tau_i is what the kernel's second moment is on a perfect lattice; on a disordered set
// the standard gradient is not exact, IAD is). The momentum and energy equations keep their
// symmetrised SPH form (momentum.hpp, energy.hpp, viscosity.hpp) with
//   grad_i W_ij(h_i) -> A_ij(h_i),   grad_i W_ij(h_j) -> C_j (r_j - r_i) W_ij(h_j) = -A_ji(h_j),
// which changes sign when i and j swap: the pair forces are antisymmetric (linear momentum and,
// with the energy equation, total energy are conserved exactly) but no longer central (angular
// momentum is conserved only as well as the IAD gradient is accurate, as the 2012 paper says).
// The grad-h factor Omega belongs to the kernel gradient and is not used with IAD (P = p/rho^2).
//
// iad_matrices is the per-particle pass before the force loop; IadGradient is the pair-pass
// geometry hook (physics/pair_pass.hpp) that fills Pair::Ai and Pair::Aj from its result. The
// matrices live in the force pass's scratch (ForceScratch::C): nothing is stored per particle.
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "sph/core/errors.hpp"
#include "sph/core/page_allocator.hpp"
#include "sph/core/types.hpp"
#include "sph/kernels/kernel.hpp"
#include "sph/physics/pair_pass.hpp"

namespace sph {

/// Entries of a packed symmetric D x D matrix: (0,0) (0,1) .. (0,D-1) (1,1) .. (D-1,D-1).
template <int D>
inline constexpr int packed_entries = D*(D + 1) / 2;

namespace detail {
template <int D>
constexpr int packed_index(int k, int l) {
  if (k > l) std::swap(k, l);
  return k * D - k * (k - 1) / 2 + (l - k);
}

/// Inverse of the packed symmetric matrix t (D = 1, 2, 3) into c; returns det t.
template <int D, class S>
S invert_packed(const S* t, S* c) {
  if constexpr (D == 1) {
    c[0] = S(1) / t[0];
    return t[0];
  } else if constexpr (D == 2) {
    const S det = t[0] * t[2] - t[1] * t[1], inv = S(1) / det;
    c[0] = t[2] * inv;
    c[1] = -t[1] * inv;
    c[2] = t[0] * inv;
    return det;
  } else {
    // t = [a b c; b d e; c e f], packed a b c d e f
    const S a = t[0], b = t[1], cc = t[2], d = t[3], e = t[4], f = t[5];
    const S A = d * f - e * e, B = cc * e - b * f, C = b * e - cc * d;
    const S det = a * A + b * B + cc * C, inv = S(1) / det;
    c[0] = A * inv;
    c[1] = B * inv;
    c[2] = C * inv;
    c[3] = (a * f - cc * cc) * inv;
    c[4] = (b * cc - a * e) * inv;
    c[5] = (a * d - b * b) * inv;
    return det;
  }
}
}  // namespace detail

/// C_i = tau_i^-1 of every particle into c (packed_entries<D> per particle, particle-major),
/// from the current positions, masses, densities and smoothing lengths. Gather neighbours
/// within support * h_i, each particle summed by one thread in the finder's fixed order.
/// Throws InstabilityError naming the first particle whose tau is singular (too few or
/// collinear neighbours).
template <class Kernel, class P, class Finder>
void iad_matrices(const P& p, const Finder& finder, WorkVector<typename P::Scalar>& c) {
  using S = typename P::Scalar;
  constexpr int D = P::dim, K = packed_entries<D>;
  using shape = typename Kernel::shape;
  const std::size_t n = p.size();
  c.resize(n * K);
  WorkVector<S> det(n);
  const S *m = p.m.data(), *rho = p.rho.data(), *h = p.h.data();
  const auto body = [&](const NeighbourSpan<D, S>& s) {
    const Index i = s.i;
    const S hinv = S(1) / h[i], wn = Kernel::sigma * ipow_dim<D>(hinv);
    S t[K] = {};
    for (std::size_t k = 0; k < s.count; ++k) {
      const std::size_t j = s.j[k];
      const S vw = m[j] / rho[j] * wn * shape::f(std::sqrt(s.r2[k]) * hinv);
      // (r_j - r_i)^k (r_j - r_i)^l = r_ij^k r_ij^l
      for (int a = 0; a < D; ++a)
        for (int b = a; b < D; ++b) t[detail::packed_index<D>(a, b)] += vw * s.rij[a][k] * s.rij[b][k];
    }
    det[i] = detail::invert_packed<D>(t, c.data() + K * i);
  };
  detail::for_spans_erased<D>(finder, ParticleSet{}, Kernel::support, Query::gather, body);
  for (std::size_t i = 0; i < n; ++i)
    if (!(det[i] > S(0)) || !std::isfinite(det[i]) || !std::isfinite(c[K * i]))
      throw InstabilityError(message("IAD: the moment matrix tau of particle ", i, " (h = ", h[i],
                                     ") is singular (det ", det[i], "): too few or collinear neighbours within ",
                                     Kernel::support, " h"));
}

/// The pair-pass geometry of IAD: Pair::Ai = C_i (r_j - r_i) W_ij(h_i) and
/// Pair::Aj = C_j (r_j - r_i) W_ij(h_j), from the matrices of iad_matrices.
template <class Kernel>
struct IadGradient {
  static constexpr int D = Kernel::dim, K = packed_entries<D>;
  using S = typename Kernel::Scalar;
  using shape = typename Kernel::shape;
  const S* C;

  struct Own {
    S c[K];
  };
  Own own(std::size_t i) const {
    Own o;
    for (int k = 0; k < K; ++k) o.c[k] = C[K * i + static_cast<std::size_t>(k)];
    return o;
  }
  void geometry(const Own& i, Pair<D, S>& g) const {
    const S* cj = C + K * g.j;
    const S Wi = Kernel::sigma * ipow_dim<D>(g.hinv_i) * shape::f(g.r * g.hinv_i);
    const S Wj = Kernel::sigma * ipow_dim<D>(g.hinv_j) * shape::f(g.r * g.hinv_j);
    S x[D];  // r_j - r_i
    for (int d = 0; d < D; ++d) x[d] = -g.r * g.rhat[d];
    for (int a = 0; a < D; ++a) {
      S ai = 0, aj = 0;
      for (int b = 0; b < D; ++b) {
        const int e = detail::packed_index<D>(a, b);
        ai += i.c[e] * x[b];
        aj += cj[e] * x[b];
      }
      g.Ai[a] = ai * Wi;
      g.Aj[a] = aj * Wj;
    }
  }
};

}  // namespace sph
