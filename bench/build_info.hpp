#pragma once
// What a benchmark's figures depend on besides the machine: the instruction set the neighbour
// filter runs, its vector width, the compiler and its flags. Every bench prints it (one
// "# build:" line, and the same members in each JSON row of the benches that write JSON), so
// that figures from a portable build and from a -march=native one are never mixed up.
#include <cstdio>
#include <string>

#include "sph/tree/candidate_filter.hpp"

#ifndef SPH_BUILD_FLAGS
#define SPH_BUILD_FLAGS "unknown"
#endif

namespace bench {

/// JSON members, without braces: "simd": ..., "simd_lanes_double": ..., "compiler": ..., "cxx_flags": ...
inline std::string build_json_members() {
  return std::string("\"simd\": \"") + sph::detail::simd_target() +
         "\", \"simd_lanes_double\": " + std::to_string(sph::detail::simd_lanes_double()) +
         ", \"compiler\": \"" __VERSION__ "\", \"cxx_flags\": \"" SPH_BUILD_FLAGS "\"";
}

/// One human-readable line.
inline std::string build_line() {
  std::string s = std::string("# build: SIMD ") + sph::detail::simd_target() + " (" +
                  std::to_string(sph::detail::simd_lanes_double()) +
                  " doubles per vector), g++ " __VERSION__ ", flags '" SPH_BUILD_FLAGS "'";
#if defined(SPH_SIMD_DISPATCH)
  sph::detail::SimdTarget t[16];
  const std::size_t n = sph::detail::simd_targets(t, 16);
  s += ", run-time dispatch among";
  for (std::size_t k = 0; k < n; ++k) s += std::string(" ") + t[k].name + (t[k].runnable ? "" : "(not on this CPU)");
#else
  s += ", static (compile-time) SIMD";
#endif
  return s;
}

/// --simd NAME: run the filter on that instruction set; false (after a message) when this
/// binary cannot. An empty name keeps the default.
inline bool choose_simd(const std::string& name, const char* program) {
  if (name.empty()) return true;
#if defined(SPH_SIMD_DISPATCH)
  if (sph::detail::use_simd_target(name)) return true;
  std::fprintf(stderr, "%s: --simd %s: not compiled into this binary or not supported by this CPU\n", program,
               name.c_str());
#else
  if (name == sph::detail::simd_target()) return true;
  std::fprintf(stderr, "%s: --simd %s: this build has only %s (static SIMD)\n", program, name.c_str(),
               sph::detail::simd_target());
#endif
  return false;
}

}  // namespace bench
