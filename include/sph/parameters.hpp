#pragma once
// Every run-time constant of a run: sph::Parameters<Scene>, and the name of the viscosity model
// they select (written into snapshots).
#include <cstdio>
#include <string>

#include "sph/core/errors.hpp"
#include "sph/integrate/timestep.hpp"
#include "sph/physics/forces.hpp"
#include "sph/physics/smoothing_length.hpp"
#include "sph/physics/switches.hpp"

namespace sph {

/// Every runtime constant of a run.
template <class Scene>
struct Parameters {
  using S = typename Scene::Scalar;
  typename Scene::Eos eos{};
  SmoothingLengthParams<S> h{};
  ForceParams<S> force{};  ///< viscosity, conductivity, XSPH
  SwitchParams<S> switches{};
  TimestepParams<S> time{};
  /// Keep a copy of the state before each step; on an instability the engine returns to it
  /// (particles() and state() are then the last good step) before rethrowing. Off by default:
  /// the copy is a second particle store (as much memory again), and what a failed run must
  /// leave intact is its last snapshot on disk, which the writer never touches after the fact.
  bool keep_last_good = false;

  void validate() const {
    eos.validate();
    h.validate();
    force.viscosity.validate();
    force.conductivity.validate();
    force.xsph.validate();
    switches.validate(force.viscosity.alpha);
    time.validate();
  }
};

/// The viscosity model a run uses, by its name and settings, e.g.
/// "Monaghan92 alpha=1 beta=2, Cullen-Dehnen 2010 switch"; "none" without viscosity.
namespace detail {
inline std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
}  // namespace detail

template <class Scene>
std::string describe_viscosity(const Parameters<Scene>& prm) {
  constexpr Physics ph = Scene::physics;
  if (!ph.viscosity) return "none";
  const auto n = [](auto x) { return detail::short_number(double(x)); };
  const auto& v = prm.force.viscosity;
  switch (ph.viscosity_switch) {
    case ViscositySwitch::none: return message("Monaghan92 alpha=", n(v.alpha), " beta=", n(v.beta));
    case ViscositySwitch::balsara:
      return message("Monaghan92 alpha=", n(v.alpha), " beta=", n(v.beta), ", Balsara 1995 switch");
    case ViscositySwitch::morris_monaghan:
      return message("Monaghan92 alpha_max=", n(v.alpha), " beta=", n(v.beta), ", Morris-Monaghan 1997 switch alpha_min=",
                     n(prm.switches.alpha_min), " sigma=", n(prm.switches.sigma));
    case ViscositySwitch::cullen_dehnen:
      return message("Monaghan92 alpha_max=", n(v.alpha), " beta=", n(v.beta), ", Cullen-Dehnen 2010 switch sigma=",
                     n(prm.switches.sigma));
  }
  return "unknown";
}

}  // namespace sph
