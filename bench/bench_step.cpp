// needs: cli
// Cost of one whole SPH step (issue 4): leapfrog kick-drift-kick with everything a 3-D adiabatic
// hydro run does per step: drift, octree rebuild (which reorders the store along the curve),
// density and h by Newton-Raphson with grad-h, velocity divergence and curl, the Cullen-Dehnen
// viscosity switch, the force loop (pressure, viscosity, du/dt, signal velocity), the closing
// kick, the EOS, the CFL step and the guards.
//
//   bench_step [--n 1e4,1e5,1e6] [--threads 1,2] [--steps 5] [--neighbours 57,93]
//
// The box: the periodic unit cube, a cubic lattice of round(n^(1/3)) per side with every
// coordinate jittered by up to 10 % of the spacing, random velocities up to 5 % of the sound
// speed (so that the viscosity and switch do real work), u = 1, gamma = 5/3, equal masses
// (rho0 = 1), the cubic spline with h = eta dx, eta = (3 N_ngb / 4 pi)^(1/3) / 2, which puts
// N_ngb neighbours inside the support 2h on the lattice; since h then adapts to the
// kernel-estimated density, eta is rescaled after the set-up until the neighbours counted within
// 2 h_i are within 2 % of N_ngb (--neighbours).
//
// Every (n, threads, neighbours) runs in a child process of its own (fork) so that its peak
// memory is its own: bytes_per_particle = (peak resident set - resident set at the child's
// start) / N, which counts the store, the octree and the engine's work arrays; with
// --keep-last-good 1 also the engine's in-memory copy of the last good state
// (Parameters::keep_last_good, off by default as in the engine). The parent never enters an
// OpenMP region, so the children start with a fresh thread pool.
// The time of a step is its wall time; the figure is the median over --steps steps (the first
// evaluation, in the constructor, is not counted). One JSON object per line on stdout with
// n, threads, neighbours_mean (neighbours within 2 h_i of the final state, i itself included),
// us_per_particle_step, ns_per_neighbour, bytes_per_particle and the rest; a table on stderr.
// Run it alone on the machine: another process on a core doubles the figures.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "build_info.hpp"
#include "common/command_line.hpp"
#include "sph/core/errors.hpp"
#include "sph/ics/lattice.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/simulation.hpp"

namespace {

constexpr sph::Physics physics{.viscosity_switch = sph::ViscositySwitch::cullen_dehnen,
                               .energy = sph::EnergyForm::asymmetric};
using Scene = sph::Scene<3, double, sph::CubicSpline, sph::IdealGas, sph::fields_for(physics, true)>;
using Store = Scene::Particles;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// A field of /proc/self/status in bytes ("VmRSS", "VmHWM"); 0 where /proc is missing.
double status_bytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return 1024.0 * std::stod(line.substr(key.size() + 1));
  return 0;
}

struct Config {
  long long n = 0;
  int threads = 1;
  double neighbours = 57;
  int steps = 5;
  std::uint64_t seed = 1;
  bool keep_last_good = false;
};

double eta_for(double neighbours) { return 0.5 * std::cbrt(3 * neighbours / (4 * std::numbers::pi)); }

Store jittered_lattice(const Config& c, int side, const sph::Box<3>& box, double eta) {
  const double dx = 1.0 / side, gamma = 5.0 / 3.0, u0 = 1.0;
  const double cs = std::sqrt(gamma * (gamma - 1) * u0);
  auto x = sph::ics::cubic_lattice<3, double>(box, side);
  const std::size_t N = static_cast<std::size_t>(x.cols());
  Store p(N);
  std::mt19937_64 rng(c.seed);
  std::uniform_real_distribution<double> jitter(-0.1 * dx, 0.1 * dx), vel(-0.05 * cs, 0.05 * cs);
  for (std::size_t i = 0; i < N; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    for (int d = 0; d < 3; ++d) {
      double xd = x(d, k) + jitter(rng);
      if (xd < 0) xd += 1;
      if (xd >= 1) xd -= 1;
      p.x(d, k) = xd;
      p.v(d, k) = vel(rng);
    }
    p.m[i] = 1.0 / double(N);
    p.h[i] = eta * dx;
    p.u[i] = u0;
    p.id[i] = static_cast<long long>(i);
  }
  return p;
}

// One measurement; runs in the child. Prints its JSON line and returns the exit status.
int measure(const Config& c) {
#ifdef _OPENMP
  omp_set_num_threads(c.threads);
#endif
  const double rss0 = status_bytes("VmRSS");
  const int side = std::max(2, int(std::lround(std::cbrt(double(c.n)))));
  sph::Box<3> box;
  box.periodic = {true, true, true};

  sph::Parameters<Scene> prm;
  prm.physics = physics;
  prm.eos.gamma = 5.0 / 3.0;
  prm.h.eta = eta_for(c.neighbours);
  prm.force.viscosity = {1.0, 2.0, 0.01};
  prm.time.courant = 0.3;
  prm.keep_last_good = c.keep_last_good;

  // h adapts to the kernel-estimated density, so the lattice's eta gives a few per cent more or
  // fewer neighbours than asked: rescale eta by (asked / counted)^(1/3) until the count is
  // within 2 % (at most three set-ups; only the steps after the last one are timed).
  // (counted per thread, without an array per particle, which would show in the peak memory)
  auto neighbours_of = [](const sph::Simulation<Scene>& s) {
    std::vector<long long> per_thread(1024, 0);
    std::atomic<int> next{0};
    s.finder().for_all_spans(
        sph::CubicSpline<3, double>::support, sph::Query::gather, [&] { return next++; },
        [&](int t, const sph::NeighbourSpan<3, double>& span) {
      per_thread[static_cast<std::size_t>(t)] += static_cast<long long>(span.count);
        });
    long long total = 0;
    for (long long k : per_thread) total += k;
    return double(total) / double(s.particles().size());
  };
  double t0 = now();
  std::optional<sph::Simulation<Scene>> sim;
  sim.emplace(jittered_lattice(c, side, box, prm.h.eta), prm, box);
  for (int k = 0; k < 3; ++k) {
    const double counted = neighbours_of(*sim);
    if (std::abs(counted / c.neighbours - 1) <= 0.02) break;
    prm.h.eta *= std::cbrt(c.neighbours / counted);
    sim.reset();  // before the new store exists, so that the peak memory is one run's
    t0 = now();
    sim.emplace(jittered_lattice(c, side, box, prm.h.eta), prm, box);
  }
  const double setup_s = now() - t0;
  const std::size_t N = sim->particles().size();

  std::vector<double> times;
  for (int s = 0; s < c.steps; ++s) {
    const double ts = now();
    sim->step();
    times.push_back(now() - ts);
  }
  const double peak = status_bytes("VmHWM");
  std::vector<double> sorted = times;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.size() % 2 ? sorted[sorted.size() / 2]
                                          : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);

  const double mean = neighbours_of(*sim);  // of the final state

  int threads_used = 1;
#ifdef _OPENMP
  threads_used = omp_get_max_threads();
#endif
  const double us = 1e6 * median / double(N);
  const double bytes = peak > rss0 ? (peak - rss0) / double(N) : 0.0;
  std::printf(
      "{\"program\": \"bench_step\", \"n\": %zu, \"n_requested\": %lld, \"threads\": %d, \"steps\": %d, "
      "\"neighbours_target\": %.6g, \"neighbours_mean\": %.6g, \"eta\": %.6g, \"us_per_particle_step\": %.6g, "
      "\"ns_per_neighbour\": %.6g, \"step_s_median\": %.6g, \"step_s_min\": %.6g, \"step_s_max\": %.6g, "
      "\"setup_s\": %.6g, \"keep_last_good\": %d, \"bytes_per_particle\": %.6g, \"store_bytes_per_particle\": %zu, "
      "\"finder_bytes_per_particle\": %.6g, \"kernel\": \"%s\", \"physics\": \"adiabatic, grad-h, Monaghan viscosity + "
      "Cullen-Dehnen switch\", %s}\n",
      N, c.n, threads_used, c.steps, c.neighbours, mean, prm.h.eta, us, 1e3 * us / mean, median, sorted.front(),
      sorted.back(), setup_s, c.keep_last_good ? 1 : 0, bytes, Store::bytes_per_particle(),
      double(sim->finder().bytes_total()) / double(N), sph::CubicSpline<3, double>::name,
      bench::build_json_members().c_str());
  std::fflush(stdout);
  std::fprintf(stderr, "%10zu %8d %12.1f %12.3f %14.1f %14.0f %10.3f\n", N, threads_used, mean, us, 1e3 * us / mean,
               bytes, median);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  sph::examples::CommandLine cl{
      "Time per particle per SPH step: 3-D periodic box, cubic spline, adiabatic hydro with viscosity", "bench_step"};
  std::vector<double> ns{1e4, 1e5, 1e6};
  std::vector<int> threads{1, 2};
  std::vector<double> neighbours{57, 93};
  int steps = 5;
  std::uint64_t seed = 1;
  cl.add("--n", ns, "particle counts (each rounded to a cube, side round(n^(1/3)))").delimiter(',').range(8.0, 1e9);
  std::string simd;
  cl.add("--simd", simd,
         "instruction set of the neighbour filter (AVX2, SSE4, EMU128, ...; default: the best this CPU runs)");
  cl.add("--threads", threads, "OpenMP thread counts").delimiter(',').range(1, 1024);
  cl.add("--steps", steps, "timed steps per measurement (the median is reported)").range(1, 100000).show_default();
  cl.add("--neighbours", neighbours, "mean neighbours within 2h on the lattice").delimiter(',').range(8.0, 2000.0);
  bool keep_last_good = sph::Parameters<Scene>{}.keep_last_good;
  cl.add("--keep-last-good", keep_last_good,
         "1: the engine keeps a copy of the last good state to return to on an instability (the "
         "memory it costs shows in bytes_per_particle); 0: without it, the engine's default")
      .show_default();
  cl.add("--seed", seed, "random seed of the jitter and velocities").show_default();
  if (auto exit_code = cl.parse(argc, argv)) return *exit_code;
  if (!bench::choose_simd(simd, "bench_step")) return 2;
  std::printf("%s\n", bench::build_line().c_str());

  std::fprintf(stderr, "%10s %8s %12s %12s %14s %14s %10s\n", "N", "threads", "neighbours", "us/part/step",
               "ns/neighbour", "bytes/part", "step [s]");
  int status = 0;
  for (double nb : neighbours)
    for (double n : ns)
      for (int t : threads) {
        const Config c{static_cast<long long>(std::llround(n)), t, nb, steps, seed, keep_last_good};
        std::fflush(stdout);
        std::fflush(stderr);
        const pid_t pid = fork();
        if (pid < 0) {
          std::perror("bench_step: fork");
          return 1;
        }
        if (pid == 0) {
          int rc = 1;
          try {
            rc = measure(c);
          } catch (const sph::Error& e) {
            std::fprintf(stderr, "bench_step: n = %lld, threads = %d, neighbours = %g: %s\n", c.n, c.threads,
                         c.neighbours, e.what());
          }
          std::fflush(stdout);
          std::fflush(stderr);
          _exit(rc);
        }
        int ws = 0;
        waitpid(pid, &ws, 0);
        if (!WIFEXITED(ws) || WEXITSTATUS(ws) != 0) {
          std::fprintf(stderr, "bench_step: the measurement n = %lld, threads = %d, neighbours = %g failed\n", c.n, t,
                       nb);
          status = 1;
        }
      }
  return status;
}
