#pragma once
// Self-gravitating spheres for initial conditions (3-D), with their sources:
//   plummer_sphere:  N equal masses of a Plummer model in Henon units (G = M = 1, E = -1/4,
//                    scale a = 3 pi/16), sampled as Aarseth, Henon & Wielen 1974 (A&A 37, 183):
//                    r = a / sqrt(X^(-2/3) - 1) from the cumulative mass M(r) = r^3/(r^2+a^2)^(3/2)
//                    (X < x_max truncates the tail), |v| = q v_esc with v_esc = sqrt(2) (r^2+a^2)^(-1/4)
//                    and q drawn from g(q) = q^2 (1 - q^2)^(7/2) by rejection; isotropic
//                    directions; then moved to the centre-of-mass frame.
//   uniform_sphere:  N equal masses at independent uniform positions in a sphere of radius R
//                    (r = R X^(1/3)), total mass M, at rest.
//   evrard_sphere:   the points of a cubic lattice inside the unit sphere, stretched radially,
//                    r -> r^(3/2), so that the enclosed mass is M(r) = r^2, i.e. rho = 1/(2 pi r)
//                    (Evrard 1988, MNRAS 235, 911), equal masses M/N.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/core/types.hpp"

namespace sph::ics {

struct SpherePoints {
  VecArray<3, double> x, v;
  std::vector<double> m;
  std::size_t size() const { return m.size(); }
};

namespace detail {
inline Vec<3, double> random_direction(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), ph(0.0, 2 * std::numbers::pi);
  const double c = u(rng), s = std::sqrt(std::max(0.0, 1 - c * c)), p = ph(rng);
  return {s * std::cos(p), s * std::sin(p), c};
}
inline void to_centre_of_mass_frame(SpherePoints& s) {
  Vec<3, double> xc = Vec<3, double>::Zero(), vc = Vec<3, double>::Zero();
  double M = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    xc += s.m[i] * s.x.col(Eigen::Index(i));
    vc += s.m[i] * s.v.col(Eigen::Index(i));
    M += s.m[i];
  }
  xc /= M;
  vc /= M;
  s.x.colwise() -= xc;
  s.v.colwise() -= vc;
}
}  // namespace detail

/// The Plummer sphere of the header, N particles, seed `seed`; radii from X < x_max.
inline SpherePoints plummer_sphere(std::size_t n, std::uint64_t seed, double x_max = 0.999) {
  if (n < 2) throw InputError(message("plummer_sphere: n = ", n, " (need at least 2 particles)"));
  if (!(x_max > 0 && x_max < 1)) throw InputError(message("plummer_sphere: x_max = ", x_max, " (must lie in (0, 1))"));
  const double a = 3 * std::numbers::pi / 16;
  SpherePoints s;
  s.x.resize(3, Eigen::Index(n));
  s.v.resize(3, Eigen::Index(n));
  s.m.assign(n, 1.0 / double(n));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    double X = 0;
    while (!(X > 0)) X = U(rng) * x_max;
    const double r = a / std::sqrt(std::pow(X, -2.0 / 3.0) - 1);
    double q = 0;
    while (true) {
      q = U(rng);
      const double g = q * q * std::pow(1 - q * q, 3.5);
      if (0.1 * U(rng) < g) break;
    }
    const double ve = std::sqrt(2.0) * std::pow(r * r + a * a, -0.25);
    s.x.col(Eigen::Index(i)) = r * detail::random_direction(rng);
    s.v.col(Eigen::Index(i)) = q * ve * detail::random_direction(rng);
  }
  detail::to_centre_of_mass_frame(s);
  return s;
}

/// N random points, uniform in the sphere of radius R centred on the origin, total mass M.
inline SpherePoints uniform_sphere(std::size_t n, double R, double M, std::uint64_t seed) {
  if (n < 1 || !(R > 0) || !(M > 0))
    throw InputError(message("uniform_sphere: n = ", n, ", R = ", R, ", M = ", M, " (need n >= 1, R > 0, M > 0)"));
  SpherePoints s;
  s.x.resize(3, Eigen::Index(n));
  s.v.setZero(3, Eigen::Index(n));
  s.m.assign(n, M / double(n));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) s.x.col(Eigen::Index(i)) = R * std::cbrt(U(rng)) * detail::random_direction(rng);
  return s;
}

/// The Evrard sphere of the header from a cubic lattice of about n_target points in the unit
/// sphere (spacing (4 pi / 3 / n_target)^(1/3)), total mass M.
inline SpherePoints evrard_sphere(std::size_t n_target, double M = 1) {
  if (n_target < 8 || !(M > 0))
    throw InputError(message("evrard_sphere: n = ", n_target, ", M = ", M, " (need n >= 8, M > 0)"));
  const double dx = std::cbrt(4 * std::numbers::pi / 3 / double(n_target));
  const int k = int(std::ceil(1 / dx)) + 1;
  std::vector<Vec<3, double>> pts;
  for (int i = -k; i <= k; ++i)
    for (int j = -k; j <= k; ++j)
      for (int l = -k; l <= k; ++l) {
        const Vec<3, double> p((i + 0.5) * dx, (j + 0.5) * dx, (l + 0.5) * dx);
        const double r = p.norm();
        if (r < 1) pts.push_back(p * std::sqrt(r));  // |p| r^(1/2) = r^(3/2)
      }
  SpherePoints s;
  const std::size_t n = pts.size();
  s.x.resize(3, Eigen::Index(n));
  s.v.setZero(3, Eigen::Index(n));
  s.m.assign(n, M / double(n));
  for (std::size_t i = 0; i < n; ++i) s.x.col(Eigen::Index(i)) = pts[i];
  return s;
}

}  // namespace sph::ics
