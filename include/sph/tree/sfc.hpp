#pragma once
// Space-filling-curve keys for the 2^D-tree: Morton (Z-order) keys and a stable radix sort.
//
// A position x in the box [lo, hi] is quantised per axis to an integer cell
//   c_d = floor((x_d - lo_d) / (hi_d - lo_d) * 2^b),  clamped to [0, 2^b - 1],
// with b = floor(63 / D) bits per axis (63, 31, 21 for D = 1, 2, 3), and the key interleaves
// the bits of c_0 .. c_{D-1}, most significant first (Morton 1966, "A computer oriented geodetic
// data base and a new technique in file sequencing", IBM report; Warren & Salmon 1993,
// Supercomputing '93, 12, "A parallel hashed oct-tree N-body algorithm", section 2):
//   key = sum_{l < b} sum_{d < D} bit_l(c_d) 2^(D l + d).
// Sorting by key orders the particles along the Z curve, and every node of the 2^D-tree is a
// contiguous key range: the particles whose keys share the node's leading D * level bits.
// Hilbert keys would keep consecutive cells face-adjacent; for SPH neighbour walks per leaf
// bucket the Z curve is as good for pruning and cheaper to compute, so only Morton is offered.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "sph/core/box.hpp"
#include "sph/core/types.hpp"

namespace sph {

/// Bits per axis of a Morton key in D dimensions (the key uses D * morton_bits<D> <= 63 bits).
template <int D>
inline constexpr int morton_bits = 63 / D;

namespace detail {

// Spread the low 32 bits of v so that bit k lands on bit 2k.
constexpr std::uint64_t spread_by_1(std::uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}
constexpr std::uint64_t compact_by_1(std::uint64_t v) {
  v &= 0x5555555555555555ULL;
  v = (v | (v >> 1)) & 0x3333333333333333ULL;
  v = (v | (v >> 2)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v >> 4)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v >> 8)) & 0x0000ffff0000ffffULL;
  v = (v | (v >> 16)) & 0x00000000ffffffffULL;
  return v;
}
// Spread the low 21 bits of v so that bit k lands on bit 3k.
constexpr std::uint64_t spread_by_2(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | (v << 32)) & 0x1f00000000ffffULL;
  v = (v | (v << 16)) & 0x1f0000ff0000ffULL;
  v = (v | (v << 8)) & 0x100f00f00f00f00fULL;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ULL;
  v = (v | (v << 2)) & 0x1249249249249249ULL;
  return v;
}
constexpr std::uint64_t compact_by_2(std::uint64_t v) {
  v &= 0x1249249249249249ULL;
  v = (v | (v >> 2)) & 0x10c30c30c30c30c3ULL;
  v = (v | (v >> 4)) & 0x100f00f00f00f00fULL;
  v = (v | (v >> 8)) & 0x1f0000ff0000ffULL;
  v = (v | (v >> 16)) & 0x1f00000000ffffULL;
  v = (v | (v >> 32)) & 0x1fffffULL;
  return v;
}

}  // namespace detail

/// Morton key of the integer cell c (each c_d < 2^morton_bits<D>).
template <int D>
  requires ValidDim<D>
constexpr std::uint64_t morton_encode(const std::array<std::uint64_t, D>& c) {
  if constexpr (D == 1) return c[0] & ((1ULL << morton_bits<1>)-1);
  else if constexpr (D == 2)
    return detail::spread_by_1(c[0] & 0x7fffffffULL) | (detail::spread_by_1(c[1] & 0x7fffffffULL) << 1);
  else return detail::spread_by_2(c[0]) | (detail::spread_by_2(c[1]) << 1) | (detail::spread_by_2(c[2]) << 2);
}

/// The integer cell of a Morton key (inverse of morton_encode).
template <int D>
  requires ValidDim<D>
constexpr std::array<std::uint64_t, D> morton_decode(std::uint64_t key) {
  if constexpr (D == 1) return {key};
  else if constexpr (D == 2) return {detail::compact_by_1(key), detail::compact_by_1(key >> 1)};
  else return {detail::compact_by_2(key), detail::compact_by_2(key >> 1), detail::compact_by_2(key >> 2)};
}

/// Quantises positions in a box to Morton keys (the box must have hi > lo on every axis; the
/// caller checks that positions lie inside it, points on hi go to the last cell).
template <int D, class S = double>
  requires ValidDim<D>
class MortonMap {
 public:
  static constexpr int bits = morton_bits<D>;
  static constexpr std::uint64_t cells = 1ULL << bits;  ///< cells per axis

  explicit MortonMap(const Box<D, S>& box) {
    for (int d = 0; d < D; ++d) {
      lo_[d] = static_cast<double>(box.lo[d]);
      scale_[d] = static_cast<double>(cells) / (static_cast<double>(box.hi[d]) - lo_[d]);
    }
  }
  std::array<std::uint64_t, D> cell(const Vec<D, S>& x) const {
    std::array<std::uint64_t, D> c{};
    for (int d = 0; d < D; ++d) c[d] = cell_1d(d, x[d]);
    return c;
  }
  std::uint64_t cell_1d(int d, S x) const {
    const double q = (static_cast<double>(x) - lo_[d]) * scale_[d];
    // q >= 0 for x in the box; the comparison also sends q = 2^bits (x = hi) to the last cell.
    return q >= static_cast<double>(cells - 1) ? cells - 1 : q > 0 ? static_cast<std::uint64_t>(q) : 0;
  }
  std::uint64_t key(const Vec<D, S>& x) const { return morton_encode<D>(cell(x)); }

 private:
  std::array<double, D> lo_{}, scale_{};
};

/// A key and the index of what it belongs to, the record the radix sort moves.
struct KeyIndex {
  std::uint64_t key;
  std::uint32_t index;
};

/// Stable least-significant-digit radix sort of `a` by key, using the low `key_bits` bits
/// (Knuth, TAOCP vol. 3, section 5.2.5). 11-bit digits; a pass whose digit is the same for every
/// record is skipped. Above 2^18 records each pass runs in parallel (OpenMP): every thread
/// counts and then scatters its own contiguous block, at offsets ordered by (digit, block), so
/// the result is the same stable order for any thread count. `tmp` is scratch.
template <class Vector>
void radix_sort(Vector& a, Vector& tmp, int key_bits = 64) {
  constexpr int radix = 11;
  constexpr std::size_t buckets = std::size_t(1) << radix;
  const std::size_t n = a.size();
  if (n < 2) return;
  tmp.resize(n);
  const int passes = (key_bits + radix - 1) / radix;
  int threads = 1;
#ifdef _OPENMP
  if (n >= (1u << 18)) threads = omp_get_max_threads();
#endif
  const auto nt = static_cast<std::size_t>(threads);
  std::vector<std::size_t> count(nt * buckets);  // count[t * buckets + digit]
  for (int p = 0; p < passes; ++p) {
    const int shift = radix * p;
    const auto digit = [shift](std::uint64_t key) { return static_cast<std::size_t>((key >> shift) & (buckets - 1)); };
    std::fill(count.begin(), count.end(), 0);
    bool trivial = false;
#pragma omp parallel num_threads(threads)
    {
      std::size_t t = 0;
#ifdef _OPENMP
      t = static_cast<std::size_t>(omp_get_thread_num());
#endif
      const std::size_t b = n * t / nt, e = n * (t + 1) / nt;
      std::size_t* c = count.data() + t * buckets;
      for (std::size_t i = b; i < e; ++i) ++c[digit(a[i].key)];
#pragma omp barrier
#pragma omp single
      {
        // Exclusive prefix over (digit, block); a pass where one digit holds everything is a no-op.
        std::size_t sum = 0, largest = 0;
        for (std::size_t d = 0; d < buckets; ++d) {
          std::size_t in_digit = 0;
          for (std::size_t u = 0; u < nt; ++u) {
            const std::size_t k = count[u * buckets + d];
            count[u * buckets + d] = sum;
            sum += k;
            in_digit += k;
          }
          largest = std::max(largest, in_digit);
        }
        trivial = largest == n;
      }
      if (!trivial)
        for (std::size_t i = b; i < e; ++i) tmp[c[digit(a[i].key)]++] = a[i];
    }
    if (!trivial) a.swap(tmp);
  }
}

}  // namespace sph
