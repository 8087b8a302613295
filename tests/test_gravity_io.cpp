// Snapshots of a self-gravitating scene: the gas as PartType0 (with its potentials) and the
// collisionless particles as PartType1 (io/snapshot_writer.hpp, snapshot_reader.hpp); a run
// restarted from such a file (io::restart_from) continues bit-identically to one that was
// never interrupted, and a file of a scene without gravity has no PartType1.
// ctest-labels: unit io gravity
// ctest-needs: io
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "io_test_support.hpp"
#include "sph/ics/spheres.hpp"
#include "sph/io/simulation_restart.hpp"
#include "sph/io/simulation_snapshot.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/physics/eos.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace test_gravity_io {

namespace {

using Scene = sph::Scene<3, double, sph::CubicSpline, sph::IdealGas, sph::Fields{.gravity = true}>;
using Plain = sph::Scene<3, double, sph::CubicSpline, sph::IdealGas>;

sph::Box<3> open_box(double half) {
  sph::Box<3> b;
  b.lo = Eigen::Vector3d::Constant(-half);
  b.hi = Eigen::Vector3d::Constant(half);
  return b;
}

template <class P>
P evrard_gas(std::size_t n) {
  const auto s = sph::ics::evrard_sphere(n);
  P p(s.size());
  p.x = s.x;
  p.v.setZero();
  for (std::size_t i = 0; i < s.size(); ++i) {
    p.m[i] = s.m[i];
    p.h[i] = 1.2 * std::cbrt(p.m[i] * 2 * std::numbers::pi * std::max(s.x.col(Eigen::Index(i)).norm(), 1e-3));
    p.u[i] = 0.05;
  }
  return p;
}

sph::Collisionless<double> stars(std::size_t n) {
  const auto s = sph::ics::plummer_sphere(n, 9);
  sph::Collisionless<double> c;
  c.resize(n);
  c.x = 0.5 * s.x;
  c.v = s.v;
  c.m.assign(n, 0.3 / double(n));
  for (std::size_t i = 0; i < n; ++i) c.eps[i] = i % 3 ? 0.02 : 0;  // 0: the run's default
  return c;
}

sph::Parameters<Scene> parameters() {
  sph::Parameters<Scene> prm;
  prm.gravity.epsilon = 0.03;
  return prm;
}

}  // namespace

TEST_CASE("a self-gravitating run restarted from its snapshot continues bit-identically", "[gravity][io]") {
  sph::test::TempDir dir("gravity");
  sph::Simulation<Scene> through(evrard_gas<Scene::Particles>(300), stars(200), parameters(), open_box(5));
  for (int s = 0; s < 4; ++s) through.step();
  sph::io::write_snapshot(dir / "snap.hdf5", through);
  const auto back = sph::io::read_collisionless<double>(dir / "snap.hdf5");
  REQUIRE(back.size() == 200);
  for (std::size_t i = 0; i < back.size(); ++i) {
    REQUIRE(back.id[i] == through.collisionless().id[i]);
    REQUIRE(back.eps[i] == through.collisionless().eps[i]);
    REQUIRE(back.phi[i] == through.collisionless().phi[i]);
    for (int d = 0; d < 3; ++d) REQUIRE(back.a(d, Eigen::Index(i)) == through.collisionless().a(d, Eigen::Index(i)));
  }
  auto resumed = sph::io::restart_from<Scene>(dir / "snap.hdf5", parameters());
  for (int s = 0; s < 4; ++s) {
    through.step();
    resumed.step();
  }
  REQUIRE(resumed.state().time == through.state().time);
  const auto &a = through.particles(), &b = resumed.particles();
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a.id[i] == b.id[i]);
    REQUIRE(a.phi[i] == b.phi[i]);
    for (int d = 0; d < 3; ++d) REQUIRE(a.x(d, Eigen::Index(i)) == b.x(d, Eigen::Index(i)));
  }
  const auto &sa = through.collisionless(), &sb = resumed.collisionless();
  for (std::size_t i = 0; i < sa.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      REQUIRE(sa.x(d, Eigen::Index(i)) == sb.x(d, Eigen::Index(i)));
      REQUIRE(sa.v(d, Eigen::Index(i)) == sb.v(d, Eigen::Index(i)));
    }
  CHECK(through.totals().total_energy() == resumed.totals().total_energy());
}

TEST_CASE("a snapshot of a scene without gravity has no collisionless particles", "[gravity][io]") {
  sph::test::TempDir dir("plain");
  sph::Simulation<Plain> sim(evrard_gas<Plain::Particles>(200), sph::Parameters<Plain>{}, open_box(5));
  sph::io::write_snapshot(dir / "snap.hdf5", sim);
  CHECK(sph::io::read_collisionless<double>(dir / "snap.hdf5").empty());
}

}  // namespace test_gravity_io
