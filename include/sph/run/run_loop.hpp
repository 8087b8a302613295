#pragma once
// The run loop: advance a Simulation to t_end, landing exactly on the output times of an
// OutputSchedule, writing each output through a callback and reporting every step.
//
//   sph::run::RunOptions<Scene> opt;
//   opt.t_end = 0.2;
//   opt.outputs = sph::run::OutputSchedule::evenly_spaced(0.2, 4);
//   opt.write = sph::run::snapshot_writer<Scene>("out", {.scene = "sod"});  // snapshot_files.hpp
//   opt.on_step = [](const sph::Simulation<Scene>& s) { ... };
//   const auto result = sph::run::run(sim, opt);   // result.outputs: what was written
//
// Steps are Simulation::step_towards(next output time, or t_end): the landing rule of
// Simulation::advance_to, so a run with outputs takes exactly the steps that advance_to would take
// between them. A restarted Simulation (io::restart_from) continues with the output after the
// one it was written as, and the rest of the run is bit-identical to an uninterrupted one.
// This header needs no HDF5: the writer is any callable.
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/run/output_schedule.hpp"
#include "sph/simulation.hpp"

namespace sph::run {

/// One output the run loop wrote.
struct Output {
  std::int64_t index = 0;  ///< output k of the schedule (snapshot_kkkk.hdf5)
  std::int64_t step = 0;   ///< the run's step count when it was written
  double time = 0;         ///< the run's time when it was written
  std::string name;        ///< what the writer returned (the file's path for snapshot_writer)
};

template <class Scene>
struct RunOptions {
  double t_end = 0;  ///< the run stops at this time exactly
  OutputSchedule outputs{};
  /// Writes output `index` of the simulation's current state; returns its name (a path).
  /// Required when `outputs` is not empty. snapshot_writer (snapshot_files.hpp) writes
  /// DIR/snapshot_kkkk.hdf5 with the metadata and the restart state.
  std::function<std::string(const Simulation<Scene>&, std::int64_t index)> write{};
  /// Called after every step and the output it wrote, if any (progress report, diagnostics, an
  /// interrupt); may be empty.
  std::function<void(const Simulation<Scene>&)> on_step{};
};

struct RunResult {
  std::vector<Output> outputs;   ///< in the order written
  std::int64_t steps = 0;        ///< steps taken by this call
  std::int64_t next_output = 0;  ///< index of the first output not written (= RunState::outputs_written of the last)
};

/// Advance `sim` to opt.t_end, writing every output of opt.outputs that falls in
/// [now, t_end] (the current state too when it is one and the run has not taken a step yet;
/// see OutputSchedule::first_pending), calling opt.on_step after each step and after the output
/// that step landed on. An on_step that ends the run by throwing (an interrupt that writes a
/// restart snapshot first) therefore finds every output up to the current state written: a
/// restart from that state continues with the next one.
/// InputError when t_end is not finite or lies before the run's time, or when there are
/// outputs and no writer.
template <class Scene>
RunResult run(Simulation<Scene>& sim, const RunOptions<Scene>& opt) {
  if (!std::isfinite(opt.t_end) || !(opt.t_end >= sim.state().time))
    throw InputError(message("run: t_end = ", opt.t_end,
                             " (must be finite and not before the run's time t = ", sim.state().time, ")"));
  if (!opt.outputs.empty() && !opt.write)
    throw InputError("run: RunOptions has an output schedule but no writer (RunOptions::write)");
  RunResult result;
  std::int64_t k = opt.outputs.first_pending(sim.state());
  auto write_if_due = [&] {
    if (opt.outputs.empty() || !opt.outputs.due(k, sim.state())) return;
    std::string name = opt.write(sim, k);
    result.outputs.push_back({k, sim.state().step, sim.state().time, std::move(name)});
    ++k;
  };
  write_if_due();
  while (sim.state().time < opt.t_end) {
    const double next = opt.outputs.time(k);  // +inf: no time to land on before t_end
    sim.step_towards(next < opt.t_end ? next : opt.t_end);
    ++result.steps;
    write_if_due();
    if (opt.on_step) opt.on_step(sim);
  }
  result.next_output = k;
  return result;
}

}  // namespace sph::run
