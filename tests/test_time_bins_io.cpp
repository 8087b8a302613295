// A run on time bins restarted from a snapshot continues bit-identically: the restart group
// carries each particle's next step (/SPH/Restart/TimeSteps), and a snapshot can only be taken
// where every particle is synchronised.
// ctest-labels: physics io
// ctest-needs: io
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "engine/program_scenes.hpp"
#include "io_test_support.hpp"
#include "problems/sedov.hpp"
#include "sph/ics/lattice.hpp"
#include "sph/io/simulation_restart.hpp"
#include "sph/io/simulation_snapshot.hpp"
#include "sph/io/snapshot_compare.hpp"
#include "sph/run/output_schedule.hpp"
#include "sph/run/run_loop.hpp"
#include "sph/run/snapshot_files.hpp"

namespace test_time_bins_io {

using namespace sph;
using Sedov3 = programs::ProgramScene<3, CubicSpline>;

namespace {
Parameters<Sedov3> parameters() {
  Parameters<Sedov3> prm;
  prm.eos.gamma = 5.0 / 3.0;
  prm.physics = Physics{.energy = EnergyForm::asymmetric};
  prm.time.courant = 0.2;
  prm.time.stepping = TimeStepping::bins;
  return prm;
}
Box<3> unit_box() {
  Box<3> box;
  box.lo.setZero();
  box.hi.setOnes();
  box.periodic = {true, true, true};
  return box;
}
Simulation<Sedov3> blast() {
  const Box<3> box = unit_box();
  auto b = scenes::sedov_blast<Sedov3>(ics::cubic_lattice<3, double>(box, 10), box, {}, parameters().eos, 1.2);
  return Simulation<Sedov3>(std::move(b.particles), parameters(), box);
}
}  // namespace

TEST_CASE("a run on time bins restarted from its middle snapshot ends bit-identical to the uninterrupted run") {
  test::TempDir full("bins-full"), resumed("bins-resumed");
  const double t_end = 0.02;
  auto options = [&](const test::TempDir& dir) {
    run::RunOptions<Sedov3> opt{.t_end = t_end, .outputs = run::OutputSchedule::evenly_spaced(t_end, 2)};
    opt.write = run::snapshot_writer<Sedov3>(dir.path, {.scene = "sedov"});
    return opt;
  };
  auto sim = blast();
  const auto first = run::run(sim, options(full));
  REQUIRE(first.outputs.size() == 3);

  auto again = io::restart_from<Sedov3>(run::snapshot_path(full.path, 1), parameters(), {.scene = "sedov"});
  CHECK(again.state().time == t_end / 2);
  REQUIRE(again.bins().allowed.size() == again.particles().size());
  run::run(again, options(resumed));
  CHECK(again.state().step == sim.state().step);
  CHECK(again.state().particle_updates == sim.state().particle_updates);
  const auto diff = test::differing_fields(again.particles(), sim.particles());
  for (const auto& d : diff) UNSCOPED_INFO("field " << d << " differs");
  CHECK(diff.empty());
  const auto files = io::snapshot_differences(run::snapshot_path(full.path, 2), run::snapshot_path(resumed.path, 2));
  for (const auto& d : files) UNSCOPED_INFO(d);
  CHECK(files.empty());
}

TEST_CASE("a run on time bins cannot write a restart file between synchronisation points") {
  test::TempDir dir("bins-between");
  auto sim = blast();
  sim.step_towards(0.01);
  REQUIRE(!sim.synchronised());
  CHECK_THROWS_WITH(io::write_snapshot(dir / "mid.hdf5", sim), Catch::Contains("synchronisation"));
  CHECK(dir.entries().empty());
}

}  // namespace test_time_bins_io
