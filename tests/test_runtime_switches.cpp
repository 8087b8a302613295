// The scheme became a run-time choice (Parameters::physics, alpha_u > 0 for conductivity,
// epsilon > 0 for XSPH) in one compiled scene that stores the fields of every choice
// (switch_fields | xsph). Each choice must reproduce what the engine computed when the scheme
// was a compile-time Scene argument and the store held only that scheme's fields: every
// viscosity switch, no viscosity, and conductivity + XSPH + the asymmetric energy form, on a
// small deterministic 3-D run (8^3 lattice in the periodic unit cube, shear and compression,
// 20 CFL steps). The figures are compared to a relative 1e-12. The arithmetic is the old one,
// term for term and in the same order (a field the old store lacked is never read), and with
// -ffp-contract=off the old and the new engine agree bit for bit on every figure here. With the
// build's default contraction (GCC -ffp-contract=fast, FMA on -march=native) they differ by 1-2
// ulp (relative <= 5e-16) in some figures: the pair terms now add into a per-pair sum before the
// particle's sum (pair_pass.hpp), so GCC fuses different multiply-adds (e.g. the XSPH drift
// x += w v_ij was one fma into the particle's sum, and is now a rounded product added to it).
// ctest-labels: physics
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <type_traits>
#include <vector>

#include "engine/program_scenes.hpp"  // the program scenes are compiled once, in sph_engine
#include "sph/kernels.hpp"
#include "sph/simulation.hpp"

namespace test_runtime_switches {

using namespace sph;

namespace {
constexpr int n_side = 8;
constexpr int n_steps = 20;

// --- The set-up and the figures: identical to tests/reference/old_switches.cpp. ---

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

// --- The new engine: one scene for every choice. ---

using AllChoices = Scene<3, double, CubicSpline, IdealGas, switch_fields | Fields{.xsph = true}>;

struct Case {
  const char* name;
  Physics physics;
  double alpha_u, epsilon;  ///< conductivity and XSPH coefficients (0: off)
  Figures old;              ///< what the compile-time engine gave
};

// Recorded with the old engine (commit 790a6d9, Physics a compile-time Scene argument, one scene
// per choice storing only that choice's fields; conductivity alpha_u = 1 and XSPH epsilon = 0.5
// where its Physics had .conductivity / .xsph) by tests/reference/old_switches.cpp, compiled
// with g++ 12 -std=c++20 -O3 -march=native (znver3) -fno-math-errno -fopenmp against
// /work/baseline/include; identical on 1 and 2 threads (512 particles run serially). The mean
// alpha is 0 where the old store had no alpha (it is compared only for the evolving switches).
// {steps, time, sum rho, sum u, kinetic, sum h, sum |x - x0|^2, mean alpha, corrections}
const Case cases[] = {
    {"none",
     Physics{.viscosity_switch = ViscositySwitch::none},
     0,
     0,
     {20, 0.23870335653288732, 529.52875613879519, 532.01745338287208, 0.058443726200187784, 76.389493993070531,
      4.1431099231078115, 0, 0}},
    {"balsara",
     Physics{.viscosity_switch = ViscositySwitch::balsara},
     0,
     0,
     {20, 0.22984330308846432, 533.9394211158226, 527.56407234318044, 0.067147871929980826, 76.286190300157571,
      4.2166465125231412, 0, 0}},
    {"morris_monaghan",
     Physics{.viscosity_switch = ViscositySwitch::morris_monaghan},
     0,
     0,
     {20, 0.23829130974831209, 529.72197196514617, 531.72727248436968, 0.059010501211151291, 76.385054635332736,
      4.1478725801751244, 0.8629847631041685, 0}},
    {"cullen_dehnen",
     Physics{.viscosity_switch = ViscositySwitch::cullen_dehnen},
     0,
     0,
     {20, 0.2381886653853531, 529.75881789719313, 531.6935268861215, 0.059076370955331824, 76.384273709399224,
      4.1472569410780329, 0.84818996457655171, 0}},
    {"inviscid",
     Physics{.viscosity = false},
     0,
     0,
     {20, 0.21978947284133923, 536.86323780109603, 525.99751013720902, 0.070208100388649081, 76.228090239218787,
      4.0525840485826947, 0, 0}},
    {"conductivity_xsph_asymmetric",
     Physics{.energy = EnergyForm::asymmetric},
     1,
     0.5,
     {20, 0.24117802411682179, 528.45951304108939, 532.18331242885097, 0.058115056486789309, 76.417724025391635,
      3.7234625131161456, 0, 0}},
};

Figures run(const Case& c) {
  Parameters<AllChoices> prm;
  prm.eos.gamma = 5.0 / 3.0;
  prm.physics = c.physics;
  prm.force.conductivity.alpha_u = c.alpha_u;
  prm.force.xsph.epsilon = c.epsilon;
  prm.switches.alpha_initial = 1.0;  // the old engine's start value (it had no other)
  Box<3> box;
  box.periodic = {true, true, true};
  Simulation<AllChoices> sim(lattice<AllChoices::Particles>(), prm, box);
  for (int s = 0; s < n_steps; ++s) sim.step();
  return figures(sim);
}

/// |a - b| <= 1e-12 |b|, with both printed to 17 digits on failure.
void same(const char* what, double now, double old) {
  INFO(what << ": now " << Catch::Detail::stringify(now) << ", old " << Catch::Detail::stringify(old)
            << ", relative difference " << (old != 0 ? (now - old) / old : now - old));
  CHECK(std::abs(now - old) <= 1e-12 * std::abs(old));
}
}  // namespace

TEST_CASE("each run-time scheme reproduces the compile-time engine's run to 1e-12 (bit-identical expected)") {
  Catch::StringMaker<double>::precision = 17;
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      const Figures f = run(c);
      CHECK(f.steps == c.old.steps);
      CHECK(f.corrections == c.old.corrections);
      same("time", f.time, c.old.time);
      same("sum rho", f.sum_rho, c.old.sum_rho);
      same("sum u", f.sum_u, c.old.sum_u);
      same("kinetic energy", f.kinetic, c.old.kinetic);
      same("sum h", f.sum_h, c.old.sum_h);
      same("sum |x - x0|^2", f.displacement, c.old.displacement);
      if (c.physics.evolves_alpha()) same("mean alpha", f.mean_alpha, c.old.mean_alpha);
    }
  }
}

}  // namespace test_runtime_switches
