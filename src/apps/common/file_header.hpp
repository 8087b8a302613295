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
#include "sph/io/snapshot_reader.hpp"

namespace sph::examples {

struct FileHeader {
  int dimension = 3;
  std::vector<long long> counts;  ///< NumPart_ThisFile; of the whole set (NumPart_Total) for a split snapshot
  std::vector<double> box;        ///< BoxSize
  long long files = 1;            ///< NumFilesPerSnapshot
};

/// The header of `given`, or of the first file of its set (io::first_file_of_set).
inline FileHeader read_header(const std::filesystem::path& given) {
  const std::filesystem::path file = io::first_file_of_set(given);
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
  if (io::h5::has_attribute(header, "NumFilesPerSnapshot"))
    h.files = io::h5::read_attribute_value<long long>(header, "NumFilesPerSnapshot");
  if (h.files > 1 && io::h5::has_attribute(header, "NumPart_Total")) {  // GADGET: the low 32 bits, then HighWord
    h.counts = io::h5::read_numeric_attribute<long long>(header, "NumPart_Total");
    if (io::h5::has_attribute(header, "NumPart_Total_HighWord")) {
      const auto high = io::h5::read_numeric_attribute<long long>(header, "NumPart_Total_HighWord");
      for (std::size_t t = 0; t < h.counts.size() && t < high.size(); ++t)
        if (high[t] > 0 && high[t] < (1LL << 30)) h.counts[t] += high[t] << 32;
    }
  }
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
