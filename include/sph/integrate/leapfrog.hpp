#pragma once
// Leapfrog kick-drift-kick (lecture notes; as in Phantom, Price et al. 2018, PASA 35, e031):
//   v^{n+1/2} = v^n + dt/2 a^n                      (kick; likewise u, alpha, and rho by continuity)
//   r^{n+1}   = r^n + dt (v^{n+1/2} + dv_xsph^n)     (drift; dv_xsph = 0 without XSPH)
//   v*        = v^{n+1/2} + dt/2 a^n                 (prediction for the velocity-dependent terms)
//   a^{n+1}   = a(r^{n+1}, v*, u*)                   (density, EOS, forces)
//   v^{n+1}   = v^{n+1/2} + dt/2 a^{n+1}              (kick)
// Second order, and symplectic for forces that depend on position only. These are the pieces;
// simulation.hpp strings them together with the density and force loops.
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/fields.hpp"
#include "sph/core/types.hpp"

namespace sph {

/// kick: q += dt dq/dt for v, u (when stored), rho (continuity) and, if RateAlpha (alpha is
/// evolved by an equation for D alpha/Dt, not set directly by the switch), alpha.
template <bool RateAlpha, class P>
void kick(P& p, typename P::Scalar dt) {
  constexpr Fields F = P::fields;
  static_assert(!RateAlpha || (F.alpha && F.alpha_rate), "alpha or its rate is not stored");
  p.v += dt * p.a;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (F.energy) p.u[i] += dt * p.du[i];
    if constexpr (RateAlpha) p.alpha[i] += dt * p.dalpha[i];
    if constexpr (F.continuity) p.rho[i] += dt * p.drho[i];
  }
}

/// drift: r += dt (v + dv_xsph), mapped back into the box along periodic axes.
template <class P>
void drift(P& p, typename P::Scalar dt, const Box<P::dim, typename P::Scalar>& box) {
  constexpr Fields F = P::fields;
  if constexpr (F.xsph) p.x += dt * (p.v + p.vxsph);
  else p.x += dt * p.v;
  if (box.any_periodic())
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      p.x.col(c) = box.wrap(p.x.col(c));
    }
}

/// The half-step values a KDK step keeps while the forces of the new positions are computed.
template <bool RateAlpha, class P>
struct HalfStep {
  using S = typename P::Scalar;
  VecArray<P::dim, S> v;
  std::vector<S> u, alpha, rho;

  void save(const P& p) {
    constexpr Fields F = P::fields;
    v = p.v;
    if constexpr (F.energy) u = p.u;
    if constexpr (RateAlpha) alpha = p.alpha;
    if constexpr (F.continuity) rho = p.rho;
  }
  /// q = q_half + dt dq/dt.
  void kick_from(P& p, S dt) const {
    p.v = v + dt * p.a;
    kick_scalars(p, dt);
  }
  /// The same, and whether the kick moved any velocity from the one the forces used (the
  /// prediction in p.v before the call) by more than tol v_sig,i: |v_i^new - v_i^*| > tol vsig[i].
  bool kick_from(P& p, S dt, S tol, const std::vector<S>& vsig) const {
    bool moved = false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      const Vec<P::dim, S> vn = v.col(c) + dt * p.a.col(c);
      moved = moved || (vn - p.v.col(c)).norm() > tol * vsig[i];
      p.v.col(c) = vn;
    }
    kick_scalars(p, dt);
    return moved;
  }

 private:
  void kick_scalars(P& p, S dt) const {
    constexpr Fields F = P::fields;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if constexpr (F.energy) p.u[i] = u[i] + dt * p.du[i];
      if constexpr (RateAlpha) p.alpha[i] = alpha[i] + dt * p.dalpha[i];
      if constexpr (F.continuity) p.rho[i] = rho[i] + dt * p.drho[i];
    }
  }
};

}  // namespace sph
