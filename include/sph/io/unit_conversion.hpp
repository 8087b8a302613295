#pragma once
// Convert what a file holds from its unit system into the run's. A quantity of dimension
// M^a L^b t^c I^d T^e (its dataset's "U_M exponent" ... attributes, io/snapshot_layout.hpp)
// stored in units U_from is, in units U_to,
//     q_to = q_from * (U_M,from / U_M,to)^a (U_L,from / U_L,to)^b (U_t,from / U_t,to)^c ...
// (SWIFT writes the same exponents with each dataset so that readers can do this; SWIFT's
// documentation, "Snapshots", units). Each U is the unit in cgs, as the files' Units group
// states it. Unit ratios that are powers of two convert without rounding.
#include <cmath>
#include <string_view>
#include <type_traits>

#include "sph/io/snapshot_layout.hpp"
#include "sph/io/snapshot_meta.hpp"

namespace sph::io {

/// The factor that takes a quantity of dimension e from units `from` to units `to`.
inline double unit_factor(const UnitExponents& e, const Units& from, const Units& to) {
  auto power = [](double ratio, float exponent) { return exponent == 0 ? 1.0 : std::pow(ratio, double(exponent)); };
  return power(from.mass / to.mass, e.M) * power(from.length / to.length, e.L) * power(from.time / to.time, e.t) *
         power(from.current / to.current, e.I) * power(from.temperature / to.temperature, e.T);
}

/// Every field of the store p, read in units `from`, into units `to`.
template <class P>
void convert_units(P& p, const Units& from, const Units& to) {
  if (from == to) return;
  using S = typename P::Scalar;
  p.for_each_field([&](std::string_view field, auto& f) {
    const double k = unit_factor(layout_of(field).units, from, to);
    if (k == 1.0) return;
    using T = std::decay_t<decltype(f)>;
    if constexpr (std::is_same_v<T, typename P::Vectors>) {
      f *= static_cast<S>(k);
    } else if constexpr (std::is_floating_point_v<typename T::value_type>) {
      for (auto& v : f) v = static_cast<typename T::value_type>(v * k);
    }
  });
}

/// The box and the time of a file's description, from units `from` to `to`.
inline void convert_units(SnapshotMeta& meta, const Units& from, const Units& to) {
  const double length = unit_factor({.L = 1}, from, to), time = unit_factor({.t = 1}, from, to);
  for (int d = 0; d < 3; ++d) meta.box_lo[d] *= length, meta.box_hi[d] *= length;
  meta.time *= time;
  meta.units = to;
}

}  // namespace sph::io
