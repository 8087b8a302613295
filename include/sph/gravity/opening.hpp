#pragma once
// When a tree node may stand for its particles: the multipole acceptance criterion of the
// gravity walk (gravity/tree_gravity.hpp), and the run-time constants of self-gravity.
//
// A node k of mass M_k, centre of mass c_k and largest box side l_k is accepted for a whole
// query group (a box B of particles) when every particle of B is far enough from it:
//   geometric (Barnes & Hut 1986, Nature 324, 446, with the distance taken box to box):
//       l_k < theta g,   g = the gap between B and the node's box,
//   relative (Springel 2005, MNRAS 364, 1105, eq. 18):  G M_k l_k^2 / d^4 <= alpha |a_old|,
// with d the distance from c_k to the nearest point of B and |a_old| the smallest acceleration
// of the group's particles at the previous evaluation (the relative criterion falls back to the
// geometric one while that is unknown, i.e. zero). Both distances are lower bounds for every
// member of B, so the test holds for each. The gap g is the smallest separation of any pair the
// node stands for; it is stricter than Barnes & Hut's distance to c_k: that one lets the
// relative error of the small forces near the centre of a uniform sphere exceed 2e-3 in its
// 99th percentile at theta = 0.5 (tests/test_gravity_tree.cpp).
// Both also require the node's box to be farther than the softening support from B,
//   gap(B, box_k) > H_max = support * max(h_max,k, h_max,B),
// so that every pair the node stands for interacts through the Newtonian law the multipole
// expansion assumes.
#include <cmath>
#include <cstddef>

#include "sph/core/errors.hpp"

namespace sph {

enum class OpeningCriterion { geometric, relative };

inline const char* name_of(OpeningCriterion c) { return c == OpeningCriterion::geometric ? "geometric" : "relative"; }

template <class S = double>
struct GravityParams {
  S G = S(1);  ///< gravitational constant
  OpeningCriterion criterion = OpeningCriterion::geometric;
  S theta = S(0.5);        ///< geometric opening angle
  S alpha = S(0.0025);     ///< relative criterion's tolerance
  bool quadrupole = true;  ///< false: monopoles only
  /// Local expansion (gravity/local_expansion.hpp): an accepted node (or far particle) at
  /// distance |R| from a box's centre goes into the box's expansion when every particle of the
  /// box lies within local_ratio |R| of the centre; 0: every node is evaluated at every target.
  S local_ratio = S(0.2);
  /// Largest outer node of the walk: each node of at most this many particles (holding whole
  /// query groups) is one task, walked from the root and then box by box down to its groups
  /// (gravity/tree_gravity.hpp).
  std::size_t local_group_size = 1024;
  /// Sum the cells and far particles of the walk in single precision (gravity/interaction_lists.hpp):
  /// the force errors stay as they are, each potential is rounded to about 1e-7.
  bool single_precision_far_field = false;
  std::size_t bucket_size = 16;  ///< largest leaf of the gravity tree
  std::size_t group_size = 128;  ///< largest query group of the walk
  /// Time step: dt <= eta sqrt(epsilon_i / |a_i|), epsilon_i the particle's softening (the
  /// Plummer-equivalent epsilon of a collisionless particle, h of a gas particle).
  S eta = S(0.2);
  /// Plummer-equivalent softening of the collisionless particles (gravity/collisionless.hpp)
  /// when they do not carry their own (their eps <= 0).
  S epsilon = S(0);

  void validate() const {
    if (!(G > S(0)) || !std::isfinite(G)) throw InputError(message("GravityParams: G = ", G, " (must be positive)"));
    if (!(theta > S(0) && theta <= S(1)))
      throw InputError(message("GravityParams: theta = ", theta, " (must lie in (0, 1])"));
    if (!(alpha > S(0)) || !std::isfinite(alpha))
      throw InputError(message("GravityParams: alpha = ", alpha, " (must be positive and finite)"));
    if (bucket_size == 0 || group_size == 0 || bucket_size > (1u << 20) || group_size > (1u << 20))
      throw InputError(message("GravityParams: bucket_size = ", bucket_size, ", group_size = ", group_size,
                               " (must lie in [1, 2^20])"));
    if (local_group_size == 0 || local_group_size > (1u << 30))
      throw InputError(message("GravityParams: local_group_size = ", local_group_size, " (must lie in [1, 2^30])"));
    if (!(local_ratio >= S(0) && local_ratio < S(1)))
      throw InputError(message("GravityParams: local_ratio = ", local_ratio, " (must lie in [0, 1))"));
    if (!(eta > S(0) && eta <= S(1))) throw InputError(message("GravityParams: eta = ", eta, " (must lie in (0, 1])"));
    if (!(epsilon >= S(0)) || !std::isfinite(epsilon))
      throw InputError(message("GravityParams: epsilon = ", epsilon, " (must be finite and >= 0)"));
  }
};

/// The acceptance test of the header comment. gap2: squared gap between the group box and the
/// node box; soft2: H_max^2; d2: squared distance from c_k to the group box; size: l_k;
/// a_old: the group's smallest previous |a| (0: unknown).
template <class S>
inline bool accept_node(const GravityParams<S>& prm, S gap2, S soft2, S d2, S size, S mass, S a_old) {
  if (!(gap2 > soft2)) return false;
  if (prm.criterion == OpeningCriterion::relative && a_old > S(0))
    return prm.G * mass * size * size <= prm.alpha * a_old * d2 * d2;
  return size * size < prm.theta * prm.theta * gap2;
}

}  // namespace sph
