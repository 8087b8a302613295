#pragma once
// Which optional per-particle fields a scene stores. A scene passes one `Fields` value as a
// template argument to `Particles`; a field that is switched off occupies no memory and any
// use of it fails to compile, so a scene pays only for what it models.
#include <type_traits>

namespace sph {

struct Fields {
  bool energy = true;               ///< internal energy u and du/dt (off: isothermal)
  bool xsph = false;                ///< XSPH-smoothed drift velocity
  bool continuity = false;          ///< d rho/dt for density by the continuity equation
  bool alpha = false;               ///< per-particle viscosity alpha (viscosity switch)
  bool velocity_gradients = false;  ///< div v and |curl v| (Balsara / Cullen-Dehnen switches)
  bool alpha_rate = false;          ///< d alpha/dt (Morris-Monaghan; Cullen-Dehnen sets alpha directly)
  bool gravity = false;             ///< self-gravity (gravity/module.hpp): potential phi; collisionless particles

  friend constexpr bool operator==(const Fields&, const Fields&) = default;
};

/// Placeholder for a field the scene does not store. Empty: costs no memory with
/// [[no_unique_address]], and has no operator[], so using it by mistake is a compile error.
struct Absent {};

template <bool Present, class T>
using Optional = std::conditional_t<Present, T, Absent>;

}  // namespace sph
