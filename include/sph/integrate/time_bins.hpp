#pragma once
// Individual time steps on power-of-two time bins (block time steps; Makino 1991, ApJ 369, 200;
// as GADGET-4 and SWIFT integrate), kick-drift-kick per particle on an integer time line.
//
// The time line. Between two synchronisation points t0 and t1 (the next output time or the
// run's end, or t0 + the largest step any particle allows) the interval [t0, t1] is 2^K ticks,
// K = time_bin_depth. A particle in bin b takes steps of 2^(K-b) ticks, L 2^-b in time
// (L = t1 - t0), and a step always starts at a multiple of its own length: the bin boundaries are
// integers, so they never drift apart in floating point, and every particle is synchronised at
// t1, which is reached exactly (outputs land on their times).
//
// One block step goes from the current tick to the next tick at which some particle's step ends;
// those particles are active:
//   drift      every particle:  x += dt_block (v_half + dv_xsph)
//   predict    every particle:  v = v_half + a (t - t_mid), likewise u, alpha, rho
//              (t_mid the middle of its own step; for an active particle this is the KDK
//              prediction v* = v_half + a dt/2, for an inactive one what its neighbours read)
//   evaluate   density, h, switches and forces of the active particles only
//   kick       active: v = v_half + a_new dt/2 (closes the step), then the next step's
//              dt_i and bin, and v_half = v + a_new dt_i/2 (opens it)
// A particle moves to a smaller bin at the end of any of its steps, and to a larger one (one bin
// at a time, dt_i <= 2 dt_previous) only where the larger bin's boundaries line up with the tick.
//
// The limiter (Saitoh & Makino 2009, ApJ 697, L99): dt_i <= f min_j dt_j over the neighbours j
// within the support (f = TimestepParams::limiter, 4). The wake-up (Durier & Dalla Vecchia 2012,
// MNRAS 419, 465): an inactive neighbour j of an active particle i whose step exceeds f dt_i has
// its step cut to end at the end of i's new step; the half kick it took at the start of its
// step is corrected to the shorter step at once (v_half, u_half, ... and its drifted position).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"
#include "sph/core/fields.hpp"
#include "sph/core/particle_set.hpp"
#include "sph/core/types.hpp"
#include "sph/integrate/leapfrog.hpp"
#include "sph/integrate/timestep.hpp"
#include "sph/physics/parallel.hpp"
#include "sph/tree/neighbour_query.hpp"

namespace sph {

using IntegerTime = std::int64_t;
/// Bins 0 .. time_bin_depth: a synchronisation interval is 2^time_bin_depth ticks.
inline constexpr int time_bin_depth = 56;
inline constexpr IntegerTime time_line_ticks = IntegerTime(1) << time_bin_depth;
/// One tick as a fraction of the interval, 2^-time_bin_depth: multiplying by a power of two is
/// exact, so tick counts become times by a multiplication (not ldexp per particle).
inline constexpr double tick_fraction = 1.0 / double(time_line_ticks);

/// Ticks of one step in bin b.
constexpr IntegerTime bin_ticks(int b) { return IntegerTime(1) << (time_bin_depth - b); }

/// One synchronisation interval [t_begin, t_end] of length `length` on 2^K ticks.
struct TimeLine {
  double t_begin = 0, length = 0, t_end = 0;
  /// The time of tick ti (t_end exactly at the last tick).
  double time_at(IntegerTime ti) const {
    return ti >= time_line_ticks ? t_end : t_begin + length * (double(ti) * tick_fraction);
  }
  /// The length in time of b - a ticks.
  double span(IntegerTime a, IntegerTime b) const { return length * (double(b - a) * tick_fraction); }
};

/// The largest step on `line` that starts at tick `now`, does not exceed dt, and whose bin's
/// boundaries include `now`: the bin b >= 0 (-1 if even the smallest bin exceeds dt).
inline int bin_for(double dt, const TimeLine& line, IntegerTime now) {
  int b = 0;
  double step = line.length;  // length 2^-b: halving is exact
  while (b < time_bin_depth && step > dt) {
    step *= 0.5;
    ++b;
  }
  if (step > dt) return -1;
  while (now % bin_ticks(b) != 0) ++b;  // ends at b = time_bin_depth (one tick) at the latest
  return b;
}

/// The bins' per-particle state beside the store: each particle's step [begin, end) in ticks,
/// the step its conditions and the limiter allow at its next step's start, and the half-step
/// values v_half, u_half, alpha_half, rho_half the kicks advance (the store's v, u, alpha, rho
/// hold the values at the current time: predicted for an inactive particle).
template <int D, class S>
struct TimeBins {
  TimeLine line{};
  IntegerTime now = 0;
  bool in_interval = false;  ///< between synchronisation points (false: every particle synchronised)
  std::vector<IntegerTime> begin, end;
  std::vector<double> allowed;  ///< dt each particle may take next (its conditions, 2x growth, limiter)
  VecArray<D, S> v_half;
  std::vector<S> u_half, alpha_half, rho_half;

  std::size_t size() const { return allowed.size(); }
  double step_of(std::size_t i) const { return line.span(begin[i], end[i]); }

  /// After the store was permuted by perm (perm[k] = old index of the particle now at k).
  void permute(const std::vector<Index>& perm) {
    const auto apply = [&perm](auto& v) {
      if (v.empty()) return;
      auto old = v;
      for (std::size_t k = 0; k < perm.size(); ++k) v[k] = old[perm[k]];
    };
    apply(begin);
    apply(end);
    apply(allowed);
    apply(u_half);
    apply(alpha_half);
    apply(rho_half);
    if (v_half.cols() > 0) {
      const VecArray<D, S> old = v_half;
      for (std::size_t k = 0; k < perm.size(); ++k)
        v_half.col(static_cast<Eigen::Index>(k)) = old.col(static_cast<Eigen::Index>(perm[k]));
    }
  }

  /// The particles whose step ends at the current tick.
  ParticleSet active() const {
    std::vector<Index> a;
    for (std::size_t i = 0; i < end.size(); ++i)
      if (end[i] == now) a.push_back(i);
    return ParticleSet::list(std::move(a));
  }
  /// The next tick at which a step ends.
  IntegerTime next_end() const {
    IntegerTime t = time_line_ticks;
    for (IntegerTime e : end) t = std::min(t, e);
    return t;
  }
};

/// Open particle i's step of length dt: q_half = q + dt/2 dq/dt for v, u and the rates r names.
template <class P, int D, class S>
void open_step(const P& p, TimeBins<D, S>& b, KickRates r, std::size_t i, S dt) {
  constexpr Fields F = P::fields;
  const auto c = static_cast<Eigen::Index>(i);
  const S h = S(0.5) * dt;
  b.v_half.col(c) = p.v.col(c) + h * p.a.col(c);
  if constexpr (F.energy) b.u_half[i] = p.u[i] + h * p.du[i];
  if constexpr (F.alpha && F.alpha_rate)
    if (r.alpha) b.alpha_half[i] = p.alpha[i] + h * p.dalpha[i];
  if constexpr (F.continuity)
    if (r.rho) b.rho_half[i] = p.rho[i] + h * p.drho[i];
}

/// Close particle i's step of length dt: q = q_half + dt/2 dq/dt (the rates just computed).
/// Returns |v_new - v_predicted| (the prediction the forces used, in p.v before the call).
template <class P, int D, class S>
S close_step(P& p, const TimeBins<D, S>& b, KickRates r, std::size_t i, S dt) {
  constexpr Fields F = P::fields;
  const auto c = static_cast<Eigen::Index>(i);
  const S h = S(0.5) * dt;
  const Vec<D, S> vn = b.v_half.col(c) + h * p.a.col(c);
  const S moved = (vn - p.v.col(c)).norm();
  p.v.col(c) = vn;
  if constexpr (F.energy) p.u[i] = b.u_half[i] + h * p.du[i];
  if constexpr (F.alpha && F.alpha_rate)
    if (r.alpha) p.alpha[i] = b.alpha_half[i] + h * p.dalpha[i];
  if constexpr (F.continuity)
    if (r.rho) p.rho[i] = b.rho_half[i] + h * p.drho[i];
  return moved;
}

/// Size the half-step arrays for n particles.
template <class P, int D, class S>
void reserve_half(TimeBins<D, S>& b, KickRates r, std::size_t n) {
  constexpr Fields F = P::fields;
  b.v_half.resize(D, static_cast<Eigen::Index>(n));
  if constexpr (F.energy) b.u_half.resize(n);
  if constexpr (F.alpha && F.alpha_rate)
    if (r.alpha) b.alpha_half.resize(n);
  if constexpr (F.continuity)
    if (r.rho) b.rho_half.resize(n);
}

/// Drift every particle by dt with its half-step velocity (plus the XSPH drift), wrapped into
/// the box along periodic axes.
template <class P, int D, class S>
void drift_bins(P& p, const TimeBins<D, S>& b, S dt, const Box<D, S>& box) {
  constexpr Fields F = P::fields;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n >= min_parallel_particles)
  for (long long ii = 0; ii < static_cast<long long>(n); ++ii) {
    const auto c = static_cast<Eigen::Index>(ii);
    if constexpr (F.xsph) p.x.col(c) += dt * (b.v_half.col(c) + p.vxsph.col(c));
    else p.x.col(c) += dt * b.v_half.col(c);
    if (box.any_periodic()) p.x.col(c) = box.wrap(p.x.col(c));
  }
}

/// Every particle's v, u, alpha, rho at the current tick from its half-step values:
/// q = q_half + dq/dt (t_now - t_mid), t_mid the middle of its step.
template <class P, int D, class S>
void predict_bins(P& p, const TimeBins<D, S>& b, KickRates r) {
  constexpr Fields F = P::fields;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n >= min_parallel_particles)
  for (long long ii = 0; ii < static_cast<long long>(n); ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const auto c = static_cast<Eigen::Index>(i);
    // t_now - t_mid = (2 now - begin - end)/2 ticks
    const S d = S(b.line.length * (double(2 * b.now - b.begin[i] - b.end[i]) * (0.5 * tick_fraction)));
    p.v.col(c) = b.v_half.col(c) + d * p.a.col(c);
    if constexpr (F.energy) p.u[i] = b.u_half[i] + d * p.du[i];
    if constexpr (F.alpha && F.alpha_rate)
      if (r.alpha) p.alpha[i] = b.alpha_half[i] + d * p.dalpha[i];
    if constexpr (F.continuity)
      if (r.rho) p.rho[i] = b.rho_half[i] + d * p.drho[i];
  }
}

/// The density and h of the particles whose step does not end at the current tick, carried over
/// the block step dt by their velocity divergence (as GADGET-2 predicts them; Springel 2005,
/// MNRAS 364, 1105): rho *= exp(-dt div v), h *= exp(dt div v / D). Needs the div v field; the
/// particles that are active now get both from the density pass instead.
template <class P, int D, class S>
void predict_density(P& p, const TimeBins<D, S>& b, S dt) {
  if constexpr (P::fields.velocity_gradients) {
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n >= min_parallel_particles)
    for (long long ii = 0; ii < static_cast<long long>(n); ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      if (b.end[i] == b.now) continue;
      const S x = dt * p.divv[i];
      p.rho[i] *= std::exp(-x);
      p.h[i] *= std::exp(x / S(D));
    }
  } else {
    (void)p;
    (void)b;
    (void)dt;
  }
}

/// The limiter pass over the active particles (after their new own steps `own[i]` are known):
/// allowed[i] = min(own[i], f min_j dt_j) over the neighbours j within the support (symmetric:
/// |r_ij| < support max(h_i, h_j)), dt_j = own[j] for an active j and its current step for an
/// inactive one; `limited[i]` says whether the limiter set it. With wake_up, every inactive
/// neighbour j whose step exceeds f times i's new step (the bin of allowed[i] at the current
/// tick) gets wake[j] = min(wake[j], now + ticks of i's new step). f = 0: no limiter, no wake-up.
template <class Finder, int D, class S>
void limit_steps(const Finder& finder, S support, const ParticleSet& active, const std::vector<char>& is_active,
                 const std::vector<double>& own, double factor, bool wake_up, TimeBins<D, S>& b,
                 std::vector<char>& limited, std::vector<IntegerTime>& wake) {
  if (!(factor > 0)) return;
  const auto body = [&](int&, const NeighbourSpan<D, S>& s) {
    const Index i = s.i;
    double dt_min = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < s.count; ++k) {
      const Index j = s.j[k];
      if (j == i) continue;
      dt_min = std::min(dt_min, is_active[j] ? own[j] : b.step_of(j));
    }
    const double lim = factor * dt_min;
    if (lim < own[i]) {
      b.allowed[i] = lim;
      limited[i] = 1;
    } else {
      b.allowed[i] = own[i];
    }
    if (!wake_up) return;
    const int bin = bin_for(b.allowed[i], b.line, b.now);
    if (bin < 0) return;  // the caller reports a step below the time line's resolution
    const IntegerTime mine = bin_ticks(bin), wake_at = b.now + mine;
    for (std::size_t k = 0; k < s.count; ++k) {
      const Index j = s.j[k];
      if (is_active[j] || double(b.end[j] - b.begin[j]) <= factor * double(mine)) continue;
      std::atomic_ref<IntegerTime> w(wake[j]);  // a minimum: the same whatever the order
      IntegerTime cur = w.load(std::memory_order_relaxed);
      while (wake_at < cur && !w.compare_exchange_weak(cur, wake_at, std::memory_order_relaxed)) {
      }
    }
  };
  finder.for_spans(
      active, support, Query::symmetric, [] { return 0; }, body);
}

/// Shorten particle j's step to end at tick `new_end` (now < new_end < end[j]): the half kick it
/// took for the old step is corrected to the new one, q_half += dq/dt (dt_new - dt_old)/2, and
/// its position, drifted with the old v_half since the step began, by the same change times
/// the time elapsed.
template <class P, int D, class S>
void wake(P& p, TimeBins<D, S>& b, KickRates r, std::size_t j, IntegerTime new_end, const Box<D, S>& box) {
  constexpr Fields F = P::fields;
  const auto c = static_cast<Eigen::Index>(j);
  const S half = S(0.5 * b.line.span(b.end[j], new_end));  // (dt_new - dt_old)/2 < 0
  const S elapsed = S(b.line.span(b.begin[j], b.now));
  const Vec<D, S> dv = half * p.a.col(c);
  b.v_half.col(c) += dv;
  p.x.col(c) += elapsed * dv;
  if (box.any_periodic()) p.x.col(c) = box.wrap(p.x.col(c));
  if constexpr (F.energy) b.u_half[j] += half * p.du[j];
  if constexpr (F.alpha && F.alpha_rate)
    if (r.alpha) b.alpha_half[j] += half * p.dalpha[j];
  if constexpr (F.continuity)
    if (r.rho) b.rho_half[j] += half * p.drho[j];
  b.end[j] = new_end;
}

}  // namespace sph
