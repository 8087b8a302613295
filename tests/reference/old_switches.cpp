// Reference figures for tests/test_runtime_switches.cpp, produced with the OLD engine, in which
// the scheme (Physics) was a compile-time Scene argument: commit 790a6d9 (checked out at
// /work/baseline). Not built by CMake; compile and run by hand:
//   g++ -std=c++20 -O3 -march=native -fno-math-errno -fopenmp -isystem /usr/include/eigen3 \
//       -I/work/baseline/include tests/reference/old_switches.cpp -o /tmp/old_switches
//   /tmp/old_switches
// The set-up (lattice(), the figures, the runs) must stay identical to the test's.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <type_traits>
#include <vector>

#include "sph/kernels.hpp"
#include "sph/simulation.hpp"

using namespace sph;

namespace {
constexpr int n_side = 8;
constexpr int n_steps = 20;

/// 8^3 particles on a cubic lattice in the periodic unit cube, rho = 1, u = 1, with a velocity
/// field that has shear, v = 0.3 (sin 2 pi y, sin 2 pi z, sin 2 pi x), and a compression towards
/// the centre, v_d -= 0.2 sin(2 pi (x_d - 1/2)).
template <class P>
P lattice() {
  const double dx = 1.0 / n_side, twopi = 2 * std::numbers::pi;
  P p(std::size_t(n_side) * n_side * n_side);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    const int a = int(k) % n_side, b = int(k) / n_side % n_side, e = int(k) / (n_side * n_side);
    const Eigen::Vector3d x((a + 0.5) * dx, (b + 0.5) * dx, (e + 0.5) * dx);
    p.x.col(c) = x;
    Eigen::Vector3d v(0.3 * std::sin(twopi * x[1]), 0.3 * std::sin(twopi * x[2]), 0.3 * std::sin(twopi * x[0]));
    for (int d = 0; d < 3; ++d) v[d] -= 0.2 * std::sin(twopi * (x[d] - 0.5));
    p.v.col(c) = v;
    p.m[k] = dx * dx * dx;
    p.h[k] = 1.2 * dx;
    p.u[k] = 1.0;
  }
  return p;
}

/// The figures a wrong scheme would change, summed in the order of the particle ids (the
/// finder reorders the store).
struct Figures {
  long long steps;
  double time, sum_rho, sum_u, kinetic, sum_h, displacement, mean_alpha;
  long long corrections;
};

template <class Sim>
Figures figures(const Sim& sim) {
  const auto& p = sim.particles();
  const auto p0 = lattice<std::remove_cvref_t<decltype(p)>>();  // start positions, by id
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return p.id[i] < p.id[j]; });
  Figures f{sim.state().step, sim.state().time, 0, 0, 0, 0, 0, 0, sim.corrections()};
  for (const std::size_t i : order) {
    const auto c = static_cast<Eigen::Index>(i);
    f.sum_rho += p.rho[i];
    f.sum_u += p.u[i];
    f.kinetic += 0.5 * p.m[i] * p.v.col(c).squaredNorm();
    f.sum_h += p.h[i];
    f.displacement += sim.box().min_image(p.x.col(c) - p0.x.col(static_cast<Eigen::Index>(p.id[i]))).squaredNorm();
    if constexpr (Sim::F.alpha) f.mean_alpha += p.alpha[i];
  }
  if constexpr (Sim::F.alpha) f.mean_alpha /= double(p.size());
  return f;
}

template <Physics ph>
void run(const char* name) {
  using Sc = Scene<3, double, CubicSpline, IdealGas, ph, std::array<bool, 3>{true, true, true}>;
  Parameters<Sc> prm;
  prm.eos.gamma = 5.0 / 3.0;
  prm.force.conductivity.alpha_u = 1;  // the old defaults, used only where ph says so
  prm.force.xsph.epsilon = 0.5;
  Box<3> box;
  box.periodic = {true, true, true};
  Simulation<Sc> sim(lattice<typename Sc::Particles>(), prm, box);
  for (int s = 0; s < n_steps; ++s) sim.step();
  const Figures f = figures(sim);
  std::printf("    {\"%s\", %lld, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %lld},\n", name, f.steps, f.time,
              f.sum_rho, f.sum_u, f.kinetic, f.sum_h, f.displacement, f.mean_alpha, f.corrections);
}
}  // namespace

int main() {
  std::printf("// {case, steps, time, sum rho, sum u, kinetic, sum h, sum |x - x0|^2, mean alpha, corrections}\n");
  run<Physics{.viscosity_switch = ViscositySwitch::none}>("none");
  run<Physics{.viscosity_switch = ViscositySwitch::balsara}>("balsara");
  run<Physics{.viscosity_switch = ViscositySwitch::morris_monaghan}>("morris_monaghan");
  run<Physics{.viscosity_switch = ViscositySwitch::cullen_dehnen}>("cullen_dehnen");
  run<Physics{.viscosity = false}>("inviscid");
  run<Physics{.conductivity = true, .xsph = true, .energy = EnergyForm::asymmetric}>("conductivity_xsph_asymmetric");
}
