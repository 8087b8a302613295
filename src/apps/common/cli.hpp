#pragma once
// Command-line conventions shared by the example programs besides those of CommandLine
// (command_line.hpp: bad input exits with status 2 and one line naming the flag, --help exits 0):
// states are written RHO,V,P; the output directory is checked for writability up front.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "common/command_line.hpp"
#include "sph/core/errors.hpp"
#include "sph/reference/analytic/riemann.hpp"

namespace sph::examples {

/// A gas state "RHO,V,P" with RHO > 0 and P >= 0.
inline analytic::Primitive parse_state(const std::string& flag, const std::string& text) {
  analytic::Primitive s{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &s.rho, &s.v, &s.p, &tail) != 3)
    throw FlagValueError(flag, "'" + text + "' is not RHO,V,P (three numbers separated by commas)");
  if (!(s.rho > 0) || !(s.p >= 0) || !std::isfinite(s.v) || !std::isfinite(s.p))
    throw FlagValueError(flag, "'" + text + "' needs density > 0, finite velocity and pressure >= 0");
  return s;
}

/// Create dir (and parents) and prove it writable by creating and removing a probe file.
/// Returns an empty string on success, else the reason.
inline std::string prepare_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return message("cannot create '", dir.string(), "': ", ec.message());
  const auto probe = dir / ".write-probe";
  {
    std::ofstream f(probe);
    if (!f) return message("'", dir.string(), "' is not writable");
  }
  std::filesystem::remove(probe, ec);
  return {};
}

}  // namespace sph::examples
