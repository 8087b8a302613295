#pragma once
// What the header of a snapshot or initial-condition file says, read before the particles are
// (`sph run` picks the scene's dimension from it and, for a file without smoothing lengths, the
// first guess of h; `sph info` prints it). InputError naming the file for a missing or unreadable
// file, a missing Header group or an attribute of the wrong kind.
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "sph/core/errors.hpp"
#include "sph/io/hdf5_data.hpp"

namespace sph::examples {

struct FileHeader {
  int dimension = 3;
  std::vector<long long> counts;  ///< NumPart_ThisFile
  std::vector<double> box;        ///< BoxSize
};

inline FileHeader read_header(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(message("'", name, "': no such file"));
  io::h5::QuietErrors quiet;
  if (H5Fis_hdf5(file.c_str()) <= 0) throw InputError(message("'", name, "': not an HDF5 file"));
  const io::h5::Node root{io::h5::file_handle(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), name,
                                              "cannot open the HDF5 file (truncated or corrupt?)"),
                          name, ""};
  const io::h5::Node header = io::h5::open_group(root, "Header");
  FileHeader h;
  if (io::h5::has_attribute(header, "Dimension")) h.dimension = io::h5::read_attribute_value<int>(header, "Dimension");
  if (io::h5::has_attribute(header, "NumPart_ThisFile"))
    h.counts = io::h5::read_numeric_attribute<long long>(header, "NumPart_ThisFile");
  if (io::h5::has_attribute(header, "BoxSize")) h.box = io::h5::read_numeric_attribute<double>(header, "BoxSize");
  return h;
}

/// The first guess of h for a file without smoothing lengths: h = eta (V / N)^(1/D), with V the
/// box volume (BoxSize read as the snapshot reader reads it: one value for every axis, else one
/// per axis, the last repeated) and N the gas particles. InputError when there are none.
inline double first_guess_h(const FileHeader& h, const std::string& file, int dim, double eta) {
  if (h.counts.empty() || h.counts[0] <= 0)
    throw InputError(message("'", file, "': Header/NumPart_ThisFile holds no gas particles (PartType0)"));
  double volume = 1;
  for (int d = 0; d < dim; ++d)
    volume *= h.box.empty() ? 1.0 : h.box[std::min(static_cast<std::size_t>(d), h.box.size() - 1)];
  return eta * std::pow(volume / double(h.counts[0]), 1.0 / dim);
}

}  // namespace sph::examples
