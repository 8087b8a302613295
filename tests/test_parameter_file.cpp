// ctest-labels: unit
// Parameter files (src/params): every key checked against the schema before a run, with the
// file, line and key in each error; the values used written back as YAML that reads the same.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "params/parameter_file.hpp"
#include "params/run_config.hpp"
#include "sph/core/errors.hpp"

namespace test_parameter_file {

using namespace sph::params;

const char* minimal = R"(TimeIntegration:
  time_begin: 0
  time_end: 0.2
  dt_min: 1e-10
  dt_max: 0.01
Snapshots:
  basename: sod
  delta_time: 0.1
InitialConditions:
  file_name: sod.hdf5
  periodic: 1
)";

std::string error_of(const std::string& text) {
  try {
    std::vector<std::string> w;
    (void)run_config_from_text(text, "p.yml", &w);
  } catch (const sph::InputError& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("edit distance counts insertions, deletions and substitutions") {
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("CFL_condtion", "CFL_condition") == 1);
  CHECK(edit_distance("abc", "") == 3);
  CHECK(edit_distance("flaw", "lawn") == 2);
}

TEST_CASE("a minimal SWIFT-style file gives the documented defaults") {
  std::vector<std::string> w;
  const RunConfig c = run_config_from_text(minimal, "p.yml", &w);
  CHECK(w.empty());
  CHECK(c.time_end == 0.2);
  CHECK(c.dt_min == 1e-10);
  CHECK(c.basename == "sod");
  CHECK(c.periodic);
  CHECK(c.kernel == "cubic");
  CHECK(c.eta == 1.2);
  CHECK(c.cfl == 0.3);
  CHECK(!c.viscosity_alpha_initial);  // not given: the switch starts at rest
  CHECK(c.dimension == 0);            // not given: the initial conditions say
  CHECK(c.used.at("SPH:CFL_condition") == "0.3");
  CHECK(c.used.count("Scheme:dimension") == 0);
}

TEST_CASE("every error names the file, the line and the key") {
  const std::string base = minimal;
  // An unknown key, with the closest known one.
  CHECK(error_of(base + "SPH:\n  CFL_condtion: 0.2\n") ==
        "p.yml:13: unknown key SPH:CFL_condtion (closest known: 'CFL_condition')");
  CHECK(error_of(base + "Snapshot:\n  x: 1\n")
            .find("p.yml:12: unknown section 'Snapshot' (closest known: "
                  "'Snapshots')") != std::string::npos);
  // A wrong type and a value out of range.
  CHECK(error_of(base + "SPH:\n  CFL_condition: fast\n") ==
        "p.yml:13: SPH:CFL_condition: expected a number, got 'fast'");
  CHECK(error_of(base + "SPH:\n  CFL_condition: 2\n") == "p.yml:13: SPH:CFL_condition: must lie in (0, 1]");
  CHECK(error_of(base + "SPH:\n  viscosity_alpha_initial: 1.5\n") ==
        "p.yml:13: SPH:viscosity_alpha_initial: must lie in [0, viscosity_alpha = 1]");
  CHECK(error_of(base + "Scheme:\n  dimension: 2.5\n") == "p.yml:13: Scheme:dimension: expected an integer, got '2.5'");
  CHECK(error_of(base + "Scheme:\n  kernel: quintic\n").find("p.yml:13: Scheme:kernel: 'quintic' is none of") == 0);
  // A required key missing, a key twice, a list where a value belongs, a section that is refused.
  std::string no_end = base;
  no_end.erase(no_end.find("  time_end: 0.2\n"), 15);
  CHECK(error_of(no_end).find("p.yml: missing required key TimeIntegration:time_end") == 0);
  CHECK(error_of(base + "SPH:\n  resolution_eta: [1, 2]\n") == "p.yml:13: SPH:resolution_eta must be a single value");
  CHECK(error_of(base + "Cosmology:\n  h: 0.7\n").find("p.yml:12: section 'Cosmology': comoving integration") == 0);
  CHECK(error_of("TimeIntegration: [1, 2\n").find("p.yml:") == 0);  // not YAML
  CHECK(error_of("").find("empty parameter file") != std::string::npos);
}

TEST_CASE("a SWIFT key that is not implemented is ignored with one warning") {
  std::vector<std::string> w;
  const RunConfig c =
      run_config_from_text(std::string(minimal) + "SPH:\n  h_tolerance: 1e-4\n  CFL_condition: 0.2\n", "p.yml", &w);
  REQUIRE(w.size() == 1);
  CHECK(w[0] == "p.yml:13: warning: SPH:h_tolerance is a SWIFT parameter this engine does not implement: ignored");
  CHECK(c.cfl == 0.2);
  CHECK(c.used.count("SPH:h_tolerance") == 0);
}

TEST_CASE("a Gravity section switches self-gravity on, with SWIFT's keys") {
  std::vector<std::string> w;
  SECTION("without the section: no gravity, and none of its keys used") {
    const RunConfig c = run_config_from_text(minimal, "p.yml", &w);
    CHECK_FALSE(c.gravity);
    for (const auto& [k, v] : c.used) CHECK(k.rfind("Gravity:", 0) != 0);
  }
  SECTION("with it: the values, the defaults, and back the same through used_parameters.yml") {
    const RunConfig c =
        run_config_from_text(std::string(minimal) +
                                 "Gravity:\n  eta: 0.02\n  MAC: adaptive\n  max_physical_DM_softening: 0.01\n",
                             "p.yml", &w);
    CHECK(w.empty());
    CHECK(c.gravity);
    CHECK(c.gravity_eta == 0.02);
    CHECK(c.mac == "adaptive");
    CHECK(c.theta_cr == 0.5);
    CHECK(c.epsilon_fmm == 0.0025);
    CHECK(c.dm_softening == 0.01);
    CHECK(c.gravity_where == "p.yml:12: section 'Gravity'");
    const RunConfig again = run_config_from_text(c.used_yaml, "used_parameters.yml", &w);
    CHECK(again.gravity);
    CHECK(again.used == c.used);
  }
  SECTION("errors name the file, the line and the key") {
    const std::string base = std::string(minimal) + "Gravity:\n";
    CHECK(error_of(base + "  MAC: geometric\n").find("p.yml: missing required key Gravity:eta") == 0);
    CHECK(error_of(base + "  eta: 0.02\n  theta_crit: 0.7\n") ==
          "p.yml:14: unknown key Gravity:theta_crit (closest known: 'theta_cr')");
    CHECK(error_of(base + "  eta: fast\n") == "p.yml:13: Gravity:eta: expected a number, got 'fast'");
    CHECK(error_of(base + "  eta: 0.02\n  MAC: fmm\n").find("p.yml:14: Gravity:MAC: 'fmm' is none of") == 0);
    CHECK(error_of(base + "  eta: 0.02\nScheme:\n  kernel: gaussian\n").find("p.yml:15: Scheme:kernel: the Gaussian") ==
          0);
  }
  SECTION("SWIFT's keys without a counterpart: one warning each") {
    (void)run_config_from_text(std::string(minimal) +
                                   "Gravity:\n  eta: 0.02\n  mesh_side_length: 64\n  comoving_DM_softening: 0.1\n",
                               "p.yml", &w);
    REQUIRE(w.size() == 2);
    CHECK(w[0] ==
          "p.yml:14: warning: Gravity:mesh_side_length is a SWIFT parameter this engine does not implement: ignored");
  }
}

TEST_CASE("G is Newton's constant in the internal units unless PhysicalConstants gives it") {
  std::vector<std::string> w;
  CHECK(run_config_from_text(minimal, "p.yml", &w).G == 6.67430e-8);  // cgs (CODATA 2018)
  // kpc, M_sun, km/s: G = 4.3009e-6 kpc (km/s)^2 / M_sun (Binney & Tremaine 2008, appendix A).
  const RunConfig galactic =
      run_config_from_text(std::string(minimal) +
                               "InternalUnitSystem:\n  UnitMass_in_cgs: 1.98841e33\n"
                               "  UnitLength_in_cgs: 3.08567758e21\n  UnitVelocity_in_cgs: 1e5\n",
                           "p.yml", &w);
  CHECK(galactic.G == Approx(4.3009e-6).epsilon(1e-4));
  CHECK(run_config_from_text(std::string(minimal) + "PhysicalConstants:\n  G: 1\n", "p.yml", &w).G == 1);
}

TEST_CASE("the used parameters read back to the same values") {
  std::vector<std::string> w;
  const RunConfig c =
      run_config_from_text(std::string(minimal) + "Scheme:\n  kernel: wendland-c2\nSPH:\n  resolution_eta: 1.45\n",
                           "p.yml", &w);
  const RunConfig again = run_config_from_text(c.used_yaml, "used_parameters.yml", &w);
  CHECK(again.used == c.used);
  CHECK(again.kernel == "wendland-c2");
  CHECK(again.eta == 1.45);
}

}  // namespace test_parameter_file
