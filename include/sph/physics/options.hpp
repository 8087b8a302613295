#pragma once
// The scheme choices a scene makes at compile time (scene.hpp passes one `Physics` value as a
// template argument), and the particle fields each choice needs.
#include "sph/core/fields.hpp"

namespace sph {

enum class DensityMethod {
  summation,   ///< rho_i = sum_j m_j W_ij(h_i), h solved with rho (density.hpp, smoothing_length.hpp)
  continuity,  ///< D rho_i/Dt = sum_j m_j v_ij . grad_i W_ij (continuity.hpp)
};

enum class EnergyForm {
  symmetric,   ///< the notes' form, 1/2 (P_i + P_j) (energy.hpp)
  asymmetric,  ///< P_i only (Springel & Hernquist 2002), entropy-conserving (energy.hpp)
};

enum class ViscositySwitch {
  none,             ///< constant alpha
  balsara,          ///< alpha times the Balsara (1995) shear limiter
  morris_monaghan,  ///< per-particle alpha evolved by Morris & Monaghan (1997)
  cullen_dehnen,    ///< per-particle alpha from D(div v)/Dt, Cullen & Dehnen (2010)
};

struct Physics {
  DensityMethod density = DensityMethod::summation;
  bool adaptive_h = true;     ///< h = eta (m/rho)^(1/D); false: h stays as given
  bool viscosity = true;      ///< Monaghan (1992) artificial viscosity (viscosity.hpp)
  ViscositySwitch viscosity_switch = ViscositySwitch::none;
  bool conductivity = false;  ///< Price (2008) artificial conductivity (conductivity.hpp)
  bool xsph = false;          ///< XSPH drift (xsph.hpp)
  EnergyForm energy = EnergyForm::symmetric;

  friend constexpr bool operator==(const Physics&, const Physics&) = default;

  constexpr bool evolves_alpha() const {
    return viscosity && (viscosity_switch == ViscositySwitch::morris_monaghan ||
                         viscosity_switch == ViscositySwitch::cullen_dehnen);
  }
  constexpr bool needs_velocity_gradients() const {
    return viscosity && viscosity_switch != ViscositySwitch::none;
  }
};

/// The particle fields a scheme needs; `energy` says whether the EOS evolves u.
constexpr Fields fields_for(const Physics& ph, bool energy) {
  Fields f;
  f.energy = energy;
  f.xsph = ph.xsph;
  f.continuity = ph.density == DensityMethod::continuity;
  f.alpha = ph.evolves_alpha();
  f.velocity_gradients = ph.needs_velocity_gradients();
  f.alpha_rate = ph.viscosity && ph.viscosity_switch == ViscositySwitch::morris_monaghan;
  return f;
}

}  // namespace sph
