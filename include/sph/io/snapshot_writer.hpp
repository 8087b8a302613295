#pragma once
// Write a particle store as an HDF5 snapshot in the SWIFT-flavoured GADGET layout of
// docs/snapshot-format.md, which yt (SWIFT frontend), swiftsimio and pynbody open unchanged:
//
//   /Header            BoxSize, Time, Dimension, NumPart_*, MassTable, Code = "SWIFT", ...
//   /Units, /InternalCodeUnits   the five "Unit ... in cgs (U_x)" values
//   /Policy, /Cosmology, /Parameters, /HydroScheme, /SubgridScheme
//   /PartType0/<Dataset>         one dataset per field of the store (snapshot_layout.hpp),
//                                vectors as N x 3 (padded with zeros in 1-D and 2-D)
//   /SPH               the engine's own: name, version, scene, exact box, stored fields
//   /SPH/Restart       (with a RunState) the integrator state as attributes, and in Fields/
//                      a hard link to every field's dataset: one file analyses and restarts
//
// Every floating field is written in the store's own precision (the scalar type S), so a
// snapshot holds the state exactly and a restart from it continues bit for bit.
// The write is atomic (atomic_file.hpp): the file appears under its name only when complete.
// All metadata (HDF5 1.10 file format: object headers, heaps and chunk indexes carry checksums)
// and every dataset (Fletcher-32) are checksummed, so a file damaged later is refused by the
// reader instead of giving wrong numbers. Any HDF5 >= 1.10 (2016) reads the files.
#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/core/fields.hpp"
#include "sph/core/particles.hpp"
#include "sph/gravity/collisionless.hpp"
#include "sph/integrate/state.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/hdf5_data.hpp"
#include "sph/io/restart.hpp"
#include "sph/io/snapshot_layout.hpp"
#include "sph/io/snapshot_meta.hpp"

namespace sph::io {

namespace detail {

template <class T>
std::size_t field_entries(const std::vector<T>& f) {
  return f.size();
}
template <class M>
std::size_t field_entries(const Eigen::MatrixBase<M>& f) {
  return static_cast<std::size_t>(f.cols());
}

inline void write_unit_attributes(const h5::Node& n, const Units& u) {
  h5::write_attribute(n, "Unit mass in cgs (U_M)", u.mass);
  h5::write_attribute(n, "Unit length in cgs (U_L)", u.length);
  h5::write_attribute(n, "Unit time in cgs (U_t)", u.time);
  h5::write_attribute(n, "Unit current in cgs (U_I)", u.current);
  h5::write_attribute(n, "Unit temperature in cgs (U_T)", u.temperature);
}

/// The attributes swiftsimio needs on every dataset (it returns None for a field without one),
/// plus the description and cgs factor SWIFT also writes.
inline void write_dataset_attributes(const h5::Node& ds, const FieldLayout& l, const Units& u) {
  const UnitExponents& e = l.units;
  h5::write_attribute(ds, "U_M exponent", e.M);
  h5::write_attribute(ds, "U_L exponent", e.L);
  h5::write_attribute(ds, "U_t exponent", e.t);
  h5::write_attribute(ds, "U_I exponent", e.I);
  h5::write_attribute(ds, "U_T exponent", e.T);
  h5::write_attribute(ds, "a-scale exponent", 0.0f);
  h5::write_attribute(ds, "h-scale exponent", 0.0f);
  const double cgs = std::pow(u.mass, e.M) * std::pow(u.length, e.L) * std::pow(u.time, e.t) *
                     std::pow(u.current, e.I) * std::pow(u.temperature, e.T);
  h5::write_attribute(ds, "Conversion factor to CGS (not including cosmological corrections)", cgs);
  h5::write_attribute(ds, "Conversion factor to physical CGS (including cosmological corrections)", cgs);
  h5::write_string_attribute(ds, "Description", std::string(l.description));
}

inline void check_meta(const std::filesystem::path& file, const SnapshotMeta& meta, int dim) {
  auto bad = [&](const char* what, auto value) {
    throw InputError(message("cannot write '", file.string(), "': SnapshotMeta.", what, " is ", value));
  };
  if (!(meta.kernel_gamma > 0) || !std::isfinite(meta.kernel_gamma)) bad("kernel_gamma", meta.kernel_gamma);
  if (!std::isfinite(meta.gamma)) bad("gamma", meta.gamma);
  if (!std::isfinite(meta.eta)) bad("eta", meta.eta);
  if (!std::isfinite(meta.time)) bad("time", meta.time);
  if (meta.compress && (meta.compression_level < 1 || meta.compression_level > 9))
    bad("compression_level (must be 1..9)", meta.compression_level);
  for (int d = 0; d < dim; ++d)
    if (!(meta.box_hi[d] > meta.box_lo[d]) || !std::isfinite(meta.box_hi[d] - meta.box_lo[d]))
      throw InputError(message("cannot write '", file.string(), "': SnapshotMeta box axis ", d, " is [", meta.box_lo[d],
                               ", ", meta.box_hi[d], "]"));
  const double units[] = {meta.units.mass, meta.units.length, meta.units.time, meta.units.current,
                          meta.units.temperature};
  for (double u : units)
    if (!(u > 0) || !std::isfinite(u)) bad("units (every unit must be positive)", u);
  for (const char* reserved : {"InitialConditions:periodic", "MetaData:run_name"})
    if (meta.params.count(reserved))
      throw InputError(message("cannot write '", file.string(), "': SnapshotMeta.params key '", reserved,
                               "' is written by the engine itself (use scene / periodic)"));
}

template <int D>
void write_metadata(const h5::Node& root, const SnapshotMeta& meta, std::uint64_t n, std::uint64_t n1 = 0) {
  std::vector<double> box_size(3);
  for (int d = 0; d < 3; ++d) box_size[d] = meta.box_hi[d] - meta.box_lo[d];
  bool all_periodic = true;
  for (int d = 0; d < D; ++d) all_periodic = all_periodic && meta.periodic[d];

  {
    h5::Node g = h5::create_group(root, "Header");
    h5::write_attribute(g, "BoxSize", box_size);
    h5::write_attribute(g, "Time", meta.time);
    h5::write_attribute(g, "Dimension", D);
    h5::write_attribute(g, "Redshift", 0.0);
    h5::write_attribute(g, "Scale-factor", 1.0);
    // As SWIFT writes them: this file's counts as 64-bit, the totals split in 32-bit words.
    std::vector<long long> this_file(num_particle_types, 0);
    std::vector<unsigned> total(num_particle_types, 0), high(num_particle_types, 0);
    this_file[0] = static_cast<long long>(n);
    total[0] = static_cast<unsigned>(n & 0xffffffffu);
    high[0] = static_cast<unsigned>(n >> 32);
    this_file[1] = static_cast<long long>(n1);  // collisionless particles (self-gravity)
    total[1] = static_cast<unsigned>(n1 & 0xffffffffu);
    high[1] = static_cast<unsigned>(n1 >> 32);
    h5::write_attribute(g, "NumPart_ThisFile", this_file);
    h5::write_attribute(g, "NumPart_Total", total);
    h5::write_attribute(g, "NumPart_Total_HighWord", high);
    h5::write_attribute(g, "MassTable", std::vector<double>(num_particle_types, 0.0));
    h5::write_attribute(g, "NumFilesPerSnapshot", 1);
    h5::write_attribute(g, "Flag_Entropy_ICs", std::vector<unsigned>(num_particle_types, 0u));
    h5::write_string_attribute(g, "Code", "SWIFT");  // how yt picks its SWIFT frontend
    h5::write_string_attribute(g, "RunName", meta.scene);
  }
  for (const char* name : {"Units", "InternalCodeUnits"}) {
    h5::Node g = h5::create_group(root, name);
    write_unit_attributes(g, meta.units);
  }
  {
    h5::Node g = h5::create_group(root, "Policy");
    h5::write_attribute(g, "cosmological integration", 0);
    h5::write_attribute(g, "hydro", 1);
  }
  {
    h5::Node g = h5::create_group(root, "Cosmology");
    h5::write_attribute(g, "Cosmological run", 0);
  }
  {
    h5::Node g = h5::create_group(root, "Parameters");
    h5::write_string_attribute(g, "InitialConditions:periodic", all_periodic ? "1" : "0");
    h5::write_string_attribute(g, "MetaData:run_name", meta.scene);
    for (const auto& [key, value] : meta.params) h5::write_string_attribute(g, key, value);
  }
  {
    h5::Node g = h5::create_group(root, "HydroScheme");
    h5::write_attribute(g, "Adiabatic index", meta.gamma);
    h5::write_string_attribute(g, "Kernel function", meta.kernel);
    h5::write_attribute(g, "Kernel gamma", meta.kernel_gamma);
    h5::write_attribute(g, "Kernel eta", meta.eta);
    h5::write_string_attribute(g, "Viscosity Model", meta.viscosity);
    h5::write_attribute(g, "Dimension", D);
  }
  h5::create_group(root, "SubgridScheme");
}

}  // namespace detail

/// Write `p` to `file` (atomically: temporary file, flush, rename). With `restart`, also the
/// group /SPH/Restart that lets a run continue from this file exactly (restart.hpp reads it).
/// InputError naming the path when the directory is missing or unwritable, the disk is full,
/// or the metadata is unusable; the previous file of that name is then left as it was.
/// With `collisionless` (a scene with self-gravity), also the group PartType1 of its particles;
/// with `time_steps` (a run on time bins), the restart group's TimeSteps (restart.hpp).
template <int D, class S, Fields F>
void write_snapshot(const std::filesystem::path& file, const Particles<D, S, F>& p, const SnapshotMeta& meta,
                    const RunState* restart = nullptr, const Collisionless<S>* collisionless = nullptr,
                    const std::vector<double>* time_steps = nullptr) {
  using P = Particles<D, S, F>;
  const std::size_t n = p.size();
  detail::check_meta(file, meta, D);
  p.for_each_field([&](std::string_view name, const auto& fld) {
    if (detail::field_entries(fld) != n)
      throw InputError(message("cannot write '", file.string(), "': field '", name, "' has ",
                               detail::field_entries(fld), " entries for ", n, " particles"));
  });
  auto progress = [&](std::string_view what) {
    if (meta.progress) meta.progress(what);
  };

  AtomicFile out(file);  // declared first: destroyed (temporary removed) after the HDF5 handles
  const std::string name = file.string();
  h5::QuietErrors quiet;
  {
    // "Semi" close: closing the file fails if any object in it is still open, so a bug cannot
    // leave the file open (and unflushed) while it is renamed. The 1.10 format is the first whose
    // chunk indexes are checksummed (the 1.8 B-tree index is not: a damaged chunk address there
    // can point at another dataset's chunk, whose own checksum then passes).
    h5::Handle fapl = h5::plist_handle(H5Pcreate(H5P_FILE_ACCESS), name, "", "cannot create property list");
    if (H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI) < 0 ||
        H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110) < 0)
      h5::fail(name, "", "cannot set file access properties");
    h5::Node root{h5::file_handle(H5Fcreate(out.temp_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), name,
                                  "cannot create the HDF5 file"),
                  name, ""};

    detail::write_metadata<D>(root, meta, n, collisionless ? collisionless->size() : 0);
    {
      h5::Node g = h5::create_group(root, engine_group);
      h5::write_string_attribute(g, "Engine", engine_name);
      h5::write_string_attribute(g, "Engine version", engine_version);
      h5::write_string_attribute(g, "Scene", meta.scene);
      h5::write_attribute(g, "Dimension", D);
      h5::write_attribute(g, "Box lower corner", std::vector<double>(meta.box_lo.begin(), meta.box_lo.end()));
      h5::write_attribute(g, "Box upper corner", std::vector<double>(meta.box_hi.begin(), meta.box_hi.end()));
      h5::write_attribute(g, "Periodic", std::vector<int>{meta.periodic[0], meta.periodic[1], meta.periodic[2]});
      h5::write_string_attribute(g, "Scalar type", scalar_type_name<S>());
      h5::write_string_attribute(g, "Fields", field_list<P>());
      h5::write_string_attribute(g, "Smoothing length convention",
                                 "PartType0/SmoothingLengths holds h; the kernel support radius is "
                                 "(HydroScheme/Kernel gamma) x h");
    }
    progress("Header");

    {
      h5::Node gas = h5::create_group(root, gas_group);
      const h5::Storage storage{.checksum = true, .compress = meta.compress, .level = meta.compression_level};
      std::vector<S> padded;
      p.for_each_field([&](std::string_view field, const auto& fld) {
        using T = std::decay_t<decltype(fld)>;
        const FieldLayout& l = layout_of(field);
        const std::string ds_name(l.dataset);
        h5::Node ds;
        if constexpr (std::is_same_v<T, typename P::Vectors>) {
          const S* data = fld.data();
          if constexpr (D < 3) {  // pad to N x 3 (SNAPSHOT.md: the readers want 3 components)
            padded.assign(3 * n, S(0));
            for (std::size_t i = 0; i < n; ++i)
              for (int d = 0; d < D; ++d) padded[3 * i + d] = fld(d, static_cast<Eigen::Index>(i));
            data = padded.data();
          }
          // Eigen stores the D x N matrix column by column: exactly N rows of 3 when D = 3.
          ds = h5::create_dataset(gas, ds_name, data, {n, 3}, storage);
        } else {
          ds = h5::create_dataset(gas, ds_name, fld.data(), {n}, storage);
        }
        detail::write_dataset_attributes(ds, l, meta.units);
        h5::close(ds);
        progress(gas.child(ds_name));
      });
    }

    if (collisionless) {  // self-gravity's collisionless particles (3-D scenes only)
      const Collisionless<S>& c = *collisionless;
      const std::size_t n1 = c.size();
      h5::Node grp = h5::create_group(root, collisionless_group);
      const h5::Storage storage{.checksum = true, .compress = meta.compress, .level = meta.compression_level};
      for (const FieldLayout& l : collisionless_layouts) {
        h5::Node ds;
        if (l.field == "x") ds = h5::create_dataset(grp, std::string(l.dataset), c.x.data(), {n1, 3}, storage);
        if (l.field == "v") ds = h5::create_dataset(grp, std::string(l.dataset), c.v.data(), {n1, 3}, storage);
        if (l.field == "a") ds = h5::create_dataset(grp, std::string(l.dataset), c.a.data(), {n1, 3}, storage);
        if (l.field == "m") ds = h5::create_dataset(grp, std::string(l.dataset), c.m.data(), {n1}, storage);
        if (l.field == "eps") ds = h5::create_dataset(grp, std::string(l.dataset), c.eps.data(), {n1}, storage);
        if (l.field == "phi") ds = h5::create_dataset(grp, std::string(l.dataset), c.phi.data(), {n1}, storage);
        if (l.field == "id") ds = h5::create_dataset(grp, std::string(l.dataset), c.id.data(), {n1}, storage);
        detail::write_dataset_attributes(ds, l, meta.units);
        h5::close(ds);
      }
      progress(collisionless_group);
    }

    if (restart) {
      detail::write_restart_group<P>(root, *restart, time_steps);
      progress(restart_group);
    }

    progress("(close)");
    if (H5Fflush(root.id(), H5F_SCOPE_GLOBAL) < 0) h5::fail(name, "", "cannot flush the file (disk full?)");
    h5::close(root, "cannot close the file (disk full?)");
  }
  out.commit();
}

}  // namespace sph::io
