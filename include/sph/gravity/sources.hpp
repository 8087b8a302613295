#pragma once
// The particles that make the gravitational field: position, mass and kernel softening h (the
// SPH h of a gas particle; gravity/softening.hpp's Plummer-equivalent h of a collisionless one),
// with, for each, where it came from (`origin`, an index the caller chooses: e.g. the gas
// index, or the number of gas particles plus the collisionless index), so results can be
// scattered back after the gravity tree has reordered its copy along the Morton curve.
#include <cmath>
#include <string_view>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/core/types.hpp"

namespace sph {

template <class S>
struct GravitySources {
  VecArray<3, S> x;
  std::vector<S> h, m;
  std::vector<Index> origin;

  std::size_t size() const { return m.size(); }
  void resize(std::size_t n) {
    x.resize(3, static_cast<Eigen::Index>(n));
    h.resize(n);
    m.resize(n);
    origin.resize(n);
  }
  /// Reorder: element k becomes element perm[k] (as Particles::permute; used by the curve order).
  void permute(const std::vector<Index>& perm) {
    VecArray<3, S> x2(3, x.cols());
    std::vector<S> h2(h.size()), m2(m.size());
    std::vector<Index> o2(origin.size());
    for (std::size_t k = 0; k < perm.size(); ++k) {
      x2.col(static_cast<Eigen::Index>(k)) = x.col(static_cast<Eigen::Index>(perm[k]));
      h2[k] = h[perm[k]];
      m2[k] = m[perm[k]];
      o2[k] = origin[perm[k]];
    }
    x.swap(x2);
    h.swap(h2);
    m.swap(m2);
    origin.swap(o2);
  }
  /// Refuse what no softened law can take: sizes that disagree, a position that is not finite,
  /// a mass or h that is not positive and finite. The message names the source and the field.
  void validate(std::string_view where) const {
    const std::size_t n = size();
    if (h.size() != n || origin.size() != n || static_cast<std::size_t>(x.cols()) != n)
      throw InputError(message(where, ": ", x.cols(), " positions, ", h.size(), " softenings, ", n, " masses and ",
                               origin.size(), " origins (must be equal)"));
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < 3; ++d)
        if (!std::isfinite(x(d, static_cast<Eigen::Index>(i))))
          throw InputError(message(where, ": source ", i, " (origin ", origin[i], ") position component ", d, " is ",
                                   x(d, static_cast<Eigen::Index>(i))));
      if (!(m[i] > S(0)) || !std::isfinite(m[i]))
        throw InputError(message(where, ": source ", i, " (origin ", origin[i], ") mass is ", m[i],
                                 " (must be positive and finite)"));
      if (!(h[i] > S(0)) || !std::isfinite(h[i]))
        throw InputError(message(where, ": source ", i, " (origin ", origin[i], ") softening h is ", h[i],
                                 " (must be positive and finite)"));
    }
  }
};

/// Accelerations and potentials per unit mass (G included) in the caller's order (by origin).
template <class S>
struct GravityField {
  VecArray<3, S> a;
  std::vector<S> phi;  ///< sum over j != i of G m_j phi_ij (no self term)
};

}  // namespace sph
