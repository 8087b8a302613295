#pragma once
// Equal-mass particles for a density that varies along one axis, rho(y) (density jumps and
// smooth shear layers: Kelvin-Helmholtz, contact discontinuities), with a locally isotropic
// spacing everywhere: the particles lie in layers perpendicular to the axis, each layer a
// lattice whose transverse spacing is the local (m/rho)^(1/D), alternate layers shifted by half
// a spacing along every transverse axis (where the density is uniform: a centred rectangular
// lattice in 2-D, body-centred in 3-D, with layer spacing equal to the transverse spacing).
//
// The layers follow the mass coordinate  mu(y) = int_{lo}^{y} rho(y') dy'  (mass per unit
// transverse area). Layer k, holding n_k transverse cells of the transverse area A_t, carries
// sigma_k = m n_k / A_t of it; its lower edge is at mu_k = sum_{j<k} sigma_j and its particles
// sit at y_k = mu^-1(mu_k + sigma_k / 2), so the mean density of every layer is exactly what
// rho(y) integrates to over its slab. n_k = prod_t max(1, round(L_t / s_k)) with
// s_k = (m / rho(y_k))^(1/D) (iterated twice with y_k). Layers are added until the mass runs
// out; the last partial layer is absorbed by scaling m (every sigma_k with it) by
// mu_total / sum_k sigma_k, a change of at most half a layer's mass over the whole domain, after
// which the layers tile [lo, hi] exactly: periodic along the axis when rho is.
//
// mu(y) is tabulated by composite 4-point Gauss-Legendre quadrature on `resolution` cells and
// inverted by bisection on the table with quadrature inside the cell, so a rho(y) with a jump is
// fine when the jump falls on a cell edge or `resolution` is large (the error is then at most
// jump x cell width per layer).
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"
#include "sph/core/types.hpp"

namespace sph::ics {

template <int D, class S>
struct EqualMassLayers {
  VecArray<D, S> x;             ///< positions
  double mass = 0;              ///< the one particle mass
  std::vector<int> layer;       ///< layer index of each particle
  std::vector<double> layer_y;  ///< position of each layer along the axis
};

/// Tabulated mass coordinate of rho on [lo, hi].
class MassCoordinate {
 public:
  MassCoordinate(std::function<double(double)> rho, double lo, double hi, int cells)
      : rho_(std::move(rho)), lo_(lo), hi_(hi), cells_(cells) {
    if (!(hi > lo) || !std::isfinite(hi - lo))
      throw InputError(message("mass coordinate: interval [", lo, ", ", hi, "] is empty or infinite"));
    if (cells < 1) throw InputError(message("mass coordinate: resolution = ", cells, " (must be >= 1)"));
    dy_ = (hi - lo) / cells;
    mu_.assign(std::size_t(cells) + 1, 0.0);
    for (int c = 0; c < cells; ++c)
      mu_[std::size_t(c) + 1] = mu_[std::size_t(c)] + integral(lo + c * dy_, lo + (c + 1) * dy_);
  }
  double total() const { return mu_.back(); }
  double rho(double y) const { return rho_(y); }
  /// mu(y) for y in [lo, hi].
  double at(double y) const {
    const int c = std::clamp(int((y - lo_) / dy_), 0, cells_ - 1);
    return mu_[std::size_t(c)] + integral(lo_ + c * dy_, y);
  }
  /// y with mu(y) = target, target in [0, total].
  double inverse(double target) const {
    const auto it = std::upper_bound(mu_.begin(), mu_.end(), target);
    const int c = std::clamp(int(it - mu_.begin()) - 1, 0, cells_ - 1);
    double a = lo_ + c * dy_, b = a + dy_;
    for (int k = 0; k < 200 && b - a > 1e-15 * (1 + std::abs(a)); ++k) {
      const double mid = 0.5 * (a + b);
      (at(mid) < target ? a : b) = mid;
    }
    return 0.5 * (a + b);
  }

 private:
  // 4-point Gauss-Legendre on [a, b] (exact for polynomials of degree 7).
  double integral(double a, double b) const {
    static constexpr std::array<double, 4> xg{-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                              0.8611363115940526};
    static constexpr std::array<double, 4> wg{0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                              0.3478548451374538};
    const double c = 0.5 * (a + b), r = 0.5 * (b - a);
    double s = 0;
    for (int k = 0; k < 4; ++k) s += wg[std::size_t(k)] * rho_(c + r * xg[std::size_t(k)]);
    return s * r;
  }
  std::function<double(double)> rho_;
  double lo_, hi_, dy_;
  int cells_;
  std::vector<double> mu_;
};

/// Layers of equal-mass particles along `axis` of the box for the density rho(y) (> 0 and finite
/// on the whole axis). `n_ref` is the number of particles across the first transverse axis where
/// the density is rho_ref (this sets the mass: m = rho_ref (L_t1 / n_ref)^D).
template <int D, class S = double>
EqualMassLayers<D, S> equal_mass_layers(const Box<D, S>& box, int axis, const std::function<double(double)>& rho,
                                        int n_ref, double rho_ref, int resolution = 20000) {
  static_assert(D >= 2, "equal_mass_layers: layers need at least one transverse axis");
  if (axis < 0 || axis >= D) throw InputError(message("equal_mass_layers: axis ", axis, " (the box is ", D, "-D)"));
  if (n_ref < 1) throw InputError(message("equal_mass_layers: n_ref = ", n_ref, " (must be >= 1)"));
  if (!(rho_ref > 0) || !std::isfinite(rho_ref))
    throw InputError(message("equal_mass_layers: rho_ref = ", rho_ref, " (must be > 0)"));
  std::array<int, D - 1> t{};  // the transverse axes
  for (int d = 0, k = 0; d < D; ++d)
    if (d != axis) t[std::size_t(k++)] = d;
  const Vec<D, S> L = box.length();
  double area = 1;
  for (int d : t) area *= double(L[d]);
  const double lo = double(box.lo[axis]), hi = double(box.hi[axis]);
  // check rho on the quadrature's own resolution before using it
  for (int c = 0; c <= resolution; ++c) {
    const double y = lo + (hi - lo) * c / resolution, r = rho(y);
    if (!(r > 0) || !std::isfinite(r))
      throw InputError(message("equal_mass_layers: rho(", y, ") = ", r, " (must be positive and finite)"));
  }
  const MassCoordinate mu(rho, lo, hi, resolution);
  const double s_ref = double(L[t[0]]) / n_ref;
  double m = rho_ref * std::pow(s_ref, D);

  // March the layers in the mass coordinate.
  std::vector<std::array<int, D - 1>> counts;
  std::vector<double> sigma;
  double mu_k = 0;
  auto layer_cells = [&](double y) {
    const double s = std::pow(m / mu.rho(y), 1.0 / D);
    std::array<int, D - 1> n{};
    for (std::size_t k = 0; k < t.size(); ++k) n[k] = std::max(1, int(std::lround(double(L[t[k]]) / s)));
    return n;
  };
  auto layer_sigma = [&](const std::array<int, D - 1>& n) {
    double cells = 1;
    for (int c : n) cells *= c;
    return m * cells / area;
  };
  while (true) {
    std::array<int, D - 1> n = layer_cells(mu.inverse(std::min(mu_k, mu.total())));
    for (int it = 0; it < 2; ++it) n = layer_cells(mu.inverse(std::min(mu_k + 0.5 * layer_sigma(n), mu.total())));
    const double sg = layer_sigma(n);
    if (mu_k + 0.5 * sg > mu.total() && !counts.empty()) break;  // the rest is less than half a layer
    counts.push_back(n);
    sigma.push_back(sg);
    mu_k += sg;
    if (counts.size() > 100000000) throw InputError("equal_mass_layers: more than 1e8 layers");
  }
  double sum = 0;
  for (double sg : sigma) sum += sg;
  const double scale = mu.total() / sum;
  m *= scale;

  EqualMassLayers<D, S> out;
  out.mass = m;
  std::size_t total = 0;
  for (const auto& n : counts) {
    std::size_t c = 1;
    for (int v : n) c *= std::size_t(v);
    total += c;
  }
  out.x.resize(D, static_cast<Eigen::Index>(total));
  out.layer.reserve(total);
  std::size_t q = 0;
  double edge = 0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const double sg = sigma[k] * scale;
    double y = mu.inverse(std::min(edge + 0.5 * sg, mu.total()));
    if (!(y < hi)) y = lo;
    out.layer_y.push_back(y);
    edge += sg;
    const auto& n = counts[k];
    const double shift = (k % 2) ? 0.5 : 0.0;
    std::array<int, D - 1> c{};
    std::size_t cells = 1;
    for (int v : n) cells *= std::size_t(v);
    for (std::size_t cell = 0; cell < cells; ++cell, ++q) {
      const auto col = static_cast<Eigen::Index>(q);
      out.x(axis, col) = S(y);
      for (std::size_t a = 0; a < t.size(); ++a) {
        const int d = t[a];
        double u = (c[a] + 0.25 + shift) / n[a];
        if (u >= 1) u -= 1;
        out.x(d, col) = S(double(box.lo[d]) + u * double(L[d]));
      }
      out.layer.push_back(int(k));
      for (std::size_t a = 0; a < t.size(); ++a) {
        if (++c[a] < n[a]) break;
        c[a] = 0;
      }
    }
  }
  return out;
}

}  // namespace sph::ics
