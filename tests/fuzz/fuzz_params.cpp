// Fuzz harness: the parameter-file reader of `sph run` (src/params: yaml-cpp, the schema of
// SWIFT's layout, the range checks of run_config.cpp). The input is the text of a parameter file.
// Every outcome must be either an InputError or a configuration whose used_parameters.yml reads
// back to the same values (what a run records is what it ran with); anything else (a crash, a
// sanitizer report, another exception escaping) is a failure.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "params/run_config.hpp"
#include "sph/core/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> warnings;
  sph::params::RunConfig c;
  try {
    c = sph::params::run_config_from_text(text, "fuzz.yml", &warnings);
  } catch (const sph::InputError&) {
    return 0;
  }
  // The used parameters, written as used_parameters.yml, are a valid file with the same values.
  sph::params::RunConfig again;
  try {
    again = sph::params::run_config_from_text(c.used_yaml, "used_parameters.yml", nullptr);
  } catch (const sph::InputError& e) {
    std::fprintf(stderr, "fuzz_params: used_parameters.yml does not read back: %s\n%s", e.what(), c.used_yaml.c_str());
    std::abort();
  }
  if (again.used != c.used) {
    std::fprintf(stderr, "fuzz_params: used_parameters.yml reads back to other values:\n%s", c.used_yaml.c_str());
    std::abort();
  }
  return 0;
}
