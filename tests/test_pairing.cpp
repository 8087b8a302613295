// ctest-labels: stability physics
// The pairing instability (Dehnen & Aly 2012, MNRAS 425, 1068, sections 3-4; Schuessler &
// Schmitt 1981; Price 2012, J. Comput. Phys. 231, 759, section 2.6). A kernel whose Fourier
// transform goes negative (the cubic spline M4 in 3-D) makes a uniform particle lattice
// unstable to pairing once the neighbour number is large: particles close in on each other in
// pairs, and the resolution is that of half as many particles. The Wendland kernels have
// non-negative transforms and stay stable at any neighbour number.
//
// The set-up: a periodic 3-D cubic lattice of 10^3 particles (spacing dx = 0.1), each moved by a
// random offset of up to 0.1 dx per axis, gas at rest with rho = 1, c = 1 (gamma = 5/3), no
// artificial viscosity (it only slows the growth: with alpha = 1, M4 at eta = 2.5 still pairs by
// t = 6, measured). h = 2 dx (eta = 2: N_ngb = 4 pi/3 (2 eta)^3 = 268 inside 2h) for both
// kernels. Measured: the smallest nearest-neighbour separation, over the mean spacing dx, and the
// fraction of particles whose nearest neighbour is closer than dx/2. At the start both are
// >= 0.8 dx and 0.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "sph/ics/lattice.hpp"
#include "sph/kernels/cubic_spline.hpp"
#include "sph/kernels/wendland.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace test_pairing {

using namespace sph;

namespace {

constexpr std::array<bool, 3> all_periodic{true, true, true};
constexpr Physics inviscid{.viscosity = false};
template <template <int, class> class K>
using Lattice = Scene<3, double, K, IdealGas, fields_for(inviscid, true)>;

constexpr int n_side = 10;
constexpr double dx = 1.0 / n_side, gamma_ = 5.0 / 3.0;

struct Pairing {
  double min_separation;  ///< smallest nearest-neighbour distance / dx
  double paired;          ///< fraction of particles with a neighbour closer than dx/2
};

template <class P>
Pairing pairing(const P& p, const Box<3, double>& box) {
  double dmin = std::numeric_limits<double>::infinity();
  std::size_t paired = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double di = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < p.size(); ++j)
      if (j != i)
        di = std::min(di, box.min_image(Vec<3, double>(p.x.col(Eigen::Index(i)) - p.x.col(Eigen::Index(j)))).norm());
    dmin = std::min(dmin, di);
    if (di < 0.5 * dx) ++paired;
  }
  return {dmin / dx, double(paired) / double(p.size())};
}

// Deterministic offsets in [-1, 1): a 64-bit LCG (Knuth, TAOCP vol. 2, MMIX constants).
struct Lcg {
  std::uint64_t s;
  double next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(s >> 11) * 0x1.0p-53 * 2 - 1;
  }
};

template <class Sc>
std::pair<Pairing, Pairing> relax(double t_end, Gradients gradients = Gradients::standard) {
  Box<3, double> box;
  box.periodic = all_periodic;
  typename Sc::Particles p;
  const auto x = ics::cubic_lattice<3, double>(box, n_side);
  p.resize(std::size_t(x.cols()));
  Lcg rng{12345};
  const double u = 1.0 / (gamma_ * (gamma_ - 1));  // c^2 = gamma (gamma - 1) u = 1
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto c = Eigen::Index(i);
    for (int d = 0; d < 3; ++d) p.x(d, c) = x(d, c) + 0.1 * dx * rng.next();
    p.x.col(c) = box.wrap(p.x.col(c));
    p.v.col(c).setZero();
    p.m[i] = dx * dx * dx;
    p.h[i] = 2 * dx;
    p.u[i] = u;
    p.rho[i] = 1;
    p.id[i] = static_cast<long long>(i);
  }
  Parameters<Sc> prm;
  prm.eos.gamma = gamma_;
  prm.physics = inviscid;
  prm.physics.gradients = gradients;
  prm.h.eta = 2.0;
  const Pairing before = pairing(p, box);
  Simulation<Sc> sim(p, prm, box);
  sim.advance_to(t_end);
  return {before, pairing(sim.particles(), box)};
}

/// Relax the noisy lattice to t = 5 with M4 and with Wendland C2 and check that M4 pairs up and
/// C2 stays regular: five sound crossings of the box, 50 of the lattice spacing.
void check_m4_pairs_c2_holds(Gradients gradients) {
  const auto [m4_0, m4] = relax<Lattice<CubicSpline>>(5.0, gradients);
  const auto [c2_0, c2] = relax<Lattice<WendlandC2>>(5.0, gradients);
  INFO(name_of(gradients) << " gradients, min separation / dx: M4 " << m4_0.min_separation << " -> "
                          << m4.min_separation << " (paired " << m4.paired << "), C2 " << c2_0.min_separation << " -> "
                          << c2.min_separation << " (paired " << c2.paired << ")");
  CHECK(m4_0.min_separation > 0.8);
  CHECK(c2_0.min_separation > 0.8);
  // M4: pairs form (closer than dx/2) for a sizeable fraction of the particles.
  CHECK(m4.min_separation < 0.3);
  CHECK(m4.paired > 0.3);
  // C2: the lattice stays regular, no particle closer than 0.7 dx to another.
  CHECK(c2.min_separation > 0.7);
  CHECK(c2.paired == 0);
}

}  // namespace

TEST_CASE(
    "Pairing instability: M4 at 268 neighbours pairs particles up, Wendland C2 at the same "
    "neighbour number keeps them apart (Dehnen & Aly 2012)",
    "[stability][pairing]") {
  // Measured: M4 0.61 dx at t = 2, pairs from t = 3 on, min 0.07 dx and 68 % paired at t = 5;
  // C2 0.77 ... 0.83 dx throughout.
  check_m4_pairs_c2_holds(Gradients::standard);
}

TEST_CASE("Pairing with IAD gradients (Garcia-Senz et al. 2012): the kernel decides, as with the kernel gradient",
          "[stability][pairing]") {
  // IAD replaces grad W in the forces by C_i (r_j - r_i) W_ij (physics/iad.hpp), but the pairing
  // comes from the kernel's shape: measured at t = 5, M4 0.055 dx and 61 % paired, C2 0.74 dx and
  // none paired, as with the kernel gradient above.
  check_m4_pairs_c2_holds(Gradients::iad);
}

}  // namespace test_pairing
