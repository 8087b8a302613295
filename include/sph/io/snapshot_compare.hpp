#pragma once
// Bit-for-bit comparison of two HDF5 files, object by object: the same groups and datasets
// under the same names, the same attributes, and for each dataset and attribute the same type,
// shape and bytes. What a restart test asks ("the final snapshots of both runs are
// bit-identical, every dataset"), with a readable list of what differs.
#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "sph/io/hdf5_data.hpp"

namespace sph::io {

namespace detail {

/// Raw bytes of a dataset or attribute, read in its own file type (no conversion).
inline std::vector<unsigned char> raw_bytes(hid_t obj, bool is_attribute, const std::string& file,
                                            const std::string& where) {
  h5::Handle type =
      h5::type_handle(is_attribute ? H5Aget_type(obj) : H5Dget_type(obj), file, where, "cannot read datatype");
  h5::Handle space =
      h5::space_handle(is_attribute ? H5Aget_space(obj) : H5Dget_space(obj), file, where, "cannot read dataspace");
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  std::vector<unsigned char> bytes(static_cast<std::size_t>(count) * H5Tget_size(type.get()));
  if (!bytes.empty()) {
    const herr_t r = is_attribute ? H5Aread(obj, type.get(), bytes.data())
                                  : H5Dread(obj, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    if (r < 0) h5::fail(file, where, "cannot read");
  }
  return bytes;
}

/// Same type, same shape? Appends a difference and returns false otherwise.
inline bool same_layout(hid_t a, hid_t b, bool is_attribute, const std::string& where, std::vector<std::string>& out,
                        const std::string& fa, const std::string& fb) {
  h5::Handle ta = h5::type_handle(is_attribute ? H5Aget_type(a) : H5Dget_type(a), fa, where, "cannot read datatype");
  h5::Handle tb = h5::type_handle(is_attribute ? H5Aget_type(b) : H5Dget_type(b), fb, where, "cannot read datatype");
  if (H5Tequal(ta.get(), tb.get()) <= 0) {
    out.push_back(where + ": different datatypes");
    return false;
  }
  if (H5Tdetect_class(ta.get(), H5T_VLEN) > 0 || H5Tis_variable_str(ta.get()) > 0) {
    out.push_back(where + ": variable-length data, not compared");
    return false;
  }
  h5::Handle sa =
      h5::space_handle(is_attribute ? H5Aget_space(a) : H5Dget_space(a), fa, where, "cannot read dataspace");
  h5::Handle sb =
      h5::space_handle(is_attribute ? H5Aget_space(b) : H5Dget_space(b), fb, where, "cannot read dataspace");
  if (H5Sextent_equal(sa.get(), sb.get()) <= 0) {
    out.push_back(where + ": different shapes");
    return false;
  }
  return true;
}

inline void compare_bytes(hid_t a, hid_t b, bool is_attribute, const std::string& where, std::vector<std::string>& out,
                          const std::string& fa, const std::string& fb) {
  if (!same_layout(a, b, is_attribute, where, out, fa, fb)) return;
  const std::vector<unsigned char> x = raw_bytes(a, is_attribute, fa, where), y = raw_bytes(b, is_attribute, fb, where);
  if (x == y) return;
  h5::Handle t = h5::type_handle(is_attribute ? H5Aget_type(a) : H5Dget_type(a), fa, where, "cannot read datatype");
  const std::size_t elem = std::max<std::size_t>(1, H5Tget_size(t.get()));
  std::size_t first = 0, differing = 0;
  for (std::size_t k = 0; k < x.size(); k += elem)
    if (std::memcmp(&x[k], &y[k], elem) != 0) {
      if (differing++ == 0) first = k / elem;
    }
  out.push_back(
      message(where, ": ", differing, " of ", x.size() / elem, " elements differ, the first at index ", first));
}

inline void compare_attributes(const h5::Node& a, const h5::Node& b, std::vector<std::string>& out) {
  const std::vector<std::string> na = h5::attribute_names(a), nb = h5::attribute_names(b);
  const std::set<std::string> sa(na.begin(), na.end()), sb(nb.begin(), nb.end());
  for (const std::string& name : na) {
    const std::string where = message(a.label(), " attribute '", name, "'");
    if (!sb.count(name)) {
      out.push_back(where + ": only in the first file");
      continue;
    }
    h5::Handle x = h5::open_attribute(a, name), y = h5::open_attribute(b, name);
    compare_bytes(x.get(), y.get(), true, where, out, a.file, b.file);
  }
  for (const std::string& name : nb)
    if (!sa.count(name)) out.push_back(message(b.label(), " attribute '", name, "': only in the second file"));
}

inline void compare_groups(const h5::Node& a, const h5::Node& b, std::vector<std::string>& out) {
  compare_attributes(a, b, out);
  const std::vector<std::string> na = h5::link_names(a), nb = h5::link_names(b);
  const std::set<std::string> sa(na.begin(), na.end()), sb(nb.begin(), nb.end());
  for (const std::string& name : na) {
    const std::string path = a.child(name);
    if (!sb.count(name)) {
      out.push_back(path + ": only in the first file");
      continue;
    }
    h5::Handle oa(H5Oopen(a.id(), name.c_str(), H5P_DEFAULT), H5Oclose);
    h5::Handle ob(H5Oopen(b.id(), name.c_str(), H5P_DEFAULT), H5Oclose);
    if (!oa || !ob) {
      out.push_back(path + ": cannot be opened in " + (!oa ? "the first" : "the second") + " file");
      continue;
    }
    const H5I_type_t ka = H5Iget_type(oa.get()), kb = H5Iget_type(ob.get());
    if (ka != kb) {
      out.push_back(path + ": a group in one file, a dataset in the other");
      continue;
    }
    if (ka == H5I_GROUP) {
      compare_groups(h5::open_group(a, name), h5::open_group(b, name), out);
    } else if (ka == H5I_DATASET) {
      const h5::Node da = h5::open_dataset(a, name), db = h5::open_dataset(b, name);
      compare_bytes(da.id(), db.id(), false, path, out, a.file, b.file);
      compare_attributes(da, db, out);
    }
  }
  for (const std::string& name : nb)
    if (!sa.count(name)) out.push_back(b.child(name) + ": only in the second file");
}

}  // namespace detail

/// Every difference between two HDF5 files (empty when they hold the same objects, attributes
/// and bytes). InputError if either cannot be opened.
inline std::vector<std::string> snapshot_differences(const std::filesystem::path& a, const std::filesystem::path& b) {
  h5::QuietErrors quiet;
  auto open = [](const std::filesystem::path& f) {
    if (H5Fis_hdf5(f.c_str()) <= 0) h5::fail(f.string(), "", "missing or not an HDF5 file");
    return h5::Node{h5::file_handle(H5Fopen(f.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), f.string(), "cannot open"),
                    f.string(), ""};
  };
  const h5::Node ra = open(a), rb = open(b);
  std::vector<std::string> out;
  detail::compare_groups(ra, rb, out);
  return out;
}

}  // namespace sph::io
