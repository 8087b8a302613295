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
  CHECK(c.dimension == 0);  // not given: the initial conditions say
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
  CHECK(error_of(base + "Scheme:\n  dimension: 2.5\n") == "p.yml:13: Scheme:dimension: expected an integer, got '2.5'");
  CHECK(error_of(base + "Scheme:\n  kernel: quintic\n").find("p.yml:13: Scheme:kernel: 'quintic' is none of") == 0);
  // A required key missing, a key twice, a list where a value belongs, a section that is refused.
  std::string no_end = base;
  no_end.erase(no_end.find("  time_end: 0.2\n"), 15);
  CHECK(error_of(no_end).find("p.yml: missing required key TimeIntegration:time_end") == 0);
  CHECK(error_of(base + "SPH:\n  resolution_eta: [1, 2]\n") == "p.yml:13: SPH:resolution_eta must be a single value");
  CHECK(error_of(base + "Gravity:\n  eta: 0.025\n").find("p.yml:12: section 'Gravity': self-gravity is not") == 0);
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
