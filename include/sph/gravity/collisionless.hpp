#pragma once
// Collisionless particles (stars, dark matter): mass, position, velocity, a fixed
// Plummer-equivalent softening epsilon (gravity/softening.hpp), and what gravity gives them
// (acceleration, potential per unit mass). No hydrodynamic fields. SWIFT and GADGET files call
// them PartType1. They move by the engine's leapfrog with the gas (gravity/module.hpp).
#include <cmath>
#include <string_view>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/core/reduction.hpp"
#include "sph/core/types.hpp"
#include "sph/integrate/diagnostics.hpp"

namespace sph {

template <class S = double>
struct Collisionless {
  VecArray<3, S> x, v, a;
  std::vector<S> m;
  std::vector<S> eps;  ///< Plummer-equivalent softening (<= 0: GravityParams::epsilon)
  std::vector<S> phi;  ///< potential per unit mass, G sum_{j != i} m_j phi_ij
  std::vector<long long> id;

  std::size_t size() const { return m.size(); }
  bool empty() const { return m.empty(); }
  /// n particles, zero everywhere, id = index.
  void resize(std::size_t n) {
    const auto c = static_cast<Eigen::Index>(n);
    x.setZero(3, c);
    v.setZero(3, c);
    a.setZero(3, c);
    m.assign(n, S(0));
    eps.assign(n, S(0));
    phi.assign(n, S(0));
    id.resize(n);
    for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<long long>(i);
  }
  /// Refuse what cannot be integrated: sizes that disagree, a position or velocity that is not
  /// finite, a mass that is not positive and finite, a softening that is not finite; and a
  /// particle with no softening at all (eps <= 0 and default_eps <= 0).
  void validate(std::string_view where, S default_eps) const {
    const std::size_t n = size();
    const auto cols = static_cast<Eigen::Index>(n);
    if (x.cols() != cols || v.cols() != cols || a.cols() != cols || eps.size() != n || phi.size() != n ||
        id.size() != n)
      throw InputError(message(where, ": collisionless fields of different sizes (", n, " masses, ", x.cols(),
                               " positions, ", v.cols(), " velocities, ", eps.size(), " softenings)"));
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      for (int d = 0; d < 3; ++d)
        if (!std::isfinite(x(d, c)) || !std::isfinite(v(d, c)))
          throw InputError(message(where, ": collisionless particle ", i, " (id ", id[i], ") x[", d, "] = ", x(d, c),
                                   ", v[", d, "] = ", v(d, c), " (must be finite)"));
      if (!(m[i] > S(0)) || !std::isfinite(m[i]))
        throw InputError(message(where, ": collisionless particle ", i, " (id ", id[i], ") mass is ", m[i],
                                 " (must be positive and finite)"));
      if (!std::isfinite(eps[i]) || (!(eps[i] > S(0)) && !(default_eps > S(0))))
        throw InputError(message(where, ": collisionless particle ", i, " (id ", id[i], ") softening eps = ", eps[i],
                                 " and GravityParams::epsilon = ", default_eps,
                                 " (one of them must be positive and finite)"));
    }
  }
  S softening(std::size_t i, S default_eps) const { return eps[i] > S(0) ? eps[i] : default_eps; }
};

/// Add the collisionless particles' totals to c (conserved() of integrate/diagnostics.hpp for
/// the gas): mass, momentum, angular momentum, kinetic energy sum m v^2/2 and potential energy
/// sum m phi/2, serially in long double, then summed over the processes.
template <class S>
void add_conserved(Conserved<3, S>& c, const Collisionless<S>& s, const Reduction& reduction = single_process()) {
  using LD = long double;
  LD mass = 0, ek = 0, ep = 0, ps = 0, ls = 0, mom[3] = {0, 0, 0}, L[3] = {0, 0, 0};
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const LD m = s.m[i];
    LD x[3], v[3], v2 = 0, x2 = 0;
    for (int d = 0; d < 3; ++d) {
      x[d] = s.x(d, k);
      v[d] = s.v(d, k);
      mom[d] += m * v[d];
      v2 += v[d] * v[d];
      x2 += x[d] * x[d];
    }
    L[0] += m * (x[1] * v[2] - x[2] * v[1]);
    L[1] += m * (x[2] * v[0] - x[0] * v[2]);
    L[2] += m * (x[0] * v[1] - x[1] * v[0]);
    mass += m;
    ek += LD(0.5) * m * v2;
    ep += LD(0.5) * m * LD(s.phi[i]);
    ps += m * std::sqrt(v2);
    ls += m * std::sqrt(x2 * v2);
  }
  std::array<double, 11> t = {double(mass), double(mom[0]), double(mom[1]), double(mom[2]), double(L[0]), double(L[1]),
                              double(L[2]), double(ek),     double(ep),     double(ps),     double(ls)};
  reduction.sum(t);
  c.mass += t[0];
  for (int d = 0; d < 3; ++d) {
    c.momentum[d] += t[1 + d];
    c.angular_momentum[d] += t[4 + d];
  }
  c.kinetic += t[7];
  c.potential += t[8];
  c.momentum_scale += t[9];
  c.angular_scale += t[10];
}

}  // namespace sph
