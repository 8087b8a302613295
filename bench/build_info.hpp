#pragma once
// What a benchmark's figures depend on besides the machine: the instruction set the neighbour
// filter was compiled for, its vector width, the compiler and its flags. Every bench prints it
// (one "# build:" line, and the same members in each JSON row), so that figures from a portable
// build and from a -march=native one are never mixed up.
#include <string>

#include "sph/tree/candidate_filter.hpp"

#ifndef SPH_BUILD_FLAGS
#define SPH_BUILD_FLAGS "unknown"
#endif

namespace bench {

/// JSON members, without braces: "simd": ..., "simd_lanes_double": ..., "compiler": ..., "cxx_flags": ...
inline std::string build_json_members() {
  return std::string("\"simd\": \"") + sph::detail::simd_target() +
         "\", \"simd_lanes_double\": " + std::to_string(sph::detail::simd_lanes<double>()) +
         ", \"compiler\": \"" __VERSION__ "\", \"cxx_flags\": \"" SPH_BUILD_FLAGS "\"";
}

/// One human-readable line.
inline std::string build_line() {
  return std::string("# build: SIMD ") + sph::detail::simd_target() + " (" +
         std::to_string(sph::detail::simd_lanes<double>()) + " doubles per vector), " __VERSION__ ", flags '" +
         SPH_BUILD_FLAGS "'";
}

}  // namespace bench
