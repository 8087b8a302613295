#pragma once
// What the self-gravity example programs (plummer_sphere, evrard_collapse) share:
//   - the flags --n --t-end --theta --criterion --out --snapshots --threads --restart;
//   - the run: K outputs evenly spaced up to t-end (steps shortened to land on them), at each a
//     program-specific record (profiles, Lagrangian radii) and a restart file
//     DIR/restart_NNNN.bin holding the whole state (every gas field, the collisionless
//     particles, the RunState, E0) in full precision, from which --restart continues the run
//     bit-identically (the HDF5 snapshots do not hold collisionless particles yet);
//   - the JSON line at the end: n, t, steps, wall_s, E0, E_error = (E - E0)/|E0|, and extras.
#include <CLI/CLI.hpp>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "cli.hpp"
#include "hydro_run.hpp"
#include "sph/core/errors.hpp"
#include "sph/gravity/collisionless.hpp"
#include "sph/simulation.hpp"

namespace sph::examples {

struct GravityFlags {
  long long n = 10000;
  double t_end = 1;
  double theta = 0.5;
  std::string criterion = "geometric";
  double alpha = 0.0025;
  std::string out;
  int snapshots = 4;
  int threads = 0;
  std::string restart;
  unsigned long long seed = 1;
};

inline void add_gravity_flags(CLI::App& app, GravityFlags& f) {
  app.add_option("--n", f.n, "number of particles")->check(CLI::Range(8LL, 1LL << 40));
  app.add_option("--t-end", f.t_end, "end time")->check(CLI::PositiveNumber);
  app.add_option("--theta", f.theta, "opening angle of the geometric criterion, in (0, 1]")
      ->check(CLI::Range(1e-6, 1.0));
  app.add_option("--criterion", f.criterion, "opening criterion: geometric or relative")
      ->check(CLI::IsMember({"geometric", "relative"}));
  app.add_option("--alpha", f.alpha, "tolerance of the relative criterion")->check(CLI::PositiveNumber);
  app.add_option("--out", f.out, "output directory");
  app.add_option("--snapshots", f.snapshots, "number of outputs up to t-end")->check(CLI::Range(0, 100000));
  app.add_option("--threads", f.threads, "OpenMP threads (0: the default)")->check(CLI::Range(0, 4096));
  app.add_option("--restart", f.restart, "continue from DIR/restart_NNNN.bin")->check(CLI::ExistingFile);
  app.add_option("--seed", f.seed, "random seed of the initial conditions");
}

inline void apply_params(GravityParams<double>& g, const GravityFlags& f) {
  g.theta = f.theta;
  g.criterion = f.criterion == "relative" ? OpeningCriterion::relative : OpeningCriterion::geometric;
  g.alpha = f.alpha;
}

namespace detail {
constexpr char restart_magic[8] = {'S', 'P', 'H', 'G', 'R', 'V', '0', '1'};

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void get(std::istream& i, T& v, const std::string& file) {
  if (!i.read(reinterpret_cast<char*>(&v), sizeof v)) throw InputError(message(file, ": truncated restart file"));
}
template <class T>
void put_field(std::ostream& o, const std::vector<T>& v) {
  put(o, std::uint64_t(v.size()));
  o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}
template <class S, int D>
void put_field(std::ostream& o, const VecArray<D, S>& v) {
  put(o, std::uint64_t(v.cols()));
  o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(std::size_t(v.size()) * sizeof(S)));
}
template <class T>
void get_field(std::istream& i, std::vector<T>& v, const std::string& file, std::string_view name) {
  std::uint64_t n = 0;
  get(i, n, file);
  if (n != v.size()) throw InputError(message(file, ": field '", name, "' has ", n, " entries, expected ", v.size()));
  if (!i.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T))))
    throw InputError(message(file, ": truncated in field '", name, "'"));
}
template <class S, int D>
void get_field(std::istream& i, VecArray<D, S>& v, const std::string& file, std::string_view name) {
  std::uint64_t n = 0;
  get(i, n, file);
  if (n != std::uint64_t(v.cols()))
    throw InputError(message(file, ": field '", name, "' has ", n, " entries, expected ", v.cols()));
  if (!i.read(reinterpret_cast<char*>(v.data()), std::streamsize(std::size_t(v.size()) * sizeof(S))))
    throw InputError(message(file, ": truncated in field '", name, "'"));
}
}  // namespace detail

/// Write the whole state of a gravity run (see the header) to `file`.
template <class Scene>
void write_gravity_restart(const std::string& file, const Simulation<Scene>& sim, double E0) {
  std::ofstream o(file, std::ios::binary);
  if (!o) throw InputError(message("cannot write '", file, "'"));
  o.write(detail::restart_magic, sizeof detail::restart_magic);
  detail::put(o, std::uint32_t(sizeof(typename Scene::Scalar)));
  RunState st = sim.state();
  RunState::for_each_member(st, [&](std::string_view, auto& v) { detail::put(o, v); });
  detail::put(o, E0);
  const auto& p = sim.particles();
  detail::put(o, std::uint64_t(p.size()));
  p.for_each_field([&](std::string_view, const auto& f) { detail::put_field(o, f); });
  const auto& s = sim.collisionless();
  detail::put(o, std::uint64_t(s.size()));
  detail::put_field(o, s.x);
  detail::put_field(o, s.v);
  detail::put_field(o, s.a);
  detail::put_field(o, s.m);
  detail::put_field(o, s.eps);
  detail::put_field(o, s.phi);
  detail::put_field(o, s.id);
  if (!o) throw InputError(message("writing '", file, "' failed"));
}

template <class Scene>
struct GravityRestart {
  typename Scene::Particles gas;
  Collisionless<typename Scene::Scalar> stars;
  RunState state;
  double E0 = 0;
};

/// Read what write_gravity_restart wrote; an InputError names the file and what is wrong.
template <class Scene>
GravityRestart<Scene> read_gravity_restart(const std::string& file) {
  std::ifstream i(file, std::ios::binary);
  if (!i) throw InputError(message("cannot read '", file, "'"));
  char magic[8];
  if (!i.read(magic, 8) || std::memcmp(magic, detail::restart_magic, 8) != 0)
    throw InputError(message(file, ": not a restart file of the gravity programs"));
  std::uint32_t ss = 0;
  detail::get(i, ss, file);
  if (ss != sizeof(typename Scene::Scalar))
    throw InputError(message(file, ": written with a ", 8 * ss, "-bit scalar, this program uses ",
                             8 * sizeof(typename Scene::Scalar)));
  GravityRestart<Scene> r;
  RunState::for_each_member(r.state, [&](std::string_view, auto& v) { detail::get(i, v, file); });
  detail::get(i, r.E0, file);
  std::uint64_t n = 0;
  detail::get(i, n, file);
  r.gas.resize(std::size_t(n));
  r.gas.for_each_field([&](std::string_view name, auto& f) { detail::get_field(i, f, file, name); });
  detail::get(i, n, file);
  r.stars.resize(std::size_t(n));
  detail::get_field(i, r.stars.x, file, "x");
  detail::get_field(i, r.stars.v, file, "v");
  detail::get_field(i, r.stars.a, file, "a");
  detail::get_field(i, r.stars.m, file, "m");
  detail::get_field(i, r.stars.eps, file, "eps");
  detail::get_field(i, r.stars.phi, file, "phi");
  detail::get_field(i, r.stars.id, file, "id");
  return r;
}

/// Run to flags.t_end with flags.snapshots outputs evenly spaced in [0, t_end] (after the start
/// or the restart time), calling record(sim, k) and writing DIR/restart_k.bin at each; prints
/// a progress line per output and the JSON line at the end, with `extra` adding to it.
template <class Scene>
int run_gravity(const std::string& program, const GravityFlags& f, Simulation<Scene>& sim, double E0,
                const std::function<void(const Simulation<Scene>&, int)>& record,
                const std::function<void(const Simulation<Scene>&, JsonLine&)>& extra) {
  const auto wall0 = std::chrono::steady_clock::now();
  const int K = std::max(f.snapshots, 1);
  const auto n = sim.particles().size() + sim.collisionless().size();
  if (sim.state().time == 0 && !f.out.empty()) record(sim, 0);
  for (int k = 1; k <= K; ++k) {
    const double t = f.t_end * k / K;
    if (t <= sim.state().time) continue;
    sim.advance_to(t);
    const double E = sim.totals().total_energy();
    std::printf("%s: t = %.4g, %lld steps, E = %.10g, (E - E0)/|E0| = %.3e\n", program.c_str(), sim.state().time,
                (long long)sim.state().step, E, (E - E0) / std::abs(E0));
    std::fflush(stdout);
    if (!f.out.empty() && f.snapshots > 0) {
      record(sim, k);
      char name[64];
      std::snprintf(name, sizeof name, "restart_%04d.bin", k);
      write_gravity_restart((std::filesystem::path(f.out) / name).string(), sim, E0);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double E = sim.totals().total_energy();
  JsonLine j;
  j.add("program", program).add("n", n).add("t", sim.state().time).add("steps", (long long)sim.state().step);
  j.add("wall_s", wall).add("E0", E0).add("E_error", (E - E0) / std::abs(E0)).add("theta", f.theta);
  j.add("criterion", f.criterion);
#ifdef _OPENMP
  j.add("threads", omp_get_max_threads());
#else
  j.add("threads", 1);
#endif
  extra(sim, j);
  std::printf("%s\n", j.str().c_str());
  return 0;
}

}  // namespace sph::examples
