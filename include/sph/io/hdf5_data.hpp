#pragma once
// Groups, attributes and datasets through the HDF5 C API, each failure reported as an
// InputError naming the file and the object ("snap.hdf5: PartType0/Densities: ...").
//
// Conventions the snapshot readers need (docs/snapshot-format.md): numeric attributes are written as
// 1-element (or n-element) arrays, never scalars, and strings as FIXED-length, null-terminated
// byte strings (a variable-length string crashes yt's SWIFT frontend). Readers accept both
// scalars and arrays, and fixed- or variable-length strings, since other codes write either.
#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/io/hdf5_handle.hpp"

namespace sph::io::h5 {

/// An open file, group or dataset together with the names an error message needs.
struct Node {
  Handle handle;
  std::string file;  ///< the file's path, for messages
  std::string path;  ///< the object's path inside the file ("" for the root group)

  hid_t id() const { return handle.get(); }
  std::string child(const std::string& name) const { return path.empty() ? name : path + "/" + name; }
  std::string label() const { return path.empty() ? std::string("/") : path; }
};

/// Close a node now and fail loudly if the library reports an error (buffers that could not be
/// written, e.g. on a full disk).
inline void close(Node& n, const char* what = "cannot close") {
  if (!n.handle.close()) fail(n.file, n.label(), what);
}

// ---- groups and links ----------------------------------------------------------------------
/// True if `name` (one path component) exists in the group; a broken link counts as absent.
inline bool has_link(const Node& parent, const std::string& name) {
  const htri_t r = H5Lexists(parent.id(), name.c_str(), H5P_DEFAULT);
  if (r < 0) fail(parent.file, parent.child(name), "cannot query whether the object exists (corrupt file?)");
  if (r == 0) return false;
  const htri_t o = H5Oexists_by_name(parent.id(), name.c_str(), H5P_DEFAULT);
  if (o < 0) fail(parent.file, parent.child(name), "exists but cannot be read (corrupt file?)");
  return o > 0;
}

inline Node create_group(const Node& parent, const std::string& name) {
  const std::string path = parent.child(name);
  return {group_handle(H5Gcreate2(parent.id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), parent.file, path,
                       "cannot create group"),
          parent.file, path};
}

inline Node open_group(const Node& parent, const std::string& name) {
  const std::string path = parent.child(name);
  if (!has_link(parent, name)) fail(parent.file, path, "missing group");
  return {group_handle(H5Gopen2(parent.id(), name.c_str(), H5P_DEFAULT), parent.file, path,
                       "exists but cannot be opened as a group"),
          parent.file, path};
}

/// A second name for an existing object (a hard link: no data is copied).
inline void link(const Node& target_loc, const std::string& target, const Node& dst, const std::string& name) {
  if (H5Lcreate_hard(target_loc.id(), target.c_str(), dst.id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
    fail(dst.file, dst.child(name), message("cannot link to ", target_loc.child(target)).c_str());
}

/// Names of the links in a group, in name order.
inline std::vector<std::string> link_names(const Node& g) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  const herr_t r = H5Literate(
      g.id(), H5_INDEX_NAME, H5_ITER_INC, &idx,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(name);
        return 0;
      },
      &names);
  if (r < 0) fail(g.file, g.label(), "cannot list the group's members");
  return names;
}

// ---- attributes ------------------------------------------------------------------------------
inline bool has_attribute(const Node& n, const std::string& name) {
  const htri_t r = H5Aexists(n.id(), name.c_str());
  if (r < 0) fail(n.file, n.label(), message("cannot query attribute '", name, "'").c_str());
  return r > 0;
}

inline void remove_attribute_if_present(const Node& n, const std::string& name) {
  if (has_attribute(n, name) && H5Adelete(n.id(), name.c_str()) < 0)
    fail(n.file, n.label(), message("cannot replace attribute '", name, "'").c_str());
}

/// A numeric attribute as a 1-D array of values.size() elements.
template <class T>
void write_attribute(const Node& n, const std::string& name, const std::vector<T>& values) {
  const std::string what = message("attribute '", name, "'");
  remove_attribute_if_present(n, name);
  const hsize_t dims[1] = {static_cast<hsize_t>(values.size())};
  Handle space = space_handle(H5Screate_simple(1, dims, nullptr), n.file, n.label(), "cannot create dataspace");
  Handle attr =
      attribute_handle(H5Acreate2(n.id(), name.c_str(), native_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                       n.file, n.label(), message("cannot create ", what).c_str());
  if (H5Awrite(attr.get(), native_type<T>(), values.data()) < 0)
    fail(n.file, n.label(), message("cannot write ", what).c_str());
  if (!attr.close()) fail(n.file, n.label(), message("cannot close ", what).c_str());
}

/// A numeric attribute as a 1-element array (what swiftsimio requires of header values).
template <class T>
void write_attribute(const Node& n, const std::string& name, T value) {
  write_attribute(n, name, std::vector<T>{value});
}

/// A fixed-length, null-terminated byte string (yt cannot read variable-length strings).
inline void write_string_attribute(const Node& n, const std::string& name, const std::string& value) {
  const std::string what = message("string attribute '", name, "'");
  remove_attribute_if_present(n, name);
  Handle type = type_handle(H5Tcopy(H5T_C_S1), n.file, n.label(), "cannot create string type");
  // HDF5 refuses a zero-size string type: an empty string is one NUL byte.
  if (H5Tset_size(type.get(), value.empty() ? 1 : value.size()) < 0 || H5Tset_strpad(type.get(), H5T_STR_NULLTERM) < 0)
    fail(n.file, n.label(), message("cannot size ", what).c_str());
  Handle space = space_handle(H5Screate(H5S_SCALAR), n.file, n.label(), "cannot create dataspace");
  Handle attr = attribute_handle(H5Acreate2(n.id(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                                 n.file, n.label(), message("cannot create ", what).c_str());
  const std::string buf = value.empty() ? std::string(1, '\0') : value;
  if (H5Awrite(attr.get(), type.get(), buf.data()) < 0) fail(n.file, n.label(), message("cannot write ", what).c_str());
  if (!attr.close()) fail(n.file, n.label(), message("cannot close ", what).c_str());
}

inline Handle open_attribute(const Node& n, const std::string& name) {
  if (!has_attribute(n, name)) fail(n.file, n.label(), message("missing attribute '", name, "'"));
  return attribute_handle(H5Aopen(n.id(), name.c_str(), H5P_DEFAULT), n.file, n.label(),
                          message("cannot open attribute '", name, "'").c_str());
}

/// Every element of a numeric attribute (scalar or array of any shape), converted to T.
template <class T>
std::vector<T> read_numeric_attribute(const Node& n, const std::string& name) {
  Handle attr = open_attribute(n, name);
  const std::string what = message("attribute '", name, "'");
  Handle ftype = type_handle(H5Aget_type(attr.get()), n.file, n.label(), "cannot read attribute type");
  const H5T_class_t cls = H5Tget_class(ftype.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) fail(n.file, n.label(), what + " is not numeric");
  Handle space = space_handle(H5Aget_space(attr.get()), n.file, n.label(), "cannot read attribute dataspace");
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0) fail(n.file, n.label(), message("cannot size ", what));
  std::vector<T> out(static_cast<std::size_t>(count));
  if (count > 0 && H5Aread(attr.get(), native_type<T>(), out.data()) < 0)
    fail(n.file, n.label(), message("cannot read ", what));
  return out;
}

/// A numeric attribute that must hold exactly one value (or, when `index` is given, at least
/// index + 1 values: element `index`).
template <class T>
T read_attribute_value(const Node& n, const std::string& name, std::size_t index = 0) {
  const std::vector<T> v = read_numeric_attribute<T>(n, name);
  if (v.size() <= index)
    fail(n.file, n.label(),
         message("attribute '", name, "' has ", v.size(), " elements, expected at least ", index + 1));
  return v[index];
}

inline bool attribute_is_string(const Node& n, const std::string& name) {
  Handle attr = open_attribute(n, name);
  Handle ftype = type_handle(H5Aget_type(attr.get()), n.file, n.label(), "cannot read attribute type");
  return H5Tget_class(ftype.get()) == H5T_STRING;
}

/// A string attribute, fixed- or variable-length (trailing NULs and padding removed).
inline std::string read_string_attribute(const Node& n, const std::string& name) {
  Handle attr = open_attribute(n, name);
  const std::string what = message("attribute '", name, "'");
  Handle ftype = type_handle(H5Aget_type(attr.get()), n.file, n.label(), "cannot read attribute type");
  if (H5Tget_class(ftype.get()) != H5T_STRING) fail(n.file, n.label(), what + " is not a string");
  Handle space = space_handle(H5Aget_space(attr.get()), n.file, n.label(), "cannot read attribute dataspace");
  if (H5Sget_simple_extent_npoints(space.get()) != 1) fail(n.file, n.label(), what + " is not a single string");
  std::string out;
  const htri_t vlen = H5Tis_variable_str(ftype.get());
  if (vlen < 0) fail(n.file, n.label(), message("cannot inspect ", what));
  if (vlen > 0) {
    Handle mtype = type_handle(H5Tcopy(H5T_C_S1), n.file, n.label(), "cannot create string type");
    H5Tset_size(mtype.get(), H5T_VARIABLE);
    char* s = nullptr;
    if (H5Aread(attr.get(), mtype.get(), &s) < 0) fail(n.file, n.label(), message("cannot read ", what));
    if (s) out = s;
    H5free_memory(s);
  } else {
    const std::size_t size = H5Tget_size(ftype.get());
    std::vector<char> buf(size + 1, '\0');
    if (size > 0 && H5Aread(attr.get(), ftype.get(), buf.data()) < 0)
      fail(n.file, n.label(), message("cannot read ", what));
    out.assign(buf.data(), strnlen(buf.data(), size));
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == '\0')) out.pop_back();
  return out;
}

/// Names of a node's attributes, in name order.
inline std::vector<std::string> attribute_names(const Node& n) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  const herr_t r = H5Aiterate2(
      n.id(), H5_INDEX_NAME, H5_ITER_INC, &idx,
      [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(name);
        return 0;
      },
      &names);
  if (r < 0) fail(n.file, n.label(), "cannot list attributes");
  return names;
}

// ---- datasets --------------------------------------------------------------------------------
/// Shape and element kind of a dataset.
struct DatasetShape {
  std::vector<hsize_t> dims;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t type_size = 0;
  bool deflate = false;      ///< stored with the gzip filter
  bool fletcher32 = false;   ///< stored with checksums
  hsize_t stored_bytes = 0;  ///< bytes the file holds for it (H5Dget_storage_size)
};

/// How a dataset is stored.
struct Storage {
  bool checksum = true;   ///< Fletcher-32 checksum per chunk: corruption is an error on reading
  bool compress = false;  ///< shuffle + gzip (lossless)
  int level = 4;          ///< gzip level 1..9
};

/// Create and fill a dataset of `dims` elements of T (row-major); returns it open so the caller
/// can attach attributes, then `close()` it. A dataset with data and any filter is chunked in
/// chunks of about 1 MiB along its first axis; the filters run shuffle, gzip, Fletcher-32.
template <class T>
Node create_dataset(const Node& parent, const std::string& name, const T* data, const std::vector<hsize_t>& dims,
                    const Storage& storage = {}) {
  const std::string path = parent.child(name);
  Handle space = space_handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), parent.file, path,
                              "cannot create dataspace");
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  Handle dcpl = plist_handle(H5Pcreate(H5P_DATASET_CREATE), parent.file, path, "cannot create property list");
  if (count > 0 && (storage.compress || storage.checksum)) {
    std::vector<hsize_t> chunk = dims;
    hsize_t row = sizeof(T);
    for (std::size_t k = 1; k < dims.size(); ++k) row *= dims[k];
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], (hsize_t(1) << 20) / std::max<hsize_t>(row, 1)));
    if (H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) < 0)
      fail(parent.file, path, "cannot set up chunked storage");
    if (storage.compress) {
      if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0)
        fail(parent.file, path, "compression was asked for but this HDF5 library has no gzip filter");
      if (H5Pset_shuffle(dcpl.get()) < 0 || H5Pset_deflate(dcpl.get(), static_cast<unsigned>(storage.level)) < 0)
        fail(parent.file, path, "cannot set up compression");
    }
    if (storage.checksum && H5Pset_fletcher32(dcpl.get()) < 0) fail(parent.file, path, "cannot set up the checksum");
  }
  Node ds{dataset_handle(H5Dcreate2(parent.id(), name.c_str(), native_type<T>(), space.get(), H5P_DEFAULT, dcpl.get(),
                                    H5P_DEFAULT),
                         parent.file, path, "cannot create dataset"),
          parent.file, path};
  if (count > 0 && H5Dwrite(ds.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(parent.file, path, "cannot write dataset");
  return ds;
}

inline Node open_dataset(const Node& parent, const std::string& name) {
  const std::string path = parent.child(name);
  if (!has_link(parent, name)) fail(parent.file, path, "missing dataset");
  return {dataset_handle(H5Dopen2(parent.id(), name.c_str(), H5P_DEFAULT), parent.file, path,
                         "exists but cannot be opened as a dataset"),
          parent.file, path};
}

inline DatasetShape shape_of(const Node& ds) {
  DatasetShape s;
  Handle space = space_handle(H5Dget_space(ds.id()), ds.file, ds.label(), "cannot read dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail(ds.file, ds.label(), "cannot read rank");
  s.dims.resize(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), s.dims.data(), nullptr) < 0)
    fail(ds.file, ds.label(), "cannot read shape");
  Handle type = type_handle(H5Dget_type(ds.id()), ds.file, ds.label(), "cannot read datatype");
  s.type_class = H5Tget_class(type.get());
  s.type_size = H5Tget_size(type.get());
  Handle dcpl = plist_handle(H5Dget_create_plist(ds.id()), ds.file, ds.label(), "cannot read creation properties");
  const int nfilters = H5Pget_nfilters(dcpl.get());
  for (int k = 0; k < nfilters; ++k) {
    unsigned flags = 0, cd[8];
    std::size_t ncd = 8;
    char fname[64];
    const H5Z_filter_t f =
        H5Pget_filter2(dcpl.get(), static_cast<unsigned>(k), &flags, &ncd, cd, sizeof fname, fname, nullptr);
    s.deflate = s.deflate || f == H5Z_FILTER_DEFLATE;
    s.fletcher32 = s.fletcher32 || f == H5Z_FILTER_FLETCHER32;
  }
  s.stored_bytes = H5Dget_storage_size(ds.id());
  return s;
}

/// Read the whole dataset into out (which must hold every element), converting to T.
template <class T>
void read_dataset(const Node& ds, T* out, std::size_t count) {
  if (count > 0 && H5Dread(ds.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
    fail(ds.file, ds.label(), "cannot read the data (corrupt or truncated file?)");
}

inline std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string s = "(";
  for (std::size_t k = 0; k < dims.size(); ++k) {
    if (k) s += ", ";
    s += std::to_string(dims[k]);
  }
  return s + (dims.size() == 1 ? ",)" : ")");
}

}  // namespace sph::io::h5
