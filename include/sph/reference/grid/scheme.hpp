#pragma once
// What every 1-D grid scheme shares: the time step, the clock, and the guards.
//
// Time step (Courant, Friedrichs & Lewy 1928; Toro 2009, eq. 6.17):
//   dt = C dx / S_max,  S_max = max_i (|v_i| + c_i)  (plus a scheme's own terms, e.g. the
//   artificial viscosity's), with 0 < C < 1 enforced. A caller may instead force a fixed dt
//   (stability studies); the Courant number it implies is then reported, not corrected.
// Guards after every step: a value that is NaN/inf, or a density or pressure <= 0, throws
// sph::InstabilityError naming the scheme, step, time, cell and quantity. Growth: for each
// conserved quantity q with a non-trivial initial profile, D_q(t) = max_i |q_i(t) - <q>(0)|
// (deviation from the initial mean); growth = max_q D_q(t) / D_q(0). It is tracked every step
// (max_growth) and throws once it exceeds the control's growth_limit. A stable scheme keeps it
// of order 1 on a bounded problem; an unstable one grows it geometrically.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "sph/core/errors.hpp"
#include "sph/reference/grid/boundary.hpp"
#include "sph/reference/grid/state.hpp"

namespace sph::grid {

struct StepControl {
  double cfl = 0;                     ///< Courant number C of dt = C dx / S_max, 0 < C < 1;
                                      ///< 0 takes the scheme's default_cfl
  double fixed_dt = 0;                ///< > 0: every step takes this dt, whatever its Courant number
  double growth_limit = 1e3;          ///< throw when growth() exceeds this; +inf disables
  std::int64_t max_steps = 10000000;  ///< advance_to gives up (InstabilityError) beyond this

  void validate() const {
    if (fixed_dt == 0 && cfl != 0 && !(cfl > 0 && cfl < 1))
      throw InputError(
          message("StepControl: cfl must satisfy 0 < cfl < 1 ((|v| + c) dt/dx < 1), "
                  "got ",
                  cfl, " (force a fixed dt to step beyond it)"));
    if (!(fixed_dt >= 0) || !std::isfinite(fixed_dt))
      throw InputError(message("StepControl: fixed_dt must be finite and >= 0, got ", fixed_dt));
    if (!(growth_limit > 1)) throw InputError(message("StepControl: growth_limit must be > 1, got ", growth_limit));
    if (max_steps < 1) throw InputError(message("StepControl: max_steps must be >= 1"));
  }
};

/// CRTP base. Derived provides
///   double signal_speed() const   S_max of the current state (for dt and the Courant number)
///   void advance(double dt)       one step of the scheme; state_ holds the result afterwards
template <class Derived>
class Scheme {
 public:
  const State& state() const { return state_; }
  const Boundaries& boundaries() const { return bc_; }
  const StepControl& control() const { return control_; }
  const char* name() const { return name_; }
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  double last_dt() const { return last_dt_; }
  /// max_i S_i dt / dx of the last step, and the largest over the run.
  double courant() const { return courant_; }
  double max_courant() const { return max_courant_; }
  double growth() const { return growth_; }
  double max_growth() const { return max_growth_; }

  /// One step of the control's dt (fixed, or C dx / S_max). Returns the dt taken.
  double step() { return step_by(std::numeric_limits<double>::infinity()); }

  /// Step until time() == t_end; the last step is shortened to land on t_end.
  void advance_to(double t_end) {
    if (!std::isfinite(t_end) || t_end < time_)
      throw InputError(message(name_, ": advance_to(", t_end, ") from t = ", time_,
                               ": the target must be finite and not in the past"));
    std::int64_t taken = 0;
    while (time_ < t_end) {
      if (++taken > control_.max_steps)
        throw InstabilityError(message(name_, ": ", control_.max_steps, " steps did not reach t = ", t_end,
                                       " (t = ", time_, ", last dt = ", last_dt_, ")"));
      step_by(t_end - time_);
    }
  }

 protected:
  Scheme(State s, Boundaries bc, StepControl control, const char* name, Index ghosts, double default_cfl)
      : state_(std::move(s)), bc_(bc), control_(control), name_(name) {
    state_.validate(name);
    bc_.validate(state_.size(), ghosts);
    control_.validate();
    if (control_.cfl == 0) control_.cfl = default_cfl;
    for (int q = 0; q < 3; ++q) {
      double mean = 0, scale = 0;
      for (const Conserved& c : state_.u) mean += get(c, q), scale = std::max(scale, std::abs(get(c, q)));
      mean /= static_cast<double>(state_.size());
      mean0_[q] = mean;
      dev0_[q] = deviation(q);
      // Only quantities that start with a profile count (a uniform field has nothing to grow).
      active_[q] = dev0_[q] > 1e-12 * scale && dev0_[q] > 0;
    }
  }

  State state_;
  Boundaries bc_;
  StepControl control_;

 private:
  Derived& self() { return static_cast<Derived&>(*this); }
  const Derived& self() const { return static_cast<const Derived&>(*this); }

  static double get(const Conserved& c, int q) { return q == 0 ? c.rho : q == 1 ? c.mom : c.e; }
  // max_i |q_i - <q>(0)|, and the cell where it is largest.
  double deviation(int q, Index* where = nullptr) const {
    double d = 0;
    for (Index i = 0; i < state_.size(); ++i) {
      const double di = std::abs(get(state_.u[i], q) - mean0_[q]);
      if (di > d) {
        d = di;
        if (where) *where = i;
      }
    }
    return d;
  }

  double step_by(double dt_max) {
    const double S = self().signal_speed();
    double dt = control_.fixed_dt;
    if (dt == 0) {
      if (!std::isfinite(S) || !(S > 0))
        throw InstabilityError(
            message(name_, ": step ", steps_ + 1, " (t = ", time_, "): signal speed ", S, " gives no time step"));
      dt = control_.cfl * state_.grid.dx() / S;
    }
    if (dt >= dt_max * (1 - 1e-12)) dt = dt_max;  // land on the target, no sliver step after
    courant_ = S * dt / state_.grid.dx();
    max_courant_ = std::max(max_courant_, courant_);
    self().advance(dt);
    ++steps_;
    time_ += dt;
    last_dt_ = dt;
    guard();
    return dt;
  }

  void guard() {
    static constexpr const char* names[3] = {"density", "momentum", "energy"};
    for (Index i = 0; i < state_.size(); ++i) {
      const Conserved& c = state_.u[i];
      const Primitive w = state_.primitive(i);
      const char* what = nullptr;
      double value = 0;
      if (!std::isfinite(c.rho)) what = "density", value = c.rho;
      else if (!std::isfinite(c.mom)) what = "momentum", value = c.mom;
      else if (!std::isfinite(c.e)) what = "energy", value = c.e;
      else if (!(w.rho > 0)) what = "density (non-positive)", value = w.rho;
      else if (!(w.p > 0) || !std::isfinite(w.p)) what = "pressure (non-positive)", value = w.p;
      if (what)
        throw InstabilityError(message(name_, ": step ", steps_, " (t = ", time_, ", dt = ", last_dt_, ", Courant ",
                                       courant_, "): cell ", i, " (x = ", state_.grid.centre(i), "): ", what, " = ",
                                       value));
    }
    growth_ = 0;
    int worst = 0;
    Index cell = 0;
    for (int q = 0; q < 3; ++q)
      if (active_[q]) {
        Index where = 0;
        const double g = deviation(q, &where) / dev0_[q];
        if (g > growth_) growth_ = g, worst = q, cell = where;
      }
    max_growth_ = std::max(max_growth_, growth_);
    if (growth_ > control_.growth_limit)
      throw InstabilityError(message(name_, ": step ", steps_, " (t = ", time_, ", dt = ", last_dt_, ", Courant ",
                                     courant_, "): cell ", cell, " (x = ", state_.grid.centre(cell), "): the ",
                                     names[worst], " deviation grew to ", growth_,
                                     " times its initial amplitude (limit ", control_.growth_limit, ")"));
  }

  const char* name_;
  double time_ = 0, last_dt_ = 0, courant_ = 0, max_courant_ = 0, growth_ = 1, max_growth_ = 1;
  std::int64_t steps_ = 0;
  std::array<double, 3> mean0_{}, dev0_{};
  std::array<bool, 3> active_{};
};

}  // namespace sph::grid
