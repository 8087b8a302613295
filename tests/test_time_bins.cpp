// Individual time steps on power-of-two bins (integrate/time_bins.hpp) against what they must
// give: the global-step run of the same problem (Sedov 3-D, Sod 1-D), total energy, exact
// landing on target times, the bins' own rules (power-of-two steps on their boundaries, growth by
// one bin, dt_max, dt_min), the failure without the limiter, and thread independence.
// ctest-labels: physics
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "engine/program_scenes.hpp"  // the program scenes are compiled once, in sph_engine
#include "io_test_support.hpp"        // differing_fields (no HDF5)
#include "problems/sedov.hpp"
#include "problems/shock_tube.hpp"
#include "sph/ics/lattice.hpp"
#include "sph/integrate/diagnostics.hpp"
#include "sph/integrate/time_bins.hpp"
#include "sph/reference/analytic/l1.hpp"
#include "sph/reference/analytic/riemann.hpp"
#include "sph/reference/analytic/sedov.hpp"
#include "sph/simulation.hpp"

namespace test_time_bins {

using namespace sph;
using Sedov3 = programs::ProgramScene<3, CubicSpline>;

namespace {

Box<3> unit_box() {
  Box<3> box;
  box.lo.setZero();
  box.hi.setOnes();
  box.periodic = {true, true, true};
  return box;
}

// The Sedov blast of test_conservation (Phantom's regression set-up: cubic spline, eta = 1.2,
// alpha = 1, beta = 2, asymmetric energy, C_cour = 0.2, velocity corrector 1e-3) in [0, 1]^3,
// the energy put in by scenes::sedov_blast.
Parameters<Sedov3> sedov_parameters(TimeStepping mode, double limiter = 4, bool wake_up = true) {
  Parameters<Sedov3> prm;
  prm.eos.gamma = 5.0 / 3.0;
  prm.physics = Physics{.energy = EnergyForm::asymmetric};
  prm.h.eta = 1.2;
  prm.time.courant = 0.2;
  prm.time.velocity_tolerance = 1e-3;
  prm.time.stepping = mode;
  prm.time.limiter = limiter;
  prm.time.wake_up = wake_up;
  return prm;
}

Simulation<Sedov3> sedov_simulation(int n, const Parameters<Sedov3>& prm, double* e0 = nullptr) {
  const Box<3> box = unit_box();
  auto blast = scenes::sedov_blast<Sedov3>(ics::cubic_lattice<3, double>(box, n), box, {}, prm.eos, 1.2);
  if (e0) *e0 = blast.total_energy;
  return Simulation<Sedov3>(std::move(blast.particles), prm, box);
}

struct SedovFigures {
  double worst_dE = 0;  ///< largest |E - E0|/E0 at the sampling times
  double R = 0, L1 = 0;
  long long updates = 0, steps = 0;
  double u_min_ratio = 1;  ///< smallest u / u0 of the cold gas (overshoot: u below its start)
};

/// The run to t_end, synchronised (and its energy sampled) every `sample`.
SedovFigures sedov_figures(int n, double t_end, const Parameters<Sedov3>& prm, double sample = 0.01) {
  double e0 = 0;
  auto sim = sedov_simulation(n, prm, &e0);
  SedovFigures f;
  const double u0 = scenes::SedovSetup{}.p0 / ((prm.eos.gamma - 1) * scenes::SedovSetup{}.rho0);
  for (double t = sample; t <= t_end + 1e-12; t += sample) {
    sim.advance_to(std::min(t, t_end));
    REQUIRE(sim.synchronised());
    f.worst_dE = std::max(f.worst_dE, std::abs(conserved(sim.particles()).total_energy() - e0) / e0);
  }
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) f.u_min_ratio = std::min(f.u_min_ratio, double(p.u[i]) / u0);
  const Box<3> box = unit_box();
  const Vec<3, double> centre = Vec<3, double>::Constant(0.5);
  const analytic::SedovTaylor exact(3, prm.eos.gamma, 1, 1);
  const double t = sim.state().time, dx = 1.0 / n;
  f.R = scenes::peak_radius(scenes::radial_profile(p, box, centre, 0.5 * dx, 0.5));
  f.L1 = scenes::sedov_l1_density(p, box, centre, exact, t, std::min(1.5 * exact.shock_radius(t), 0.5));
  f.updates = sim.state().particle_updates;
  f.steps = sim.state().step;
  return f;
}

/// Steps a run on bins block by block and calls check(sim, active count) after each.
template <class Scene, class Check>
void block_steps_to(Simulation<Scene>& sim, double t, Check&& check) {
  while (sim.state().time < t) {
    const auto before = sim.state().particle_updates;
    sim.step_towards(t);
    check(sim, sim.state().particle_updates - before);
  }
}

bool is_power_of_two(IntegerTime x) { return x > 0 && (x & (x - 1)) == 0; }

}  // namespace

TEST_CASE("time line: power-of-two steps on their own boundaries, the last tick lands exactly") {
  const TimeLine line{0.1, 0.3, 0.4};
  CHECK(line.time_at(0) == 0.1);
  CHECK(line.time_at(time_line_ticks) == 0.4);  // exactly, although 0.1 + 0.3 is not 0.4 in binary
  CHECK(line.span(0, time_line_ticks / 4) == 0.075);
  // the largest 0.3 / 2^b not above dt
  CHECK(bin_for(1.0, line, 0) == 0);
  CHECK(bin_for(0.3, line, 0) == 0);
  CHECK(bin_for(0.2999, line, 0) == 1);
  CHECK(bin_for(0.3 / 1024, line, 0) == 10);
  CHECK(bin_for(0.3 / 1025, line, 0) == 11);
  // a larger bin only where its boundaries include the tick
  CHECK(bin_for(1.0, line, bin_ticks(3)) == 3);
  CHECK(bin_for(1.0, line, bin_ticks(1)) == 1);
  CHECK(bin_for(0.01, line, bin_ticks(1)) == 5);
  // below one tick: not representable
  CHECK(bin_for(0.3 * std::ldexp(1.0, -time_bin_depth - 1), line, 0) == -1);
}

TEST_CASE("Sedov 3-D 16^3 to t = 0.1 on bins: energy to 2e-4, shock radius and L1(rho) within 1 % of global steps") {
  const auto global = sedov_figures(16, 0.1, sedov_parameters(TimeStepping::global));
  const auto bins = sedov_figures(16, 0.1, sedov_parameters(TimeStepping::bins));
  INFO("global: dE " << global.worst_dE << ", R " << global.R << ", L1 " << global.L1 << ", updates " << global.updates
                     << ", steps " << global.steps);
  INFO("bins:   dE " << bins.worst_dE << ", R " << bins.R << ", L1 " << bins.L1 << ", updates " << bins.updates
                     << ", steps " << bins.steps);
  CHECK(bins.worst_dE <= 2e-4);
  CHECK(std::abs(bins.R / global.R - 1) <= 0.01);
  CHECK(std::abs(bins.L1 / global.L1 - 1) <= 0.01);
  // the work: the cold gas outside the shock takes long steps
  CHECK(double(bins.updates) < 0.8 * double(global.updates));
}

TEST_CASE("Sedov on bins without the limiter and wake-up fails, with them it holds") {
  // Without the limiter the cold gas sits in the largest bin (its sound speed is 1e-3 of the
  // blast's signal speeds), here the whole run in one interval, while the shock runs into it: it
  // takes its step with the forces of its start and the shock's work on it is lost.
  const auto with = sedov_figures(12, 0.05, sedov_parameters(TimeStepping::bins), 0.05);
  SedovFigures without;
  bool unstable = false;
  try {
    without = sedov_figures(12, 0.05, sedov_parameters(TimeStepping::bins, 0, false), 0.05);
  } catch (const InstabilityError& e) {
    unstable = true;
    UNSCOPED_INFO("without the limiter: " << e.what());
  }
  INFO("with: dE " << with.worst_dE << ", u_min/u0 " << with.u_min_ratio << ", updates " << with.updates);
  INFO("without: dE " << without.worst_dE << ", u_min/u0 " << without.u_min_ratio << ", updates " << without.updates);
  CHECK(with.worst_dE <= 2e-4);
  CHECK(with.u_min_ratio > 0.5);
  CHECK((unstable || without.worst_dE > 10 * with.worst_dE || without.u_min_ratio < 0.5));
}

TEST_CASE("Sod 1-D on bins: L1(rho) within 5 % of global steps") {
  using scenes::ShockTubeDefaults;
  auto l1 = [](TimeStepping mode) {
    auto tube = ShockTubeDefaults::tube(scenes::sod_left, scenes::sod_right, 720, scenes::sod_gamma);
    auto prm = ShockTubeDefaults::parameters(scenes::sod_gamma);
    prm.time.stepping = mode;
    Simulation<ShockTubeDefaults::Scene> sim(tube.particles, prm, tube.box);
    sim.advance_to(0.15);
    REQUIRE(sim.state().time == 0.15);
    const analytic::ExactRiemann exact(tube.left, tube.right, scenes::sod_gamma);
    const auto& p = sim.particles();
    return analytic::riemann_l1(p.x.row(0), p.rho, p.v.row(0), p.p, exact, 0.15, 0.0, -0.4, 0.4).rho;
  };
  const double global = l1(TimeStepping::global), bins = l1(TimeStepping::bins);
  INFO("L1(rho): global " << global << ", bins " << bins);
  CHECK(std::abs(bins / global - 1) <= 0.05);
}

TEST_CASE("bins: steps are powers of two on their own boundaries, grow by one bin at most, and never empty") {
  auto sim = sedov_simulation(12, sedov_parameters(TimeStepping::bins));
  std::map<long long, double> last_step;  // by particle id
  std::map<int, long long> occupied;      // bin -> block steps in which it held particles
  bool emptied = false, entered_smaller = false, woken = false;
  std::vector<int> previous_bins;
  block_steps_to(sim, 0.03, [&](const Simulation<Sedov3>& s, long long active) {
    REQUIRE(active > 0);  // no block step for an empty bin
    const auto& b = s.bins();
    const auto& p = s.particles();
    if (!s.synchronised()) {
      std::vector<int> count(time_bin_depth + 1, 0);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const IntegerTime len = b.end[i] - b.begin[i];
        REQUIRE(b.end[i] > b.now);
        if (!is_power_of_two(len)) {  // cut short by the wake-up: ends on a boundary of a smaller bin
          woken = true;
          continue;
        }
        REQUIRE(b.begin[i] % len == 0);
        const int bin = time_bin_depth - int(std::countr_zero(static_cast<std::uint64_t>(len)));
        ++count[static_cast<std::size_t>(bin)];
        if (b.begin[i] == b.now) {  // a step that starts now: at most twice the one before
          const double step = b.step_of(i);
          const auto it = last_step.find(p.id[i]);
          if (it != last_step.end()) {
            CHECK(step <= 2 * it->second * (1 + 1e-12));
            entered_smaller = entered_smaller || step < 0.75 * it->second;
          }
          last_step[p.id[i]] = step;
        }
      }
      std::vector<int> bins_now;
      for (int k = 0; k <= time_bin_depth; ++k)
        if (count[static_cast<std::size_t>(k)] > 0) bins_now.push_back(k);
      for (int k : previous_bins)
        if (std::find(bins_now.begin(), bins_now.end(), k) == bins_now.end()) emptied = true;
      previous_bins = bins_now;
      for (int k : bins_now) ++occupied[k];
    } else {
      last_step.clear();  // the next interval's line has other lengths
      previous_bins.clear();
    }
    // the block step taken is the time to the earliest end
    CHECK(s.state().dt > 0);
  });
  CHECK(sim.state().time == 0.03);
  CHECK(occupied.size() >= 3);  // the blast, the shock and the cold gas in different bins
  CHECK(entered_smaller);       // a particle moved to a smaller bin (the shock reached it)
  CHECK(emptied);               // and some bin emptied while the run went on
  CHECK(woken);                 // the wake-up cut steps short
}

TEST_CASE("bins: a target time that is no bin boundary is reached exactly, all particles synchronised") {
  double e0 = 0;
  auto sim = sedov_simulation(10, sedov_parameters(TimeStepping::bins), &e0);
  auto ref = sedov_simulation(10, sedov_parameters(TimeStepping::global));
  const double t1 = 0.0123456789, t2 = 0.0200000001;
  sim.advance_to(t1);
  ref.advance_to(t1);
  CHECK(sim.state().time == t1);
  CHECK(sim.synchronised());
  // a target before the end of the current interval cannot be reached: refused
  sim.step_towards(t2);
  if (!sim.synchronised()) CHECK_THROWS_AS(sim.step_towards(sim.bins().line.t_end * 0.999), InputError);
  sim.advance_to(t2);
  ref.advance_to(t2);
  CHECK(sim.state().time == t2);
  CHECK(sim.synchronised());
  // the synchronised state is the global-step state up to the integration error, and conserves
  // the total energy E + u0 M
  const auto a = conserved(sim.particles()), b = conserved(ref.particles());
  CHECK(a.kinetic == Approx(b.kinetic).epsilon(0.02));
  CHECK(a.total_energy() == Approx(e0).epsilon(2e-4));
}

TEST_CASE("bins: dt_max caps every step and the interval, dt_min stops a run whose steps fall below it") {
  auto prm = sedov_parameters(TimeStepping::bins);
  prm.time.dt_max = 2e-3;  // above the blast's first steps, far below the cold gas's
  auto sim = sedov_simulation(10, prm);
  int intervals = 0;
  block_steps_to(sim, 0.01, [&](const Simulation<Sedov3>& s, long long) {
    if (s.synchronised()) {
      ++intervals;
      return;
    }
    CHECK(s.bins().line.length <= 2e-3);
    for (std::size_t i = 0; i < s.particles().size(); ++i) CHECK(s.bins().step_of(i) <= 2e-3);
  });
  CHECK(sim.state().time == 0.01);
  // the cold gas takes dt_max: one interval of dt_max each (the last may be split in two by the
  // landing rule when the time left comes out a rounding error above dt_max)
  CHECK(intervals >= 5);
  CHECK(intervals <= 6);

  auto floor = sedov_parameters(TimeStepping::bins);
  floor.time.dt_min = 1e-2;  // above the blast's own steps: the first bins are refused
  CHECK_THROWS_WITH(sedov_simulation(10, floor), Catch::Contains("dt_min"));
}

TEST_CASE("bins: results do not depend on the number of threads") {
#ifdef _OPENMP
  const int saved = omp_get_max_threads();
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    auto sim = sedov_simulation(16, sedov_parameters(TimeStepping::bins));  // 4096: the parallel loops run
    sim.advance_to(0.004);
    return sim.particles();
  };
  const auto one = run(1), two = run(2);
  omp_set_num_threads(saved);
  const auto diff = test::differing_fields(one, two);
  for (const auto& d : diff) UNSCOPED_INFO("field " << d << " differs");
  CHECK(diff.empty());
#else
  SUCCEED("built without OpenMP");
#endif
}

TEST_CASE("bins refuse a limiter below 2 with an InputError naming it") {
  auto prm = sedov_parameters(TimeStepping::bins, 1.5);
  CHECK_THROWS_WITH(prm.validate(), Catch::Contains("limiter"));
}

}  // namespace test_time_bins
