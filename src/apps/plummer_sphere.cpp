// needs: io cli scenes-3d-gravity
// A Plummer sphere of collisionless particles in equilibrium (Henon units: G = M = 1,
// E = -1/4, scale a = 3 pi/16; Aarseth, Henon & Wielen 1974, A&A 37, 183), self-gravity on the
// octree with a Plummer-equivalent softening epsilon (gravity/). The velocities of the sample
// are scaled so that 2K = |W| (W of the softened law by direct summation for n <= 20000, else
// by the tree at theta 0.3). Writes DIR/lagrangian.csv (t, r_10, r_50, r_90, 2K/|W|, E) at
// each output and the snapshots; the JSON line adds the largest relative change of the 10, 50,
// 90 % Lagrangian radii and of the virial ratio from 1 over the outputs.
//
//   plummer_sphere --n 10000 --t-end 10 --snapshots 20 --out output/plummer
//   plummer_sphere --restart output/plummer/snapshot_0010.hdf5 --t-end 10 --out output/plummer
//   plummer_sphere --n 10000 --t-end 10 --time-steps bins       each particle its own step
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "common/gravity_run.hpp"
#include "engine/program_scenes.hpp"
#include "problems/plummer.hpp"

namespace {

using namespace sph;
using namespace sph::examples;
// The engine library's compiled gravity scene (src/engine): with no gas particles its hydro
// fields stay empty.
using GravityScene = programs::ProgramGravityScene<CubicSpline>;
const std::string program = "plummer_sphere";

std::array<double, 3> lagrangian(const Collisionless<double>& s) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double M = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    c += s.m[i] * s.x.col(Eigen::Index(i));
    M += s.m[i];
  }
  c /= M;
  std::vector<std::pair<double, double>> r(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) r[i] = {(s.x.col(Eigen::Index(i)) - c).norm(), s.m[i]};
  std::sort(r.begin(), r.end());
  std::array<double, 3> out{};
  const double f[3] = {0.1, 0.5, 0.9};
  double acc = 0;
  std::size_t k = 0;
  for (const auto& [ri, mi] : r) {
    acc += mi;
    while (k < 3 && acc >= f[k] * M) out[k++] = ri;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine cl{"Plummer sphere of collisionless particles under self-gravity", program};
  GravityFlags f;
  f.t_end = 10;
  f.snapshots = 10;
  double eps = 0.01, eta = 0.2;
  add_gravity_flags(cl, f);
  cl.add("--eps", eps, "Plummer-equivalent softening").positive();
  cl.add("--eta", eta, "gravitational time-step factor, dt <= eta sqrt(eps/|a|)").range(1e-6, 1.0);
  if (auto exit_code = cl.parse(argc, argv)) return *exit_code;
#ifdef _OPENMP
  if (f.threads > 0) omp_set_num_threads(f.threads);
#endif
  try {
    if (!f.out.empty())
      if (const auto why = prepare_output_dir(f.out); !why.empty()) {
        std::fprintf(stderr, "%s: error: --out: %s\n", program.c_str(), why.c_str());
        return bad_input;
      }
    Parameters<GravityScene> prm;
    apply_params(prm.gravity, f);
    apply_params(prm.time, f);
    prm.gravity.epsilon = eps;
    prm.gravity.eta = eta;
    Box<3> box;  // the gas box (there is no gas): any open box
    box.lo.setConstant(-1);
    box.hi.setConstant(1);
    std::optional<Simulation<GravityScene>> sim;
    double E0 = 0;
    if (!f.restart.empty()) {
      auto [restarted, e0] = restart_gravity<GravityScene>(program, f.restart, prm);
      E0 = e0;
      sim.emplace(std::move(restarted));
      std::printf("%s: restarted from %s at t = %g\n", program.c_str(), f.restart.c_str(), sim->state().time);
    } else {
      sim.emplace(GravityScene::Particles{}, scenes::plummer_stars<GravityScene::Kernel>(std::size_t(f.n), f.seed, eps),
                  prm, box);
      E0 = sim->totals().total_energy();
    }
    std::array<double, 3> r0 = lagrangian(sim->collisionless());
    double worst_r = 0, worst_q = 0;
    const auto record = [&](const Simulation<GravityScene>& s, int k) {
      const auto c = s.totals();
      const auto r = lagrangian(s.collisionless());
      const double q = 2 * c.kinetic / std::abs(c.potential);
      for (int i = 0; i < 3; ++i) worst_r = std::max(worst_r, std::abs(r[std::size_t(i)] / r0[std::size_t(i)] - 1));
      worst_q = std::max(worst_q, std::abs(q - 1));
      std::ofstream csv(std::filesystem::path(f.out) / "lagrangian.csv", k == 0 ? std::ios::trunc : std::ios::app);
      if (k == 0) csv << "t,r10,r50,r90,virial,E\n";
      char line[256];
      std::snprintf(line, sizeof line, "%.6g,%.8g,%.8g,%.8g,%.8g,%.12g\n", s.state().time, r[0], r[1], r[2], q,
                    c.total_energy());
      csv << line;
    };
    return run_gravity<GravityScene>(program, f, *sim, E0, record, [&](const Simulation<GravityScene>& s, JsonLine& j) {
      const auto r = lagrangian(s.collisionless());
      const auto c = s.totals();
      j.add("eps", eps).add("r10", r[0]).add("r50", r[1]).add("r90", r[2]);
      j.add("virial", 2 * c.kinetic / std::abs(c.potential));
      j.add("lagrangian_max_change", worst_r).add("virial_max_deviation", worst_q);
    });
  } catch (const InstabilityError& e) {
    std::fprintf(stderr, "%s: unstable: %s\n", program.c_str(), e.what());
    return 3;
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), e.what());
    return bad_input;
  }
}
