// needs: cli
// Individual time steps (issue 16), each problem run once with global steps and once on time bins
// (integrate/time_bins.hpp, limiter 4 with wake-up), in one process:
//   sedov   the 3-D Sedov blast of the sedov_blast example (its defaults: Wendland C4, eta 1.8,
//           Monaghan viscosity, asymmetric energy, C_cour 0.3, cubic lattice, periodic unit box,
//           E = 1, p0 = 1e-6) at each --n (particles per side), to --t-end (default 0.05);
//   evrard  the Evrard collapse of the evrard_collapse example (cubic spline, asymmetric energy,
//           self-gravity at theta 0.5) with about --n particles (default 10000), to --t-end
//           (default 0.8).
//
//   bench_time_bins [--problem sedov] [--n 32,64] [--t-end 0.05] [--threads 2] [--corrector 0]
//   bench_time_bins --problem evrard --n 10000 --t-end 0.8 --threads 2
//   bench_time_bins --problem evrard --n 1000 --modes bins --cfl 0.15 --limiter 2 --syncs 4
//
// The step choices can be varied for accuracy studies (bench/README.md, individual time steps):
// --cfl (C_cour, default 0.3), --limiter (the bins' limiter factor, default 4), --dt-max, --eta
// (evrard: the gravitational step factor, default the program's), --syncs K (advance to t_end in
// K equal parts, every particle synchronised at each, as at output times; default 1), --modes
// (global, bins or both).
//
// Per run one JSON line: n, N, time_steps, steps, particle_updates, wall_s, us_per_update,
// E_error (and R_shock, L1_rho for the Sedov blast); per n one line with the ratios global / bins
// of the updates and of the wall time, and the relative differences of R_shock and L1_rho (Sedov)
// or both energy errors (Evrard). Particle updates and energy errors are deterministic; the wall
// times mean something only on an otherwise idle machine.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "common/command_line.hpp"
#include "engine/program_scenes.hpp"
#include "problems/evrard.hpp"
#include "problems/sedov.hpp"
#include "sph/ics/lattice.hpp"
#include "sph/integrate/diagnostics.hpp"
#include "sph/reference/analytic/sedov.hpp"
#include "sph/simulation.hpp"

namespace {

using namespace sph;
using Scene = programs::ProgramScene<3, WendlandC4>;

struct Figures {
  long long steps = 0, updates = 0, N = 0;
  double wall = 0, R = 0, L1 = 0, E_error = 0;
};

/// The step choices of a run (the flags of main).
struct Choices {
  double corrector = 0, cfl = 0.3, limiter = 4, dt_max = std::numeric_limits<double>::infinity();
  std::optional<double> eta;
  int syncs = 1;
  template <class S>
  void apply(TimestepParams<S>& t, TimeStepping mode) const {
    t.courant = cfl;
    t.velocity_tolerance = corrector;
    t.limiter = limiter;
    t.dt_max = dt_max;
    t.stepping = mode;
  }
};

/// Advance to t_end in `syncs` equal parts (each end a synchronisation point).
template <class Sim>
void advance(Sim& sim, double t_end, int syncs) {
  for (int k = 1; k <= syncs; ++k) sim.advance_to(k == syncs ? t_end : t_end * k / syncs);
}

Figures run(int n, double t_end, TimeStepping mode, const Choices& ch) {
  Box<3, double> box;
  box.lo.setZero();
  box.hi.setOnes();
  box.periodic = {true, true, true};
  const scenes::SedovSetup setup;
  Parameters<Scene> prm;
  prm.physics = Physics{.energy = EnergyForm::asymmetric};
  prm.eos.gamma = 5.0 / 3.0;
  prm.h.eta = 1.8;
  ch.apply(prm.time, mode);
  auto blast = scenes::sedov_blast<Scene>(ics::cubic_lattice<3, double>(box, n), box, setup, prm.eos, 1.8);
  const double e0 = blast.total_energy;
  const auto t0 = std::chrono::steady_clock::now();
  Simulation<Scene> sim(std::move(blast.particles), prm, box);
  const long long u0 = sim.state().particle_updates;
  advance(sim, t_end, ch.syncs);
  Figures f;
  f.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.steps = sim.state().step;
  f.updates = sim.state().particle_updates - u0;
  const auto& p = sim.particles();
  const Vec<3, double> centre = Vec<3, double>::Constant(0.5);
  const analytic::SedovTaylor exact(3, prm.eos.gamma, setup.E, setup.rho0);
  f.R = scenes::peak_radius(scenes::radial_profile(p, box, centre, 0.5 / n, 0.5));
  f.L1 = scenes::sedov_l1_density(p, box, centre, exact, t_end, std::min(1.5 * exact.shock_radius(t_end), 0.5));
  f.E_error = (conserved(p).total_energy() - e0) / e0;
  f.N = static_cast<long long>(p.size());
  return f;
}

// The evrard_collapse example's scene (the engine library's, with div v for the bins' density
// prediction) and set-up (problems/evrard.hpp).
using GravityScene = programs::ProgramGravityScene<CubicSpline>;

Figures run_evrard(int n, double t_end, TimeStepping mode, const Choices& ch) {
  Parameters<GravityScene> prm;
  prm.physics.energy = EnergyForm::asymmetric;
  ch.apply(prm.time, mode);
  if (ch.eta) prm.gravity.eta = *ch.eta;
  auto gas = scenes::evrard_gas<GravityScene>(std::size_t(n), prm.h.eta);
  const Box<3, double> box = scenes::evrard_box();
  const auto t0 = std::chrono::steady_clock::now();
  Simulation<GravityScene> sim(std::move(gas), Collisionless<double>{}, prm, box);
  const double e0 = sim.totals().total_energy();
  const long long u0 = sim.state().particle_updates;
  advance(sim, t_end, ch.syncs);
  Figures f;
  f.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.steps = sim.state().step;
  f.updates = sim.state().particle_updates - u0;
  f.E_error = (sim.totals().total_energy() - e0) / std::abs(e0);
  f.N = static_cast<long long>(sim.particles().size());
  return f;
}

std::vector<int> parse_ints(const std::string& s) {
  std::vector<int> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) v.push_back(std::stoi(item));
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  sph::examples::CommandLine cl{"Sedov 3-D with global steps against time bins", "bench_time_bins"};
  std::string problem = "sedov", ns, modes = "global,bins";
  std::optional<double> t_end_flag;
  Choices ch;
  int threads = 0;
  cl.add("--problem", problem, "sedov or evrard").choices({"sedov", "evrard"}).show_default();
  cl.add("--n", ns, "comma separated: particles per side (sedov, default 32,64) or in all (evrard, default 10000)");
  cl.add("--t-end", t_end_flag, "end time (default 0.05 sedov, 0.8 evrard)").positive();
  cl.add("--threads", threads, "OpenMP threads (0: the default)");
  cl.add("--corrector", ch.corrector, "velocity corrector tolerance (0: off, the example's default)");
  cl.add("--cfl", ch.cfl, "Courant factor C_cour").range(1e-6, 1.0).show_default();
  cl.add("--limiter", ch.limiter, "the bins' limiter factor (0: off, else >= 2)").show_default();
  cl.add("--dt-max", ch.dt_max, "largest step").positive();
  cl.add("--eta", ch.eta, "evrard: gravitational step factor (default: the program's)").positive();
  cl.add("--syncs", ch.syncs, "synchronisation points: advance to t-end in this many equal parts").range(1, 1000000);
  cl.add("--modes", modes, "global, bins or both").choices({"global", "bins", "global,bins"}).show_default();
  if (auto exit_code = cl.parse(argc, argv)) return *exit_code;
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
#endif
  const bool evrard = problem == "evrard";
  if (ns.empty()) ns = evrard ? "10000" : "32,64";
  const double t_end = t_end_flag.value_or(evrard ? 0.8 : 0.05);
  try {
    for (int n : parse_ints(ns)) {
      Figures g, b;
      std::vector<TimeStepping> run_modes;
      if (modes != "bins") run_modes.push_back(TimeStepping::global);
      if (modes != "global") run_modes.push_back(TimeStepping::bins);
      for (TimeStepping mode : run_modes) {
        if (evrard) {
          const Figures f = run_evrard(n, t_end, mode, ch);
          std::printf(
              "{\"bench\": \"time_bins_evrard\", \"n\": %d, \"N\": %lld, \"time_steps\": \"%s\", \"t\": %g, "
              "\"steps\": %lld, \"particle_updates\": %lld, \"wall_s\": %.4g, \"us_per_update\": %.4g, "
              "\"E_error\": %.4g}\n",
              n, f.N, to_string(mode), t_end, f.steps, f.updates, f.wall, 1e6 * f.wall / double(f.updates), f.E_error);
          std::fflush(stdout);
          (mode == TimeStepping::global ? g : b) = f;
          continue;
        }
        const Figures f = run(n, t_end, mode, ch);
        std::printf(
            "{\"bench\": \"time_bins\", \"n\": %d, \"N\": %lld, \"time_steps\": \"%s\", \"t\": %g, \"steps\": %lld, "
            "\"particle_updates\": %lld, \"wall_s\": %.4g, \"us_per_update\": %.4g, \"R_shock\": %.6g, "
            "\"L1_rho\": %.6g, \"E_error\": %.4g}\n",
            n, f.N, to_string(mode), t_end, f.steps, f.updates, f.wall, 1e6 * f.wall / double(f.updates), f.R, f.L1,
            f.E_error);
        std::fflush(stdout);
        (mode == TimeStepping::global ? g : b) = f;
      }
      if (run_modes.size() < 2) continue;
      if (evrard) {
        std::printf(
            "{\"bench\": \"time_bins_evrard_ratio\", \"n\": %d, \"updates_global_over_bins\": %.4g, "
            "\"wall_global_over_bins\": %.4g, \"E_error_global\": %.4g, \"E_error_bins\": %.4g}\n",
            n, double(g.updates) / double(b.updates), g.wall / b.wall, g.E_error, b.E_error);
        continue;
      }
      std::printf(
          "{\"bench\": \"time_bins_ratio\", \"n\": %d, \"updates_global_over_bins\": %.4g, "
          "\"wall_global_over_bins\": %.4g, \"R_rel_diff\": %.3e, \"L1_rel_diff\": %.3e}\n",
          n, double(g.updates) / double(b.updates), g.wall / b.wall, b.R / g.R - 1, b.L1 / g.L1 - 1);
    }
  } catch (const sph::InputError& e) {
    std::fprintf(stderr, "bench_time_bins: error: %s\n", e.what());
    return 2;
  } catch (const sph::Error& e) {
    std::fprintf(stderr, "bench_time_bins: %s\n", e.what());
    return 3;
  }
  return 0;
}
