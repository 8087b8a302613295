#pragma once
// Helpers shared by the snapshot and restart tests: a private scratch directory, a particle
// store filled with random full-precision values, a bit-for-bit comparison of two stores, and
// byte-level access to files (to damage them on purpose).
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sph/core/particles.hpp"

namespace sph::test {

/// A fresh directory under the system temporary directory, removed with everything in it.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    static int counter = 0;
    path = std::filesystem::temp_directory_path() /
           ("sph-io-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::permissions(path, std::filesystem::perms::owner_all, ec);
    std::filesystem::remove_all(path, ec);
  }
  std::filesystem::path operator/(const std::string& name) const { return path / name; }
  /// Names of the entries in the directory.
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path)) out.push_back(e.path().filename().string());
    return out;
  }
};

/// Fill every field of a store of n particles with random values that use every mantissa bit:
/// positions in [lo, hi)^D, positive masses, smoothing lengths, densities and energies, ids a
/// shuffled range (so that the order of the file matters).
template <class P>
P random_store(std::size_t n, unsigned seed, double lo = 0, double hi = 1) {
  using S = typename P::Scalar;
  P p(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(lo, hi), pos_scalar(0.5, 2.0), any(-3.0, 3.0);
  p.for_each_field([&](std::string_view name, auto& fld) {
    using T = std::decay_t<decltype(fld)>;
    if constexpr (std::is_same_v<T, typename P::Vectors>) {
      for (Eigen::Index i = 0; i < fld.cols(); ++i)
        for (int d = 0; d < P::dim; ++d) fld(d, i) = static_cast<S>(name == "x" ? pos(rng) : any(rng));
    } else if constexpr (std::is_integral_v<typename T::value_type>) {
      for (std::size_t i = 0; i < fld.size(); ++i) fld[i] = static_cast<long long>(1000 + 7 * i);
      std::shuffle(fld.begin(), fld.end(), rng);
    } else {
      const bool positive = name == "m" || name == "h" || name == "rho" || name == "u" || name == "cs" ||
                            name == "omega" || name == "p" || name == "alpha";
      for (auto& v : fld) v = static_cast<S>(positive ? pos_scalar(rng) : any(rng));
    }
  });
  return p;
}

/// Names of the fields whose bytes differ between two stores of one kind (empty: identical).
template <class P>
std::vector<std::string> differing_fields(const P& a, const P& b) {
  std::vector<std::string> out;
  P::zip_fields(
      [&](std::string_view name, const auto& x, const auto& y) {
    using T = std::decay_t<decltype(x)>;
    std::size_t bytes = 0, bytes_y = 0;
    if constexpr (std::is_same_v<T, typename P::Vectors>) {
      bytes = static_cast<std::size_t>(x.size()) * sizeof(typename P::Scalar);
      bytes_y = static_cast<std::size_t>(y.size()) * sizeof(typename P::Scalar);
    } else {
      bytes = x.size() * sizeof(typename T::value_type);
      bytes_y = y.size() * sizeof(typename T::value_type);
    }
    if (bytes != bytes_y || (bytes > 0 && std::memcmp(x.data(), y.data(), bytes) != 0)) out.emplace_back(name);
      },
      a, b);
  return out;
}

inline std::vector<char> read_bytes(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& f, const std::vector<char>& bytes) {
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace sph::test
