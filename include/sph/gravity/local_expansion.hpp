#pragma once
// The far field of a query group as one Cartesian Taylor ("local") expansion about the group's
// centre z (the cell-to-group half of a fast multipole method: Greengard & Rokhlin 1987,
// J. Comput. Phys. 73, 325; in Cartesian form Warren & Salmon 1995, Comput. Phys. Commun. 87,
// 266, and Dehnen 2002, J. Comput. Phys. 179, 27, section 2). A node of mass M, centre of mass c
// and traceless quadrupole Q (gravity/multipoles.hpp) has, per unit G, the potential
//   phi(x) = -[ M f(r) + (1/6) Q_ab d_a d_b f(r) ],   f = 1/|r|,   r = x - c,
// (the second moment's trace drops out because f is harmonic; this is multipoles.hpp's
// -M/r - (r.Q.r)/(2 r^5)). At x = z + y, r = R + y with R = z - c, and the Taylor series in y,
//   phi(z + y) = sum_k F_k y^k,   y^k = y_x^kx y_y^ky y_z^kz,   |k| = kx + ky + kz <= P,
// has the coefficients (M2L)
//   F_k = -[ M b_k + (1/6) sum_ab Q_ab ((k + e_a + e_b)! / k!) b_{k+e_a+e_b} ],
//   b_k = (1/k!) d^k f (R),
// the quadrupole part kept for |k| <= P - 2, so that only b of order <= P are needed (its
// first neglected term is smaller than the monopole's by (l/|R|)^2 (|R|/|y|)^... : both are
// of order (|y|/|R|)^(P+1) relative to the node's field when its size l is about |y|). The
// b_k follow from b_0 = 1/|R| by the recurrence for the Taylor coefficients of 1/|R| (Duan &
// Krasny 2001, J. Comput. Chem. 22, 184, eq. 11; it is d^k of |R|^2 grad f = -R f by Leibniz)
//   |k| |R|^2 b_k = -(2|k| - 1) sum_i R_i b_{k-e_i} - (|k| - 1) sum_i b_{k-2e_i}
// (terms with a negative index left out). Each target then evaluates (L2P)
//   phi_i = sum_k F_k y^k,   a_i = -grad phi = -sum_k F_k k_a y^(k - e_a),   y = x_i - z.
// The series converges for |y| < |R|; the error of phi is of order (|y|/|R|)^(P+1), of the
// force (|y|/|R|)^P, relative to the node's contribution; the walk (gravity/tree_gravity.hpp)
// sends a node here only when max |y| over the group <= rho |R|.
//
// An expansion moves to a new centre z' = z + d inside its region of convergence without loss
// (L2L): with y = d + y' every y^j is a polynomial in y' (binomial theorem per axis), so
//   F'_k = sum_{j >= k, |j| <= P} F_j C(j, k) d^(j - k),   C(j, k) = prod_a binom(j_a, k_a),
// which is the same truncated series about the new centre (Dehnen 2002, section 2.4). The walk
// shifts a box's expansion into each of its children and adds their own far field there.
//
// The coefficients are stored in the order of total degree n = |k|, then kx falling, then ky
// falling: index(k) = n(n+1)(n+2)/6 + a(a+1)/2 + (a - ky), a = n - kx.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include "sph/core/inline.hpp"

namespace sph {

template <int P>
struct TaylorTerms {
  static_assert(P >= 2 && P <= 8, "local expansions of order 2 to 8");
  static constexpr int count(int p) { return (p + 1) * (p + 2) * (p + 3) / 6; }
  static constexpr int size = count(P);
  static constexpr int index(int kx, int ky, int kz) {
    const int n = kx + ky + kz, a = n - kx;
    return count(n - 1) + a * (a + 1) / 2 + (a - ky);
  }
  struct Term {
    int k[3];
    int degree;
    int minus1[3];  ///< index of k - e_i, or -1
    int minus2[3];  ///< index of k - 2 e_i, or -1
    int plus2[6];   ///< index of k + e_a + e_b for (xx, xy, xz, yy, yz, zz), or -1 beyond P
  };
  static constexpr std::array<Term, size> table() {
    std::array<Term, size> t{};
    for (int n = 0; n <= P; ++n)
      for (int a = 0; a <= n; ++a)
        for (int ky = a; ky >= 0; --ky) {
          const int kx = n - a, kz = a - ky;
          Term& e = t[static_cast<std::size_t>(index(kx, ky, kz))];
          e.k[0] = kx;
          e.k[1] = ky;
          e.k[2] = kz;
          e.degree = n;
          for (int i = 0; i < 3; ++i) {
            int m1[3] = {kx, ky, kz}, m2[3] = {kx, ky, kz};
            m1[i] -= 1;
            m2[i] -= 2;
            e.minus1[i] = m1[i] >= 0 ? index(m1[0], m1[1], m1[2]) : -1;
            e.minus2[i] = m2[i] >= 0 ? index(m2[0], m2[1], m2[2]) : -1;
          }
          const int ab[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
          for (int q = 0; q < 6; ++q) {
            int p[3] = {kx, ky, kz};
            p[ab[q][0]] += 1;
            p[ab[q][1]] += 1;
            e.plus2[q] = n + 2 <= P ? index(p[0], p[1], p[2]) : -1;
          }
        }
    return t;
  }
  static constexpr std::array<Term, size> terms = table();
};

/// The pairs (k, j) of the L2L shift with j >= k and |j| <= P: F'_k += c F_j d^(j - k).
template <int P>
struct ShiftTerms {
  struct Term {
    int k, j, m;  ///< indices of k, j and j - k
    double c;     ///< C(j, k)
  };
  static constexpr int count() {
    int c = 0;
    for (const auto& a : TaylorTerms<P>::terms)
      for (const auto& b : TaylorTerms<P>::terms) c += b.k[0] >= a.k[0] && b.k[1] >= a.k[1] && b.k[2] >= a.k[2];
    return c;
  }
  static constexpr double binomial(int n, int k) {
    double r = 1;
    for (int i = 1; i <= k; ++i) r = r * double(n - k + i) / double(i);
    return r;
  }
  static constexpr std::array<Term, count()> table() {
    std::array<Term, count()> t{};
    std::size_t c = 0;
    for (int ka = 0; ka < TaylorTerms<P>::size; ++ka)
      for (int jb = 0; jb < TaylorTerms<P>::size; ++jb) {
        const auto& a = TaylorTerms<P>::terms[static_cast<std::size_t>(ka)];
        const auto& b = TaylorTerms<P>::terms[static_cast<std::size_t>(jb)];
        if (b.k[0] < a.k[0] || b.k[1] < a.k[1] || b.k[2] < a.k[2]) continue;
        t[c++] = {ka, jb, TaylorTerms<P>::index(b.k[0] - a.k[0], b.k[1] - a.k[1], b.k[2] - a.k[2]),
                  binomial(b.k[0], a.k[0]) * binomial(b.k[1], a.k[1]) * binomial(b.k[2], a.k[2])};
      }
    return t;
  }
  static constexpr std::array<Term, count()> terms = table();
};

/// The local expansion of one group: F_k (TaylorTerms<P> order) about the centre z.
template <int P, class S>
struct LocalExpansion {
  std::array<S, 3> z{};
  std::array<S, TaylorTerms<P>::size> F{};
};

namespace detail {

// The unrolled steps below are inlined into the vectorised node loop (one straight-line body per
// lane).

/// One b_t of the header's recurrence from the b of lower degree (t > 0).
template <int P, std::size_t t, class S>
SPH_ALWAYS_INLINE void inverse_distance_step(S Rx, S Ry, S Rz, S r2inv, S* b) {
  if constexpr (t > 0) {
    constexpr auto e = TaylorTerms<P>::terms[t];
    constexpr int n = e.degree;
    S s1 = 0, s2 = 0;
    if constexpr (e.minus1[0] >= 0) s1 += Rx * b[e.minus1[0]];
    if constexpr (e.minus1[1] >= 0) s1 += Ry * b[e.minus1[1]];
    if constexpr (e.minus1[2] >= 0) s1 += Rz * b[e.minus1[2]];
    if constexpr (e.minus2[0] >= 0) s2 += b[e.minus2[0]];
    if constexpr (e.minus2[1] >= 0) s2 += b[e.minus2[1]];
    if constexpr (e.minus2[2] >= 0) s2 += b[e.minus2[2]];
    constexpr S c1 = -S(2 * n - 1) / S(n), c2 = -S(n - 1) / S(n);
    if constexpr (n > 1) b[t] = (c1 * s1 + c2 * s2) * r2inv;
    else b[t] = c1 * s1 * r2inv;
  }
}

/// b_k = (1/k!) d^k (1/|R|) for |k| <= P (the header's recurrence); r2inv = 1/|R|^2, ri = 1/|R|.
template <int P, class S, std::size_t... T>
SPH_ALWAYS_INLINE void taylor_of_inverse_distance(S Rx, S Ry, S Rz, S r2inv, S ri, S* b, std::index_sequence<T...>) {
  b[0] = ri;
  (inverse_distance_step<P, T>(Rx, Ry, Rz, r2inv, b), ...);
}

/// F_t = -[M b_t + (1/6) sum_ab Q_ab ((k+e_a+e_b)!/k!) b_{k+e_a+e_b}] for one term t.
template <int P, bool Quadrupole, std::size_t t, class S>
SPH_ALWAYS_INLINE void m2l_step(S M, S qxx, S qxy, S qxz, S qyy, S qyz, S qzz, const S* b, S* F) {
  constexpr auto e = TaylorTerms<P>::terms[t];
  S v = M * b[t];
  if constexpr (Quadrupole && e.degree + 2 <= P) {
    constexpr S kx = S(e.k[0]), ky = S(e.k[1]), kz = S(e.k[2]);
    constexpr S cxx = (kx + 1) * (kx + 2) / S(6), cyy = (ky + 1) * (ky + 2) / S(6), czz = (kz + 1) * (kz + 2) / S(6);
    constexpr S cxy = (kx + 1) * (ky + 1) / S(3), cxz = (kx + 1) * (kz + 1) / S(3), cyz = (ky + 1) * (kz + 1) / S(3);
    v += cxx * qxx * b[e.plus2[0]] + cxy * qxy * b[e.plus2[1]] + cxz * qxz * b[e.plus2[2]] + cyy * qyy * b[e.plus2[3]] +
         cyz * qyz * b[e.plus2[4]] + czz * qzz * b[e.plus2[5]];
  }
  F[t] = -v;
}

/// The header's M2L for every term.
template <int P, bool Quadrupole, class S, std::size_t... T>
SPH_ALWAYS_INLINE void set_m2l(S M, S qxx, S qxy, S qxz, S qyy, S qyz, S qzz, const S* b, S* F,
                               std::index_sequence<T...>) {
  (m2l_step<P, Quadrupole, T>(M, qxx, qxy, qxz, qyy, qyz, qzz, b, F), ...);
}

/// buf[t * stride + w] = F[t] for every t.
template <class S, std::size_t... T>
SPH_ALWAYS_INLINE void store_column(const S* F, S* buf, std::size_t stride, std::size_t w, std::index_sequence<T...>) {
  ((buf[T * stride + w] = F[T]), ...);
}

/// One term of the L2P sums: y^k from y^(k - e_i) of the first axis with k_i > 0, then phi and
/// the gradient.
template <int P, std::size_t t, class S>
SPH_ALWAYS_INLINE void l2p_step(const S* F, S yx, S yy, S yz, S* pw, S& ax, S& ay, S& az, S& ph) {
  constexpr auto e = TaylorTerms<P>::terms[t];
  if constexpr (t > 0) {
    if constexpr (e.minus1[0] >= 0) pw[t] = pw[e.minus1[0]] * yx;
    else if constexpr (e.minus1[1] >= 0) pw[t] = pw[e.minus1[1]] * yy;
    else pw[t] = pw[e.minus1[2]] * yz;
  }
  ph += F[t] * pw[t];
  if constexpr (e.minus1[0] >= 0) ax -= S(e.k[0]) * F[t] * pw[e.minus1[0]];
  if constexpr (e.minus1[1] >= 0) ay -= S(e.k[1]) * F[t] * pw[e.minus1[1]];
  if constexpr (e.minus1[2] >= 0) az -= S(e.k[2]) * F[t] * pw[e.minus1[2]];
}

/// phi = sum_k F_k y^k and a = -sum_k F_k k_a y^(k - e_a) (the header's L2P).
template <int P, class S, std::size_t... T>
SPH_ALWAYS_INLINE void eval_l2p(const S* F, S yx, S yy, S yz, S a[3], S& phi, std::index_sequence<T...>) {
  S pw[TaylorTerms<P>::size];
  pw[0] = S(1);
  S ax = 0, ay = 0, az = 0, ph = 0;
  (l2p_step<P, T>(F, yx, yy, yz, pw, ax, ay, az, ph), ...);
  a[0] += ax;
  a[1] += ay;
  a[2] += az;
  phi += ph;
}

}  // namespace detail

/// Add to L the field of n nodes (mass m, centre of mass (x, y, z) relative to the expansion
/// centre L.z, quadrupole q0..q5 as in multipoles.hpp; the quadrupole only when Quadrupole).
/// Every node must lie away from the centre.
/// The nodes go in blocks: each node's coefficients into a block buffer (a loop over nodes that
/// vectorises), then each coefficient summed over the block in node order; the result depends
/// on the list alone.
template <int P, bool Quadrupole, class S>
SPH_ALWAYS_INLINE void add_nodes_to_local(LocalExpansion<P, S>& L, std::size_t n, const S* m, const S* x, const S* y,
                                          const S* z, const S* const q[6]) {
  constexpr int NT = TaylorTerms<P>::size;
  constexpr std::size_t B = 64;
  alignas(64) S buf[NT][B];
  const auto seq = std::make_index_sequence<NT>{};
  for (std::size_t c0 = 0; c0 < n; c0 += B) {
    const std::size_t nb = std::min(B, n - c0);
    // (no omp simd here: GCC 12 then keeps b and F as per-lane arrays and gives up; its
    // auto-vectoriser takes the loop once the steps are inlined)
    for (std::size_t w = 0; w < nb; ++w) {
      const std::size_t c = c0 + w;
      const S Rx = -x[c], Ry = -y[c], Rz = -z[c];
      const S r2inv = S(1) / (Rx * Rx + Ry * Ry + Rz * Rz), ri = std::sqrt(r2inv);
      S b[NT], F[NT];
      detail::taylor_of_inverse_distance<P>(Rx, Ry, Rz, r2inv, ri, b, seq);
      if constexpr (Quadrupole)
        detail::set_m2l<P, true>(m[c], q[0][c], q[1][c], q[2][c], q[3][c], q[4][c], q[5][c], b, F, seq);
      else detail::set_m2l<P, false>(m[c], S(0), S(0), S(0), S(0), S(0), S(0), b, F, seq);
      detail::store_column(F, &buf[0][0], B, w, seq);
    }
    for (int t = 0; t < NT; ++t) {
      S s = 0;
      const S* row = buf[t];
#pragma omp simd reduction(+ : s)
      for (std::size_t w = 0; w < nb; ++w) s += row[w];
      L.F[static_cast<std::size_t>(t)] += s;
    }
  }
}

/// `to` = `from` moved to the centre to.z (the header's L2L; to.z must be set).
template <int P, class S>
inline void shift_local(const LocalExpansion<P, S>& from, LocalExpansion<P, S>& to) {
  constexpr int NT = TaylorTerms<P>::size;
  const S d[3] = {to.z[0] - from.z[0], to.z[1] - from.z[1], to.z[2] - from.z[2]};
  S pw[NT];  // d^m, each from d^(m - e_i) of its first axis with m_i > 0
  pw[0] = S(1);
  for (std::size_t t = 1; t < std::size_t(NT); ++t) {
    const auto& e = TaylorTerms<P>::terms[t];
    const int a = e.minus1[0] >= 0 ? 0 : e.minus1[1] >= 0 ? 1 : 2;
    pw[t] = pw[e.minus1[a]] * d[a];
  }
  to.F.fill(S(0));
  for (const auto& q : ShiftTerms<P>::terms)
    to.F[static_cast<std::size_t>(q.k)] += S(q.c) * from.F[static_cast<std::size_t>(q.j)] * pw[q.m];
}

/// The expansion's potential and acceleration (per unit G) at x = (xi, yi, zi), added to a, phi.
template <int P, class S>
SPH_ALWAYS_INLINE void local_field(const LocalExpansion<P, S>& L, S xi, S yi, S zi, S a[3], S& phi) {
  detail::eval_l2p<P>(L.F.data(), xi - L.z[0], yi - L.z[1], zi - L.z[2], a, phi,
                      std::make_index_sequence<TaylorTerms<P>::size>{});
}

}  // namespace sph
