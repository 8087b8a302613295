#pragma once
// When a run writes its outputs: at a list of times (which the run loop lands on exactly), or
// every k steps. Output k has index k, which names its file (snapshot_kkkk.hdf5) and is saved
// in the restart state as RunState::outputs_written = k + 1.
//
//   OutputSchedule::at_times({0.1, 0.2, 0.5})   outputs 0, 1, 2 at those times
//   OutputSchedule::evenly_spaced(t_end, K)     K + 1 outputs at t_k = k t_end / K, k = 0..K: the
//                                               initial state and K evenly spaced times (what the
//                                               example programs' --snapshots K does)
//   OutputSchedule::every_steps(k)              output j after step j k (j = 0: the initial state)
//   OutputSchedule{}                            no outputs
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/integrate/state.hpp"

namespace sph::run {

class OutputSchedule {
 public:
  /// No outputs.
  OutputSchedule() = default;

  /// Outputs at these times, in strictly increasing order, each finite and >= 0.
  static OutputSchedule at_times(std::vector<double> times) {
    for (std::size_t k = 0; k < times.size(); ++k) {
      if (!(times[k] >= 0) || !std::isfinite(times[k]))
        throw InputError(message("OutputSchedule: output time ", k, " is ", times[k], " (must be finite and >= 0)"));
      if (k > 0 && !(times[k] > times[k - 1]))
        throw InputError(message("OutputSchedule: output time ", k, " = ", times[k], " does not follow output time ",
                                 k - 1, " = ", times[k - 1], " (the times must increase strictly)"));
    }
    OutputSchedule s;
    s.times_ = std::move(times);
    return s;
  }

  /// count + 1 outputs at t_k = k t_end / count, k = 0..count (t_count is t_end itself);
  /// count = 0: no outputs.
  static OutputSchedule evenly_spaced(double t_end, int count) {
    if (count < 0) throw InputError(message("OutputSchedule::evenly_spaced: count = ", count, " (must be >= 0)"));
    if (!(t_end > 0) || !std::isfinite(t_end))
      throw InputError(message("OutputSchedule::evenly_spaced: t_end = ", t_end, " (must be finite and > 0)"));
    std::vector<double> t;
    if (count > 0)
      for (int k = 0; k <= count; ++k) t.push_back(k == count ? t_end : t_end * k / count);
    return at_times(std::move(t));
  }

  /// Output j after step j k, j = 0, 1, ... (output 0 is the state before the first step).
  static OutputSchedule every_steps(std::int64_t k) {
    if (k < 1) throw InputError(message("OutputSchedule::every_steps: k = ", k, " (must be >= 1)"));
    OutputSchedule s;
    s.every_ = k;
    return s;
  }

  bool empty() const { return every_ == 0 && times_.empty(); }
  bool by_steps() const { return every_ > 0; }
  const std::vector<double>& times() const { return times_; }
  std::int64_t every() const { return every_; }

  /// The index of the first output still to come for a run in `state`: the first whose time
  /// (step) lies after the state's, or at it when the run has not taken a step yet (its initial
  /// state is then an output); never one below state.outputs_written (a restart continues after
  /// the output it was written as).
  std::int64_t first_pending(const RunState& state) const {
    const bool fresh = state.step == 0;
    std::int64_t k = 0;
    if (by_steps()) {
      k = fresh ? 0 : state.step / every_ + 1;
    } else {
      while (k < std::int64_t(times_.size()) &&
             (fresh ? times_[std::size_t(k)] < state.time : times_[std::size_t(k)] <= state.time))
        ++k;
    }
    return std::max(k, state.outputs_written);
  }

  /// Output k's time (+infinity for a step schedule or past the last output: no time to land on).
  double time(std::int64_t k) const {
    if (by_steps() || k >= std::int64_t(times_.size())) return std::numeric_limits<double>::infinity();
    return times_[std::size_t(k)];
  }

  /// Whether output k is due in `state`: the run is at its time (exactly: the run loop lands on
  /// it) or at its step.
  bool due(std::int64_t k, const RunState& state) const {
    if (by_steps()) return state.step == k * every_;
    return k < std::int64_t(times_.size()) && state.time == times_[std::size_t(k)];
  }

 private:
  std::vector<double> times_;
  std::int64_t every_ = 0;
};

}  // namespace sph::run
