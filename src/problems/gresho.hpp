#pragma once
// The Gresho-Chan vortex (Gresho & Chan 1990, Int. J. Numer. Meth. Fluids 11, 621; in the form
// of Liska & Wendroff 2003, SIAM J. Sci. Comput. 25, 995, and Springel 2010, MNRAS 401, 791):
// a stationary, rotating solution of the Euler equations in 2-D, rho = 1,
//   v_phi(r) = 5 r            p(r) = 5 + 25/2 r^2                          r < 0.2
//              2 - 5 r               9 + 25/2 r^2 - 20 r + 4 ln(5 r)       0.2 <= r < 0.4
//              0                     3 + 4 ln 2                            r >= 0.4
// (dp/dr = rho v_phi^2 / r holds piece by piece, and p is continuous), about the centre of the
// periodic unit square. Any error in the azimuthal velocity is the scheme's: the exact solution
// does not change. The measured error
//   L1(v_phi) = (1/N_w) sum_{r_i < r_w} |v_phi,i - v_phi(r_i)|,   r_w = 0.5 by default,
// over the N_w particles of the disc inscribed in the box (the vortex and a ring of gas at rest).
#include <cmath>
#include <cstddef>
#include <numbers>

#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"
#include "sph/core/types.hpp"

namespace sph::scenes {

struct GreshoVortex {
  double rho0 = 1;

  static double v_phi(double r) {
    if (r < 0.2) return 5 * r;
    if (r < 0.4) return 2 - 5 * r;
    return 0;
  }
  static double pressure(double r) {
    if (r < 0.2) return 5 + 12.5 * r * r;
    if (r < 0.4) return 9 + 12.5 * r * r - 20 * r + 4 * std::log(5 * r);
    return 3 + 4 * std::numbers::ln2;
  }
};

template <class Scene>
struct Gresho {
  using S = typename Scene::Scalar;
  typename Scene::Particles particles;
  Box<2, S> box;
  Vec<2, S> centre;
  double mass = 0;
};

/// The vortex in the periodic unit square with particles at x (a lattice or a glass filling it).
template <class Scene>
Gresho<Scene> gresho_vortex(const VecArray<2, typename Scene::Scalar>& x, const typename Scene::Eos& eos, double eta,
                            const GreshoVortex& set = {}) {
  static_assert(Scene::dim == 2, "the Gresho vortex is 2-D");
  static_assert(Scene::Eos::needs_energy, "the Gresho vortex lays down u: it needs an EOS with energy");
  using S = typename Scene::Scalar;
  eos.validate();
  if (!(eta > 0)) throw InputError(message("gresho_vortex: eta = ", eta));
  if (!(set.rho0 > 0)) throw InputError(message("gresho_vortex: rho0 = ", set.rho0));
  const std::size_t n = static_cast<std::size_t>(x.cols());
  if (n == 0) throw InputError("gresho_vortex: no particles");
  Gresho<Scene> g;
  g.box.periodic = {true, true};
  g.centre = Vec<2, S>(S(0.5), S(0.5));
  g.mass = set.rho0 / double(n);
  const double h0 = eta * std::sqrt(1.0 / double(n)), gamma = double(eos.gamma);
  auto& p = g.particles;
  p.resize(n);
  p.x = x;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    if (!g.box.contains(p.x.col(c))) throw InputError(message("gresho_vortex: particle ", i, " lies outside the box"));
    const double dx = double(p.x(0, c)) - 0.5, dy = double(p.x(1, c)) - 0.5, r = std::hypot(dx, dy);
    const double vphi = GreshoVortex::v_phi(r);
    p.v(0, c) = S(r > 0 ? -vphi * dy / r : 0.0);
    p.v(1, c) = S(r > 0 ? vphi * dx / r : 0.0);
    p.m[i] = S(g.mass);
    p.rho[i] = S(set.rho0);
    p.h[i] = S(h0);
    p.u[i] = S(GreshoVortex::pressure(r) / ((gamma - 1) * set.rho0));
    p.id[i] = static_cast<long long>(i);
  }
  return g;
}

/// L1(v_phi) of the header comment about `centre`, radii by minimum image in `box`.
template <class P, class S>
double gresho_l1_vphi(const P& p, const Box<2, S>& box, const Vec<2, S>& centre, double r_window = 0.5,
                      std::size_t* count = nullptr) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    const Vec<2, S> d = box.min_image(Vec<2, S>(p.x.col(c) - centre));
    const double r = double(d.norm());
    if (!(r < r_window)) continue;
    const double vphi = r > 0 ? (double(d[0]) * double(p.v(1, c)) - double(d[1]) * double(p.v(0, c))) / r : 0.0;
    sum += std::abs(vphi - GreshoVortex::v_phi(r));
    ++n;
  }
  if (count) *count = n;
  if (n == 0) throw InputError(message("gresho_l1_vphi: no particle within r = ", r_window));
  return sum / double(n);
}

}  // namespace sph::scenes
