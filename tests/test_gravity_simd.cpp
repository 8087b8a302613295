// ctest-labels: unit gravity
// The gravity group sums (gravity/group_sums.hpp) on every instruction set this binary holds
// that this CPU runs (run-time dispatch, src/simd/gravity_targets.cpp). On two clustered
// spheres of 10^4 particles (test_gravity_tree's hardest set), with the far field in double and
// in float: each set's tree field meets the accuracy bound of issue 15 against the all-pairs
// oracle (gravity/direct.hpp), and agrees with the baseline's to rounding. A cap on the neighbour
// filter's set also caps the gravity sums'.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gravity_test_support.hpp"
#include "simd_test_support.hpp"
#include "sph/gravity/direct.hpp"
#include "sph/gravity/group_sums.hpp"
#include "sph/gravity/tree_gravity.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/tree/candidate_filter.hpp"

namespace test_gravity_simd {

#if defined(SPH_SIMD_DISPATCH)
namespace {

using Kernel = sph::CubicSpline<3>;

double p99_error(const sph::GravityField<double>& tree, const sph::GravityField<double>& exact) {
  std::vector<double> e(static_cast<std::size_t>(exact.a.cols()));
  for (Eigen::Index i = 0; i < exact.a.cols(); ++i)
    e[std::size_t(i)] = (tree.a.col(i) - exact.a.col(i)).norm() / exact.a.col(i).norm();
  std::sort(e.begin(), e.end());
  return e[std::size_t(0.99 * double(e.size()))];
}

}  // namespace

TEST_CASE("the gravity sums meet the oracle and agree to rounding on every SIMD target", "[simd]") {
  const auto src = sph::test::two_clustered_spheres<Kernel>(23, 24);
  const auto exact = sph::direct_gravity<Kernel>(src, 1.0);
  const auto targets = sph::test::runnable_simd_targets();
  REQUIRE(!targets.empty());
  const std::string baseline = targets.back();  // the filter's list ends with the baseline
  for (const bool single : {false, true}) {
    sph::GravityParams<double> prm;
    prm.single_precision_far_field = single;
    sph::TreeGravity<Kernel> tg(prm);
    tg.build(src);
    REQUIRE(sph::detail::use_simd_target(baseline));
    const auto base = tg.compute();
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const std::string& t = targets[k];
      REQUIRE(sph::detail::use_simd_target(t));
      const std::string g = sph::detail::gravity_simd_target();
      INFO("far field in " << (single ? "float" : "double") << ", filter on " << t << ", gravity sums on " << g);
      // the gravity set is one of the filter's sets no better than t (the list is best first)
      const auto at = std::find(targets.begin(), targets.end(), g);
      REQUIRE(at != targets.end());
      CHECK(static_cast<std::size_t>(at - targets.begin()) >= k);
      const auto f = tg.compute();
      CHECK(p99_error(f, exact) <= 2e-3);
      // The same interactions, summed in another order (vector width) and with or without fused
      // multiply-adds. A sum of m terms then moves by about sqrt(m) ulps of the sum of its
      // terms' magnitudes: with m ~ 10^3, about 4e-15 in double and 2e-6 in float (whose
      // rounding the cells and far particles carry). The bounds leave room for forces that
      // cancel to a fifth (float) or a 250th (double) of that sum, and for potentials, whose terms
      // nearly all share a sign, a tenth of it in double.
      const double tol_a = single ? 1e-5 : 1e-12, tol_phi = single ? 5e-6 : 1e-13;
      double worst_a = 0, worst_phi = 0;
      for (Eigen::Index i = 0; i < f.a.cols(); ++i) {
        worst_a = std::max(worst_a, (f.a.col(i) - base.a.col(i)).norm() / base.a.col(i).norm());
        worst_phi = std::max(worst_phi, std::abs(f.phi[std::size_t(i)] - base.phi[std::size_t(i)]) /
                                            std::abs(base.phi[std::size_t(i)]));
      }
      INFO("largest relative change from the baseline " << baseline << ": a " << worst_a << ", phi " << worst_phi);
      CHECK(worst_a <= tol_a);
      CHECK(worst_phi <= tol_phi);
    }
  }
  REQUIRE(sph::detail::use_simd_target(targets.front()));  // back to the default
}
#endif

}  // namespace test_gravity_simd
