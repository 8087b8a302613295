#pragma once
// The particle store: structure of arrays, templated on dimension D, scalar S and the set of
// optional fields F. Vector fields are D x N Eigen matrices (column i is particle i), scalar
// fields are std::vector<S>. Fields switched off in F are `Absent` and cost nothing.
#include <cmath>
#include <cstddef>
#include <numeric>
#include <string_view>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/core/fields.hpp"
#include "sph/core/types.hpp"

namespace sph {

template <int D, class S = double, Fields F = Fields{}>
  requires ValidDim<D> && std::is_floating_point_v<S>
class Particles {
 public:
  static constexpr int dim = D;
  static constexpr Fields fields = F;
  using Scalar = S;
  using VecD = Vec<D, S>;
  using Vectors = VecArray<D, S>;
  using Scalars = std::vector<S>;

  // --- always stored ---------------------------------------------------------------------
  Vectors x;                  ///< position
  Vectors v;                  ///< velocity
  Vectors a;                  ///< acceleration dv/dt
  Scalars m;                  ///< mass
  Scalars h;                  ///< smoothing length (support radius = Kernel::support * h)
  Scalars rho;                ///< density
  Scalars p;                  ///< pressure (from the equation of state)
  Scalars cs;                 ///< sound speed
  Scalars omega;              ///< grad-h correction factor Omega (1 for fixed h)
  std::vector<long long> id;  ///< particle identifier, preserved by reordering

  // --- stored only when the scene asks ------------------------------------------------------
  [[no_unique_address]] Optional<F.energy, Scalars> u;                  ///< specific internal energy
  [[no_unique_address]] Optional<F.energy, Scalars> du;                 ///< du/dt
  [[no_unique_address]] Optional<F.xsph, Vectors> vxsph;                ///< XSPH drift velocity
  [[no_unique_address]] Optional<F.continuity, Scalars> drho;           ///< d rho/dt
  [[no_unique_address]] Optional<F.alpha, Scalars> alpha;               ///< viscosity alpha_i
  [[no_unique_address]] Optional<F.alpha_rate, Scalars> dalpha;         ///< d alpha/dt
  [[no_unique_address]] Optional<F.velocity_gradients, Scalars> divv;   ///< div v
  [[no_unique_address]] Optional<F.velocity_gradients, Scalars> curlv;  ///< |curl v|
  [[no_unique_address]] Optional<F.gravity, Scalars> phi;               ///< gravitational potential per unit mass

  Particles() = default;
  explicit Particles(std::size_t n) { resize(n); }

  std::size_t size() const { return m.size(); }
  bool empty() const { return m.empty(); }

  /// Call f(name, field) for every stored field (vector fields are Eigen matrices, scalar
  /// fields std::vector). The order is fixed; IO and permutation both rely on it.
  template <class Fn>
  void for_each_field(Fn&& f) {
    zip_fields(f, *this);
  }
  template <class Fn>
  void for_each_field(Fn&& f) const {
    zip_fields(f, *this);
  }

  /// Call f(name, field_of_s0, field_of_s1, ...) for every field of several stores of one kind.
  template <class Fn, class... Stores>
  static void zip_fields(Fn&& f, Stores&... s) {
    f("x", s.x...);
    f("v", s.v...);
    f("a", s.a...);
    f("m", s.m...);
    f("h", s.h...);
    f("rho", s.rho...);
    f("p", s.p...);
    f("cs", s.cs...);
    f("omega", s.omega...);
    f("id", s.id...);
    if constexpr (F.energy) {
      f("u", s.u...);
      f("du", s.du...);
    }
    if constexpr (F.xsph) f("vxsph", s.vxsph...);
    if constexpr (F.continuity) f("drho", s.drho...);
    if constexpr (F.alpha) f("alpha", s.alpha...);
    if constexpr (F.alpha_rate) f("dalpha", s.dalpha...);
    if constexpr (F.velocity_gradients) {
      f("divv", s.divv...);
      f("curlv", s.curlv...);
    }
    if constexpr (F.gravity) f("phi", s.phi...);
  }

  /// Resize every field to n particles; new particles get zeroes (h, m, rho zero too: they
  /// must be set before `validate()`), omega = 1 and id = their index.
  void resize(std::size_t n) {
    const std::size_t old = size();
    for_each_field([&](std::string_view, auto& fld) { resize_field(fld, n); });
    for (std::size_t i = old; i < n; ++i) {
      omega[i] = S(1);
      id[i] = static_cast<long long>(i);
    }
  }

  /// Append one particle at position x0 with velocity v0 and mass m0; other fields zero.
  /// Returns its index. Each call may reallocate every field (the vector fields have no spare
  /// capacity), so a loop of n appends can cost O(n^2) copies: for many particles, resize(n)
  /// once and fill.
  std::size_t append(const VecD& x0, const VecD& v0, S m0, S h0) {
    const std::size_t i = size();
    resize(i + 1);
    x.col(i) = x0;
    v.col(i) = v0;
    m[i] = m0;
    h[i] = h0;
    return i;
  }

  /// Append all particles of another store of the same kind.
  void append(const Particles& other) {
    const std::size_t n0 = size(), n1 = other.size();
    resize(n0 + n1);
    zip_fields([&](std::string_view, auto& dst, const auto& src) { copy_tail(dst, src, n0, n1); }, *this, other);
  }

  /// Reorder every field: particle k of the result is particle perm[k] of the input.
  /// perm must be a permutation of 0..N-1 (checked). In place, along the cycles of perm, all
  /// fields of a particle moved together: no copy of a field is made, so the peak memory is the
  /// store's own (and one walk along each cycle serves every field).
  void permute(const std::vector<std::size_t>& perm) {
    const std::size_t n = size();
    if (perm.size() != n)
      throw InputError(message("Particles::permute: permutation has ", perm.size(), " entries for ", n, " particles"));
    std::vector<char> seen(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
      if (perm[k] >= n || seen[perm[k]])
        throw InputError(message("Particles::permute: entry ", k, " = ", perm[k], " is out of range or repeated"));
      seen[perm[k]] = 1;
    }
    // seen[k] = 1 for every k now; it marks the particles still to be moved.
    Particles first(1);
    for (std::size_t k0 = 0; k0 < n; ++k0) {
      if (!seen[k0] || perm[k0] == k0) continue;
      zip_fields([&](std::string_view, auto& r, const auto& f) { copy_element(r, 0, f, k0); }, first, *this);
      std::size_t k = k0;
      for (std::size_t next = perm[k]; next != k0; k = next, next = perm[k]) {
        for_each_field([&](std::string_view, auto& f) { copy_element(f, k, f, next); });
        seen[k] = 0;
      }
      zip_fields([&](std::string_view, auto& f, const auto& r) { copy_element(f, k, r, 0); }, *this, first);
      seen[k] = 0;
    }
  }

  /// Refuse a particle set that cannot be simulated: sizes that disagree, a non-finite
  /// position or velocity, a non-positive or non-finite mass or smoothing length, and (when
  /// stored) a negative or non-finite internal energy. The message names the particle and field.
  void validate(std::string_view where = "particles") const {
    const std::size_t n = size();
    for_each_field([&](std::string_view name, const auto& fld) {
      if (field_size(fld) != n)
        throw InputError(message(where, ": field '", name, "' has ", field_size(fld), " entries, expected ", n));
    });
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < D; ++d) {
        if (!std::isfinite(x(d, i)))
          throw InputError(
              message(where, ": particle ", i, " (id ", id[i], ") field 'x' component ", d, " is ", x(d, i)));
        if (!std::isfinite(v(d, i)))
          throw InputError(
              message(where, ": particle ", i, " (id ", id[i], ") field 'v' component ", d, " is ", v(d, i)));
      }
      if (!(m[i] > 0) || !std::isfinite(m[i]))
        throw InputError(message(where, ": particle ", i, " (id ", id[i], ") field 'm' is ", m[i],
                                 " (must be positive and finite)"));
      if (!(h[i] > 0) || !std::isfinite(h[i]))
        throw InputError(message(where, ": particle ", i, " (id ", id[i], ") field 'h' is ", h[i],
                                 " (must be positive and finite)"));
      if constexpr (F.energy) {
        if (!(u[i] >= 0) || !std::isfinite(u[i]))
          throw InputError(message(where, ": particle ", i, " (id ", id[i], ") field 'u' is ", u[i],
                                   " (must be non-negative and finite)"));
      }
    }
  }

  /// Bytes of storage per particle for the fields this scene stores.
  static constexpr std::size_t bytes_per_particle() {
    std::size_t b = 3 * D * sizeof(S) + 6 * sizeof(S) + sizeof(long long);
    if constexpr (F.energy) b += 2 * sizeof(S);
    if constexpr (F.xsph) b += D * sizeof(S);
    if constexpr (F.continuity) b += sizeof(S);
    if constexpr (F.alpha) b += sizeof(S);
    if constexpr (F.alpha_rate) b += sizeof(S);
    if constexpr (F.velocity_gradients) b += 2 * sizeof(S);
    if constexpr (F.gravity) b += sizeof(S);
    return b;
  }

 private:
  template <class T>
  static std::size_t field_size(const std::vector<T>& f) {
    return f.size();
  }
  static std::size_t field_size(const Vectors& f) { return static_cast<std::size_t>(f.cols()); }

  template <class T>
  static void resize_field(std::vector<T>& f, std::size_t n) {
    f.resize(n, T(0));
  }
  static void resize_field(Vectors& f, std::size_t n) {
    const auto old = f.cols();
    f.conservativeResize(Eigen::NoChange, static_cast<Eigen::Index>(n));
    if (f.cols() > old) f.rightCols(f.cols() - old).setZero();
  }

  template <class T>
  static void copy_element(std::vector<T>& d, std::size_t a, const std::vector<T>& src, std::size_t b) {
    d[a] = src[b];
  }
  static void copy_element(Vectors& d, std::size_t a, const Vectors& src, std::size_t b) {
    d.col(static_cast<Eigen::Index>(a)) = src.col(static_cast<Eigen::Index>(b));
  }

  template <class T>
  static void copy_tail(std::vector<T>& d, const std::vector<T>& src, std::size_t n0, std::size_t n1) {
    std::copy(src.begin(), src.begin() + static_cast<std::ptrdiff_t>(n1), d.begin() + static_cast<std::ptrdiff_t>(n0));
  }
  static void copy_tail(Vectors& d, const Vectors& src, std::size_t n0, std::size_t n1) {
    d.middleCols(static_cast<Eigen::Index>(n0), static_cast<Eigen::Index>(n1)) =
        src.leftCols(static_cast<Eigen::Index>(n1));
  }
};

}  // namespace sph
