#pragma once
// Where each field of the particle store lives in a snapshot: the dataset name under PartType0,
// the names other codes use for it (GADGET and SWIFT initial conditions use singular names), its
// unit exponents and a description. docs/snapshot-format.md fixes the names the analysis tools read
// (Coordinates ... ParticleIDs, SWIFT's plural names); the engine's further fields follow SWIFT's
// naming where SWIFT has the quantity (ViscosityParameters, VelocityDivergences) and the same
// style where it has not.
#include <array>
#include <string>
#include <string_view>

#include "sph/core/errors.hpp"

namespace sph::io {

/// Exponents of the five base units (mass, length, time, current, temperature) in a quantity's
/// dimension, written as the attributes "U_M exponent" ... "U_T exponent" of its dataset.
struct UnitExponents {
  float M = 0, L = 0, t = 0, I = 0, T = 0;
};

struct FieldLayout {
  std::string_view field;        ///< the store's name (Particles::for_each_field)
  std::string_view dataset;      ///< name under PartType0
  std::string_view alternative;  ///< another accepted name on reading ("" if none)
  UnitExponents units;
  std::string_view description;
};

inline constexpr std::array<FieldLayout, 19> field_layouts{{
    {"x", "Coordinates", "", {0, 1, 0, 0, 0}, "Positions of the particles"},
    {"v", "Velocities", "", {0, 1, -1, 0, 0}, "Velocities of the particles"},
    {"a", "Accelerations", "Acceleration", {0, 1, -2, 0, 0}, "Hydrodynamic accelerations dv/dt"},
    {"m", "Masses", "Mass", {1, 0, 0, 0, 0}, "Masses of the particles"},
    {"h",
     "SmoothingLengths",
     "SmoothingLength",
     {0, 1, 0, 0, 0},
     "Smoothing lengths h; the kernel support radius is (HydroScheme/Kernel gamma) x h"},
    {"rho", "Densities", "Density", {1, -3, 0, 0, 0}, "Densities by kernel summation"},
    {"p", "Pressures", "Pressure", {1, -1, -2, 0, 0}, "Pressures from the equation of state"},
    {"cs", "SoundSpeeds", "SoundSpeed", {0, 1, -1, 0, 0}, "Sound speeds"},
    {"omega",
     "GradHCorrections",
     "",
     {0, 0, 0, 0, 0},
     "Grad-h correction factors Omega = 1 + h/(D rho) sum_j m_j dW_ij/dh "
     "(Springel & Hernquist 2002; Price 2012, sec. 3)"},
    {"id", "ParticleIDs", "ParticleID", {0, 0, 0, 0, 0}, "Unique identifiers of the particles"},
    {"u", "InternalEnergies", "InternalEnergy", {0, 2, -2, 0, 0}, "Specific internal energies"},
    {"du", "InternalEnergyRates", "", {0, 2, -3, 0, 0}, "Rates of change du/dt of the specific internal energies"},
    {"vxsph", "XSPHVelocities", "", {0, 1, -1, 0, 0}, "XSPH-smoothed drift velocities (Monaghan 1989)"},
    {"drho", "DensityRates", "", {1, -3, -1, 0, 0}, "Rates of change d rho/dt by the continuity equation"},
    {"alpha", "ViscosityParameters", "", {0, 0, 0, 0, 0}, "Artificial viscosity coefficients alpha"},
    {"dalpha", "ViscosityParameterRates", "", {0, 0, -1, 0, 0}, "Rates of change of the viscosity coefficients"},
    {"divv", "VelocityDivergences", "", {0, 0, -1, 0, 0}, "Velocity divergences div v"},
    {"curlv", "VelocityCurls", "", {0, 0, -1, 0, 0}, "Magnitudes of the velocity curls |curl v|"},
    {"phi", "Potentials", "", {0, 2, -2, 0, 0}, "Gravitational potentials per unit mass (self term included)"},
}};

/// The datasets of PartType1 (gravity/collisionless.hpp's fields).
inline constexpr std::array<FieldLayout, 7> collisionless_layouts{{
    {"x", "Coordinates", "", {0, 1, 0, 0, 0}, "Positions of the particles"},
    {"v", "Velocities", "", {0, 1, -1, 0, 0}, "Velocities of the particles"},
    {"a", "Accelerations", "", {0, 1, -2, 0, 0}, "Gravitational accelerations"},
    {"m", "Masses", "", {1, 0, 0, 0, 0}, "Masses of the particles"},
    {"eps", "Softenings", "", {0, 1, 0, 0, 0}, "Plummer-equivalent softening lengths (0: the run's default)"},
    {"phi", "Potentials", "", {0, 2, -2, 0, 0}, "Gravitational potentials per unit mass"},
    {"id", "ParticleIDs", "", {0, 0, 0, 0, 0}, "Unique identifiers of the particles"},
}};

/// The layout of a store field; a field without one is a programming error (a field added to
/// Particles needs its line above), reported loudly rather than left out of the files.
inline const FieldLayout& layout_of(std::string_view field) {
  for (const FieldLayout& l : field_layouts)
    if (l.field == field) return l;
  throw Error(message("snapshot_layout: the particle field '", field,
                      "' has no snapshot dataset; add it to field_layouts in sph/io/snapshot_layout.hpp"));
}

/// "float64" / "float32": how a file records the store's scalar type.
template <class S>
std::string scalar_type_name() {
  return message("float", 8 * sizeof(S));
}

/// The space-separated names of the fields a store of kind P holds, in for_each_field order.
template <class P>
std::string field_list() {
  std::string names;
  P::zip_fields([&](std::string_view name, auto&...) {
    if (!names.empty()) names += ' ';
    names += name;
  });
  return names;
}

// ---- group and attribute names shared by the writer and the reader ----------------------------
inline constexpr const char* gas_group = "PartType0";
/// Collisionless particles (self-gravity, gravity/collisionless.hpp), as SWIFT's dark matter.
inline constexpr const char* collisionless_group = "PartType1";
inline constexpr const char* engine_group = "SPH";                         ///< the engine's own group
inline constexpr const char* restart_group = "SPH/Restart";                ///< integrator state, if written
inline constexpr const char* restart_fields_group = "SPH/Restart/Fields";  ///< links to every store field
inline constexpr int num_particle_types = 7;                               ///< SWIFT's particle types; gas is type 0

}  // namespace sph::io
