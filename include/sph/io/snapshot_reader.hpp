#pragma once
// Load a snapshot back into a particle store: this engine's own files (snapshot_writer.hpp) and
// the initial-condition files SWIFT and GADGET users have (HDF5, gas = PartType0; singular
// dataset names such as SmoothingLength, InternalEnergy, Density accepted; a scalar BoxSize; no
// Dimension attribute, which means 3-D; particle masses from Header/MassTable when there is no
// Masses dataset). Only gas particles (type 0) are read; other types are counted in
// SnapshotMeta::num_part and otherwise ignored.
//
// A snapshot split over N files (Header/NumFilesPerSnapshot = N > 1, GADGET's multi-file layout)
// is read whole: the files are BASE.0.hdf5 ... BASE.(N-1).hdf5, any one of them may be named, or
// BASE itself (GADGET's InitCondFile) or BASE.hdf5 when no such file exists; their particles are
// concatenated in file order and their counts checked against Header/NumPart_Total.
//
// Every problem is an InputError naming the file and the object: missing file, not HDF5,
// truncated or corrupt, missing group or dataset, wrong shape or type, a dimension that is not
// the scene's, a non-finite value (naming the particle), a non-positive mass or smoothing length.
//
// Smoothing lengths. A file's particle has support radius gamma_K x SmoothingLength, with
// gamma_K = HydroScheme/Kernel gamma (SWIFT's convention, and ours: gamma_K = Kernel::support).
// A file without that attribute (GADGET, SWIFT initial conditions) gives gamma_K through
// ReadOptions::file_kernel_gamma (GADGET: 1, the stored value is the support radius). With
// ReadOptions::kernel_support set, the store gets h = gamma_K x SmoothingLength / kernel_support,
// the engine's convention for that kernel; without it the stored values are kept, and a file that
// does not state its gamma_K is refused rather than guessed at.
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/core/particles.hpp"
#include "sph/gravity/collisionless.hpp"
#include "sph/integrate/state.hpp"
#include "sph/io/hdf5_data.hpp"
#include "sph/io/restart.hpp"
#include "sph/io/snapshot_layout.hpp"
#include "sph/io/snapshot_meta.hpp"

namespace sph::io {

struct ReadOptions {
  /// Support radius of the scene's kernel in units of h (Kernel::support); 0 keeps the file's h.
  double kernel_support = 0;
  /// Support radius / stored SmoothingLength(s) for files without HydroScheme/Kernel gamma.
  /// GADGET: 1. SWIFT initial conditions use SWIFT's kernel gamma (1.825742 for its cubic spline).
  double file_kernel_gamma = 1;
  /// h (in the engine's convention) for a file without smoothing lengths: GADGET initial
  /// conditions often have none, leaving h to the code's density loop. 0: the dataset is required.
  double missing_h = 0;
};

namespace detail {

/// An attribute as text: strings as they are, numbers space-separated.
inline std::string attribute_text(const h5::Node& n, const std::string& name) {
  if (h5::attribute_is_string(n, name)) return h5::read_string_attribute(n, name);
  std::string out;
  for (double v : h5::read_numeric_attribute<double>(n, name)) {
    if (!out.empty()) out += ' ';
    out += message(v);
  }
  return out;
}

/// Which fields a file must hold: the ones without which there is no particle set.
inline bool field_required(std::string_view field, bool have_mass_table, bool have_missing_h) {
  return field == "x" || field == "v" || field == "u" || (field == "m" && !have_mass_table) ||
         (field == "h" && !have_missing_h);
}

/// A dataset may declare more elements than it stores (chunks never written read as the fill
/// value), so a file of a few kilobytes could make the reader allocate terabytes for its count.
/// Deflate compresses at most about 1032:1 (zlib's limit), so a dataset that stores less than
/// 1/1100 of its raw size beyond a megabyte is refused as sparse or truncated, before anything is
/// allocated for it.
inline void check_stored(const h5::Node& ds, const h5::DatasetShape& s) {
  double raw = static_cast<double>(s.type_size);
  for (hsize_t d : s.dims) raw *= static_cast<double>(d);
  if (raw > 1100.0 * static_cast<double>(s.stored_bytes) + 1048576.0)
    h5::fail(ds.file, ds.label(),
             message("declares ", h5::shape_text(s.dims), " elements (", raw, " bytes) but stores ", s.stored_bytes,
                     " bytes: a sparse or truncated dataset"));
}

/// Fields that must be positive (m, h) or non-negative (u).
inline void check_sign(std::string_view field, const h5::Node& ds, std::size_t i, double value) {
  if ((field == "m" || field == "h") && !(value > 0))
    h5::fail(ds.file, ds.label(), message("particle ", i, " has ", value, " (must be positive)"));
  if (field == "u" && !(value >= 0))
    h5::fail(ds.file, ds.label(), message("particle ", i, " has ", value, " (must be non-negative)"));
}

template <class S>
void check_finite(const h5::Node& ds, const S* v, std::size_t count, std::size_t stride) {
  for (std::size_t k = 0; k < count; ++k)
    if (!std::isfinite(v[k])) {
      std::string where = message("particle ", k / stride);
      if (stride > 1) where += message(" component ", k % stride);
      h5::fail(ds.file, ds.label(), message(where, " is ", v[k]));
    }
}

/// Read one vector dataset (N x 3, or N x D) into a D x N matrix; the padding columns of a
/// lower-dimensional file must be zero.
template <int D, class S>
void read_vectors(const h5::Node& ds, VecArray<D, S>& out, std::size_t n) {
  const h5::DatasetShape s = h5::shape_of(ds);
  if (s.type_class != H5T_FLOAT && s.type_class != H5T_INTEGER) h5::fail(ds.file, ds.label(), "is not numeric");
  if (s.dims.size() != 2 || s.dims[0] != n || (s.dims[1] != 3 && s.dims[1] != static_cast<hsize_t>(D)))
    h5::fail(ds.file, ds.label(),
             message("has shape ", h5::shape_text(s.dims), ", expected (", n, ", 3) for ", n, " particles"));
  const std::size_t cols = static_cast<std::size_t>(s.dims[1]);
  std::vector<S> buf(n * cols);
  h5::read_dataset(ds, buf.data(), buf.size());
  check_finite(ds, buf.data(), buf.size(), cols);
  out.resize(D, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) out(d, static_cast<Eigen::Index>(i)) = buf[i * cols + d];
    for (std::size_t d = D; d < cols; ++d)
      if (buf[i * cols + d] != S(0))
        h5::fail(ds.file, ds.label(),
                 message("particle ", i, " component ", d, " is ", buf[i * cols + d], " but the file is ", D,
                         "-D (padding components must be zero)"));
  }
}

template <class T>
void read_scalars(const h5::Node& ds, std::vector<T>& out, std::size_t n) {
  const h5::DatasetShape s = h5::shape_of(ds);
  if constexpr (std::is_integral_v<T>) {
    if (s.type_class != H5T_INTEGER) h5::fail(ds.file, ds.label(), "is not an integer dataset");
  } else if (s.type_class != H5T_FLOAT && s.type_class != H5T_INTEGER) {
    h5::fail(ds.file, ds.label(), "is not numeric");
  }
  if (s.dims.size() != 1 || s.dims[0] != n)
    h5::fail(ds.file, ds.label(),
             message("has shape ", h5::shape_text(s.dims), ", expected (", n, ",) for ", n, " particles"));
  out.resize(n);
  h5::read_dataset(ds, out.data(), n);
  if constexpr (std::is_floating_point_v<T>) check_finite(ds, out.data(), n, 1);
}

inline void read_units(const h5::Node& g, Units& u) {
  u.mass = h5::read_attribute_value<double>(g, "Unit mass in cgs (U_M)");
  u.length = h5::read_attribute_value<double>(g, "Unit length in cgs (U_L)");
  u.time = h5::read_attribute_value<double>(g, "Unit time in cgs (U_t)");
  u.current = h5::read_attribute_value<double>(g, "Unit current in cgs (U_I)");
  u.temperature = h5::read_attribute_value<double>(g, "Unit temperature in cgs (U_T)");
  for (auto [value, attribute] : {std::pair{u.mass, "Unit mass in cgs (U_M)"},
                                  {u.length, "Unit length in cgs (U_L)"},
                                  {u.time, "Unit time in cgs (U_t)"},
                                  {u.current, "Unit current in cgs (U_I)"},
                                  {u.temperature, "Unit temperature in cgs (U_T)"}})
    if (!(value > 0) || !std::isfinite(value))
      h5::fail(g.file, g.label(), message("attribute '", attribute, "' is ", value, " (a unit must be > 0)"));
}

template <class P>
void read_meta(const h5::Node& root, const h5::Node& header, SnapshotMeta& meta, double kernel_gamma) {
  constexpr int D = P::dim;
  meta.kernel_gamma = kernel_gamma;
  if (h5::has_attribute(header, "Time")) meta.time = h5::read_attribute_value<double>(header, "Time");
  if (h5::has_attribute(header, "Code")) meta.code = attribute_text(header, "Code");
  if (h5::has_attribute(header, "RunName")) meta.scene = attribute_text(header, "RunName");
  const std::vector<double> box = h5::has_attribute(header, "BoxSize")
                                      ? h5::read_numeric_attribute<double>(header, "BoxSize")
                                      : std::vector<double>{};
  for (int d = 0; d < 3; ++d) {
    meta.box_lo[d] = 0;
    if (!box.empty()) meta.box_hi[d] = box.size() == 1 ? box[0] : box[std::min<std::size_t>(d, box.size() - 1)];
  }
  meta.units_given = false;
  for (const char* g : {"InternalCodeUnits", "Units"})
    if (h5::has_link(root, g)) {
      read_units(h5::open_group(root, g), meta.units);
      meta.units_given = true;
    }
  meta.params.clear();
  if (h5::has_link(root, "Parameters")) {
    const h5::Node g = h5::open_group(root, "Parameters");
    for (const std::string& key : h5::attribute_names(g)) {
      const std::string value = attribute_text(g, key);
      if (key == "InitialConditions:periodic") {
        for (int d = 0; d < 3; ++d) meta.periodic[d] = d < D && (value == "1" || value == "true");
      } else if (key == "MetaData:run_name") {
        if (meta.scene.empty()) meta.scene = value;
      } else {
        meta.params[key] = value;
      }
    }
  }
  if (h5::has_link(root, "HydroScheme")) {
    const h5::Node g = h5::open_group(root, "HydroScheme");
    if (h5::has_attribute(g, "Adiabatic index")) meta.gamma = h5::read_attribute_value<double>(g, "Adiabatic index");
    if (h5::has_attribute(g, "Kernel function")) meta.kernel = attribute_text(g, "Kernel function");
    if (h5::has_attribute(g, "Kernel eta")) meta.eta = h5::read_attribute_value<double>(g, "Kernel eta");
    if (h5::has_attribute(g, "Viscosity Model")) meta.viscosity = attribute_text(g, "Viscosity Model");
  }
  if (h5::has_link(root, engine_group)) {
    const h5::Node g = h5::open_group(root, engine_group);
    if (h5::has_attribute(g, "Engine")) meta.engine = attribute_text(g, "Engine");
    if (h5::has_attribute(g, "Engine version")) meta.engine_version = attribute_text(g, "Engine version");
    if (h5::has_attribute(g, "Scene")) meta.scene = attribute_text(g, "Scene");
    if (h5::has_attribute(g, "Box lower corner") && h5::has_attribute(g, "Box upper corner")) {
      const auto lo = h5::read_numeric_attribute<double>(g, "Box lower corner");
      const auto hi = h5::read_numeric_attribute<double>(g, "Box upper corner");
      if (lo.size() != 3 || hi.size() != 3) h5::fail(g.file, g.label(), "box corners must have 3 values");
      for (int d = 0; d < 3; ++d) meta.box_lo[d] = lo[d], meta.box_hi[d] = hi[d];
    }
    if (h5::has_attribute(g, "Periodic")) {
      const auto per = h5::read_numeric_attribute<int>(g, "Periodic");
      if (per.size() != 3) h5::fail(g.file, g.label(), "attribute 'Periodic' must have 3 values");
      for (int d = 0; d < 3; ++d) meta.periodic[d] = per[d] != 0;
    }
  }
}

}  // namespace detail

namespace detail {

/// What one file of a snapshot says beyond its particles.
struct FileRead {
  long long files = 1;       ///< Header/NumFilesPerSnapshot (1 when absent)
  bool ids = false;          ///< the file holds ParticleIDs
  long long total_gas = -1;  ///< Header/NumPart_Total[0] (with NumPart_Total_HighWord); -1 when absent
};

/// The gas particles of one file (read_snapshot below, which joins the files of a set).
template <class P>
P read_file(const std::filesystem::path& file, SnapshotMeta* meta_out, RunState* state_out, const ReadOptions& opt,
            FileRead& said) {
  constexpr int D = P::dim;
  using S = typename P::Scalar;
  namespace fs = std::filesystem;
  const std::string name = file.string();
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (!fs::exists(st)) throw InputError(message("'", name, "': no such file"));
  if (!fs::is_regular_file(st)) throw InputError(message("'", name, "': not a regular file"));

  h5::QuietErrors quiet;
  const htri_t is_hdf5 = H5Fis_hdf5(file.c_str());
  if (is_hdf5 <= 0)
    h5::fail(name, "", "not an HDF5 file (no HDF5 signature; empty, garbage or truncated at the start)");
  const h5::Node root{h5::file_handle(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), name,
                                      "cannot open the HDF5 file (truncated or corrupt?)"),
                      name, ""};
  const h5::Node header = h5::open_group(root, "Header");

  const int dim = h5::has_attribute(header, "Dimension") ? h5::read_attribute_value<int>(header, "Dimension") : 3;
  if (dim != D) h5::fail(name, "Header/Dimension", message("the file is ", dim, "-D but the scene is ", D, "-D"));
  if (h5::has_attribute(header, "NumFilesPerSnapshot")) {
    said.files = h5::read_attribute_value<long long>(header, "NumFilesPerSnapshot");
    if (said.files < 1 || said.files > 1000000)
      h5::fail(name, "Header/NumFilesPerSnapshot", message("is ", said.files, " (must be 1 to 1000000)"));
  }
  if (h5::has_attribute(header, "NumPart_Total")) {
    const std::vector<long long> total = h5::read_numeric_attribute<long long>(header, "NumPart_Total");
    std::vector<long long> high;
    if (h5::has_attribute(header, "NumPart_Total_HighWord"))
      high = h5::read_numeric_attribute<long long>(header, "NumPart_Total_HighWord");
    if (!total.empty()) {
      const long long hw = high.empty() ? 0 : high[0];
      if (total[0] < 0 || hw < 0 || hw >= (1LL << 30))
        h5::fail(name, "Header/NumPart_Total", message("gas count ", total[0], " (high word ", hw, ")"));
      said.total_gas = total[0] + (hw << 32);
    }
  }
  const std::vector<long long> counts = h5::read_numeric_attribute<long long>(header, "NumPart_ThisFile");
  if (counts.empty() || counts[0] < 0)
    h5::fail(name, "Header/NumPart_ThisFile", "must hold a non-negative gas particle count");
  const std::size_t n = static_cast<std::size_t>(counts[0]);
  double table_mass = 0;
  if (h5::has_attribute(header, "MassTable")) table_mass = h5::read_attribute_value<double>(header, "MassTable", 0);
  if (!std::isfinite(table_mass) || table_mass < 0)
    h5::fail(name, "Header/MassTable", message("has gas mass ", table_mass));

  // The smoothing-length convention (see the top of this file).
  bool have_gamma = false;
  double file_gamma = opt.file_kernel_gamma;
  if (h5::has_link(root, "HydroScheme")) {
    const h5::Node hs = h5::open_group(root, "HydroScheme");
    have_gamma = h5::has_attribute(hs, "Kernel gamma");
    if (have_gamma) file_gamma = h5::read_attribute_value<double>(hs, "Kernel gamma");
  }
  if (!(file_gamma > 0) || !std::isfinite(file_gamma))
    h5::fail(name, have_gamma ? "HydroScheme/Kernel gamma" : "ReadOptions::file_kernel_gamma",
             message("is ", file_gamma));
  if (!have_gamma && !(opt.kernel_support > 0))
    h5::fail(name, "HydroScheme/Kernel gamma",
             "missing, so the meaning of the smoothing lengths is unknown (a GADGET or SWIFT initial-condition "
             "file?): pass ReadOptions::kernel_support = Kernel::support (and file_kernel_gamma unless the file "
             "follows GADGET's convention that the stored value is the support radius)");
  const double h_factor = opt.kernel_support > 0 ? file_gamma / opt.kernel_support : 1.0;

  if (state_out) detail::read_restart_state<P>(root, *state_out);

  const bool have_gas = h5::has_link(root, gas_group);
  if (!have_gas && n > 0) h5::fail(name, gas_group, message("missing group (Header says ", n, " gas particles)"));
  const h5::Node gas = have_gas ? h5::open_group(root, gas_group) : h5::Node{};
  bool compressed = false;
  if (have_gas && n > 0) {  // check the count against the data before allocating for it
    const h5::Node coordinates = h5::open_dataset(gas, "Coordinates");
    const h5::DatasetShape s = h5::shape_of(coordinates);
    if (s.dims.empty() || s.dims[0] != n)
      h5::fail(name, gas.child("Coordinates"),
               message("has shape ", h5::shape_text(s.dims), " but Header/NumPart_ThisFile[0] is ", n));
    detail::check_stored(coordinates, s);
    compressed = s.deflate;
  }
  P p(n);
  bool h_in_file = false;
  if (have_gas) {
    p.for_each_field([&](std::string_view field, auto& fld) {
      const FieldLayout& l = layout_of(field);
      std::string ds_name(l.dataset);
      if (!h5::has_link(gas, ds_name) && !l.alternative.empty() && h5::has_link(gas, std::string(l.alternative)))
        ds_name = l.alternative;
      if (!h5::has_link(gas, ds_name)) {
        if (state_out || detail::field_required(field, table_mass > 0, opt.missing_h > 0))
          h5::fail(name, gas.child(std::string(l.dataset)),
                   state_out ? "missing dataset (a restart needs every field of the store)" : "missing dataset");
        if (field == "m") std::fill(p.m.begin(), p.m.end(), static_cast<S>(table_mass));
        if (field == "h") std::fill(p.h.begin(), p.h.end(), static_cast<S>(opt.missing_h));
        return;  // optional field: keeps the store's default (zero; omega = 1; id = index)
      }
      const h5::Node ds = h5::open_dataset(gas, ds_name);
      h_in_file = h_in_file || field == "h";
      said.ids = said.ids || field == "id";
      using T = std::decay_t<decltype(fld)>;
      if constexpr (std::is_same_v<T, typename P::Vectors>) {
        detail::read_vectors<D, S>(ds, fld, n);
      } else {
        detail::read_scalars(ds, fld, n);
        if constexpr (std::is_floating_point_v<typename T::value_type>)
          for (std::size_t i = 0; i < n; ++i) detail::check_sign(field, ds, i, static_cast<double>(fld[i]));
      }
    });
  }
  if (h_in_file && h_factor != 1.0)
    for (S& h : p.h) h = static_cast<S>(h * h_factor);

  if (meta_out) {
    SnapshotMeta& m = *meta_out;
    m.dimension = dim;
    m.num_part.fill(0);
    for (std::size_t k = 0; k < counts.size() && k < m.num_part.size(); ++k)
      m.num_part[k] = static_cast<std::uint64_t>(std::max(0LL, counts[k]));
    m.compress = compressed;
    detail::read_meta<P>(root, header, m, opt.kernel_support > 0 ? opt.kernel_support : file_gamma);
  }
  p.validate(message("'", name, "'"));
  return p;
}

/// BASE and K of a file named BASE.K.hdf5; K = -1 when the name is not of that form.
inline std::pair<std::string, long long> set_member_name(const std::filesystem::path& file) {
  const std::string s = file.string();
  constexpr std::string_view suffix = ".hdf5";
  if (!s.ends_with(suffix)) return {s, -1};
  const std::size_t end = s.size() - suffix.size();  // one past K
  std::size_t begin = end;                           // first digit of K
  while (begin > 0 && end - begin < 8 && s[begin - 1] >= '0' && s[begin - 1] <= '9') --begin;
  const std::size_t digits = end - begin;
  if (digits < 1 || digits > 7 || begin == 0 || s[begin - 1] != '.') return {s, -1};
  return {s.substr(0, begin - 1), std::stoll(s.substr(begin, digits))};
}

}  // namespace detail

/// The file to open for `given`: itself when it exists, else the first file of a set named by
/// its base (GADGET's InitCondFile "ics" for ics.0.hdf5 ..., or "ics.hdf5" for the same).
inline std::filesystem::path first_file_of_set(const std::filesystem::path& given) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(given, ec)) return given;
  std::string base = given.string();
  for (const std::string& candidate :
       {base + ".0.hdf5",
        base.size() > 5 && base.ends_with(".hdf5") ? base.substr(0, base.size() - 5) + ".0.hdf5" : std::string()})
    if (!candidate.empty() && fs::exists(candidate, ec)) return candidate;
  return given;
}

/// Read the gas particles of `file` into a store of kind P (= Particles<D, S, F>): of every file
/// of its set when it is one of several (top of this file). With `meta_out`, also the file's
/// description (for a set: the first file's, with the counts of all); with `state_out`, the
/// integrator state of the restart group (the file must have one, written by a store of the same
/// kind, and must hold every field of P; a restart is never split). InputError naming the file
/// and the dataset for anything wrong.
template <class P>
P read_snapshot(const std::filesystem::path& given, SnapshotMeta* meta_out = nullptr, RunState* state_out = nullptr,
                const ReadOptions& opt = {}) {
  const std::filesystem::path file = first_file_of_set(given);
  detail::FileRead said;
  SnapshotMeta given_meta;
  P p = detail::read_file<P>(file, &given_meta, state_out, opt, said);
  if (said.files == 1) {
    if (meta_out) *meta_out = std::move(given_meta);
    return p;
  }
  const std::string name = file.string();
  if (state_out)
    h5::fail(name, "Header/NumFilesPerSnapshot", message("is ", said.files, ": a restart file is never split"));
  const auto [base, part] = detail::set_member_name(file);
  if (part < 0 || part >= said.files)
    h5::fail(name, "Header/NumFilesPerSnapshot",
             message("is ", said.files, ", but the file's name is not BASE.K.hdf5 with 0 <= K < ", said.files,
                     ", so the other files of its set are unknown"));
  const long long files = said.files, total = said.total_gas;
  P all(0);
  SnapshotMeta first;
  decltype(first.num_part) counts{};
  bool ids = true;
  for (long long k = 0; k < files; ++k) {
    const std::string member = message(base, ".", k, ".hdf5");
    SnapshotMeta mk;
    detail::FileRead sk;
    const P pk = k == part ? std::move(p) : detail::read_file<P>(member, &mk, nullptr, opt, sk);
    if (k == part) {  // read above
      sk = said;
      mk = given_meta;
    }
    if (sk.files != files)
      h5::fail(member, "Header/NumFilesPerSnapshot", message("is ", sk.files, " but '", name, "' says ", files));
    if (k == 0) first = mk;
    for (std::size_t t = 0; t < counts.size(); ++t) counts[t] += mk.num_part[t];
    ids = ids && sk.ids;
    all.append(pk);
  }
  if (total >= 0 && static_cast<std::uint64_t>(total) != all.size())
    h5::fail(name, "Header/NumPart_Total",
             message("says ", total, " gas particles, but the ", files, " files hold ", all.size()));
  if (!ids)  // ids default to the index within each file: number the whole set instead
    for (std::size_t i = 0; i < all.size(); ++i) all.id[i] = static_cast<long long>(i);
  if (meta_out) {
    *meta_out = first;
    meta_out->num_part = counts;
  }
  return all;
}

/// The collisionless particles (group PartType1, self-gravity) of a snapshot `file`: none when
/// the file has no such group. InputError naming the file and the dataset for a missing
/// dataset, a count that disagrees with Header/NumPart_ThisFile[1], or values that are not
/// finite (masses must be positive).
template <class S>
Collisionless<S> read_collisionless(const std::filesystem::path& file) {
  const std::string name = file.string();
  if (!std::filesystem::is_regular_file(file)) throw InputError(message("'", name, "': no such file"));
  h5::QuietErrors quiet;
  if (H5Fis_hdf5(file.c_str()) <= 0) h5::fail(name, "", "not an HDF5 file");
  const h5::Node root{h5::file_handle(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), name,
                                      "cannot open the HDF5 file (truncated or corrupt?)"),
                      name, ""};
  Collisionless<S> c;
  if (!h5::has_link(root, collisionless_group)) return c;
  const h5::Node header = h5::open_group(root, "Header");
  const std::vector<long long> counts = h5::read_numeric_attribute<long long>(header, "NumPart_ThisFile");
  if (counts.size() < 2 || counts[1] < 0)
    h5::fail(name, "Header/NumPart_ThisFile", "must hold a non-negative count of type 1 (collisionless) particles");
  const auto n = static_cast<std::size_t>(counts[1]);
  const h5::Node g = h5::open_group(root, collisionless_group);
  {  // check the count against the data before allocating for it
    const h5::Node coordinates = h5::open_dataset(g, "Coordinates");
    const h5::DatasetShape s = h5::shape_of(coordinates);
    if (s.dims.empty() || s.dims[0] != n)
      h5::fail(name, g.child("Coordinates"),
               message("has shape ", h5::shape_text(s.dims), " but Header/NumPart_ThisFile[1] is ", n));
    detail::check_stored(coordinates, s);
  }
  c.resize(n);
  for (const FieldLayout& l : collisionless_layouts) {
    const std::string ds_name(l.dataset);
    if (!h5::has_link(g, ds_name)) h5::fail(name, g.child(ds_name), "missing dataset");
    const h5::Node ds = h5::open_dataset(g, ds_name);
    if (l.field == "x") detail::read_vectors<3, S>(ds, c.x, n);
    if (l.field == "v") detail::read_vectors<3, S>(ds, c.v, n);
    if (l.field == "a") detail::read_vectors<3, S>(ds, c.a, n);
    if (l.field == "m") detail::read_scalars(ds, c.m, n);
    if (l.field == "eps") detail::read_scalars(ds, c.eps, n);
    if (l.field == "phi") detail::read_scalars(ds, c.phi, n);
    if (l.field == "id") detail::read_scalars(ds, c.id, n);
  }
  c.validate(message("'", name, "'"), S(1));  // softenings: a default is the run's to give
  return c;
}

/// The restart group's TimeSteps (a run on time bins: restart.hpp), n entries; empty when the
/// file has none (written with global steps). InputError naming the file and dataset otherwise.
inline std::vector<double> read_time_steps(const std::filesystem::path& file, std::size_t n) {
  const std::string name = file.string();
  h5::QuietErrors quiet;
  if (H5Fis_hdf5(file.c_str()) <= 0) h5::fail(name, "", "not an HDF5 file");
  const h5::Node root{h5::file_handle(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), name,
                                      "cannot open the HDF5 file (truncated or corrupt?)"),
                      name, ""};
  std::vector<double> steps;
  if (!h5::has_link(root, engine_group)) return steps;
  const h5::Node sph = h5::open_group(root, engine_group);
  if (!h5::has_link(sph, "Restart")) return steps;
  const h5::Node g = h5::open_group(sph, "Restart");
  if (!h5::has_link(g, "TimeSteps")) return steps;
  const h5::Node ds = h5::open_dataset(g, "TimeSteps");
  detail::read_scalars(ds, steps, n);
  for (std::size_t i = 0; i < n; ++i)
    if (!(steps[i] > 0)) h5::fail(name, ds.label(), message("entry ", i, " is ", steps[i], " (a step must be > 0)"));
  return steps;
}

}  // namespace sph::io
