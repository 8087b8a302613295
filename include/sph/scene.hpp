#pragma once
// A scene names, at compile time, what shapes the data layout and the inner loops' types:
// dimension D, scalar S, kernel, equation of state, the optional field groups its store holds
// (core/fields.hpp), the neighbour finder, and any pair or per-particle terms of its own
// (physics/pair_pass.hpp). The store holds only those fields: an isothermal scene has no u, a
// scene without XSPH no vxsph.
//
//   using Sod = sph::Scene<1, double, sph::CubicSpline, sph::IdealGas, sph::switch_fields>;
//   Sod::Particles p;                 // sph::Particles<1, double, Sod::fields>
//   sph::Simulation<Sod> sim(p, params, box);
//
// Everything else is a run-time choice in sph::Parameters<Scene> (parameters.hpp): the viscosity
// and its switch, the density method, the energy form, conductivity and XSPH coefficients,
// Courant factors, and the box (its extent and which axes are periodic).
#include <tuple>

#include "sph/core/particles.hpp"
#include "sph/physics/options.hpp"
#include "sph/tree/octree.hpp"

namespace sph {

/// The neighbour finder scenes use unless they name one (BruteForce, tree/brute_force.hpp, is the
/// oracle the tests compare it with).
template <int D, class S>
using DefaultFinder = Octree<D, S>;

/// A scene's own terms (physics/pair_pass.hpp), e.g. Terms<ConstantAcceleration<2>>; their
/// values are Parameters::terms.
template <class... T>
struct Terms {
  using tuple = std::tuple<T...>;
};

template <int D, class S, template <int, class> class KernelT, template <class> class EosT, Fields F = Fields{},
          template <int, class> class FinderT = DefaultFinder, class ExtraTerms = Terms<>>
  requires ValidDim<D>
struct Scene {
  static constexpr int dim = D;
  using Scalar = S;
  using Kernel = KernelT<D, S>;
  using Eos = EosT<S>;
  /// The fields stored: F, with u and du exactly when the EOS evolves an energy.
  static constexpr Fields fields = [] {
    Fields f = F;
    f.energy = EosT<S>::needs_energy;
    return f;
  }();
  using Particles = sph::Particles<D, S, fields>;
  using Finder = FinderT<D, S>;
  using ExtraTermsTuple = typename ExtraTerms::tuple;
};

}  // namespace sph
