#pragma once
// The self-gravitating set-ups the gravity tests share (test_gravity_physics, test_time_bins_gravity):
// an open box, the raw Plummer sample as collisionless particles, Evrard's gas sphere (the
// programs' set-up, src/problems/evrard.hpp), a mixed set of both, Lagrangian radii, and the
// gravity sources of a point set softened alike and two clustered spheres (test_gravity_tree,
// test_gravity_local, test_gravity_simd too).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

#include "problems/evrard.hpp"
#include "sph/core/box.hpp"
#include "sph/gravity/collisionless.hpp"
#include "sph/gravity/softening.hpp"
#include "sph/gravity/sources.hpp"
#include "sph/ics/spheres.hpp"

namespace sph::test {

/// The gravity sources of points s (anything with x, m and size()) in their own order, each
/// softened with the Plummer-equivalent epsilon of Kernel's softened law.
template <class Kernel, class Points>
GravitySources<double> equally_softened(const Points& s, double epsilon) {
  GravitySources<double> src;
  src.resize(s.size());
  src.x = s.x;
  src.m = s.m;
  std::fill(src.h.begin(), src.h.end(), SoftenedGravity<Kernel>::plummer_equivalent_h(epsilon));
  for (std::size_t i = 0; i < s.size(); ++i) src.origin[i] = i;
  return src;
}

inline Box<3> open_box(double half) {
  Box<3> b;
  b.lo = Eigen::Vector3d::Constant(-half);
  b.hi = Eigen::Vector3d::Constant(half);
  return b;
}

/// n particles of the Plummer model (Henon units; ics::plummer_sphere's sample, velocities of
/// the unsoftened model).
inline Collisionless<double> plummer_sample(std::size_t n, std::uint64_t seed) {
  const auto s = ics::plummer_sphere(n, seed);
  Collisionless<double> st;
  st.resize(n);
  st.x = s.x;
  st.v = s.v;
  st.m = s.m;
  return st;
}

/// Evrard's sphere (M = R = 1, rho = 1/(2 pi r), u = 0.05, at rest), about n particles, h from
/// the profile's density with eta = 1.2 (solved again by the engine).
template <class Scene>
typename Scene::Particles evrard_gas(std::size_t n) {
  return scenes::evrard_gas<Scene>(n, 1.2);
}

/// 400 gas particles of the Evrard sphere (mass 1) and 600 Plummer stars of scale 0.3 and mass
/// 0.5 around it.
template <class Scene>
std::pair<typename Scene::Particles, Collisionless<double>> evrard_in_plummer() {
  auto stars = plummer_sample(600, 21);
  stars.x *= 0.3 / (3 * std::numbers::pi / 16);
  stars.v *= std::sqrt((3 * std::numbers::pi / 16) / 0.3);
  for (auto& m : stars.m) m = 0.5 / 600;
  return {evrard_gas<Scene>(400), stars};
}

/// Two Plummer spheres (ics::plummer_sphere's samples of seeds seed_a and seed_b): 7000
/// particles of scale 0.05 at (-1, 0, 0) and 3000 of scale 0.3 at (1, 0.5, 0), each of total mass
/// 1/2 (a density contrast of about 10^2 at their centres), as the gravity sources of Kernel's
/// softened law with epsilon = 0.005.
template <class Kernel>
GravitySources<double> two_clustered_spheres(std::uint64_t seed_a, std::uint64_t seed_b) {
  const double a0 = 3 * std::numbers::pi / 16;
  auto A = ics::plummer_sphere(7000, seed_a), B = ics::plummer_sphere(3000, seed_b);
  ics::SpherePoints s;
  s.x.resize(3, 10000);
  s.v.setZero(3, 10000);
  s.m.resize(10000);
  for (Eigen::Index i = 0; i < 7000; ++i) {
    s.x.col(i) = A.x.col(i) * (0.05 / a0) + Eigen::Vector3d(-1, 0, 0);
    s.m[std::size_t(i)] = 0.5 / 7000;
  }
  for (Eigen::Index i = 0; i < 3000; ++i) {
    s.x.col(7000 + i) = B.x.col(i) * (0.3 / a0) + Eigen::Vector3d(1, 0.5, 0);
    s.m[std::size_t(7000 + i)] = 0.5 / 3000;
  }
  return equally_softened<Kernel>(s, 0.005);
}

/// Radii enclosing the fractions f of the (equal-mass) particles, about the centre of mass.
inline std::vector<double> lagrangian_radii(const Collisionless<double>& s, const std::vector<double>& f) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double M = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    c += s.m[i] * s.x.col(Eigen::Index(i));
    M += s.m[i];
  }
  c /= M;
  std::vector<double> r(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) r[i] = (s.x.col(Eigen::Index(i)) - c).norm();
  std::sort(r.begin(), r.end());
  std::vector<double> out;
  for (double q : f) out.push_back(r[std::size_t(q * double(r.size()))]);
  return out;
}

}  // namespace sph::test
