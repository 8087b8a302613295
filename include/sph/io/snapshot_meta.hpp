#pragma once
// What a snapshot says about the run besides the particles: units, the scene's parameters, the
// kernel and its smoothing-length convention, the box, the time. The writer puts all of it into
// the file (docs/snapshot-format.md) so that a snapshot explains itself; the reader fills it back.
#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>

#include "sph/core/box.hpp"
#include "sph/core/errors.hpp"

namespace sph::io {

/// The engine's name and version as written into every snapshot (group /SPH).
inline constexpr const char* engine_name = "sph";
inline constexpr const char* engine_version = "0.1.0";

/// The internal unit system: the value of each internal unit in cgs (SWIFT's U_M ... U_T).
/// The defaults make the internal units cgs units, which is what a dimensionless test problem
/// (Sod, Sedov) gets: the numbers in the file are the code's numbers.
struct Units {
  double mass = 1;         ///< U_M, grams
  double length = 1;       ///< U_L, centimetres
  double time = 1;         ///< U_t, seconds
  double current = 1;      ///< U_I, amperes
  double temperature = 1;  ///< U_T, kelvin

  friend bool operator==(const Units&, const Units&) = default;
};

struct SnapshotMeta {
  // ---- the scene, written by the writer and read back ---------------------------------------
  std::string scene;                    ///< scene name (Header/RunName, SPH/Scene)
  std::string kernel = "cubic-spline";  ///< Kernel::name (HydroScheme/Kernel function)
  /// Support radius / stored smoothing length. The engine stores h with support = K::support h,
  /// so this is K::support (2 for cubic spline and Wendland, 3 for the truncated Gaussian);
  /// it becomes HydroScheme/Kernel gamma.
  double kernel_gamma = 2;
  double gamma = 5.0 / 3.0;  ///< adiabatic index (HydroScheme/Adiabatic index)
  double eta = 1.2;          ///< h = eta (m/rho)^(1/D) (HydroScheme/Kernel eta)
  std::string viscosity;     ///< viscosity model and its settings, e.g. "Monaghan92 alpha=1 beta=2"
                             ///< (describe_viscosity, sph/parameters.hpp)
  /// Further scene parameters, written as string attributes of group Parameters under their
  /// key as given; SWIFT's convention is "Section:name" (e.g. "Viscosity:alpha").
  std::map<std::string, std::string> params;
  /// The box [box_lo, box_hi] (SPH/Box lower corner, SPH/Box upper corner); Header/BoxSize is
  /// box_hi - box_lo (SWIFT's readers take the domain as [0, BoxSize]). Axes beyond D are padding.
  std::array<double, 3> box_lo{0, 0, 0};
  std::array<double, 3> box_hi{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  double time = 0;  ///< Header/Time
  Units units;

  // ---- how to write ----------------------------------------------------------------------
  bool compress = false;      ///< gzip + shuffle on every particle dataset (lossless)
  int compression_level = 4;  ///< gzip level 1..9
  /// Called after each object is written, with its path ("PartType0/Coordinates"), and with
  /// "(close)" before the file is flushed and closed. For progress reports (and for the tests
  /// that kill a writer mid-write).
  std::function<void(std::string_view)> progress;

  // ---- filled by the reader --------------------------------------------------------------
  int dimension = 0;                        ///< Header/Dimension (3 when absent: GADGET)
  std::array<std::uint64_t, 7> num_part{};  ///< Header/NumPart_ThisFile (types 1..6 are not read)
  bool units_given = false;                 ///< the file has a Units (or InternalCodeUnits) group
  std::string code;                         ///< Header/Code ("SWIFT" for ours)
  std::string engine;                       ///< SPH/Engine ("" for a file not written by this engine)
  std::string engine_version;               ///< SPH/Engine version
};

/// Set kernel name and gamma from a kernel type (Kernel<Shape, D, S>).
template <class K>
void set_kernel(SnapshotMeta& meta) {
  meta.kernel = K::name;
  meta.kernel_gamma = static_cast<double>(K::support);
}

/// Copy a box into the snapshot description (axes beyond D span [0, largest extent of the
/// others], so that tools that draw the full BoxSize see a sensible aspect, and are not periodic).
template <int D, class S>
void set_box(SnapshotMeta& meta, const Box<D, S>& box) {
  double longest = 0;
  for (int d = 0; d < D; ++d) {
    meta.box_lo[d] = static_cast<double>(box.lo[d]);
    meta.box_hi[d] = static_cast<double>(box.hi[d]);
    meta.periodic[d] = box.periodic[d];
    longest = std::max(longest, meta.box_hi[d] - meta.box_lo[d]);
  }
  for (int d = D; d < 3; ++d) {
    meta.box_lo[d] = 0;
    meta.box_hi[d] = longest;
    meta.periodic[d] = false;
  }
}

/// The box a snapshot describes, in D dimensions.
template <int D, class S = double>
Box<D, S> box_of(const SnapshotMeta& meta) {
  Box<D, S> box;
  for (int d = 0; d < D; ++d) {
    box.lo[d] = static_cast<S>(meta.box_lo[d]);
    box.hi[d] = static_cast<S>(meta.box_hi[d]);
    box.periodic[d] = meta.periodic[d];
  }
  return box;
}

}  // namespace sph::io
