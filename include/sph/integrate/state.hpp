#pragma once
// The integrator's own state besides the particles: everything a restart needs to continue a
// run exactly as an uninterrupted one would (together with every particle field in full
// precision). Restart files write and read it through for_each_member, so a member added here
// is saved and restored without touching the IO code.
#include <cstdint>
#include <string_view>

namespace sph {

struct RunState {
  std::int64_t step = 0;             ///< steps taken
  double time = 0;                   ///< simulated time
  double dt = 0;                     ///< the last step taken (the time-step growth limit needs it)
  double dt_next = 0;                ///< the step the CFL condition allows next (0: not yet computed)
  std::int64_t outputs_written = 0;  ///< snapshots written so far (index of the next one)
  /// Particle force evaluations so far (one per particle of each force pass, corrections and
  /// the first evaluation included): the work of the run, global steps or time bins.
  std::int64_t particle_updates = 0;

  template <class Self, class Fn>
  static void for_each_member(Self& s, Fn&& f) {
    f(std::string_view("step"), s.step);
    f(std::string_view("time"), s.time);
    f(std::string_view("dt"), s.dt);
    f(std::string_view("dt_next"), s.dt_next);
    f(std::string_view("outputs_written"), s.outputs_written);
    f(std::string_view("particle_updates"), s.particle_updates);
  }
};

}  // namespace sph
