// needs: io cli scenes-3d-gravity
// The Evrard collapse (Evrard 1988, MNRAS 235, 911): a cold gas sphere M = R = G = 1 of
// density rho = 1/(2 pi r), u = 0.05, gamma = 5/3, at rest, collapsing under its own gravity
// (gravity/: kernel softening with the gas's h and its softening-gradient term). Particles on a
// cubic lattice stretched radially (ics/spheres.hpp). Writes at each output
// DIR/profile_NNNN.csv, the radial profiles of rho, v_r, p and the entropy p/rho^gamma
// (mass-weighted means in 40 logarithmic shells from r = 0.01 to 2; t = 0.8 is the
// literature's comparison time), and the snapshots.
//
//   evrard_collapse --n 10000 --t-end 3 --snapshots 15 --out output/evrard
//   evrard_collapse --n 10000 --t-end 0.8 --time-steps bins     individual time steps (the default
//                   is global: on bins the energy error is that of each particle's own steps,
//                   bench/README.md, individual time steps)
#include <cmath>
#include <cstdio>
#include <fstream>

#include "common/gravity_run.hpp"
#include "engine/program_scenes.hpp"
#include "problems/evrard.hpp"

namespace {

using namespace sph;
using namespace sph::examples;
// The engine library's gravity scene (compiled once, the one `sph run` runs): it stores div v,
// with which the time bins predict the density and h of the inactive particles.
using GravityScene = programs::ProgramGravityScene<CubicSpline>;
const std::string program = "evrard_collapse";

void write_profile(const Simulation<GravityScene>& sim, const std::filesystem::path& file, double gamma) {
  constexpr int nb = 40;
  const double r0 = 0.01, r1 = 2;
  std::vector<double> m(nb, 0), rho(nb, 0), vr(nb, 0), p(nb, 0), A(nb, 0);
  const auto& g = sim.particles();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d x = g.x.col(Eigen::Index(i)), v = g.v.col(Eigen::Index(i));
    const double r = x.norm();
    if (!(r > r0 && r < r1)) continue;
    const int b = std::min(nb - 1, int(nb * std::log(r / r0) / std::log(r1 / r0)));
    const double w = g.m[i];
    m[std::size_t(b)] += w;
    rho[std::size_t(b)] += w * g.rho[i];
    vr[std::size_t(b)] += w * x.dot(v) / r;
    p[std::size_t(b)] += w * g.p[i];
    A[std::size_t(b)] += w * g.p[i] / std::pow(g.rho[i], gamma);
  }
  std::ofstream csv(file);
  csv << "# t = " << sim.state().time << "\nr,rho,v_r,p,entropy,mass\n";
  for (int b = 0; b < nb; ++b) {
    const auto k = std::size_t(b);
    if (!(m[k] > 0)) continue;
    const double rc = r0 * std::pow(r1 / r0, (b + 0.5) / nb);
    char line[256];
    std::snprintf(line, sizeof line, "%.6g,%.8g,%.8g,%.8g,%.8g,%.6g\n", rc, rho[k] / m[k], vr[k] / m[k], p[k] / m[k],
                  A[k] / m[k], m[k]);
    csv << line;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine cl{"Evrard collapse of a cold self-gravitating gas sphere", program};
  GravityFlags f;
  f.t_end = 3;
  f.snapshots = 15;
  add_gravity_flags(cl, f);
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
    // du_i from P_i alone (Springel & Hernquist 2002, the grad-h form's own energy equation):
    // the symmetric form's 1/2 (P_i + P_j) lets the hot core drive the cold, expanding outer
    // shell's u through zero after the bounce (physics/options.hpp).
    prm.physics.energy = EnergyForm::asymmetric;
    Box<3> box;  // open; large enough for the outer layers thrown out after the bounce
    box.lo.setConstant(-20);
    box.hi.setConstant(20);
    std::optional<Simulation<GravityScene>> sim;
    double E0 = 0;
    if (!f.restart.empty()) {
      auto [restarted, e0] = restart_gravity<GravityScene>(program, f.restart, prm);
      E0 = e0;
      sim.emplace(std::move(restarted));
      std::printf("%s: restarted from %s at t = %g\n", program.c_str(), f.restart.c_str(), sim->state().time);
    } else {
      sim.emplace(scenes::evrard_gas<GravityScene>(std::size_t(f.n), prm.h.eta), Collisionless<double>{}, prm, box);
      E0 = sim->totals().total_energy();
    }
    const double gamma = prm.eos.gamma;
    const auto record = [&](const Simulation<GravityScene>& s, int k) {
      char name[64];
      std::snprintf(name, sizeof name, "profile_%04d.csv", k);
      write_profile(s, std::filesystem::path(f.out) / name, gamma);
    };
    return run_gravity<GravityScene>(program, f, *sim, E0, record, [&](const Simulation<GravityScene>& s, JsonLine& j) {
      const auto c = s.totals();
      j.add("K", c.kinetic).add("U", c.internal).add("W", c.potential);
    });
  } catch (const InstabilityError& e) {
    std::fprintf(stderr, "%s: unstable: %s\n", program.c_str(), e.what());
    return 3;
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), e.what());
    return bad_input;
  }
}
