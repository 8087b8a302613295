#pragma once
// A relaxed "glass": N equal-mass particles in a periodic box, settled from a random distribution
// under the SPH pressure forces with damping, so that the density is uniform to a fraction of a
// per cent while the arrangement has no preferred direction (unlike a lattice, which has
// preferred axes; White 1994, "Formation and evolution of galaxies", Les Houches lectures, for
// the idea of a glass settled under repulsive forces with damping). Here the repulsion is the
// SPH pressure force itself.
//
// The relaxation: an isothermal gas (p = c0^2 rho, c0 = 1, target rho0 = 1, m = V/N) without
// artificial viscosity, advanced by the engine (simulation.hpp) with the CFL step, and after
// every step the velocities damped as
//   v <- v exp(-dt / tau),   tau = damping * dx / c0,   dx = (V/N)^(1/D),
// i.e. D v/Dt = a - v/tau: an over-dense spot pushes its particles out, and the damping takes
// the kinetic energy away so the motion settles. With p = c0^2 rho the force on a particle
// vanishes only where the SPH density is uniform and the particle arrangement regular (the
// zeroth-order "E0" error of the momentum equation, Read, Hayfield & Agertz 2010, MNRAS 405, 1513,
// is what the particles relax away).
// It stops when the relative density scatter
//   sigma_rho = sqrt( (1/N) sum_i (rho_i / <rho> - 1)^2 )
// drops below `tolerance`, or when it has settled (fallen by less than 1 % over the last
// `window` steps: a glass keeps a floor of sigma_rho, about 3e-3 for the cubic spline at eta = 1.2
// in 2-D, set by the kernel estimate on an irregular arrangement), or after max_steps; the report
// says which. From a random start (sigma_rho ~ 0.8 with adaptive h) a damping of 3 dx/c0 settles
// in about 300 steps in 2-D; much lighter or heavier damping takes longer (measured: 1.5 and 5
// are still falling after 500 steps).
//
// The result depends only on (box, N, params): random positions from a fixed 64-bit generator
// (std::mt19937_64, whose sequence the standard fixes) turned into doubles by hand (the standard
// distributions are implementation-defined), and the engine's sums do not depend on the thread
// count. Positions are returned in particle-id order.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"
#include "sph/core/types.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/physics/eos.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "sph/tree/octree.hpp"

namespace sph::ics {

struct GlassParams {
  double eta = 1.2;         ///< h = eta (m/rho)^(1/D) while relaxing (cubic spline kernel)
  double damping = 3.0;     ///< tau in units of dx / c0 (the sound crossing time of one spacing)
  double tolerance = 1e-3;  ///< stop when sigma_rho < tolerance
  int window = 50;          ///< or when sigma_rho fell by less than 1 % over this many steps
  int max_steps = 3000;     ///< or after this many steps at the latest
  std::uint64_t seed = 1;   ///< of the random start

  void validate() const {
    if (!(eta > 0) || !std::isfinite(eta)) throw InputError(message("glass: eta = ", eta, " (must be > 0)"));
    if (!(damping > 0) || !std::isfinite(damping))
      throw InputError(message("glass: damping = ", damping, " (must be > 0)"));
    if (!(tolerance > 0) || !std::isfinite(tolerance))
      throw InputError(message("glass: tolerance = ", tolerance, " (must be > 0)"));
    if (max_steps < 0) throw InputError(message("glass: max_steps = ", max_steps, " (must be >= 0)"));
    if (window < 1) throw InputError(message("glass: window = ", window, " (must be >= 1)"));
  }
};

struct GlassReport {
  int steps = 0;             ///< relaxation steps taken
  double sigma_initial = 0;  ///< sigma_rho of the random start
  double sigma_final = 0;    ///< sigma_rho of the result
  bool converged = false;    ///< sigma_final < tolerance
  bool settled = false;      ///< stopped because sigma_rho no longer fell
};

namespace detail {

template <int D, class S>
using GlassScene = Scene<D, S, CubicSpline, Isothermal>;

/// A double uniform in [0, 1) from the top 53 bits of one draw.
inline double unit_draw(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

template <class P>
double density_scatter(const P& p) {
  double mean = 0;
  for (std::size_t i = 0; i < p.size(); ++i) mean += double(p.rho[i]);
  mean /= double(p.size());
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = double(p.rho[i]) / mean - 1;
    s += d * d;
  }
  return std::sqrt(s / double(p.size()));
}

}  // namespace detail

/// N uniformly random points in the box (the glass's start; also a "Poisson" reference).
template <int D, class S = double>
VecArray<D, S> random_points(const Box<D, S>& box, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  VecArray<D, S> x(D, static_cast<Eigen::Index>(n));
  const Vec<D, S> L = box.length();
  for (Eigen::Index k = 0; k < x.cols(); ++k)
    for (int d = 0; d < D; ++d) {
      S c = box.lo[d] + S(detail::unit_draw(g)) * L[d];
      if (!(c < box.hi[d])) c = box.lo[d];  // rounding of lo + u L can reach hi
      x(d, k) = c;
    }
  return x;
}

/// A glass of n particles filling the periodic box (every axis must be periodic).
template <int D, class S = double>
VecArray<D, S> glass(const Box<D, S>& box, std::size_t n, const GlassParams& prm = {}, GlassReport* report = nullptr) {
  prm.validate();
  for (int d = 0; d < D; ++d) {
    if (!box.periodic[d])
      throw InputError(message("glass: box axis ", d, " is open; a glass is made in a periodic box"));
    if (!(box.hi[d] > box.lo[d]) || !std::isfinite(box.hi[d] - box.lo[d]))
      throw InputError(message("glass: box axis ", d, " has lo = ", box.lo[d], ", hi = ", box.hi[d]));
  }
  if (n < 2) throw InputError(message("glass: ", n, " particles (need at least 2)"));
  using Sc = detail::GlassScene<D, S>;
  const Vec<D, S> L = box.length();
  double volume = 1;
  for (int d = 0; d < D; ++d) volume *= double(L[d]);
  const double m = volume / double(n), dx = std::pow(m, 1.0 / D);

  typename Sc::Particles p(n);
  p.x = random_points<D, S>(box, n, prm.seed);
  for (std::size_t i = 0; i < n; ++i) {
    p.m[i] = S(m);
    p.h[i] = S(prm.eta * dx);
    p.rho[i] = S(1);
  }
  Parameters<Sc> par;
  par.eos.c0 = S(1);
  par.h.eta = S(prm.eta);
  par.physics.viscosity = false;
  par.keep_last_good = false;
  Simulation<Sc> sim(std::move(p), par, box);
  GlassReport rep;
  rep.sigma_initial = rep.sigma_final = detail::density_scatter(sim.particles());
  const double tau = prm.damping * dx;           // c0 = 1
  std::vector<double> history{rep.sigma_final};  // sigma_rho after each step
  while (rep.sigma_final >= prm.tolerance && rep.steps < prm.max_steps) {
    const double dt = double(sim.step());
    sim.particles().v *= S(std::exp(-dt / tau));
    ++rep.steps;
    rep.sigma_final = detail::density_scatter(sim.particles());
    history.push_back(rep.sigma_final);
    if (rep.steps >= prm.window && rep.sigma_final > 0.99 * history[history.size() - 1 - std::size_t(prm.window)]) {
      rep.settled = true;
      break;
    }
  }
  rep.converged = rep.sigma_final < prm.tolerance;
  if (report) *report = rep;

  const auto& q = sim.particles();
  VecArray<D, S> x(D, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = q.id[i];
    if (id < 0 || static_cast<std::size_t>(id) >= n)
      throw Error(message("glass: particle ", i, " has id ", id, " outside [0, ", n, ")"));
    x.col(static_cast<Eigen::Index>(id)) = q.x.col(static_cast<Eigen::Index>(i));
  }
  return x;
}

}  // namespace sph::ics
