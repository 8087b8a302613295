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

/// Per-particle factors of the force loop, computed once per evaluation instead of per pair.
template <class S>
struct ForceScratch {
  std::vector<S> hinv;    ///< 1/h_i
  std::vector<S> dwnorm;  ///< sigma / h_i^(D+1): dW/dr(r, h_i) = dwnorm_i f'(r/h_i)
  std::vector<S> P;       ///< p_i/(Omega_i rho_i^2)
  std::vector<S> bal;     ///< Balsara f_i (when used)
};

template <class Kernel, Physics Ph, class P, class Finder>
void compute_forces(P& p, const Finder& finder, const ForceParams<typename P::Scalar>& prm,
                    std::vector<typename P::Scalar>& vsig, ForceScratch<typename P::Scalar>& sc) {
  using S = typename P::Scalar;
  constexpr int D = P::dim;
  using VecD = Vec<D, S>;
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
  sc.dwnorm.resize(n);
  sc.P.resize(n);
  if constexpr (balsara) sc.bal.resize(n);
#pragma omp parallel for schedule(static) if (n >= min_parallel_particles)
  for (long long ii = 0; ii < nn; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const S hinv = S(1) / p.h[i];
    sc.hinv[i] = hinv;
    sc.dwnorm[i] = Kernel::sigma * ipow_dim<D>(hinv) * hinv;
    sc.P[i] = pressure_over_rho2(p.p[i], p.rho[i], p.omega[i]);
    if constexpr (balsara) sc.bal[i] = balsara_factor(p.divv[i], p.curlv[i], p.cs[i], p.h[i]);
    p.a.col(static_cast<Eigen::Index>(i)).setZero();
    if constexpr (energy) p.du[i] = S(0);
    if constexpr (Ph.xsph) p.vxsph.col(static_cast<Eigen::Index>(i)).setZero();
    vsig[i] = S(2) * p.cs[i];
  }
  const S alpha0 = prm.viscosity.alpha, beta = prm.viscosity.beta, eta2 = prm.viscosity.eta2;
  const S alpha_u = prm.conductivity.alpha_u, eps = prm.xsph.epsilon;
  const S* hinv = sc.hinv.data();
  const S* dwn = sc.dwnorm.data();
  const S* Pp = sc.P.data();

  // Sums of particle i, kept per thread while the walk visits i's neighbours and stored when it
  // is done with i (the same additions in the same order as updating the arrays per pair).
  struct Sums {
    VecD a = VecD::Zero(), vx = VecD::Zero();
    S du = 0, vsig = 0;
  };
  auto make = [] { return Sums{}; };
  auto done = [&](Sums& s, Index i) {
    const auto ci = static_cast<Eigen::Index>(i);
    p.a.col(ci) = s.a;
    if constexpr (energy) p.du[i] = s.du;
    if constexpr (Ph.xsph) p.vxsph.col(ci) = s.vx;
    vsig[i] = std::max(vsig[i], s.vsig);
    s = Sums{};
  };
  finder.for_all_particles(Kernel::support, Query::symmetric, make, [&](Sums& s, Index i, Index j, const VecD& rij,
                                                                          S r2) {
    if (!(r2 > S(0))) return;  // i itself (and exactly coincident particles): no force
    const auto ci = static_cast<Eigen::Index>(i), cj = static_cast<Eigen::Index>(j);
    const S r = std::sqrt(r2);
    const S rinv = S(1) / r;
    const VecD rhat = rij * rinv;
    const S dWi = dwn[i] * shape::df(r * hinv[i]), dWj = dwn[j] * shape::df(r * hinv[j]);
    const VecD vij = p.v.col(ci) - p.v.col(cj);
    const S w = vij.dot(rhat);
    const S mj = p.m[j], Pi = Pp[i], Pj = Pp[j];
    S coeff = pressure_force(mj, Pi, Pj, dWi, dWj);
    S du = 0;
    if constexpr (energy) {
      if constexpr (Ph.energy == EnergyForm::symmetric) du += pressure_heating_symmetric(mj, Pi, Pj, dWi, dWj, w);
      else du += pressure_heating_asymmetric(mj, Pi, dWi, w);
    }
    const S rhobar = S(0.5) * (p.rho[i] + p.rho[j]);
    const S dWbar = S(0.5) * (dWi + dWj);
    const S ci_ = p.cs[i], cj_ = p.cs[j];
    if constexpr (Ph.viscosity) {
      S alpha = alpha0, b = beta;
      if constexpr (per_particle_alpha) alpha = S(0.5) * (p.alpha[i] + p.alpha[j]);
      if constexpr (balsara) {
        const S f = S(0.5) * (sc.bal[i] + sc.bal[j]);
        alpha *= f;
        b *= f;
      }
      const S Pi_ij = monaghan_viscosity(w * r, r2, S(0.5) * (p.h[i] + p.h[j]), S(0.5) * (ci_ + cj_), rhobar,
                                         alpha, b, eta2);
      coeff -= mj * Pi_ij * dWbar;
      if constexpr (energy) du += S(0.5) * mj * Pi_ij * dWbar * w;
    }
    if constexpr (Ph.conductivity)
      du += price_conductivity(mj, alpha_u, p.u[i], p.u[j], p.p[i], p.p[j], rhobar, dWbar);
    if constexpr (Ph.xsph) {
      const S Wbar = S(0.5) * Kernel::sigma *
                     (ipow_dim<D>(hinv[i]) * shape::f(r * hinv[i]) + ipow_dim<D>(hinv[j]) * shape::f(r * hinv[j]));
      s.vx += xsph_term<D>(mj, vij, rhobar, Wbar, eps);
    }
    s.vsig = std::max(s.vsig, signal_velocity(ci_, cj_, w, beta));
    s.a += coeff * rhat;
    if constexpr (energy) s.du += du;
  }, done);
}

/// The same with a scratch of its own (convenient; the engine keeps one between steps).
template <class Kernel, Physics Ph, class P, class Finder>
void compute_forces(P& p, const Finder& finder, const ForceParams<typename P::Scalar>& prm,
                    std::vector<typename P::Scalar>& vsig) {
  ForceScratch<typename P::Scalar> sc;
  compute_forces<Kernel, Ph>(p, finder, prm, vsig, sc);
}

}  // namespace sph
