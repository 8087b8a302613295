#pragma once
// The global time step (Monaghan 1992, ARA&A 30, 543; Monaghan 1997, J. Comput.
// Phys. 136, 298; lecture notes):
//   dt = min_i min( C_cour h_i / v_sig,i ,  C_force sqrt(h_i / |a_i|) ,  C_u u_i / |du_i/dt| ),
// the last only where u_i falls (du_i/dt < 0) and C_u > 0,
//   v_sig,i = max_j (c_i + c_j - beta min(0, v_ij . r_ij/|r_ij|))   (from the force loop),
// then limited in growth, dt <= growth * dt_previous, and capped at dt_max, the minimum taken over
// the particles of a ParticleSet (all by default) and then over all processes through the run's
// Reduction (core/reduction.hpp). The particle that set the step is reported, so a step below the
// floor dt_min can be diagnosed (guards.hpp).
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/core/particle_set.hpp"
#include "sph/core/reduction.hpp"
#include "sph/core/types.hpp"

namespace sph {

/// How the particles share the time step: all the smallest one (global), or each its own
/// power-of-two fraction of a synchronisation interval (bins: integrate/time_bins.hpp).
enum class TimeStepping { global, bins };

inline const char* to_string(TimeStepping m) { return m == TimeStepping::bins ? "bins" : "global"; }

template <class S = double>
struct TimestepParams {
  S courant = S(0.3);   ///< C_cour (with v_sig ~ 2c: dt ~ 0.15 h/c)
  S force = S(0.25);    ///< C_force
  S energy = S(0.3);    ///< C_u: dt <= C_u u_i / |du_i| where u_i falls (0 switches it off)
  S growth = S(1.1);    ///< largest ratio of one step to the previous
  S dt_min = S(1e-12);  ///< floor: a step below it is an instability
  /// Velocity-dependent forces (viscosity, pressure work) are evaluated with the predicted
  /// velocity v* = v^{n+1/2} + dt/2 a^n. If the final kick moves some v_i by more than
  /// velocity_tolerance * v_sig,i from v*, the forces are evaluated again with the corrected
  /// velocities, up to max_corrections times (as Phantom does: Price et al. 2018, PASA 35, e031).
  /// 0 switches the check off.
  S velocity_tolerance = S(0);
  int max_corrections = 3;
  S dt_max = std::numeric_limits<S>::infinity();
  /// Global steps, or individual steps on time bins (integrate/time_bins.hpp).
  TimeStepping stepping = TimeStepping::global;
  /// Bins: a particle's step is at most `limiter` times the smallest step of its neighbours
  /// (Saitoh & Makino 2009, ApJ 697, L99); 0 switches the limiter off.
  S limiter = S(4);
  /// Bins: an inactive particle whose step exceeds `limiter` times that of an active neighbour
  /// has its step cut short at once (Durier & Dalla Vecchia 2012, MNRAS 419, 465).
  bool wake_up = true;

  void validate() const {
    if (!(courant > S(0) && courant <= S(1)))
      throw InputError(message("TimestepParams: courant = ", courant, " (must lie in (0, 1])"));
    if (!(force > S(0) && force <= S(1)))
      throw InputError(message("TimestepParams: force = ", force, " (must lie in (0, 1])"));
    if (!(energy >= S(0) && energy <= S(1)))
      throw InputError(message("TimestepParams: energy = ", energy, " (must lie in [0, 1])"));
    if (!(growth >= S(1))) throw InputError(message("TimestepParams: growth = ", growth, " (must be >= 1)"));
    if (!(velocity_tolerance >= S(0)) || max_corrections < 0)
      throw InputError(message("TimestepParams: velocity_tolerance = ", velocity_tolerance,
                               ", max_corrections = ", max_corrections, " (need >= 0)"));
    if (!(limiter == S(0) || (limiter >= S(2) && std::isfinite(limiter))))
      throw InputError(message("TimestepParams: limiter = ", limiter,
                               " (0 switches it off; else it must be >= 2: the bins differ by factors of 2)"));
    if (!(dt_min >= S(0)) || !(dt_max > dt_min))
      throw InputError(
          message("TimestepParams: dt_min = ", dt_min, ", dt_max = ", dt_max, " (need 0 <= dt_min < dt_max)"));
  }
};

enum class TimestepCriterion {
  courant,
  force,
  energy,
  growth,
  maximum,
  elsewhere,  ///< a smaller step came from another process's particles, through the Reduction
  gravity,    ///< dt <= eta sqrt(epsilon / |a|) (gravity/module.hpp)
  limiter     ///< bins: limiter x the smallest step of a neighbour (integrate/time_bins.hpp)
};

inline const char* to_string(TimestepCriterion c) {
  switch (c) {
    case TimestepCriterion::courant: return "Courant";
    case TimestepCriterion::force: return "force";
    case TimestepCriterion::energy: return "cooling";
    case TimestepCriterion::growth: return "growth limit";
    case TimestepCriterion::maximum: return "dt_max";
    case TimestepCriterion::elsewhere: return "another process's";
    case TimestepCriterion::gravity: return "gravitational";
    case TimestepCriterion::limiter: return "time-step limiter";
  }
  return "?";
}

template <class S>
struct Timestep {
  S dt = std::numeric_limits<S>::infinity();
  std::size_t particle = 0;  ///< the particle that set dt (Courant or force)
  TimestepCriterion criterion = TimestepCriterion::maximum;
};

/// Particle i's own step: min(dt_max, C_cour h_i / v_sig,i, C_force sqrt(h_i/|a_i|), C_u u_i/|du_i|)
/// (the last where u_i falls), and which condition set it.
template <class P>
Timestep<typename P::Scalar> particle_timestep(const P& p, const std::vector<typename P::Scalar>& vsig,
                                               const TimestepParams<typename P::Scalar>& prm, std::size_t i) {
  using S = typename P::Scalar;
  Timestep<S> t{prm.dt_max, i, TimestepCriterion::maximum};
  const S dc = prm.courant * p.h[i] / vsig[i];
  if (dc < t.dt) t = {dc, i, TimestepCriterion::courant};
  const S an = p.a.col(static_cast<Eigen::Index>(i)).norm();
  if (an > S(0)) {
    const S df = prm.force * std::sqrt(p.h[i] / an);
    if (df < t.dt) t = {df, i, TimestepCriterion::force};
  }
  if constexpr (P::fields.energy)
    if (prm.energy > S(0) && p.du[i] < S(0)) {
      const S du = prm.energy * p.u[i] / -p.du[i];
      if (du < t.dt) t = {du, i, TimestepCriterion::energy};
    }
  return t;
}

/// The CFL step of the current state. dt_previous <= 0 disables the growth limit (first step).
/// A serial minimum over the particles of `active` (ties to the lowest index), so the result is
/// deterministic, then reduction.min over the processes.
template <class P>
Timestep<typename P::Scalar> cfl_timestep(const P& p, const std::vector<typename P::Scalar>& vsig,
                                          const TimestepParams<typename P::Scalar>& prm, typename P::Scalar dt_previous,
                                          const ParticleSet& active = {},
                                          const Reduction& reduction = single_process()) {
  using S = typename P::Scalar;
  active.check(p.size(), "cfl_timestep");
  Timestep<S> t;
  t.dt = prm.dt_max;
  for (std::size_t k = 0; k < active.size(p.size()); ++k) {
    const auto ti = particle_timestep(p, vsig, prm, active[k]);
    if (ti.dt < t.dt) t = ti;
  }
  if (dt_previous > S(0) && prm.growth * dt_previous < t.dt) {
    t.dt = prm.growth * dt_previous;
    t.criterion = TimestepCriterion::growth;
  }
  const S global = S(reduction.min(double(t.dt)));
  if (global < t.dt) {
    t.dt = global;
    t.criterion = TimestepCriterion::elsewhere;
  }
  return t;
}

}  // namespace sph
