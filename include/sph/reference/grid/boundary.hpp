#pragma once
// Boundary conditions of the 1-D grid schemes, applied through ghost cells (Toro 2009,
// section 14.2; LeVeque 2002, "Finite Volume Methods for Hyperbolic Problems", chapter 7):
//   transmissive: the ghost cells copy the edge cell (zero gradient), waves leave the domain;
//   reflective:   ghost cell k mirrors interior cell k across the wall with the velocity
//                 negated, a solid wall;
//   periodic:     the ghost cells hold the cells from the other end (both sides must say so).
// An extended array holds `ghosts` cells, then the N interior cells, then `ghosts` cells.
#include <string>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/reference/grid/state.hpp"

namespace sph::grid {

enum class Boundary { transmissive, reflective, periodic };

inline const char* to_string(Boundary b) {
  switch (b) {
    case Boundary::reflective: return "reflective";
    case Boundary::periodic: return "periodic";
    default: return "transmissive";
  }
}

inline Boundary boundary_from_string(const std::string& s) {
  if (s == "transmissive") return Boundary::transmissive;
  if (s == "reflective") return Boundary::reflective;
  if (s == "periodic") return Boundary::periodic;
  throw InputError("boundary '" + s + "' is not one of transmissive, reflective, periodic");
}

struct Boundaries {
  Boundary left = Boundary::transmissive, right = Boundary::transmissive;

  void validate(Index cells, Index ghosts) const {
    if ((left == Boundary::periodic) != (right == Boundary::periodic))
      throw InputError(message("boundaries: periodic must be set on both sides, got left ", to_string(left), ", right ",
                               to_string(right)));
    if (cells < ghosts)
      throw InputError(message("boundaries: ", cells, " cells, need at least ", ghosts, " for this scheme's ", ghosts,
                               " ghost cells"));
  }
};

/// Fill the ghost cells of an extended array of any cell type T. `mirror(t)` returns the
/// reflection of a cell (velocity negated).
template <class T, class Mirror>
void fill_ghosts(std::vector<T>& ext, Index ghosts, const Boundaries& bc, Mirror&& mirror) {
  const Index n = ext.size() - 2 * ghosts;
  for (Index k = 0; k < ghosts; ++k) {
    T& left = ext[ghosts - 1 - k];  // k-th ghost away from the left edge
    T& right = ext[ghosts + n + k];
    switch (bc.left) {
      case Boundary::transmissive: left = ext[ghosts]; break;
      case Boundary::reflective: left = mirror(ext[ghosts + k]); break;
      case Boundary::periodic: left = ext[ghosts + n - 1 - k]; break;
    }
    switch (bc.right) {
      case Boundary::transmissive: right = ext[ghosts + n - 1]; break;
      case Boundary::reflective: right = mirror(ext[ghosts + n - 1 - k]); break;
      case Boundary::periodic: right = ext[ghosts + k]; break;
    }
  }
}

inline void fill_ghosts(std::vector<Conserved>& ext, Index ghosts, const Boundaries& bc) {
  fill_ghosts(ext, ghosts, bc, [](Conserved c) {
    c.mom = -c.mom;
    return c;
  });
}

}  // namespace sph::grid
