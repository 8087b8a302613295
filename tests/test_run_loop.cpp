// ctest-labels: unit io
// ctest-needs: io
// The run loop (sph/run): output schedules, landing on output times with the landing rule of
// Simulation::advance_to (the oracle: the same run stepped by advance_to, bit for bit), the
// snapshot metadata taken from the scene's parameters (read back by the reader), and restarts:
// a run restarted from its middle snapshot ends bit-identical to the uninterrupted run.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "io_test_support.hpp"
#include "problems/shock_tube.hpp"
#include "sph/io/simulation_restart.hpp"
#include "sph/io/simulation_snapshot.hpp"
#include "sph/io/snapshot.hpp"
#include "sph/kernels.hpp"
#include "sph/run/output_schedule.hpp"
#include "sph/run/run_loop.hpp"
#include "sph/run/snapshot_files.hpp"

namespace test_run_loop {

namespace {

// ---- the scenes (the Scene template is changing: they are named here only) -------------------
/// A Sod tube with the Morris & Monaghan (1997) viscosity switch.
using Tube = sph::scenes::ShockTubeDefaults::Scene;
constexpr const char* tube_switch = "Morris-Monaghan 1997 switch";  ///< how describe_viscosity names it
/// An isothermal gas (an EOS without gamma), constant viscosity.
using Iso = sph::Scene<1, double, sph::CubicSpline, sph::Isothermal>;
// -------------------------------------------------------------------------------------------------

using sph::run::OutputSchedule;

sph::Parameters<Tube> tube_parameters(sph::Gradients g = sph::Gradients::standard) {
  auto prm = sph::scenes::ShockTubeDefaults::parameters(1.4);
  prm.physics.gradients = g;
  return prm;
}

sph::Simulation<Tube> tube_simulation(std::size_t n = 180, sph::Gradients g = sph::Gradients::standard) {
  auto tube = sph::scenes::ShockTubeDefaults::tube(sph::scenes::sod_left, sph::scenes::sod_right, n, 1.4);
  return sph::Simulation<Tube>(std::move(tube.particles), tube_parameters(g), tube.box);
}

sph::Simulation<Iso> iso_simulation(double c0) {
  const std::size_t n = 64;
  Iso::Particles p(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.x(0, Eigen::Index(i)) = (double(i) + 0.5) / double(n);
    p.m[i] = 1.0 / double(n);
    p.h[i] = 1.2 / double(n);
  }
  sph::Box<1> box;
  box.periodic = {true};
  sph::Parameters<Iso> prm;
  prm.eos.c0 = c0;
  return sph::Simulation<Iso>(std::move(p), prm, box);
}

/// Step, time, dt and dt_next agree to the bit (outputs_written is the run loop's own count).
void check_same_run(const sph::RunState& a, const sph::RunState& b) {
  CHECK(a.step == b.step);
  CHECK(a.time == b.time);
  CHECK(a.dt == b.dt);
  CHECK(a.dt_next == b.dt_next);
}

}  // namespace

TEST_CASE("output schedules: evenly spaced times end on t_end, bad lists are refused", "[run]") {
  const auto s = OutputSchedule::evenly_spaced(0.3, 3);
  REQUIRE(s.times().size() == 4);
  CHECK(s.times().front() == 0);
  CHECK(s.times().back() == 0.3);   // t_end itself, not 3 * (0.3 / 3)
  CHECK(s.time(1) == 0.3 * 1 / 3);  // t_k = t_end k / K, as the programs compute it
  CHECK(s.time(4) == std::numeric_limits<double>::infinity());
  CHECK(OutputSchedule::evenly_spaced(1, 0).empty());
  CHECK(OutputSchedule{}.empty());

  CHECK_THROWS_WITH(OutputSchedule::at_times({0.1, 0.1}), Catch::Contains("output time 1") && Catch::Contains("0.1"));
  CHECK_THROWS_WITH(OutputSchedule::at_times({-1}), Catch::Contains("output time 0") && Catch::Contains("-1"));
  CHECK_THROWS_WITH(OutputSchedule::every_steps(0), Catch::Contains("k = 0"));
  CHECK_THROWS_WITH(OutputSchedule::evenly_spaced(0.3, -2), Catch::Contains("count = -2"));

  // The first output still to come: the initial state counts before the first step only, and
  // a restart continues after the output it was written as.
  sph::RunState fresh, later{.step = 7, .time = 0.1, .dt = 0.01, .dt_next = 0.01, .outputs_written = 0};
  CHECK(s.first_pending(fresh) == 0);
  CHECK(s.first_pending(later) == 2);
  later.outputs_written = 3;
  CHECK(s.first_pending(later) == 3);
  const auto k5 = OutputSchedule::every_steps(5);
  CHECK(k5.first_pending(fresh) == 0);
  CHECK(k5.first_pending(sph::RunState{.step = 5}) == 2);
  CHECK(k5.first_pending(sph::RunState{.step = 6}) == 2);
  CHECK(k5.due(2, sph::RunState{.step = 10}));
  CHECK_FALSE(k5.due(2, sph::RunState{.step = 11}));
}

TEST_CASE("the run loop takes the steps of advance_to between output times, bit for bit", "[run]") {
  const std::vector<double> times{0.0, 0.0123456789, 0.03, 0.031};
  const double t_end = 0.04;
  auto sim = tube_simulation();
  sph::run::RunOptions<Tube> opt;
  opt.t_end = t_end;
  opt.outputs = OutputSchedule::at_times(times);
  std::vector<std::int64_t> steps_seen;
  std::vector<double> written_at;
  opt.write = [&](const sph::Simulation<Tube>& s, std::int64_t k) {
    written_at.push_back(s.state().time);
    return "output " + std::to_string(k);
  };
  opt.on_step = [&](const sph::Simulation<Tube>& s) { steps_seen.push_back(s.state().step); };
  const auto result = sph::run::run(sim, opt);

  // The oracle: advance_to each output time, then t_end.
  auto ref = tube_simulation();
  for (double t : times) ref.advance_to(t);
  ref.advance_to(t_end);
  check_same_run(sim.state(), ref.state());
  CHECK(sph::test::differing_fields(sim.particles(), ref.particles()).empty());

  CHECK(written_at == times);  // landed on each exactly
  REQUIRE(result.outputs.size() == times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    CHECK(result.outputs[k].index == std::int64_t(k));
    CHECK(result.outputs[k].time == times[k]);
    CHECK(result.outputs[k].name == "output " + std::to_string(k));
  }
  CHECK(result.next_output == 4);
  CHECK(result.steps == sim.state().step);
  REQUIRE(steps_seen.size() == std::size_t(result.steps));  // on_step once after every step
  for (std::size_t i = 0; i < steps_seen.size(); ++i) CHECK(steps_seen[i] == std::int64_t(i + 1));

  // Without outputs it is advance_to(t_end).
  auto plain = tube_simulation();
  sph::run::run(plain, {.t_end = t_end});
  auto direct = tube_simulation();
  direct.advance_to(t_end);
  check_same_run(plain.state(), direct.state());
  CHECK(sph::test::differing_fields(plain.particles(), direct.particles()).empty());
}

TEST_CASE("on_step sees the output of its step written, so a run stopped there loses no output", "[run]") {
  // sph run stops on SIGINT from on_step (after writing a restart snapshot, by throwing): when that
  // happened on the step landing on an output time, the output must already be written, or the
  // restart (which continues after the outputs that exist) would never write it.
  const std::vector<double> times{0.0, 0.01, 0.02, 0.03};
  auto sim = tube_simulation();
  sph::run::RunOptions<Tube> opt;
  opt.t_end = 0.03;
  opt.outputs = OutputSchedule::at_times(times);
  std::vector<double> written_at;
  opt.write = [&](const sph::Simulation<Tube>& s, std::int64_t k) {
    written_at.push_back(s.state().time);
    return "output " + std::to_string(k);
  };
  std::size_t checked = 0;
  opt.on_step = [&](const sph::Simulation<Tube>& s) {
    std::size_t due = 0;  // outputs at or before this state's time
    for (double t : times) due += t <= s.state().time;
    CHECK(written_at.size() == due);
    ++checked;
  };
  const auto result = sph::run::run(sim, opt);
  CHECK(checked == std::size_t(result.steps));
  CHECK(written_at == times);

  // A run stopped on the step that lands on the last output, restarted from that state.
  auto stopped = tube_simulation();
  opt.on_step = [&](const sph::Simulation<Tube>& s) {
    if (s.state().time == times.back()) throw std::runtime_error("stop");
  };
  written_at.clear();
  CHECK_THROWS_AS(sph::run::run(stopped, opt), std::runtime_error);
  CHECK(written_at == times);  // the output of the stopping step is there
}

TEST_CASE("every k steps: outputs after steps 0, k, 2k, ... and the run still ends on t_end", "[run]") {
  auto sim = tube_simulation();
  std::vector<std::int64_t> at_step;
  sph::run::RunOptions<Tube> opt{.t_end = 0.02, .outputs = OutputSchedule::every_steps(7)};
  opt.write = [&](const sph::Simulation<Tube>& s, std::int64_t k) {
    at_step.push_back(s.state().step);
    CHECK(s.state().step == 7 * k);
    return std::string();
  };
  const auto result = sph::run::run(sim, opt);
  CHECK(sim.state().time == 0.02);
  REQUIRE(sim.state().step > 14);
  CHECK(std::int64_t(at_step.size()) == sim.state().step / 7 + 1);
  CHECK(result.next_output == std::int64_t(at_step.size()));
  // A second call continues the count, without writing step 7 k again.
  opt.t_end = 0.03;
  const auto more = sph::run::run(sim, opt);
  REQUIRE_FALSE(more.outputs.empty());
  CHECK(more.outputs.front().index == result.next_output);
}

TEST_CASE("the run loop refuses a schedule without a writer and an end before the run's time", "[run]") {
  auto sim = tube_simulation();
  CHECK_THROWS_WITH(sph::run::run(sim, {.t_end = 0.01, .outputs = OutputSchedule::every_steps(2)}),
                    Catch::Contains("writer"));
  sim.advance_to(0.01);
  CHECK_THROWS_WITH(sph::run::run(sim, {.t_end = 0.005}), Catch::Contains("t_end = 0.005"));
  CHECK_THROWS_WITH(sim.step_towards(0.01), Catch::Contains("step_towards"));
}

TEST_CASE("a snapshot's metadata names the scheme that ran: kernel, gamma, eta, viscosity, box, units", "[run][io]") {
  sph::test::TempDir dir("run-meta");
  auto sim = tube_simulation();
  sim.advance_to(0.002);
  const auto file = dir / "tube.hdf5";
  sph::io::Units units{.mass = 2, .length = 3, .time = 5};
  sph::io::write_snapshot(file, sim, {.scene = "sod", .units = units, .params = {{"Run:particles", "180"}}});

  sph::io::SnapshotMeta meta;
  sph::RunState state;
  const auto back = sph::io::read_snapshot<Tube::Particles>(file, &meta, &state);
  const auto& prm = sim.parameters();
  CHECK_THAT(meta.viscosity, Catch::Contains(tube_switch));
  CHECK(meta.viscosity == sph::describe_viscosity(prm));
  CHECK(meta.kernel == Tube::Kernel::name);
  CHECK(meta.kernel_gamma == double(Tube::Kernel::support));
  CHECK(meta.gamma == 1.4);
  CHECK(meta.eta == double(prm.h.eta));
  CHECK(meta.box_lo[0] == double(sim.box().lo[0]));
  CHECK(meta.box_hi[0] == double(sim.box().hi[0]));
  CHECK(meta.periodic[0]);
  CHECK(meta.units == units);
  CHECK(meta.time == sim.state().time);
  CHECK(meta.scene == "sod");
  CHECK(meta.params.at("Run:particles") == "180");
  CHECK(meta.params.at("EoS:equation_of_state") == "ideal-gas");
  CHECK(meta.params.at("Scheme:gradients") == "standard");
  check_same_run(state, sim.state());
  CHECK(sph::test::differing_fields(back, sim.particles()).empty());

  // An EOS without gamma: adiabatic index 1, the sound speed among the parameters.
  const auto iso = iso_simulation(0.75);
  sph::io::write_snapshot(dir / "iso.hdf5", iso);
  sph::io::read_snapshot<Iso::Particles>(dir / "iso.hdf5", &meta);
  CHECK(meta.gamma == 1);
  CHECK(meta.params.at("EoS:c0") == sph::message(0.75));
  CHECK(meta.viscosity == sph::describe_viscosity(iso.parameters()));
  CHECK_THAT(meta.viscosity, !Catch::Contains("switch"));
  CHECK(meta.scene == sph::io::default_scene_name<Iso>());
}

TEST_CASE("a run restarted from its middle snapshot ends bit-identical to the uninterrupted run", "[run][io]") {
  const sph::Gradients g = GENERATE(sph::Gradients::standard, sph::Gradients::iad);
  INFO("gradients " << sph::name_of(g));
  sph::test::TempDir full("run-full"), resumed("run-resumed");
  const double t_end = 0.04;
  auto options = [&](const sph::test::TempDir& dir) {
    sph::run::RunOptions<Tube> opt{.t_end = t_end, .outputs = OutputSchedule::evenly_spaced(t_end, 2)};
    opt.write = sph::run::snapshot_writer<Tube>(dir.path, {.scene = "sod"});
    return opt;
  };
  auto sim = tube_simulation(180, g);
  const auto first = sph::run::run(sim, options(full));
  REQUIRE(first.outputs.size() == 3);
  CHECK(first.outputs[1].name == sph::run::snapshot_path(full.path, 1).string());

  sph::io::SnapshotMeta meta;
  auto again =
      sph::io::restart_from<Tube>(sph::run::snapshot_path(full.path, 1), tube_parameters(g), {.scene = "sod"}, &meta);
  CHECK(again.state().time == t_end / 2);
  CHECK(again.state().outputs_written == 2);
  const auto rest = sph::run::run(again, options(resumed));
  REQUIRE(rest.outputs.size() == 1);  // only the last output: the middle one is where it started
  CHECK(rest.outputs[0].index == 2);

  check_same_run(again.state(), sim.state());
  const auto diff = sph::test::differing_fields(again.particles(), sim.particles());
  for (const auto& d : diff) UNSCOPED_INFO("field " << d << " differs");
  CHECK(diff.empty());
  // The last snapshot of each run is the same file, dataset for dataset and attribute for attribute.
  const auto files =
      sph::io::snapshot_differences(sph::run::snapshot_path(full.path, 2), sph::run::snapshot_path(resumed.path, 2));
  for (const auto& d : files) UNSCOPED_INFO(d);
  CHECK(files.empty());
  CHECK(resumed.entries() == std::vector<std::string>{"snapshot_0002.hdf5"});

  // From the initial state (step 0): output 0 is where it started, so 1 and 2 follow.
  sph::test::TempDir from_start("run-from-start");
  auto first_again = sph::io::restart_from<Tube>(sph::run::snapshot_path(full.path, 0), tube_parameters(g));
  const auto all = sph::run::run(first_again, options(from_start));
  REQUIRE(all.outputs.size() == 2);
  CHECK(all.outputs[0].index == 1);
  check_same_run(first_again.state(), sim.state());
  CHECK(sph::test::differing_fields(first_again.particles(), sim.particles()).empty());
}

TEST_CASE("a restart with other parameters or from another scene is refused, naming what differs", "[run][io]") {
  sph::test::TempDir dir("run-restart-check");
  auto sim = tube_simulation(90);
  sim.advance_to(0.001);
  const auto file = dir / "snap.hdf5";
  sph::io::write_snapshot(file, sim, {.scene = "sod", .params = {{"Flags:--particles", "90"}}});

  auto prm = tube_parameters();
  prm.h.eta = 1.1;
  CHECK_THROWS_WITH(sph::io::restart_from<Tube>(file, prm),
                    Catch::Contains("snap.hdf5") && Catch::Contains("Kernel eta") && Catch::Contains("1.1"));
  prm = tube_parameters();
  prm.force.viscosity.alpha = 1.5;
  CHECK_THROWS_WITH(sph::io::restart_from<Tube>(file, prm),
                    Catch::Contains("Viscosity Model") && Catch::Contains("alpha_max=1.5"));
  CHECK_THROWS_WITH(sph::io::restart_from<Tube>(file, tube_parameters(sph::Gradients::iad)),
                    Catch::Contains("Parameters/Scheme:gradients") && Catch::Contains("standard") &&
                        Catch::Contains("iad"));
  CHECK_THROWS_WITH(sph::io::restart_from<Tube>(file, tube_parameters(), {.scene = "sedov"}),
                    Catch::Contains("'sod'") && Catch::Contains("'sedov'"));
  CHECK_THROWS_WITH(sph::io::restart_from<Tube>(file, tube_parameters(), {.params = {{"Flags:--particles", "180"}}}),
                    Catch::Contains("Parameters/Flags:--particles") && Catch::Contains("90") && Catch::Contains("180"));
  // The matching settings restart.
  const auto ok =
      sph::io::restart_from<Tube>(file, tube_parameters(), {.scene = "sod", .params = {{"Flags:--particles", "90"}}});
  check_same_run(ok.state(), sim.state());
}

}  // namespace test_run_loop
