#pragma once
// Self-gravity in the engine: what a scene with Fields::gravity adds to a step. It holds the
// collisionless particles (gravity/collisionless.hpp) and the gravity tree (tree_gravity.hpp),
// and the Simulation calls it at four points:
//   setup       refuse a periodic box ("periodic gravity is not supported (yet)"), a scene
//               that is not 3-D, bad collisionless particles;
//   kick, drift the collisionless particles move with the gas (leapfrog KDK);
//   forces      after the hydrodynamic force pass: the tree over gas and collisionless
//               particles; a_i += a_grav,i for the gas (added, not assigned), a = a_grav for
//               the collisionless particles; phi_i stored; and, with adaptive h, the gas's
//               softening-gradient term;
//   time step   dt <= eta sqrt(epsilon_i / |a_i|) over all particles, epsilon_i the
//               Plummer-equivalent softening (a gas particle's h / (-phi~(0))).
//
// Energy (Price & Monaghan 2007, MNRAS 374, 1347, section 3): the potential energy is
//   W = (G/2) sum_a sum_b m_a m_b phi_ab,  phi_ab = (phi(r_ab, h_a) + phi(r_ab, h_b))/2,
// the self term b = a included for the gas (its h varies, so phi(0, h_a) does), left out for
// the collisionless particles (a constant with a fixed epsilon). With h_a = h(rho_a) the
// Lagrangian gives the gas, besides the softened attraction, the softening-gradient term
//   a_a += -(G/2) sum_b m_b [ (zeta_a/Omega_a) dW_ab(h_a)/dr + (zeta_b/Omega_b) dW_ab(h_b)/dr ] r_ab/|r_ab|,
//   zeta_a = (dh_a/drho_a) sum_b m_b d phi(r_ab, h_a)/dh_a,   dh/drho = -h/(3 rho),
// over the gas neighbours b (the self term included in zeta), Omega the grad-h factor of the
// density pass. Collisionless particles do not enter the density, so their terms are zero; the
// small h_a-dependence of the mixed gas-collisionless pairs within the gas support is left out
// of zeta (exact conservation is for gas-only or well separated components).
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"
#include "sph/core/page_allocator.hpp"
#include "sph/core/particle_set.hpp"
#include "sph/core/reduction.hpp"
#include "sph/gravity/collisionless.hpp"
#include "sph/gravity/opening.hpp"
#include "sph/gravity/softening.hpp"
#include "sph/gravity/tree_gravity.hpp"
#include "sph/integrate/timestep.hpp"
#include "sph/tree/neighbour_query.hpp"

namespace sph {

template <class Scene>
class GravityModule {
 public:
  using S = typename Scene::Scalar;
  using P = typename Scene::Particles;
  using Kernel = typename Scene::Kernel;
  using Law = SoftenedGravity<Kernel>;
  static_assert(Scene::dim == 3, "self-gravity (Fields::gravity) needs a 3-D scene");

  Collisionless<S> stars;

  /// Refuse what the module cannot run (see the header); `gas` is the initial gas store.
  void check_setup(const Box<3, S>& box, const P& gas, const GravityParams<S>& prm) const {
    prm.validate();
    for (int d = 0; d < 3; ++d)
      if (box.periodic[d])
        throw InputError(message("Simulation: the box is periodic along axis ", d,
                                 ", and periodic gravity is not supported (yet): self-gravity needs an open box"));
    stars.validate("Simulation", prm.epsilon);
    if (gas.empty() && stars.empty()) throw InputError("Simulation: no gas and no collisionless particles");
  }

  /// v += dt a for the collisionless particles.
  void kick(S dt) { stars.v += dt * stars.a; }
  /// x += dt v for the collisionless particles; a non-finite position or velocity is an
  /// instability naming the particle.
  void drift(S dt, std::int64_t step, double time) {
    stars.x += dt * stars.v;
    for (std::size_t i = 0; i < stars.size(); ++i)
      for (int d = 0; d < 3; ++d)
        if (!std::isfinite(stars.x(d, Eigen::Index(i))) || !std::isfinite(stars.v(d, Eigen::Index(i))))
          throw InstabilityError(message("step ", step, " (t = ", time, "): collisionless particle ", i, " (id ",
                                         stars.id[i], ") x[", d, "] = ", stars.x(d, Eigen::Index(i)), ", v[", d,
                                         "] = ", stars.v(d, Eigen::Index(i)), " is not finite"));
  }

  /// Record |a| of every particle as it stands (the previous evaluation's), for the relative
  /// opening criterion; call before the hydrodynamic pass overwrites the gas's a.
  void remember_accelerations(const P& gas, const GravityParams<S>& prm) {
    a_old_.clear();
    if (prm.criterion != OpeningCriterion::relative) return;
    const std::size_t ng = gas.size(), ns = stars.size();
    a_old_.resize(ng + ns);
    for (std::size_t i = 0; i < ng; ++i) a_old_[i] = gas.a.col(Eigen::Index(i)).norm();
    for (std::size_t i = 0; i < ns; ++i) a_old_[ng + i] = stars.a.col(Eigen::Index(i)).norm();
  }

  /// The forces of the header, after the hydrodynamic pass has set the gas's a.
  template <class Finder>
  void add_forces(P& gas, const Finder& finder, const GravityParams<S>& prm, bool adaptive_h) {
    const std::size_t ng = gas.size(), ns = stars.size();
    GravitySources<S> src;
    src.resize(ng + ns);
    for (std::size_t i = 0; i < ng; ++i) {
      src.x.col(Eigen::Index(i)) = gas.x.col(Eigen::Index(i));
      src.h[i] = gas.h[i];
      src.m[i] = gas.m[i];
      src.origin[i] = i;
    }
    for (std::size_t i = 0; i < ns; ++i) {
      src.x.col(Eigen::Index(ng + i)) = stars.x.col(Eigen::Index(i));
      src.h[ng + i] = Law::plummer_equivalent_h(stars.softening(i, prm.epsilon));
      src.m[ng + i] = stars.m[i];
      src.origin[ng + i] = ng + i;
    }
    tree_.set_parameters(prm);
    tree_.build(std::move(src));
    const GravityField<S> g = tree_.compute(a_old_);
    for (std::size_t i = 0; i < ng; ++i) {
      gas.a.col(Eigen::Index(i)) += g.a.col(Eigen::Index(i));
      gas.phi[i] = g.phi[i] + prm.G * gas.m[i] * Law::self_phi(gas.h[i]);
    }
    for (std::size_t i = 0; i < ns; ++i) {
      stars.a.col(Eigen::Index(i)) = g.a.col(Eigen::Index(ng + i));
      stars.phi[i] = g.phi[ng + i];
    }
    if (adaptive_h && ng > 0) add_softening_gradient(gas, finder, prm.G);
  }

  /// The gravitational step of the header, the minimum over all particles (ties to the lowest
  /// index, gas first) and then over the processes. A step below dt_min is an instability
  /// naming the particle.
  Timestep<S> timestep(const P& gas, const GravityParams<S>& prm, S dt_min, const Reduction& reduction,
                       std::int64_t step, double time) const {
    Timestep<S> t;
    const S e0 = S(1) / Law::plummer_equivalent_h(S(1));  // epsilon = h / (-phi~(0))
    const auto consider = [&](S eps, S a, std::size_t i) {
      if (!(a > S(0))) return;
      const S dt = prm.eta * std::sqrt(eps / a);
      if (dt < t.dt) t = {dt, i, TimestepCriterion::gravity};
    };
    for (std::size_t i = 0; i < gas.size(); ++i) consider(gas.h[i] * e0, gas.a.col(Eigen::Index(i)).norm(), i);
    for (std::size_t i = 0; i < stars.size(); ++i)
      consider(stars.softening(i, prm.epsilon), stars.a.col(Eigen::Index(i)).norm(), gas.size() + i);
    if (t.dt < dt_min || !(t.dt > S(0))) {
      const bool star = t.particle >= gas.size();
      const std::size_t k = star ? t.particle - gas.size() : t.particle;
      throw InstabilityError(
          message("step ", step, " (t = ", time, "): time step dt = ", t.dt, " is below the floor dt_min = ", dt_min,
                  " (set by the gravitational condition of ", star ? "collisionless particle " : "gas particle ", k,
                  ", id ", star ? stars.id[k] : gas.id[k]));
    }
    const S global = S(reduction.min(double(t.dt)));
    if (global < t.dt) t = {global, t.particle, TimestepCriterion::elsewhere};
    return t;
  }

  const TreeGravity<Kernel>& tree() const { return tree_; }

 private:
  // zeta_a and the softening-gradient term of the header, through the finder's neighbour spans.
  template <class Finder>
  void add_softening_gradient(P& gas, const Finder& finder, S G) {
    const std::size_t n = gas.size();
    zeta_.assign(n, S(0));
    const S* m = gas.m.data();
    const S* h = gas.h.data();
    const auto make = [] { return 0; };
    finder.for_spans(ParticleSet{}, Kernel::support, Query::gather, make, [&](int&, const NeighbourSpan<3, S>& s) {
      const std::size_t i = s.i;
      S sum = 0;
      for (std::size_t k = 0; k < s.count; ++k) sum += m[s.j[k]] * Law::dphi_dh(std::sqrt(s.r2[k]), h[i]);
      zeta_[i] = -h[i] / (S(3) * gas.rho[i]) * sum / gas.omega[i];  // zeta_i / Omega_i
    });
    const S* zo = zeta_.data();
    finder.for_spans(ParticleSet{}, Kernel::support, Query::symmetric, make, [&](int&, const NeighbourSpan<3, S>& s) {
      const std::size_t i = s.i;
      S a[3] = {0, 0, 0};
      for (std::size_t k = 0; k < s.count; ++k) {
        if (!(s.r2[k] > S(0))) continue;
        const std::size_t j = s.j[k];
        const S r = std::sqrt(s.r2[k]);
        const S c = -S(0.5) * G * m[j] * (zo[i] * Kernel::dWdr(r, h[i]) + zo[j] * Kernel::dWdr(r, h[j])) / r;
        for (int d = 0; d < 3; ++d) a[d] += c * s.rij[d][k];
      }
      for (int d = 0; d < 3; ++d) gas.a(d, Eigen::Index(i)) += a[d];
    });
  }

  TreeGravity<Kernel> tree_;
  std::vector<S> a_old_, zeta_;
};

}  // namespace sph
