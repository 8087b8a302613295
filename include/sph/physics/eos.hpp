#pragma once
// Equations of state: pressure and sound speed from density and specific internal energy.
//   Ideal gas:   p = (gamma - 1) rho u,   c^2 = gamma p / rho          (lecture notes; Monaghan 1992,
//                                                                     ARA&A 30, 543)
//   Isothermal:  p = c0^2 rho,            c = c0  (gamma = 1, no energy equation)
// An EOS type says at compile time whether the scene evolves u (`needs_energy`); its constants
// (gamma, c0) are runtime values of the EOS object.
#include <cmath>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/physics/parallel.hpp"

namespace sph {

template <class S = double>
struct IdealGas {
  static constexpr bool needs_energy = true;
  static constexpr const char* name = "ideal-gas";
  S gamma = S(5) / S(3);

  S pressure(S rho, S u) const { return (gamma - S(1)) * rho * u; }
  S sound_speed(S rho, S p) const { return std::sqrt(gamma * p / rho); }
  /// Specific internal energy of a state (rho, p): u = p / ((gamma - 1) rho).
  S energy(S rho, S p) const { return p / ((gamma - S(1)) * rho); }
  void validate() const {
    if (!(gamma > S(1)) || !std::isfinite(gamma))
      throw InputError(message("IdealGas: gamma = ", gamma, " (must be finite and > 1)"));
  }
};

template <class S = double>
struct Isothermal {
  static constexpr bool needs_energy = false;
  static constexpr const char* name = "isothermal";
  S c0 = S(1);  ///< the constant sound speed

  S pressure(S rho, S /*u*/ = S(0)) const { return c0 * c0 * rho; }
  S sound_speed(S /*rho*/, S /*p*/) const { return c0; }
  void validate() const {
    if (!(c0 > S(0)) || !std::isfinite(c0))
      throw InputError(message("Isothermal: sound speed c0 = ", c0, " (must be finite and > 0)"));
  }
};

/// p_i and c_i of every particle from rho_i (and u_i when the EOS needs it).
template <class Eos, class P>
void apply_eos(const Eos& eos, P& p) {
  using S = typename P::Scalar;
  const auto n = static_cast<long long>(p.size());
#pragma omp parallel for schedule(static) if (p.size() >= min_parallel_particles)
  for (long long ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    if constexpr (Eos::needs_energy) p.p[i] = eos.pressure(p.rho[i], p.u[i]);
    else p.p[i] = eos.pressure(p.rho[i], S(0));
    p.cs[i] = eos.sound_speed(p.rho[i], p.p[i]);
  }
}

}  // namespace sph
