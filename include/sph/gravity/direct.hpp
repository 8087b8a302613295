#pragma once
// The all-pairs oracle of self-gravity, with exactly the softened law of the tree walk
// (gravity/softening.hpp; Price & Monaghan 2007, MNRAS 374, 1347, section 2.3), per unit G:
//   a_i   = -G sum_{j != i} m_j (d phi_ij/dr) r_ij / r,
//   phi_i =  G sum_{j != i} m_j phi_ij,   phi_ij = (phi(r, h_i) + phi(r, h_j)) / 2.
// O(N^2), in parallel over i, each sum in the order of j: what the tree is tested against, as
// the brute-force finder is for the neighbour queries. Results in the caller's order (origin).
#include <cmath>
#include <vector>

#include "sph/gravity/softening.hpp"
#include "sph/gravity/sources.hpp"

namespace sph {

template <class Kernel>
GravityField<typename Kernel::Scalar> direct_gravity(const GravitySources<typename Kernel::Scalar>& src,
                                                     typename Kernel::Scalar G) {
  using S = typename Kernel::Scalar;
  using Law = SoftenedGravity<Kernel>;
  src.validate("direct_gravity");
  const std::size_t n = src.size();
  GravityField<S> out;
  out.a.setZero(3, static_cast<Eigen::Index>(n));
  out.phi.assign(n, S(0));
#pragma omp parallel for schedule(dynamic, 16)
  for (long long ii = 0; ii < static_cast<long long>(n); ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const auto ci = static_cast<Eigen::Index>(i);
    const S hii = S(1) / src.h[i];
    S a[3] = {0, 0, 0}, ph = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const auto cj = static_cast<Eigen::Index>(j);
      S r[3];
      S r2 = 0;
      for (int d = 0; d < 3; ++d) {
        r[d] = src.x(d, ci) - src.x(d, cj);
        r2 += r[d] * r[d];
      }
      const S rr = std::sqrt(r2);
      S pi, fi, pj, fj;
      Law::pair(r2, rr, hii, pi, fi);
      Law::pair(r2, rr, S(1) / src.h[j], pj, fj);
      const S w = S(0.5) * src.m[j];
      for (int d = 0; d < 3; ++d) a[d] -= w * (fi + fj) * r[d];
      ph += w * (pi + pj);
    }
    const auto o = static_cast<Eigen::Index>(src.origin[i]);
    for (int d = 0; d < 3; ++d) out.a(d, o) = G * a[d];
    out.phi[static_cast<std::size_t>(o)] = G * ph;
  }
  return out;
}

}  // namespace sph
