#pragma once
// How the tests name a scheme now that it is a run-time choice (Parameters::physics) and the
// store's optional fields a compile-time one (Scene's Fields): a Scheme is the Physics value plus
// whether conductivity and XSPH are on (they are on when their coefficients are; the tests use
// alpha_u = 1 and epsilon = 0.5, the engine's former defaults), SchemeScene the scene that stores
// exactly the fields the scheme needs (sph::fields_for), and use_scheme() puts the choice into the
// parameters of a run.
#include "sph/parameters.hpp"
#include "sph/scene.hpp"

namespace sph::test {

struct Scheme {
  Physics physics{};
  bool conductivity = false;  ///< Price (2008) conductivity with alpha_u = 1
  bool xsph = false;          ///< XSPH with epsilon = 0.5
};

template <int D, template <int, class> class K, template <class> class Eos, Scheme sc,
          template <int, class> class Finder = DefaultFinder>
using SchemeScene = Scene<D, double, K, Eos, fields_for(sc.physics, Eos<double>::needs_energy, sc.xsph), Finder>;

template <class Sc>
void use_scheme(Parameters<Sc>& prm, const Scheme& sc) {
  prm.physics = sc.physics;
  prm.force.conductivity.alpha_u = sc.conductivity ? 1 : 0;
  prm.force.xsph.epsilon = sc.xsph ? 0.5 : 0;
}

}  // namespace sph::test
