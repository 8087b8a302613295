#pragma once
// The softened law of gravity: the potential of a particle whose mass is spread as its SPH
// kernel (Price & Monaghan 2007, MNRAS 374, 1347, section 2: "kernel softening"). A unit mass
// with density W(r, h) has, by Gauss's theorem,
//   d phi/dr (r, h) = M(r) / r^2,   M(r) = 4 pi int_0^r W(r', h) r'^2 dr',
//   phi(r, h)      = -1/r for r >= H (the support radius), else -1/H - int_r^H d phi/dr dr',
// and in q = r/h these are phi = phi~(q)/h, d phi/dr = f~(q)/h^2, and
//   d phi/dh = -(phi~(q) + q f~(q)) / h^2,
// zero beyond the support. The polynomials below were integrated from the kernels' shapes
// (kernels/cubic_spline.hpp, kernels/wendland.hpp) in 3-D; the cubic spline's are those of
// Price & Monaghan 2007, appendix A. Every kernel's M reaches 1 at the support, so the law is
// Newtonian beyond it, continuous with its first derivative at the edge.
//
// A pair i, j interacts through the mean of the two laws (Price & Monaghan 2007, section 2.3),
//   phi_ij = (phi(r, h_i) + phi(r, h_j)) / 2,
// so forces are antisymmetric and momentum is conserved. A collisionless particle has a fixed
// softening epsilon, "Plummer-equivalent": its kernel h is chosen so that the potential at its
// centre is that of a Plummer sphere of scale epsilon, phi(0, h) = -1/epsilon, i.e.
//   h = -phi~(0) epsilon   (for the cubic spline h = 1.4 epsilon: support 2.8 epsilon, as
//   GADGET-2; Springel 2005, MNRAS 364, 1105, section 2.1).
// Only 3-D has a softened law here; a kernel without one (the Gaussian has no compact
// support) is refused at compile time.
#include <type_traits>

#include "sph/kernels/cubic_spline.hpp"
#include "sph/kernels/wendland.hpp"

namespace sph {

/// phi~, f~ = d phi~/dq and -(phi~ + q f~) of one kernel shape in 3-D (support q = 2); the
/// primary template is deliberately empty: a kernel with no entry has no softened law.
template <class Shape>
struct SoftenedShape {};

template <class S>
struct SoftenedShape<CubicSplineShape<3, S>> {
  static constexpr S support = 2;
  static constexpr S phi0 = S(-7) / S(5);  ///< phi~(0)
  // q < 1:     phi~ = q^5/10 - 3q^4/10 + 2q^2/3 - 7/5,  f~ = q^4/2 - 6q^3/5 + 4q/3
  // 1 <= q < 2: phi~ = -q^5/30 + 3q^4/10 - q^3 + 4q^2/3 - 8/5 + 1/(15q),
  //             f~ = -q^4/6 + 6q^3/5 - 3q^2 + 8q/3 - 1/(15q^2)
  // (Price & Monaghan 2007, appendix A).
  static void eval(S q, S& phi, S& f) {
    const S q2 = q * q;
    if (q < S(1)) {
      phi = ((S(0.1) * q - S(0.3)) * q2 + S(2) / S(3)) * q2 - S(1.4);
      f = q * ((S(0.5) * q - S(1.2)) * q2 + S(4) / S(3));
    } else if (q < S(2)) {
      const S qi = S(1) / q;
      phi = (((-q / S(30) + S(0.3)) * q - S(1)) * q + S(4) / S(3)) * q2 - S(1.6) + qi / S(15);
      f = (((-q / S(6) + S(1.2)) * q - S(3)) * q + S(8) / S(3)) * q - qi * qi / S(15);
    } else {
      phi = -S(1) / q;
      f = S(1) / q2;
    }
  }
};

template <class S>
struct SoftenedShape<WendlandC2Shape<3, S>> {
  static constexpr S support = 2;
  static constexpr S phi0 = S(-3) / S(2);
  // q < 2: phi~ = 3q^7/256 - 15q^6/128 + 7q^5/16 - 21q^4/32 + 7q^2/8 - 3/2,
  //        f~ = 21q^6/256 - 45q^5/64 + 35q^4/16 - 21q^3/8 + 7q/4
  // (integrated from f = (1 - q/2)^4 (1 + 2q), sigma = 21/(16 pi), by the header's formulae).
  static void eval(S q, S& phi, S& f) {
    if (q < S(2)) {
      const S q2 = q * q;
      phi = ((((S(3) / S(256) * q - S(15) / S(128)) * q + S(7) / S(16)) * q - S(21) / S(32)) * q2 + S(7) / S(8)) * q2 -
            S(1.5);
      f = q * ((((S(21) / S(256) * q - S(45) / S(64)) * q + S(35) / S(16)) * q - S(21) / S(8)) * q2 + S(7) / S(4));
    } else {
      phi = -S(1) / q;
      f = S(1) / (q * q);
    }
  }
};

template <class S>
struct SoftenedShape<WendlandC4Shape<3, S>> {
  static constexpr S support = 2;
  static constexpr S phi0 = S(-55) / S(32);
  // q < 2: phi~ = 105q^10/32768 - 11q^9/256 + 1925q^8/8192 - 165q^7/256 + 825q^6/1024
  //               - 231q^4/256 + 165q^2/128 - 55/32,
  //        f~ = 525q^9/16384 - 99q^8/256 + 1925q^7/1024 - 1155q^6/256 + 2475q^5/512
  //               - 231q^3/64 + 165q/64
  // (integrated from f = (1 - q/2)^6 (1 + 3q + 35q^2/12), sigma = 495/(256 pi)).
  static void eval(S q, S& phi, S& f) {
    if (q < S(2)) {
      const S q2 = q * q;
      const S hi_phi = ((((S(105) / S(32768) * q - S(11) / S(256)) * q + S(1925) / S(8192)) * q - S(165) / S(256)) * q +
                        S(825) / S(1024)) *
                       q2;
      phi = ((hi_phi - S(231) / S(256)) * q2 + S(165) / S(128)) * q2 - S(55) / S(32);
      const S hi_f = ((((S(525) / S(16384) * q - S(99) / S(256)) * q + S(1925) / S(1024)) * q - S(1155) / S(256)) * q +
                      S(2475) / S(512)) *
                     q2;
      f = q * ((hi_f - S(231) / S(64)) * q2 + S(165) / S(64));
    } else {
      phi = -S(1) / q;
      f = S(1) / (q * q);
    }
  }
};

/// True when the kernel has a softened law (3-D cubic spline, Wendland C2, C4).
template <class Kernel>
inline constexpr bool has_softened_law = requires(typename Kernel::Scalar q, typename Kernel::Scalar& a) {
  SoftenedShape<typename Kernel::shape>::eval(q, a, a);
};

/// The softened law of the kernel (see the header comment): a unit point mass's potential,
/// its radial derivative and its h-derivative.
template <class Kernel>
struct SoftenedGravity {
  using S = typename Kernel::Scalar;
  using Shape = SoftenedShape<typename Kernel::shape>;
  static_assert(Kernel::dim == 3, "self-gravity is 3-D only");
  static_assert(has_softened_law<Kernel>,
                "this kernel has no softened gravity law (cubic spline, Wendland C2 and C4 have one)");
  static constexpr S support = Shape::support;

  /// phi(r, h) = phi~(r/h)/h.
  static S phi(S r, S h) {
    S p, f;
    Shape::eval(r / h, p, f);
    return p / h;
  }
  /// d phi/dr (r, h) = f~(r/h)/h^2 (>= 0: the attraction per unit mass is G m d phi/dr).
  static S dphi_dr(S r, S h) {
    S p, f;
    Shape::eval(r / h, p, f);
    return f / (h * h);
  }
  /// d phi/dh (r, h) = -(phi~(q) + q f~(q))/h^2, zero for r >= support h.
  static S dphi_dh(S r, S h) {
    const S q = r / h;
    if (q >= support) return S(0);
    S p, f;
    Shape::eval(q, p, f);
    return -(p + q * f) / (h * h);
  }
  /// phi and (d phi/dr)/r of a pair at squared distance r2 > 0 with softening h (1/h given):
  /// the inner loop's form, a_i = -G m_j (d phi/dr / r) r_ij.
  static void pair(S r2, S r, S hinv, S& phi_out, S& f_over_r) {
    if (r2 >= support * support / (hinv * hinv)) {
      const S ri = S(1) / r;
      phi_out = -ri;
      f_over_r = ri * ri * ri;
      return;
    }
    S p, f;
    const S q = r * hinv;
    Shape::eval(q, p, f);
    phi_out = p * hinv;
    f_over_r = q > S(0) ? f * hinv * hinv / r : S(0);
  }
  /// The kernel h of a collisionless particle of Plummer-equivalent softening epsilon:
  /// phi(0, h) = -1/epsilon.
  static S plummer_equivalent_h(S epsilon) { return -Shape::phi0 * epsilon; }
  /// The self-potential phi(0, h) = phi~(0)/h.
  static S self_phi(S h) { return Shape::phi0 / h; }
};

}  // namespace sph
