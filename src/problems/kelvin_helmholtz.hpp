#pragma once
// The Kelvin-Helmholtz instability with smooth, well-posed initial conditions (McNally, Lyra &
// Passy 2012, ApJS 201, 18, section 2): the periodic unit square, two shear layers at y = 1/4 and
// y = 3/4 whose density and velocity change over a length L,
//   rho(y) = rho1 - rho_m e^{(y - 1/4)/L}     0   <= y < 1/4      rho_m = (rho1 - rho2)/2
//            rho2 + rho_m e^{(1/4 - y)/L}     1/4 <= y < 1/2
//            rho2 + rho_m e^{(y - 3/4)/L}     1/2 <= y < 3/4
//            rho1 - rho_m e^{(3/4 - y)/L}     3/4 <= y < 1
// and v_x(y) the same with (U1, U2, U_m = (U1 - U2)/2) in place of (rho1, rho2, rho_m); uniform
// pressure P0; the seed v_y = A sin(2 pi x / lambda). Defaults: rho1 = 1, rho2 = 2, U1 = 0.5,
// U2 = -0.5, L = 0.025, P0 = 2.5, gamma = 5/3, A = 0.01, lambda = 1/2.
//
// Particles: equal masses in layers that follow rho(y) (ics/equal_mass.hpp), n across x where
// rho = rho1 (so about n^2 (rho1 + rho2)/(2 rho1) in all); velocities and u = P0/((gamma-1) rho)
// from the profile at each particle's y (the exact profile, not the SPH density).
//
// Mode amplitude (McNally et al. 2012, section 3, their diagnostic written for particles with
// volume V_i = m_i/rho_i in place of the cell area): with the weight
//   d_i = V_i exp(-k |y_i - 1/4|)  for y_i < 1/2,   V_i exp(-k |(1 - y_i) - 1/4|)  otherwise,
//   s = sum_i v_y,i sin(k x_i) d_i / sum_i d_i,   c = sum_i v_y,i cos(k x_i) d_i / sum_i d_i,
//   M = 2 sqrt(s^2 + c^2),
// k = 2 pi / lambda; the seed has M = A.
//
// The linear growth rate the amplitude is compared with: the eigenmode of one of the two layers
// (the one at y = 1/4, with the profile continued beyond [0, 1/2] by its own formula: the other
// layer is 1/2 away, coupling as exp(-k/2) = 0.2 % for lambda = 1/2) from the compressible
// linearised Euler equations, scenes/shear_layer_stability.hpp. For the defaults,
// Im omega = 2.82 (compressible at P0 = 2.5; 3.02 in the incompressible limit), against the
// vortex sheet's k |U1 - U2| sqrt(rho1 rho2)/(rho1 + rho2) = 5.92: the smooth layer grows at
// half the rate of the sharp one. The seed A sin(k x) is not the eigenmode: kh_linear_amplitude
// follows it through the linearised equations, transient included, so the SPH amplitude M(t)
// can be compared with linear theory curve against curve and not only in its final slope.
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "problems/shear_layer_stability.hpp"
#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"
#include "sph/core/types.hpp"
#include "sph/ics/equal_mass.hpp"

namespace sph::scenes {

struct KelvinHelmholtzSetup {
  double rho1 = 1, rho2 = 2;   ///< outer (0 < y < 1/4, 3/4 < y < 1) and inner densities
  double U1 = 0.5, U2 = -0.5;  ///< outer and inner velocities along x
  double L = 0.025;            ///< transition length
  double P0 = 2.5;             ///< uniform pressure
  double amplitude = 0.01;     ///< A of the seed v_y = A sin(k x)
  double wavelength = 0.5;     ///< lambda (must divide 1)

  double k() const { return 2 * std::numbers::pi / wavelength; }

  void validate() const {
    auto pos = [](double v) { return v > 0 && std::isfinite(v); };
    if (!pos(rho1) || !pos(rho2))
      throw InputError(message("Kelvin-Helmholtz set-up: rho1 = ", rho1, ", rho2 = ", rho2, " (must be > 0)"));
    if (!std::isfinite(U1) || !std::isfinite(U2))
      throw InputError(message("Kelvin-Helmholtz set-up: U1 = ", U1, ", U2 = ", U2, " (must be finite)"));
    if (!pos(L) || !(L < 0.1)) throw InputError(message("Kelvin-Helmholtz set-up: L = ", L, " (must lie in (0, 0.1))"));
    if (!pos(P0)) throw InputError(message("Kelvin-Helmholtz set-up: P0 = ", P0, " (must be > 0)"));
    if (!(amplitude >= 0) || !std::isfinite(amplitude))
      throw InputError(message("Kelvin-Helmholtz set-up: amplitude = ", amplitude, " (must be >= 0)"));
    const double waves = 1 / wavelength;
    if (!pos(wavelength) || std::abs(waves - std::round(waves)) > 1e-9)
      throw InputError(message("Kelvin-Helmholtz set-up: wavelength = ", wavelength,
                               " (must divide the unit box: 1, 1/2, 1/3, ...)"));
  }

  /// The McNally profile q(y) for outer value q1, inner q2 (y taken modulo 1).
  double profile(double q1, double q2, double y) const {
    y -= std::floor(y);
    const double qm = 0.5 * (q1 - q2);
    if (y < 0.25) return q1 - qm * std::exp((y - 0.25) / L);
    if (y < 0.5) return q2 + qm * std::exp((0.25 - y) / L);
    if (y < 0.75) return q2 + qm * std::exp((y - 0.75) / L);
    return q1 - qm * std::exp((0.75 - y) / L);
  }
  /// d q / dy of the same.
  double profile_slope(double q1, double q2, double y) const {
    y -= std::floor(y);
    const double qm = 0.5 * (q1 - q2);
    if (y < 0.25) return -qm / L * std::exp((y - 0.25) / L);
    if (y < 0.5) return -qm / L * std::exp((0.25 - y) / L);
    if (y < 0.75) return qm / L * std::exp((y - 0.75) / L);
    return qm / L * std::exp((0.75 - y) / L);
  }
  double density(double y) const { return profile(rho1, rho2, y); }
  double velocity_x(double y) const { return profile(U1, U2, y); }
  double velocity_y(double x) const { return amplitude * std::sin(k() * x); }

  /// The layer at y = 1/4 on its own (header comment), for shear_layer_mode.
  ShearLayer lower_layer(double gamma) const {
    ShearLayer s;
    const double qr = 0.5 * (rho1 - rho2), qu = 0.5 * (U1 - U2), l = L;
    const double r1 = rho1, r2 = rho2, u1 = U1, u2 = U2;
    s.rho = [=](double y) {
      return y < 0.25 ? r1 - qr * std::exp((y - 0.25) / l) : r2 + qr * std::exp((0.25 - y) / l);
    };
    s.U = [=](double y) { return y < 0.25 ? u1 - qu * std::exp((y - 0.25) / l) : u2 + qu * std::exp((0.25 - y) / l); };
    s.dU = [=](double y) { return -qu / l * std::exp(-std::abs(y - 0.25) / l); };
    s.P0 = P0;
    s.gamma = gamma;
    s.y_lo = 0.25 - 25 * L;  // the profile is uniform there to exp(-25)
    s.y_hi = 0.25 + 25 * L;
    s.y_match = 0.25;
    return s;
  }

  /// The linear eigenmode of the layer: Im omega is the growth rate of M.
  ShearMode linear_mode(double gamma) const {
    // start from the vortex sheet: omega = k (rho1 U1 + rho2 U2)/(rho1 + rho2) + i k |dU| sqrt(rho1 rho2)/(rho1 + rho2)
    const double kk = k(), sr = rho1 + rho2;
    const std::complex<double> guess(0.5 * kk * (rho1 * U1 + rho2 * U2) / sr,
                                     0.5 * kk * std::abs(U1 - U2) * std::sqrt(rho1 * rho2) / sr);
    return shear_layer_mode(lower_layer(gamma), kk, guess, 20000);
  }
};

template <class Scene>
struct KelvinHelmholtz {
  using S = typename Scene::Scalar;
  typename Scene::Particles particles;
  Box<2, S> box;
  double mass = 0;
  std::size_t layers = 0;
};

/// The set-up with n particles across x where rho = rho1.
template <class Scene>
KelvinHelmholtz<Scene> kelvin_helmholtz(const KelvinHelmholtzSetup& set, int n, const typename Scene::Eos& eos,
                                        double eta) {
  static_assert(Scene::dim == 2, "the Kelvin-Helmholtz set-up is 2-D");
  static_assert(Scene::Eos::needs_energy, "the Kelvin-Helmholtz set-up lays down u: it needs an EOS with energy");
  using S = typename Scene::Scalar;
  set.validate();
  eos.validate();
  if (n < 4) throw InputError(message("kelvin_helmholtz: n = ", n, " particles across (need at least 4)"));
  if (!(eta > 0)) throw InputError(message("kelvin_helmholtz: eta = ", eta));
  KelvinHelmholtz<Scene> kh;
  kh.box.periodic = {true, true};
  const auto lay = ics::equal_mass_layers<2, S>(
      kh.box, 1, [&](double y) { return set.density(y); }, n, set.rho1);
  kh.mass = lay.mass;
  kh.layers = lay.layer_y.size();
  auto& p = kh.particles;
  const std::size_t N = static_cast<std::size_t>(lay.x.cols());
  p.resize(N);
  p.x = lay.x;
  const double gamma = double(eos.gamma);
  for (std::size_t i = 0; i < N; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    const double x = double(p.x(0, c)), y = double(p.x(1, c)), rho = set.density(y);
    p.v(0, c) = S(set.velocity_x(y));
    p.v(1, c) = S(set.velocity_y(x));
    p.m[i] = S(lay.mass);
    p.rho[i] = S(rho);
    p.h[i] = S(eta * std::sqrt(lay.mass / rho));
    p.u[i] = S(set.P0 / ((gamma - 1) * rho));
    p.id[i] = static_cast<long long>(i);
  }
  return kh;
}

/// The McNally weight of the mode amplitude at height y (volume factor aside).
inline double kh_mode_weight(double k, double y) {
  y -= std::floor(y);
  return y < 0.5 ? std::exp(-k * std::abs(y - 0.25)) : std::exp(-k * std::abs((1 - y) - 0.25));
}

/// The mode amplitude M of the header comment.
template <class P>
double kh_mode_amplitude(const P& p, const KelvinHelmholtzSetup& set) {
  static_assert(P::dim == 2, "the Kelvin-Helmholtz amplitude is 2-D");
  const double k = set.k();
  double s = 0, c = 0, d = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto col = static_cast<Eigen::Index>(i);
    const double x = double(p.x(0, col)), y = double(p.x(1, col));
    const double di = double(p.m[i]) / double(p.rho[i]) * kh_mode_weight(k, y);
    const double vy = double(p.v(1, col));
    s += vy * std::sin(k * x) * di;
    c += vy * std::cos(k * x) * di;
    d += di;
  }
  if (!(d > 0)) throw InputError("kh_mode_amplitude: no particles");
  return 2 * std::sqrt((s / d) * (s / d) + (c / d) * (c / d));
}

/// Linear theory for the seed itself: the mode amplitude M(t) of the linearised evolution of
/// v_y = A sin(k x) on the two-layer profile (ShearFlowEvolution, scenes/shear_layer_stability.hpp),
/// with v_y = Re(v'(y) e^{ikx}) and the amplitude's integrals over x done exactly:
///   M(t) = |int v'(y, t) w(y) dy| / int w(y) dy,   w = exp(-k |y - 1/4|) (mirrored above 1/2),
/// at each of the (ascending) `times`. It includes the seed's transient (the part of A sin(k x)
/// that is not the eigenmode) and tends to exp(Im omega t) growth. For the defaults the grid
/// converges at second order (U'' jumps at the layer centres): 1024 cells are within 8e-4 of
/// 2048 in M up to t = 2 (512: 3.8e-3), and the rate of M over 1 <= t <= 2 is 2.826 against the
/// eigenvalue's 2.819: the two solutions of the linear problem check each other.
inline std::vector<double> kh_linear_amplitude(const KelvinHelmholtzSetup& set, double gamma,
                                               const std::vector<double>& times, int cells = 1024) {
  set.validate();
  ShearFlowEvolution ev([&](double y) { return set.density(y); }, [&](double y) { return set.velocity_x(y); },
                        [&](double y) { return set.profile_slope(set.U1, set.U2, y); }, set.P0, gamma, set.k(), 1.0,
                        cells);
  const std::complex<double> v0(0, -set.amplitude);  // A sin(kx) = Re(-i A e^{ikx})
  ev.set_v([&](double) { return v0; });
  double wsum = 0;
  std::vector<double> w(ev.y().size());
  for (std::size_t q = 0; q < w.size(); ++q) wsum += (w[q] = kh_mode_weight(set.k(), ev.y()[q]));
  std::vector<double> M;
  M.reserve(times.size());
  for (double t : times) {
    ev.advance_to(t);
    std::complex<double> s = 0;
    for (std::size_t q = 0; q < w.size(); ++q) s += ev.v()[q] * w[q];
    M.push_back(std::abs(s) / wsum);
  }
  return M;
}

/// Least-squares slope of ln M against t over the samples with t_from <= t <= t_to.
inline double exponential_growth_rate(const std::vector<double>& t, const std::vector<double>& M, double t_from,
                                      double t_to, std::size_t* used = nullptr) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < t.size() && k < M.size(); ++k) {
    if (t[k] < t_from || t[k] > t_to || !(M[k] > 0)) continue;
    const double y = std::log(M[k]);
    st += t[k];
    sy += y;
    stt += t[k] * t[k];
    sty += t[k] * y;
    ++n;
  }
  if (used) *used = n;
  if (n < 2) return std::nan("");
  const double den = double(n) * stt - st * st;
  return den > 0 ? (double(n) * sty - st * sy) / den : std::nan("");
}

}  // namespace sph::scenes
