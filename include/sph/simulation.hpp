#pragma once
// The engine: a scene's particles, parameters and box, advanced by leapfrog KDK with the global
// CFL step. One step, as data flows (docs/design.md):
//   kick half (v, u, alpha, rho) -> drift (XSPH optional) -> finder build (may reorder the store)
//   -> predict v*, u* -> density + h (grad-h Omega, div v, curl v, continuity rate) -> EOS
//   -> switches -> forces (a, du, vxsph, v_sig) -> kick half -> EOS of the final state
//   -> next CFL step -> guards.
// A restart (constructor with a RunState) takes every field as saved and continues bit-identically
// to an uninterrupted run, provided the store is handed back in the order it was saved.
// With TimestepParams::stepping = bins, each particle takes its own power-of-two step on the
// integer time line of integrate/time_bins.hpp: a step of step_towards is then one block step,
// in which only the active particles get density, h and forces, the others are drifted and
// predicted for them; every particle is synchronised at the target time (an output, t_end).
// A scene with Fields::gravity adds self-gravity (gravity/module.hpp): collisionless particles
// beside the gas, gravitational forces after the hydrodynamic ones, the gravitational time step;
// every such addition below is marked "gravity". On time bins the collisionless particles take
// their own steps too (gravity/collisionless_bins.hpp), and gravity is computed for the active
// particles only, from every particle where it stands.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"
#include "sph/core/page_allocator.hpp"
#include "sph/core/reduction.hpp"
#include "sph/gravity/collisionless_bins.hpp"
#include "sph/gravity/module.hpp"
#include "sph/integrate/diagnostics.hpp"
#include "sph/integrate/guards.hpp"
#include "sph/integrate/leapfrog.hpp"
#include "sph/integrate/state.hpp"
#include "sph/integrate/time_bins.hpp"
#include "sph/integrate/timestep.hpp"
#include "sph/parameters.hpp"
#include "sph/physics/continuity.hpp"
#include "sph/physics/density.hpp"
#include "sph/physics/eos.hpp"
#include "sph/physics/forces.hpp"
#include "sph/physics/parallel.hpp"
#include "sph/physics/smoothing_length.hpp"
#include "sph/physics/switches.hpp"
#include "sph/physics/velocity_gradients.hpp"
#include "sph/scene.hpp"
#include "sph/tree/curve_order.hpp"
#include "sph/tree/neighbour_query.hpp"

namespace sph {

template <class Scene>
class Simulation {
 public:
  using S = typename Scene::Scalar;
  using P = typename Scene::Particles;
  using Kernel = typename Scene::Kernel;
  using Finder = typename Scene::Finder;
  static constexpr int D = Scene::dim;
  static constexpr Fields F = Scene::fields;
  static_assert(NeighbourFinder<Finder, D, S>, "the scene's finder must meet tree/neighbour_query.hpp");

  /// Start a run: the particles need x, v, m, a positive h (any positive value: h is solved with
  /// the density when adaptive) and u > 0 for an EOS with energy. Density, h, forces and the
  /// first time step are computed here. `reduction` combines the time step over processes
  /// (core/reduction.hpp); it must outlive the Simulation.
  Simulation(P particles, Parameters<Scene> prm, Box<D, S> box, const Reduction& reduction = single_process());

  /// Restart: every particle field as saved by a run of the same scene, and its RunState.
  /// Nothing is recomputed, so the run continues exactly as the saved one would have.
  Simulation(P particles, Parameters<Scene> prm, Box<D, S> box, const RunState& state,
             const Reduction& reduction = single_process());

  // ---- gravity: a scene with Fields::gravity may also hold collisionless particles ----
  // (The out-of-line constructors spell the constraint Scene::fields.gravity: clang 14 does not
  // find the class member F in the trailing requires-clause of an out-of-line definition.)
  /// Start a run with gas (may be empty) and collisionless particles.
  Simulation(P gas, Collisionless<S> stars, Parameters<Scene> prm, Box<D, S> box,
             const Reduction& reduction = single_process()) requires(Scene::fields.gravity);
  /// Restart with gas and collisionless particles as saved (in the order saved).
  Simulation(P gas, Collisionless<S> stars, Parameters<Scene> prm, Box<D, S> box, const RunState& state,
             const Reduction& reduction = single_process()) requires(Scene::fields.gravity);
  const Collisionless<S>& collisionless() const requires(F.gravity) { return gravity_.stars; }
  Collisionless<S>& collisionless() requires(F.gravity) { return gravity_.stars; }
  /// Conserved totals (integrate/diagnostics.hpp) of the gas and, with gravity, of the
  /// collisionless particles; the potential energy included.
  Conserved<D, S> totals() const {
    Conserved<D, S> c = conserved(p_, ParticleSet{}, *reduce_);
    if constexpr (F.gravity) add_conserved(c, gravity_.stars, *reduce_);
    return c;
  }

  /// One KDK step of the CFL size; returns the dt taken. With time bins: one block step (of a
  /// synchronisation interval as long as the largest step a particle allows).
  S step() {
    return time_bins() ? bin_step(std::numeric_limits<double>::infinity()) : step_with(S(state_.dt_next), false, 0.0);
  }

  /// Step until time t exactly: the last step is shortened to land on t (and a step that would
  /// Step until time t exactly: the last step is shortened to land on t (and a step that would
  /// leave a sliver of less than one step is halved first). The steps are those of step_towards.
  void advance_to(double t);

  /// One step of the landing rule towards a time t later than the current one: the CFL step
  /// dt_next when at least another dt_next remains after it; half the remaining time when the
  /// CFL step would leave a sliver of less than one step; exactly the remaining time (the time is
  /// then t itself, not a sum that rounds near it) when the CFL step reaches t. Returns the dt
  /// taken. A run loop that stops on output times calls this so that it takes the same steps as
  /// advance_to between them.
  S step_towards(double t);

  const P& particles() const { return p_; }
  /// Mutable access (e.g. to perturb a state in a test); the next step uses what is there.
  P& particles() { return p_; }
  const RunState& state() const { return state_; }
  const Parameters<Scene>& parameters() const { return prm_; }
  const Box<D, S>& box() const { return box_; }
  const Finder& finder() const { return finder_; }
  /// Where the run's global minima and sums are taken (core/reduction.hpp).
  const Reduction& reduction() const { return *reduce_; }
  /// Force evaluations repeated because the final kick moved a velocity by more than
  /// TimestepParams::velocity_tolerance * v_sig from its prediction (since construction).
  std::int64_t corrections() const { return state_corrections_; }
  /// v_sig,i of the last force evaluation (Courant condition).
  const std::vector<S>& signal_velocity() const { return vsig_; }

  // ---- individual time steps (TimestepParams::stepping = bins; integrate/time_bins.hpp) ----
  bool time_bins() const { return prm_.time.stepping == TimeStepping::bins; }
  /// Whether every particle is at the current time (always, with global steps). Between
  /// synchronisation points the store holds predicted v, u for the inactive particles.
  bool synchronised() const { return !bins_.in_interval; }
  /// The particles (gas, and with gravity collisionless) the last step computed forces for:
  /// every particle with global steps and at the start, the active ones of the last block step
  /// on time bins.
  std::size_t last_active() const {
    std::size_t all = p_.size();
    if constexpr (F.gravity) all += gravity_.stars.size();
    return time_bins() && last_active_ != all_active ? last_active_ : all;
  }
  const TimeBins<D, S>& bins() const { return bins_; }
  /// What a restart needs besides the store and the RunState: with time bins and synchronised,
  /// the step each particle allows next (in store order; with gravity the gas, then the
  /// collisionless particles); nullptr with global steps. InputError between synchronisation
  /// points (a restart file must be written where all are synchronised).
  const std::vector<double>* restart_time_steps() const {
    if (!time_bins()) return nullptr;
    if (!synchronised())
      throw InputError(message("Simulation at t = ", state_.time,
                               ": the time bins are between synchronisation points (until t = ", bins_.line.t_end,
                               "), so no restart file can be written now"));
    if constexpr (F.gravity) {
      if (star_bins_.allowed.empty()) return bins_.allowed.empty() ? nullptr : &bins_.allowed;
      restart_steps_ = bins_.allowed;
      restart_steps_.insert(restart_steps_.end(), star_bins_.allowed.begin(), star_bins_.allowed.end());
      return &restart_steps_;
    }
    return bins_.allowed.empty() ? nullptr : &bins_.allowed;
  }
  /// The number of entries restart_time_steps() gives: one per particle, gas and collisionless.
  std::size_t time_step_count() const {
    if constexpr (F.gravity) return p_.size() + gravity_.stars.size();
    return p_.size();
  }
  /// A restart with time bins: the steps restart_time_steps() gave (InputError unless one
  /// positive entry per particle). Without it a restart starts every particle from dt_next.
  void restore_time_steps(std::vector<double> allowed) {
    if (allowed.size() != time_step_count())
      throw InputError(
          message("Simulation restart: ", allowed.size(), " time steps for ", time_step_count(), " particles"));
    for (std::size_t i = 0; i < allowed.size(); ++i)
      if (!(allowed[i] > 0))
        throw InputError(message("Simulation restart: particle ", i, " has time step ", allowed[i], " (must be > 0)"));
    if constexpr (F.gravity) {
      star_bins_.allowed.assign(allowed.begin() + std::ptrdiff_t(p_.size()), allowed.end());
      allowed.resize(p_.size());
    }
    bins_.allowed = std::move(allowed);
  }
  /// Time bins with gravity: the collisionless particles' steps (gravity/collisionless_bins.hpp).
  const CollisionlessBins<S>& collisionless_bins() const requires(F.gravity) { return star_bins_; }

 private:
  void validate_setup();
  void start();
  /// The CFL step, and with gravity the gravitational step too.
  Timestep<S> next_timestep(S dt_previous);

  S step_with(S dt, bool landing, double t_land);

  /// Time bins: one block step towards t (integrate/time_bins.hpp), starting a synchronisation
  /// interval ending at t (or earlier: the landing rule of step_towards) when synchronised.
  S bin_step(double t);
  void begin_interval(double t);
  /// The active particles' next steps after their forces: own conditions, growth by 2 at most
  /// (`growth`: they have a step behind them), the limiter, the wake-up of inactive neighbours
  /// and, with `open`, the bins and the opening half kicks (without: the interval ends here).
  void assign_steps(const ParticleSet& active, bool growth, bool open);
  /// Gas particle i's own step: its Courant, force and cooling conditions, and with gravity the
  /// gravitational one.
  Timestep<S> own_timestep(std::size_t i) const {
    Timestep<S> t = particle_timestep(p_, vsig_, prm_.time, i);
    if constexpr (F.gravity)
      if (const auto g = gravity_.gas_timestep(p_, prm_.gravity, i); g.dt < t.dt) t = g;
    return t;
  }

  /// Density (+ h), EOS, switches and forces of the current positions and predicted velocities,
  /// for the particles of `active` (all by default), each with its own step dt_each[i] when
  /// given (else dt). first_of_step: the positions are new (not a correction), so h may be predicted.
  void evaluate(S dt, bool initial, bool first_of_step = false, const ParticleSet& active = {},
                const S* dt_each = nullptr);

  /// The rates a kick advances besides v and u under this run's choices.
  KickRates rates() const { return {prm_.physics.rates_alpha(), prm_.physics.density == DensityMethod::continuity}; }
  bool cullen_dehnen() const { return prm_.physics.active_switch() == ViscositySwitch::cullen_dehnen; }
  /// Gas and collisionless particles: what decides whether a step runs on one thread (SerialBelow).
  std::size_t all_particles() const {
    if constexpr (F.gravity) return p_.size() + gravity_.stars.size();
    else return p_.size();
  }

  void density_pass(bool initial, S predict_dt, const ParticleSet& active, const S* dt_each);

  /// The engine orders the store along the Morton curve (tree/curve_order.hpp: neighbours near
  /// in memory, tree nodes contiguous); the finder then only reads positions and h. What is
  /// kept per particle beside the store (the time bins, v_sig) follows the permutation.
  void order_and_index() {
    const std::vector<Index> perm = order_along_curve(p_, box_);
    if (bins_.size() == p_.size()) bins_.permute(perm);
    if (vsig_.size() == p_.size()) {
      const std::vector<S> old = vsig_;
      for (std::size_t k = 0; k < perm.size(); ++k) vsig_[k] = old[perm[k]];
    }
    finder_.build(p_.x, p_.h, box_);
  }

  /// The switches' per-particle coefficients, before the force pass (switches.hpp), for the
  /// particles of `active` (each with its own step dt_each[i] when given).
  void update_switches(S dt, bool initial, const ParticleSet& active, const S* dt_each);

  /// Make the stored state consistent after the final kick: h from an evolved density, p and c
  /// from the final rho and u.
  void finish();

  P p_;
  Parameters<Scene> prm_;
  Box<D, S> box_;
  RunState state_{};
  Finder finder_{};
  const Reduction* reduce_;
  std::vector<S> vsig_;
  WorkVector<S> divv_prev_, alpha_prev_;  // Cullen-Dehnen: div v and alpha before the step
  std::int64_t state_corrections_ = 0;
  HalfStep<P> half_{};
  P backup_{};
  RunState backup_state_{};
  TimeBins<D, S> bins_{}, backup_bins_{};  // time bins: the per-particle steps and half-step values
  std::vector<S> step_dt_;                 // time bins: the active particles' steps
  // gravity: the module, and its particles' copy for keep_last_good
  [[no_unique_address]] Optional<F.gravity, GravityModule<Scene>> gravity_{};
  [[no_unique_address]] Optional<F.gravity, Collisionless<S>> backup_stars_{};
  // gravity on time bins: the collisionless particles' steps, their copy, the active count
  [[no_unique_address]] Optional<F.gravity, CollisionlessBins<S>> star_bins_{}, backup_star_bins_{};
  mutable std::vector<double> restart_steps_;  // restart_time_steps() with collisionless particles
  std::size_t stars_active_ = 0;
  static constexpr std::size_t all_active = std::numeric_limits<std::size_t>::max();
  std::size_t last_active_ = all_active;  // last_active(): all_active until a block step
};

// ---- the members that do the work, out of the class: compiled once per scene in the engine
// library (explicit instantiation), not in every program that includes this header --------

template <class Scene>
Simulation<Scene>::Simulation(P particles, Parameters<Scene> prm, Box<D, S> box, const Reduction& reduction)
    : p_(std::move(particles)), prm_(prm), box_(box), reduce_(&reduction) {
  start();
}

template <class Scene>
Simulation<Scene>::Simulation(P gas, Collisionless<S> stars, Parameters<Scene> prm, Box<D, S> box,
                              const Reduction& reduction) requires(Scene::fields.gravity)
    : p_(std::move(gas)), prm_(prm), box_(box), reduce_(&reduction) {
  gravity_.stars = std::move(stars);
  start();
}

template <class Scene>
Simulation<Scene>::Simulation(P gas, Collisionless<S> stars, Parameters<Scene> prm, Box<D, S> box,
                              const RunState& state, const Reduction& reduction) requires(Scene::fields.gravity)
    : p_(std::move(gas)), prm_(prm), box_(box), state_(state), reduce_(&reduction) {
  gravity_.stars = std::move(stars);
  validate_setup();
  if (!(state_.dt_next > 0) || !std::isfinite(state_.dt_next))
    throw InputError(message("Simulation restart: RunState dt_next = ", state_.dt_next,
                             " (must be positive: the state was not saved by a running engine)"));
}

template <class Scene>
void Simulation<Scene>::start() {
  validate_setup();
  const SerialBelow serial(all_particles());
  if constexpr (F.alpha)
    std::fill(p_.alpha.begin(), p_.alpha.end(),
              prm_.physics.evolves_alpha() ? prm_.switches.initial_alpha(cullen_dehnen())
              : prm_.physics.viscosity     ? prm_.force.viscosity.alpha
                                           : S(0));
  if constexpr (F.alpha_rate) std::fill(p_.dalpha.begin(), p_.dalpha.end(), S(0));
  if constexpr (F.velocity_gradients) {
    std::fill(p_.divv.begin(), p_.divv.end(), S(0));
    std::fill(p_.curlv.begin(), p_.curlv.end(), S(0));
  }
  order_and_index();
  evaluate(S(0), true);
  finish();
  const auto ts = next_timestep(S(0));
  state_.dt_next = double(ts.dt);
  check_state(p_, state_.step, state_.time);
  if (time_bins()) assign_steps(ParticleSet{}, false, false);  // each particle's step, with the floor
  else check_timestep(p_, ts, prm_.time.dt_min, vsig_, state_.step, state_.time);
}

template <class Scene>
Simulation<Scene>::Simulation(P particles, Parameters<Scene> prm, Box<D, S> box, const RunState& state,
                              const Reduction& reduction)
    : p_(std::move(particles)), prm_(prm), box_(box), state_(state), reduce_(&reduction) {
  validate_setup();
  if (!(state_.dt_next > 0) || !std::isfinite(state_.dt_next))
    throw InputError(message("Simulation restart: RunState dt_next = ", state_.dt_next,
                             " (must be positive: the state was not saved by a running engine)"));
}

template <class Scene>
Timestep<typename Simulation<Scene>::S> Simulation<Scene>::next_timestep(S dt_previous) {
  auto ts = cfl_timestep(p_, vsig_, prm_.time, dt_previous, ParticleSet{}, *reduce_);
  if constexpr (F.gravity) {  // gravity
    const auto tg = gravity_.timestep(p_, prm_.gravity, prm_.time.dt_min, *reduce_, state_.step, state_.time);
    if (tg.dt < ts.dt) ts = tg;
  }
  return ts;
}

template <class Scene>
void Simulation<Scene>::advance_to(double t) {
  if (!(t >= state_.time))
    throw InputError(message("Simulation::advance_to(", t, "): the run is already at t = ", state_.time));
  while (state_.time < t) step_towards(t);
}

template <class Scene>
typename Simulation<Scene>::S Simulation<Scene>::step_towards(double t) {
  if (!(t > state_.time))
    throw InputError(message("Simulation::step_towards(", t, "): the run is already at t = ", state_.time));
  if (time_bins()) return bin_step(t);
  const double dt = state_.dt_next, remaining = t - state_.time;
  if (dt >= remaining) return step_with(S(remaining), true, t);
  if (2 * dt > remaining) return step_with(S(0.5 * remaining), false, 0.0);
  return step_with(S(dt), false, 0.0);
}

template <class Scene>
void Simulation<Scene>::validate_setup() {
  prm_.validate();
  for (int d = 0; d < D; ++d) {
    if (!(box_.hi[d] > box_.lo[d]))
      throw InputError(message("Simulation: box axis ", d, " has lo = ", box_.lo[d], " >= hi = ", box_.hi[d]));
  }
  p_.validate("Simulation: initial particles");
  if constexpr (F.gravity) {  // gravity: gas may be empty
    gravity_.check_setup(box_, p_, prm_.gravity);
  } else if (p_.empty()) throw InputError("Simulation: no particles");
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    for (int d = 0; d < D; ++d) {
      if (box_.periodic[d] && !(p_.x(d, c) >= box_.lo[d] && p_.x(d, c) < box_.hi[d]))
        throw InputError(message("Simulation: particle ", i, " (id ", p_.id[i], ") x[", d, "] = ", p_.x(d, c),
                                 " lies outside the periodic box [", box_.lo[d], ", ", box_.hi[d], ")"));
      if (!box_.periodic[d] && !(p_.x(d, c) >= box_.lo[d] && p_.x(d, c) <= box_.hi[d]))
        throw InputError(message("Simulation: particle ", i, " (id ", p_.id[i], ") x[", d, "] = ", p_.x(d, c),
                                 " lies outside the box [", box_.lo[d], ", ", box_.hi[d],
                                 "] (an open axis still bounds the domain: make the box large enough)"));
    }
    if constexpr (F.energy)
      if (!(p_.u[i] > S(0)))
        throw InputError(message("Simulation: particle ", i, " (id ", p_.id[i], ") field 'u' is ", p_.u[i], ": the ",
                                 Scene::Eos::name, " EOS needs u > 0 (give a cold medium a small positive u)"));
  }
}

template <class Scene>
typename Simulation<Scene>::S Simulation<Scene>::step_with(S dt, bool landing, double t_land) {
  if (!(dt > S(0)) || !std::isfinite(dt))
    throw InstabilityError(message("step ", state_.step + 1, " (t = ", state_.time, "): time step dt = ", dt,
                                   " is not positive and finite"));
  const SerialBelow serial(all_particles());
  if (prm_.keep_last_good) {
    backup_ = p_;
    backup_state_ = state_;
    if constexpr (F.gravity) backup_stars_ = gravity_.stars;
  }
  try {
    kick(p_, S(0.5) * dt, rates());
    if constexpr (F.gravity) gravity_.kick(S(0.5) * dt);
    drift(p_, dt, box_);
    if constexpr (F.gravity) gravity_.drift(dt, state_.step + 1, state_.time);
    check_drift(p_, box_, state_.step + 1, state_.time);
    order_and_index();  // reorders the store: from here on, indices are the new ones
    half_.save(p_, rates());
    kick(p_, S(0.5) * dt, rates());  // predicted v*, u*, alpha*, rho* at the end of the step
    if constexpr (F.alpha && F.velocity_gradients)
      if (cullen_dehnen()) {
        divv_prev_.assign(p_.divv.begin(), p_.divv.end());
        alpha_prev_.assign(p_.alpha.begin(), p_.alpha.end());
      }
    evaluate(dt, false, true);
    for (int c = 0;; ++c) {
      const bool check = c < prm_.time.max_corrections && prm_.time.velocity_tolerance > S(0);
      if (!check) {
        half_.kick_from(p_, S(0.5) * dt);
        break;
      }
      if (!half_.kick_from(p_, S(0.5) * dt, prm_.time.velocity_tolerance, vsig_)) break;
      ++state_corrections_;
      evaluate(dt, false);  // the forces again, with the corrected v, u, alpha, rho
    }
    release(divv_prev_);  // needed by the evaluations of this step only
    release(alpha_prev_);
    if constexpr (F.gravity) gravity_.kick(S(0.5) * dt);  // the collisionless particles' final kick
    finish();
    ++state_.step;
    state_.time = landing ? t_land : state_.time + double(dt);
    state_.dt = double(dt);
    const auto ts = next_timestep(S(state_.dt_next));
    state_.dt_next = double(ts.dt);
    check_state(p_, state_.step, state_.time);
    check_timestep(p_, ts, prm_.time.dt_min, vsig_, state_.step, state_.time);
  } catch (const Error&) {
    if (prm_.keep_last_good) {
      p_ = backup_;
      state_ = backup_state_;
      if constexpr (F.gravity) gravity_.stars = backup_stars_;
    }
    throw;
  }
  return dt;
}

template <class Scene>
void Simulation<Scene>::begin_interval(double t) {
  auto& b = bins_;
  const std::size_t n = p_.size();
  if (b.allowed.size() != n) b.allowed.assign(n, state_.dt_next);  // a restart from global steps
  double top = 0;
  for (double a : b.allowed) top = std::max(top, a);
  if constexpr (F.gravity) {  // gravity: the collisionless particles' steps
    auto& sb = star_bins_;
    if (sb.allowed.size() != gravity_.stars.size()) sb.allowed.assign(gravity_.stars.size(), state_.dt_next);
    for (double a : sb.allowed) top = std::max(top, a);
  }
  // the landing rule of step_towards, with the largest step a particle allows
  const double remaining = t - state_.time;
  const bool land = top >= remaining;
  const double length = land ? remaining : 2 * top > remaining ? 0.5 * remaining : top;
  b.line = {state_.time, length, land ? t : state_.time + length};
  b.now = 0;
  reserve_half<P>(b, rates(), n);
  b.begin.assign(n, 0);
  b.end.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int bin = bin_for(b.allowed[i], b.line, 0);
    if (bin < 0)
      detail::instability(p_, i, state_.step + 1, state_.time,
                          message("time step ", b.allowed[i], " is below the time line's resolution (",
                                  b.line.span(0, 1), ")"));
    b.end[i] = bin_ticks(bin);
    open_step(p_, b, rates(), i, S(b.step_of(i)));
  }
  if constexpr (F.gravity) {
    auto& sb = star_bins_;
    auto& st = gravity_.stars;
    const std::size_t ns = st.size();
    sb.begin.assign(ns, 0);
    sb.end.assign(ns, 0);
    sb.v_half.resize(3, static_cast<Eigen::Index>(ns));
    for (std::size_t i = 0; i < ns; ++i) {
      const int bin = bin_for(sb.allowed[i], b.line, 0);
      if (bin < 0)
        throw InstabilityError(message("step ", state_.step + 1, " (t = ", state_.time, "): collisionless particle ", i,
                                       " (id ", st.id[i], ") time step ", sb.allowed[i],
                                       " is below the time line's resolution (", b.line.span(0, 1), ")"));
      sb.end[i] = bin_ticks(bin);
      open_step(st, sb, i, S(sb.step_of(b.line, i)));
    }
  }
  b.in_interval = true;
}

template <class Scene>
typename Simulation<Scene>::S Simulation<Scene>::bin_step(double t) {
  auto& b = bins_;
  if (b.in_interval && t < b.line.t_end)
    throw InputError(message("Simulation::step_towards(", t, "): the time bins are between synchronisation points ",
                             "until t = ", b.line.t_end, ", so an earlier target cannot be reached exactly"));
  const std::size_t n = p_.size();
  const SerialBelow serial(all_particles());
  if (prm_.keep_last_good) {
    backup_ = p_;
    backup_state_ = state_;
    backup_bins_ = b;
    if constexpr (F.gravity) {
      backup_stars_ = gravity_.stars;
      backup_star_bins_ = star_bins_;
    }
  }
  S dt = 0;
  try {
    if (!b.in_interval) begin_interval(t);
    IntegerTime next = b.next_end();
    if constexpr (F.gravity) next = std::min(next, star_bins_.next_end());
    const double t_next = b.line.time_at(next);
    dt = S(t_next - state_.time);
    if (!(dt > S(0)) || !std::isfinite(dt))
      throw InstabilityError(message("step ", state_.step + 1, " (t = ", state_.time, "): block step dt = ", dt,
                                     " is not positive and finite"));
    drift_bins(p_, b, dt, box_);
    if constexpr (F.gravity) {
      drift_bins(gravity_.stars, star_bins_, dt, state_.step + 1, state_.time);
      stars_active_ = star_bins_.mark_active(next);
    }
    b.now = next;
    predict_bins(p_, b, rates());
    if (prm_.physics.density == DensityMethod::summation) predict_density(p_, b, dt);
    check_drift(p_, box_, state_.step + 1, state_.time);
    order_and_index();  // reorders the store and the bins: from here on, indices are the new ones
    const ParticleSet active = b.active();
    const std::size_t na = active.size(n);
    last_active_ = na;
    if constexpr (F.gravity) last_active_ += stars_active_;
    step_dt_.assign(n, S(0));
    for (std::size_t k = 0; k < na; ++k) step_dt_[active[k]] = S(b.step_of(active[k]));
    if constexpr (F.alpha && F.velocity_gradients)
      if (cullen_dehnen()) {
        divv_prev_.assign(p_.divv.begin(), p_.divv.end());
        alpha_prev_.assign(p_.alpha.begin(), p_.alpha.end());
      }
    evaluate(S(0), false, true, active, step_dt_.data());
    for (int c = 0;; ++c) {
      const bool check = c < prm_.time.max_corrections && prm_.time.velocity_tolerance > S(0);
      bool moved = false;
      for (std::size_t k = 0; k < na; ++k) {
        const std::size_t i = active[k];
        const S m = close_step(p_, b, rates(), i, step_dt_[i]);
        moved = moved || (check && m > prm_.time.velocity_tolerance * vsig_[i]);
      }
      if (!moved) break;
      ++state_corrections_;
      evaluate(S(0), false, false, active, step_dt_.data());
    }
    release(divv_prev_);
    release(alpha_prev_);
    if constexpr (F.gravity)  // the collisionless particles' closing kicks
      for (std::size_t i = 0; i < gravity_.stars.size(); ++i)
        if (star_bins_.active[i]) close_step(gravity_.stars, star_bins_, i, S(star_bins_.step_of(b.line, i)));
    finish();
    ++state_.step;
    state_.time = t_next;
    state_.dt = double(dt);
    assign_steps(active, true, next < time_line_ticks);
    check_state(p_, state_.step, state_.time);
  } catch (const Error&) {
    if (prm_.keep_last_good) {
      p_ = backup_;
      state_ = backup_state_;
      b = backup_bins_;
      if constexpr (F.gravity) {
        gravity_.stars = backup_stars_;
        star_bins_ = backup_star_bins_;
      }
    }
    throw;
  }
  return dt;
}

template <class Scene>
void Simulation<Scene>::assign_steps(const ParticleSet& active, bool growth, bool open) {
  auto& b = bins_;
  const std::size_t n = p_.size(), na = active.size(n);
  if (b.allowed.size() != n) b.allowed.assign(n, 0.0);
  std::vector<double> own(n, 0.0);
  std::vector<char> is_active(n, 0), limited(n, 0);
  std::vector<IntegerTime> wake_at(n, std::numeric_limits<IntegerTime>::max());
  for (std::size_t k = 0; k < na; ++k) {
    const std::size_t i = active[k];
    is_active[i] = 1;
    double dt = double(own_timestep(i).dt);
    if (growth) dt = std::min(dt, 2 * b.step_of(i));  // one bin up at most
    own[i] = dt;
    b.allowed[i] = dt;
  }
  const double factor = double(prm_.time.limiter);
  limit_steps(finder_, Kernel::support, active, is_active, own, factor, prm_.time.wake_up && open, b, limited, wake_at);
  // the smallest step, for the floor (the first particle of the smallest, whatever the threads)
  Timestep<S> smallest{std::numeric_limits<S>::infinity(), 0, TimestepCriterion::maximum};
  for (std::size_t k = 0; k < na; ++k) {
    const std::size_t i = active[k];
    const S a = S(b.allowed[i]);
    if (a >= smallest.dt) continue;
    Timestep<S> t = own_timestep(i);
    if (limited[i]) t.criterion = TimestepCriterion::limiter;
    else if (a < t.dt) t.criterion = TimestepCriterion::growth;
    t.dt = a;
    smallest = t;
    if (std::isnan(a)) break;  // reported as it is
  }
  if constexpr (F.gravity) {  // gravity: the collisionless particles' own steps
    auto& sb = star_bins_;
    const std::size_t ns = gravity_.stars.size();
    const bool all = active.is_all();
    if (sb.allowed.size() != ns) sb.allowed.assign(ns, 0.0);
    const bool nan_found = std::isnan(smallest.dt);
    for (std::size_t i = 0; i < ns; ++i) {
      if (!all && !sb.active[i]) continue;
      Timestep<S> t = gravity_.star_timestep(prm_.gravity, i, n);
      if (prm_.time.dt_max < t.dt) t = {prm_.time.dt_max, n + i, TimestepCriterion::maximum};
      double dt = double(t.dt);
      if (growth && 2 * sb.step_of(b.line, i) < dt) {
        dt = 2 * sb.step_of(b.line, i);
        t.criterion = TimestepCriterion::growth;
      }
      sb.allowed[i] = dt;
      t.dt = S(dt);
      if (!nan_found && (t.dt < smallest.dt || std::isnan(t.dt))) smallest = t;
    }
    if (smallest.particle >= n &&
        !(std::isfinite(smallest.dt) && smallest.dt >= prm_.time.dt_min && smallest.dt > S(0)))
      gravity_.below_floor(p_, smallest, prm_.time.dt_min, state_.step, state_.time);
  }
  if (smallest.particle < n) check_timestep(p_, smallest, prm_.time.dt_min, vsig_, state_.step, state_.time);
  state_.dt_next = double(smallest.dt);
  if (!open) {
    b.in_interval = false;
    return;
  }
  for (std::size_t k = 0; k < na; ++k) {
    const std::size_t i = active[k];
    const int bin = bin_for(b.allowed[i], b.line, b.now);
    if (bin < 0)
      detail::instability(p_, i, state_.step, state_.time,
                          message("time step ", b.allowed[i], " is below the time line's resolution (",
                                  b.line.span(0, 1), ")"));
    b.begin[i] = b.now;
    b.end[i] = b.now + bin_ticks(bin);
    open_step(p_, b, rates(), i, S(b.step_of(i)));
  }
  for (std::size_t j = 0; j < n; ++j)
    if (wake_at[j] < b.end[j]) wake(p_, b, rates(), j, wake_at[j], box_);
  IntegerTime next = b.next_end();
  if constexpr (F.gravity) {
    auto& sb = star_bins_;
    auto& st = gravity_.stars;
    for (std::size_t i = 0; i < st.size(); ++i) {
      if (!sb.active[i]) continue;
      const int bin = bin_for(sb.allowed[i], b.line, b.now);
      if (bin < 0)
        throw InstabilityError(message("step ", state_.step, " (t = ", state_.time, "): collisionless particle ", i,
                                       " (id ", st.id[i], ") time step ", sb.allowed[i],
                                       " is below the time line's resolution (", b.line.span(0, 1), ")"));
      sb.begin[i] = b.now;
      sb.end[i] = b.now + bin_ticks(bin);
      open_step(st, sb, i, S(sb.step_of(b.line, i)));
    }
    next = std::min(next, sb.next_end());
  }
  state_.dt_next = b.line.span(b.now, next);
}

template <class Scene>
void Simulation<Scene>::evaluate(S dt, bool initial, bool first_of_step, const ParticleSet& active, const S* dt_each) {
  density_pass(initial, first_of_step ? dt : S(0), active, first_of_step ? dt_each : nullptr);
  finder_.refit_h(p_.h);
  apply_eos(prm_.eos, p_);
  update_switches(dt, initial, active, dt_each);
  ForceScratch<S> scratch;  // per evaluation: its memory is returned after the pass
  if constexpr (F.gravity) gravity_.remember_accelerations(p_, prm_.gravity);
  compute_forces<Kernel>(p_, finder_, prm_.physics, prm_.force, vsig_, scratch, prm_.terms, active);
  state_.particle_updates += static_cast<std::int64_t>(active.size(p_.size()));
  if constexpr (F.gravity) {  // gravity: added to the hydrodynamic a; the collisionless particles counted
    const bool subset = time_bins() && !active.is_all();
    gravity_.add_forces(p_, finder_, prm_.gravity,
                        prm_.physics.adaptive_h && prm_.physics.density == DensityMethod::summation, active,
                        subset ? &star_bins_.active : nullptr);
    state_.particle_updates += static_cast<std::int64_t>(subset ? stars_active_ : gravity_.stars.size());
  }
}

template <class Scene>
void Simulation<Scene>::density_pass(bool initial, S predict_dt, const ParticleSet& active, const S* dt_each) {
  const bool continuity = prm_.physics.density == DensityMethod::continuity;
  // time bins: div v also predicts the density and h of inactive particles (predict_density)
  const bool full = prm_.physics.needs_velocity_gradients() || continuity;
  const bool gradients = full || (time_bins() && F.velocity_gradients);
  auto rates = [this, continuity, gradients, full](Index i, const auto& cache, S h) {
    if (continuity) p_.omega[i] = S(1);
    if (!gradients) return;
    (void)full;  // read only by a scene that stores the velocity gradients
    if constexpr (F.velocity_gradients)
      if (!full) {  // time bins only: div v, not the curl nothing reads
        p_.divv[i] = velocity_gradient_sums<Kernel, false>(cache, p_.v.data(), i, h).divergence(p_.omega[i], p_.rho[i]);
        return;
      }
    const auto vg = velocity_gradient_sums<Kernel>(cache, p_.v.data(), i, h);
    if constexpr (F.velocity_gradients) {
      p_.divv[i] = vg.divergence(p_.omega[i], p_.rho[i]);
      p_.curlv[i] = vg.curl_norm(p_.omega[i], p_.rho[i]);
    }
    // D rho_i/Dt = sum_j m_j v_ij . grad_i W_ij(h_i) (continuity.hpp) is the divergence sum
    if constexpr (F.continuity)
      if (continuity) p_.drho[i] = vg.div;
  };
  if (prm_.physics.adaptive_h && (!continuity || initial)) {
    // Start h from the continuity equation's prediction over the step, dh/dt = h (div v)/D
    // with div v of the step before (when stored): one Newton iteration fewer than from h.
    solve_density_h<Kernel>(
        p_, finder_, prm_.h, rates,
        [&](Index i) {
      if constexpr (F.velocity_gradients) {
        const S f = S(1) + (dt_each ? dt_each[i] : predict_dt) * p_.divv[i] / S(D);
        return p_.h[i] * std::clamp(f, S(0.8), S(1.25));
      } else {
        return p_.h[i];
      }
        },
        active);
    return;
  }
  if (continuity && !initial) {
    for (std::size_t k = 0; k < active.size(p_.size()); ++k) {
      const std::size_t i = active[k];
      if (!(p_.rho[i] > S(0)) || !std::isfinite(p_.rho[i]))
        detail::instability(p_, i, state_.step + 1, state_.time,
                            message("density rho = ", p_.rho[i],
                                    " (predicted by the continuity equation) is not positive"));
    }
    if (prm_.physics.adaptive_h)
      for (std::size_t k = 0; k < active.size(p_.size()); ++k) {
        const std::size_t i = active[k];
        p_.h[i] = h_of_rho<D>(p_.m[i], p_.rho[i], prm_.h.eta);
      }
    gather_pass<Kernel>(p_, finder_, rates, active);
    return;
  }
  // fixed h, density by summation
  gather_pass<Kernel>(
      p_, finder_,
      [&](Index i, const auto& cache, S h) {
    S rho = 0;
    for (const auto& e : cache) rho += e.m * Kernel::W(e.r, h);
    p_.rho[i] = rho;
    p_.omega[i] = S(1);
    rates(i, cache, h);
      },
      active);
}

template <class Scene>
void Simulation<Scene>::update_switches(S dt, bool initial, const ParticleSet& active, const S* dt_each) {
  const std::size_t n = active.size(p_.size());
  if constexpr (F.alpha && F.alpha_rate && F.velocity_gradients) {
    if (prm_.physics.rates_alpha())
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = active[k];
        p_.dalpha[i] = morris_monaghan_rate(p_.alpha[i], p_.divv[i], p_.cs[i], p_.h[i], prm_.switches.alpha_min,
                                            prm_.force.viscosity.alpha, prm_.switches.sigma);
      }
  }
  if constexpr (F.alpha && F.velocity_gradients) {
    if (cullen_dehnen() && !initial)
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = active[k];
        p_.alpha[i] = cullen_dehnen_alpha(alpha_prev_[i], p_.divv[i], divv_prev_[i], p_.curlv[i], p_.cs[i], p_.h[i],
                                          Kernel::support * p_.h[i], dt_each ? dt_each[i] : dt,
                                          prm_.force.viscosity.alpha, prm_.switches.sigma);
      }
  }
  (void)n;
  (void)dt;
  (void)dt_each;
  (void)initial;
}

template <class Scene>
void Simulation<Scene>::finish() {
  if (prm_.physics.density == DensityMethod::continuity && prm_.physics.adaptive_h)
    for (std::size_t i = 0; i < p_.size(); ++i) p_.h[i] = h_of_rho<D>(p_.m[i], p_.rho[i], prm_.h.eta);
  apply_eos(prm_.eos, p_);
}

}  // namespace sph
