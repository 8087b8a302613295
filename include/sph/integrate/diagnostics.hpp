#pragma once
// Conserved totals of a particle set: mass, linear momentum sum m v, angular momentum
// sum m r x v (about the origin; the z component only in 2-D, zero in 1-D), kinetic and internal
// energy sum m v^2/2, sum m u. Serial sums in long double in index order over the particles of a
// ParticleSet (all by default): deterministic, and accurate enough to see round-off-level
// conservation; then summed over the processes through the run's Reduction (core/reduction.hpp).
// With self-gravity (Fields::gravity) also the potential energy sum m phi/2 (phi per unit mass,
// self term included: gravity/module.hpp); collisionless particles add theirs through
// add_conserved (gravity/collisionless.hpp).
#include <array>

#include "sph/core/particle_set.hpp"
#include "sph/core/reduction.hpp"
#include "sph/core/types.hpp"

namespace sph {

template <int D, class S>
struct Conserved {
  double mass = 0;
  Vec<D, double> momentum = Vec<D, double>::Zero();
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();
  double kinetic = 0, internal = 0;
  double potential = 0;       ///< gravitational, sum m phi/2 (0 without self-gravity)
  double momentum_scale = 0;  ///< sum m |v|: the scale for relative momentum errors
  double angular_scale = 0;   ///< sum m |r| |v|
  double total_energy() const { return kinetic + internal + potential; }
};

template <class P>
Conserved<P::dim, typename P::Scalar> conserved(const P& p, const ParticleSet& active = {},
                                                const Reduction& reduction = single_process()) {
  constexpr int D = P::dim;
  using LD = long double;
  LD mass = 0, ek = 0, eu = 0, ep = 0, ps = 0, ls = 0;
  LD mom[3] = {0, 0, 0}, L[3] = {0, 0, 0};
  active.check(p.size(), "conserved");
  for (std::size_t k = 0; k < active.size(p.size()); ++k) {
    const std::size_t i = active[k];
    const auto c = static_cast<Eigen::Index>(i);
    const LD m = p.m[i];
    LD x[3] = {0, 0, 0}, v[3] = {0, 0, 0};
    for (int d = 0; d < D; ++d) {
      x[d] = p.x(d, c);
      v[d] = p.v(d, c);
    }
    mass += m;
    LD v2 = 0, x2 = 0;
    for (int d = 0; d < 3; ++d) {
      mom[d] += m * v[d];
      v2 += v[d] * v[d];
      x2 += x[d] * x[d];
    }
    L[0] += m * (x[1] * v[2] - x[2] * v[1]);
    L[1] += m * (x[2] * v[0] - x[0] * v[2]);
    L[2] += m * (x[0] * v[1] - x[1] * v[0]);
    ek += LD(0.5) * m * v2;
    ps += m * std::sqrt(v2);
    ls += m * std::sqrt(x2 * v2);
    if constexpr (P::fields.energy) eu += m * LD(p.u[i]);
    if constexpr (P::fields.gravity) ep += LD(0.5) * m * LD(p.phi[i]);
  }
  std::array<double, 11> s = {double(mass), double(mom[0]), double(mom[1]), double(mom[2]), double(L[0]), double(L[1]),
                              double(L[2]), double(ek),     double(eu),     double(ps),     double(ls)};
  reduction.sum(s);
  double potential = 0;
  (void)ep;
  if constexpr (P::fields.gravity) {  // a separate sum, so scenes without gravity reduce as before
    std::array<double, 1> w = {double(ep)};
    reduction.sum(w);
    potential = w[0];
  }
  Conserved<D, typename P::Scalar> c;
  c.mass = s[0];
  for (int d = 0; d < D; ++d) c.momentum[d] = s[1 + d];
  for (int d = 0; d < 3; ++d) c.angular_momentum[d] = s[4 + d];
  c.kinetic = s[7];
  c.internal = s[8];
  c.potential = potential;
  c.momentum_scale = s[9];
  c.angular_scale = s[10];
  return c;
}

}  // namespace sph
