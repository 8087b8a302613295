#pragma once
// The interaction lists of one query group of the gravity walk (gravity/tree_gravity.hpp) and
// their evaluation in structure-of-arrays loops that vectorise (the list form of a grouped tree
// walk: Barnes 1990, J. Comput. Phys. 87, 161). The walk appends, for the whole group,
//   local: the accepted nodes (and far particles, as point masses) far enough from the group
//          for its local expansion (gravity/local_expansion.hpp), gathered into it once per
//          group and evaluated at each target from it;
//   cells: the other accepted nodes, as mass, centre of mass and traceless quadrupole
//          (gravity/multipoles.hpp), evaluated at each target by the far-field formulae per unit G
//            phi += -M/|r| - (r . Q . r) / (2 |r|^5),
//            a   += -M r/|r|^3 + Q . r/|r|^5 - (5/2) (r . Q . r) r/|r|^7,   r = x_i - c;
//   far:   the other particles of every opened leaf whose box lies beyond the softening support
//          of the group (every pair Newtonian):  phi += -m_j/r,  a += -m_j r_ij/r^3;
//   near:  the particles of the other opened leaves, with their h and index: Newtonian first,
//          then the pairs closer than support max(h_i, h_j) exchange the Newtonian law for the
//          softened one (gravity/softening.hpp; Price & Monaghan 2007, MNRAS 374, 1347):
//            phi += m_j (phi(r, h_i) + phi(r, h_j))/2 + m_j/r,
//            a   += -m_j [(phi'(r, h_i) + phi'(r, h_j))/(2r) - 1/r^3] r_ij.
// The cells and the far particles are stored and summed in the far-field type F (S by
// default), with positions relative to the group centre; the near particles, whose Newtonian
// and softened terms cancel at small r, always in S. F = float leaves the force errors as they
// are (their pairs lie beyond the softening support), but rounds each potential to 1e-7,
// which a finite difference of the potential energy (tests/test_gravity_engine.cpp) resolves.
// A particle never acts on itself; a particle at the same position as i adds its softened
// potential and no force. Each target's sums run over the lists in their order, so the result
// is fixed by the walk alone (not by the thread that runs it).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sph/core/inline.hpp"
#include "sph/gravity/multipoles.hpp"

namespace sph {

/// Nodes as mass, centre of mass and quadrupole (Q_xx, Q_xy, Q_xz, Q_yy, Q_yz, Q_zz), in
/// structure-of-arrays form, stored in type T with the centre of mass relative to an origin o
/// (the group centre).
template <class T>
struct NodeList {
  std::vector<T> m, x, y, z, q0, q1, q2, q3, q4, q5;  ///< the first size() entries are the list

  void clear() { n_ = 0; }
  std::size_t size() const { return n_; }
  template <class S>
  void add(const NodeMoments<S>& mo, const std::array<S, 3>& o) {
    const std::size_t k = slot();
    m[k] = T(mo.mass);
    x[k] = T(mo.com[0] - o[0]);
    y[k] = T(mo.com[1] - o[1]);
    z[k] = T(mo.com[2] - o[2]);
    q0[k] = T(mo.quad[0]);
    q1[k] = T(mo.quad[1]);
    q2[k] = T(mo.quad[2]);
    q3[k] = T(mo.quad[3]);
    q4[k] = T(mo.quad[4]);
    q5[k] = T(mo.quad[5]);
  }
  /// A point mass (no quadrupole) at (px, py, pz).
  template <class S>
  void add_point(S mass, S px, S py, S pz, const std::array<S, 3>& o) {
    const std::size_t k = slot();
    m[k] = T(mass);
    x[k] = T(px - o[0]);
    y[k] = T(py - o[1]);
    z[k] = T(pz - o[2]);
    for (auto* v : {&q0, &q1, &q2, &q3, &q4, &q5}) (*v)[k] = T(0);
  }
  std::array<const T*, 6> quad() const { return {q0.data(), q1.data(), q2.data(), q3.data(), q4.data(), q5.data()}; }

 private:
  std::size_t n_ = 0;
  /// The index of a new entry; the arrays grow (doubling) only when full, and keep their size
  /// across clear(), so a reused list allocates nothing.
  std::size_t slot() {
    if (n_ == m.size())
      for (auto* v : {&m, &x, &y, &z, &q0, &q1, &q2, &q3, &q4, &q5}) v->resize(std::max<std::size_t>(64, 2 * n_));
    return n_++;
  }
};

/// A view of a group's near particles: positions, masses, h and tree indices.
template <class S>
struct NearParticles {
  const S *x, *y, *z, *m, *h;
  const std::uint32_t* index;
  std::size_t n;
  // scratch of n entries each for near_correction: which particles are within reach of one
  // target, and their indices
  std::uint8_t* in_reach;
  std::uint32_t* reach;
};

/// The lists of one group in scalar type S, with the cells and far particles in the far-field
/// type F (positions relative to the group centre).
template <class S, class F = S>
struct GravityLists {
  NodeList<F> cells;  ///< evaluated at every target (M2P)
  NodeList<S> local;  ///< gathered into the group's local expansion (gravity/local_expansion.hpp)
  // far particles: position relative to the group centre, and mass
  std::vector<F> fx, fy, fz, fm;
  // near particles: position, mass, h and index in the tree's order
  std::vector<S> nx, ny, nz, nm, nh;
  std::vector<std::uint32_t> ni;
  std::vector<std::uint8_t> in_reach;  // near_correction's scratch (near())
  std::vector<std::uint32_t> reach;

  void clear() {
    cells.clear();
    local.clear();
    for (auto* v : {&fx, &fy, &fz, &fm}) v->clear();
    for (auto* v : {&nx, &ny, &nz, &nm, &nh}) v->clear();
    ni.clear();
  }
  std::size_t particles() const { return fm.size() + nm.size(); }
  /// The near particles' view, with near_correction's scratch at least as long as the list (it
  /// only grows, so a reused list allocates nothing once it has grown).
  NearParticles<S> near() {
    if (reach.size() < nm.size()) {
      in_reach.resize(nm.size());
      reach.resize(nm.size());
    }
    return {nx.data(), ny.data(), nz.data(), nm.data(), nh.data(), ni.data(), nm.size(), in_reach.data(), reach.data()};
  }

  /// Far particle j of the tree's order (x[d] the coordinates, m the masses), o the group centre.
  void add_far(const S* const x[3], const S* m, std::uint32_t j, const std::array<S, 3>& o) {
    fx.push_back(F(x[0][j] - o[0]));
    fy.push_back(F(x[1][j] - o[1]));
    fz.push_back(F(x[2][j] - o[2]));
    fm.push_back(F(m[j]));
  }
  /// Near particles [j0, j1) of the tree's order, with h.
  void add_near(const S* const x[3], const S* m, const S* h, std::uint32_t j0, std::uint32_t j1) {
    nx.insert(nx.end(), x[0] + j0, x[0] + j1);
    ny.insert(ny.end(), x[1] + j0, x[1] + j1);
    nz.insert(nz.end(), x[2] + j0, x[2] + j1);
    nm.insert(nm.end(), m + j0, m + j1);
    nh.insert(nh.end(), h + j0, h + j1);
    for (std::uint32_t j = j0; j < j1; ++j) ni.push_back(j);
  }
};

/// The cells' field at target (xi, yi, zi), added to a[3] and phi (the header's formulae;
/// quadrupole terms only when Quadrupole).
template <bool Quadrupole, class S, class T>
SPH_ALWAYS_INLINE void cells_field(const NodeList<T>& L, T xi, T yi, T zi, S a[3], S& phi) {
  const std::size_t nc = L.size();
  const T *cm = L.m.data(), *cx = L.x.data(), *cy = L.y.data(), *cz = L.z.data();
  const T *q0 = L.q0.data(), *q1 = L.q1.data(), *q2 = L.q2.data(), *q3 = L.q3.data(), *q4 = L.q4.data(),
          *q5 = L.q5.data();
  T ax = 0, ay = 0, az = 0, ph = 0;
#pragma omp simd reduction(+ : ax, ay, az, ph)
  for (std::size_t c = 0; c < nc; ++c) {
    const T dx = xi - cx[c], dy = yi - cy[c], dz = zi - cz[c];
    const T r2 = dx * dx + dy * dy + dz * dz;
    const T ri = T(1) / std::sqrt(r2), ri2 = ri * ri, ri3 = ri * ri2;
    const T mri3 = cm[c] * ri3;
    T px = -mri3 * dx, py = -mri3 * dy, pz = -mri3 * dz, pp = -cm[c] * ri;
    if constexpr (Quadrupole) {
      const T Qx = q0[c] * dx + q1[c] * dy + q2[c] * dz;
      const T Qy = q1[c] * dx + q3[c] * dy + q4[c] * dz;
      const T Qz = q2[c] * dx + q4[c] * dy + q5[c] * dz;
      const T rQr = dx * Qx + dy * Qy + dz * Qz;
      const T ri5 = ri3 * ri2, ri7 = ri5 * ri2;
      const T t = T(2.5) * rQr * ri7;
      px += Qx * ri5 - t * dx;
      py += Qy * ri5 - t * dy;
      pz += Qz * ri5 - t * dz;
      pp -= T(0.5) * rQr * ri5;
    }
    ax += px;
    ay += py;
    az += pz;
    ph += pp;
  }
  a[0] += S(ax);
  a[1] += S(ay);
  a[2] += S(az);
  phi += S(ph);
}

/// The Newtonian field of n particles (x, y, z, m) at target (xi, yi, zi): pairs at zero
/// distance (the target itself, or a coincident particle) add nothing here.
template <class S, class T>
SPH_ALWAYS_INLINE void newtonian_field(std::size_t n, const T* x, const T* y, const T* z, const T* m, T xi, T yi, T zi,
                                       S a[3], S& phi) {
  T ax = 0, ay = 0, az = 0, ph = 0;
#pragma omp simd reduction(+ : ax, ay, az, ph)
  for (std::size_t j = 0; j < n; ++j) {
    const T dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
    const T d2 = dx * dx + dy * dy + dz * dz;
    const T w = d2 > T(0) ? T(1) : T(0);  // 0 for a pair at zero distance (no branch: it vectorises)
    const T ri = T(1) / std::sqrt(d2 + (T(1) - w)), mj = w * m[j];
    const T f = mj * ri * ri * ri;
    ax -= f * dx;
    ay -= f * dy;
    az -= f * dz;
    ph -= mj * ri;
  }
  a[0] += S(ax);
  a[1] += S(ay);
  a[2] += S(az);
  phi += S(ph);
}

/// The softened law's correction over the near particles for target i (tree index i, position
/// xi, softening h_i with hinv = 1/h_i): pairs closer than support max(h_i, h_j) exchange the
/// Newtonian law (added by newtonian_field) for the softened one. Most near particles lie beyond
/// reach, so the loop runs in three passes that each vectorise or have no branch: the reach test
/// of every particle, the indices of those in reach (compacted), and the two laws over them
/// (bench/README.md, "Self-gravity" and "The near correction in three passes").
template <class Law, class S>
SPH_ALWAYS_INLINE void near_correction(const NearParticles<S>& L, std::uint32_t i, S xi, S yi, S zi, S hi, S hinv,
                                       S a[3], S& phi) {
  const S support = Law::support;
  const S *x = L.x, *y = L.y, *z = L.z, *m = L.m, *h = L.h;
  const std::uint32_t* index = L.index;
  std::uint8_t* in = L.in_reach;
  std::uint32_t* reach = L.reach;
#pragma omp simd
  for (std::size_t j = 0; j < L.n; ++j) {
    const S dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
    const S r2 = dx * dx + dy * dy + dz * dz;
    const S hm = support * std::max(hi, h[j]);
    in[j] = (r2 < hm * hm) & (index[j] != i);
  }
  std::size_t nr = 0;
  for (std::size_t j = 0; j < L.n; ++j) {
    reach[nr] = static_cast<std::uint32_t>(j);
    nr += in[j];
  }
  using Shape = typename Law::Shape;
  S ax = 0, ay = 0, az = 0, ph = 0;
#pragma omp simd reduction(+ : ax, ay, az, ph)
  for (std::size_t k = 0; k < nr; ++k) {
    const std::uint32_t j = reach[k];
    const S dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
    const S r2 = dx * dx + dy * dy + dz * dz;
    const S r = std::sqrt(r2);
    const S hjinv = S(1) / h[j];
    S pi, fi, pj, fj;
    Shape::eval(r * hinv, pi, fi);
    Shape::eval(r * hjinv, pj, fj);
    const S mj = m[j], w = S(0.5) * mj;
    const S ri = r > S(0) ? S(1) / r : S(0);
    const S df = (w * (fi * hinv * hinv + fj * hjinv * hjinv) - mj * ri * ri) * ri;  // softened minus Newtonian
    ax -= df * dx;
    ay -= df * dy;
    az -= df * dz;
    ph += w * (pi * hinv + pj * hjinv) + mj * ri;
  }
  a[0] += ax;
  a[1] += ay;
  a[2] += az;
  phi += ph;
}

}  // namespace sph
