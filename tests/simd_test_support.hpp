#pragma once
// The instruction sets a test of the run-time SIMD dispatch walks through (test_simd_targets,
// test_gravity_simd): those compiled into this binary that this CPU runs, best first, the
// baseline last.
#include <string>
#include <vector>

#include "sph/tree/candidate_filter.hpp"

namespace sph::test {

#if defined(SPH_SIMD_DISPATCH)
inline std::vector<std::string> runnable_simd_targets() {
  detail::SimdTarget t[16];
  const std::size_t n = detail::simd_targets(t, 16);
  std::vector<std::string> names;
  for (std::size_t k = 0; k < n; ++k)
    if (t[k].runnable) names.emplace_back(t[k].name);
  return names;
}
#endif

}  // namespace sph::test
