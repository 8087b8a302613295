#pragma once
// The force loop: for every particle i, every neighbour j within support * max(h_i, h_j), the
// pure pairwise terms of the scheme, accumulated by i alone in the finder's fixed order (each pair
// is evaluated from both sides, so no reduction depends on the thread count):
//   momentum.hpp      pressure force with grad-h factors
//   energy.hpp        pressure work (symmetric or asymmetric form)
//   viscosity.hpp     Monaghan (1992) viscosity, momentum and energy parts; pair signal velocity
//   switches.hpp      Balsara factor / per-particle alpha
//   conductivity.hpp  Price (2008) conductivity
//   xsph.hpp          XSPH velocity correction
// Outputs: a, du (if the EOS has energy), vxsph (if XSPH), and vsig_i = max_j v_sig,ij (for the
// Courant condition, at least 2 c_i).
#include <algorithm>
#include <cmath>
#include <vector>

#include "sph/core/fields.hpp"
#include "sph/core/page_allocator.hpp"
#include "sph/core/types.hpp"
#include "sph/kernels/kernel.hpp"
#include "sph/physics/conductivity.hpp"
#include "sph/physics/energy.hpp"
#include "sph/physics/momentum.hpp"
#include "sph/physics/options.hpp"
#include "sph/physics/parallel.hpp"
#include "sph/physics/switches.hpp"
#include "sph/physics/viscosity.hpp"
#include "sph/physics/xsph.hpp"
#include "sph/tree/neighbour_query.hpp"

namespace sph {

template <class S = double>
struct ForceParams {
  ViscosityParams<S> viscosity{};
  ConductivityParams<S> conductivity{};
  XsphParams<S> xsph{};
};

/// Per-particle factors of the force loop, computed once per evaluation instead of per pair
/// (work arrays: their memory goes back to the system when the scratch is destroyed).
template <class S>
struct ForceScratch {
  WorkVector<S> hinv;  ///< 1/h_i (dW/dr(r, h_i) = sigma hinv_i^(D+1) f'(r hinv_i))
  WorkVector<S> P;     ///< p_i/(Omega_i rho_i^2)
  WorkVector<S> bal;   ///< Balsara f_i (when used)
};

template <class Kernel, Physics Ph, class P, class Finder>
void compute_forces(P& p, const Finder& finder, const ForceParams<typename P::Scalar>& prm,
                    std::vector<typename P::Scalar>& vsig, ForceScratch<typename P::Scalar>& sc) {
  using S = typename P::Scalar;
  constexpr int D = P::dim;
  using shape = typename Kernel::shape;
  constexpr Fields F = P::fields;
  constexpr bool energy = F.energy;
  constexpr bool balsara = Ph.viscosity && Ph.viscosity_switch == ViscositySwitch::balsara;
  constexpr bool per_particle_alpha = Ph.evolves_alpha();
  static_assert(!Ph.conductivity || energy, "artificial conductivity needs an energy equation");
  static_assert(!Ph.xsph || F.xsph, "XSPH needs the vxsph field");

  const std::size_t n = p.size();
  const auto nn = static_cast<long long>(n);
  vsig.resize(n);
  sc.hinv.resize(n);
  sc.P.resize(n);
  if constexpr (balsara) sc.bal.resize(n);
#pragma omp parallel for schedule(static) if (n >= min_parallel_particles)
  for (long long ii = 0; ii < nn; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const S hinv = S(1) / p.h[i];
    sc.hinv[i] = hinv;
    sc.P[i] = pressure_over_rho2(p.p[i], p.rho[i], p.omega[i]);
    if constexpr (balsara) sc.bal[i] = balsara_factor(p.divv[i], p.curlv[i], p.cs[i], p.h[i]);
  }
  const S alpha0 = prm.viscosity.alpha, beta = prm.viscosity.beta, eta2 = prm.viscosity.eta2;
  const S alpha_u = prm.conductivity.alpha_u, eps = prm.xsph.epsilon;
  // Plain pointers for the loop over a particle's neighbours, which the compiler vectorises
  // (gathering j's fields): v is D x N column-major, so v_j[d] = v[D j + d].
  const S* hinv = sc.hinv.data();
  const S* Pp = sc.P.data();
  const S* bal = balsara ? sc.bal.data() : nullptr;
  const S* v = p.v.data();
  const S *m = p.m.data(), *rho = p.rho.data(), *cs = p.cs.data(), *h = p.h.data();
  const S* alpha = nullptr;
  if constexpr (per_particle_alpha) alpha = p.alpha.data();
  const S *u = nullptr, *pr = nullptr;
  if constexpr (Ph.conductivity) {
    u = p.u.data();
    pr = p.p.data();
  }

  // All sums of particle i over its neighbours in one loop, stored once when it is done. The
  // additions follow the finder's fixed order of j (split into the vector lanes the same way
  // whatever the thread), so a, du and v_sig do not depend on the thread count.
  finder.for_all_spans(Kernel::support, Query::symmetric, [] { return 0; }, [&](int&, const NeighbourSpan<D, S>& s) {
    const Index i = s.i;
    const S hinv_i = hinv[i], dwn_i = Kernel::dW_norm(hinv_i), P_i = Pp[i], rho_i = rho[i], c_i = cs[i], h_i = h[i];
    const S alpha_i = per_particle_alpha ? alpha[i] : S(0), bal_i = balsara ? bal[i] : S(0);
    const S u_i = Ph.conductivity ? u[i] : S(0), p_i = Ph.conductivity ? pr[i] : S(0);
    S vi[D];
    for (int d = 0; d < D; ++d) vi[d] = v[D * i + static_cast<std::size_t>(d)];
    S a0 = 0, a1 = 0, a2 = 0, x0 = 0, x1 = 0, x2 = 0, du_i = 0, vs_i = 0;
    const std::size_t count = s.count;
#pragma omp simd reduction(+ : a0, a1, a2, x0, x1, x2, du_i) reduction(max : vs_i)
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t j = s.j[k];
      const S r2 = s.r2[k];
      const bool pair = r2 > S(0);  // i itself (and exactly coincident particles): no force
      const S r = std::sqrt(r2);
      const S rinv = pair ? S(1) / r : S(0);
      S rhat[D], vij[D];
      S w = 0;
      for (int d = 0; d < D; ++d) {
        rhat[d] = s.rij[d][k] * rinv;
        vij[d] = vi[d] - v[D * j + static_cast<std::size_t>(d)];
        w += vij[d] * rhat[d];
      }
      const S dWi = dwn_i * shape::df(r * hinv_i), dWj = Kernel::dW_norm(hinv[j]) * shape::df(r * hinv[j]);
      const S mj = m[j], Pj = Pp[j];
      S coeff = pressure_force(mj, P_i, Pj, dWi, dWj);
      S du = 0;
      if constexpr (energy) {
        if constexpr (Ph.energy == EnergyForm::symmetric) du += pressure_heating_symmetric(mj, P_i, Pj, dWi, dWj, w);
        else du += pressure_heating_asymmetric(mj, P_i, dWi, w);
      }
      const S rhobar = S(0.5) * (rho_i + rho[j]);
      const S dWbar = S(0.5) * (dWi + dWj);
      const S c_j = cs[j];
      if constexpr (Ph.viscosity) {
        S al = alpha0, b = beta;
        if constexpr (per_particle_alpha) al = S(0.5) * (alpha_i + alpha[j]);
        if constexpr (balsara) {
          const S f = S(0.5) * (bal_i + bal[j]);
          al *= f;
          b *= f;
        }
        const S Pi_ij =
            monaghan_viscosity(w * r, r2, S(0.5) * (h_i + h[j]), S(0.5) * (c_i + c_j), rhobar, al, b, eta2);
        coeff -= mj * Pi_ij * dWbar;
        if constexpr (energy) du += S(0.5) * mj * Pi_ij * dWbar * w;
      }
      if constexpr (Ph.conductivity) du += price_conductivity(mj, alpha_u, u_i, u[j], p_i, pr[j], rhobar, dWbar);
      if constexpr (Ph.xsph) {
        const S Wbar = S(0.5) * Kernel::sigma *
                       (ipow_dim<D>(hinv_i) * shape::f(r * hinv_i) + ipow_dim<D>(hinv[j]) * shape::f(r * hinv[j]));
        const S wx = pair ? xsph_weight(mj, rhobar, Wbar, eps) : S(0);
        x0 += wx * vij[0];
        if constexpr (D > 1) x1 += wx * vij[1];
        if constexpr (D > 2) x2 += wx * vij[2];
      }
      const S fa = pair ? coeff : S(0);
      a0 += fa * rhat[0];
      if constexpr (D > 1) a1 += fa * rhat[1];
      if constexpr (D > 2) a2 += fa * rhat[2];
      if constexpr (energy) du_i += pair ? du : S(0);
      vs_i = std::max(vs_i, pair ? signal_velocity(c_i, c_j, w, beta) : S(0));
    }
    const auto ci = static_cast<Eigen::Index>(i);
    const S as[3] = {a0, a1, a2}, xs[3] = {x0, x1, x2};
    for (int d = 0; d < D; ++d) p.a(d, ci) = as[d];
    if constexpr (energy) p.du[i] = du_i;
    if constexpr (Ph.xsph)
      for (int d = 0; d < D; ++d) p.vxsph(d, ci) = xs[d];
    vsig[i] = std::max(S(2) * c_i, vs_i);
  });
}

/// The same with a scratch of its own (convenient; the engine keeps one between steps).
template <class Kernel, Physics Ph, class P, class Finder>
void compute_forces(P& p, const Finder& finder, const ForceParams<typename P::Scalar>& prm,
                    std::vector<typename P::Scalar>& vsig) {
  ForceScratch<typename P::Scalar> sc;
  compute_forces<Kernel, Ph>(p, finder, prm, vsig, sc);
}

}  // namespace sph
