#pragma once
// The data of the octree's candidate filter (tree/candidate_filter.hpp): the candidate chunks of
// one query group, the particles in tree order, and where the hits of one particle go.
#include <array>
#include <cstddef>
#include <cstdint>

namespace sph::detail {

inline constexpr std::size_t chunk_size = 8;

/// Candidate chunks of one group, structure of arrays.
template <int D, class S>
struct ChunkList {
  std::array<const S*, D> lo, hi;  ///< image box of each chunk (box moved by -s)
  std::array<const S*, D> shift;   ///< image shift s of each chunk
  const S* reach;                  ///< support * (largest h in the chunk), for the symmetric query
  const std::uint32_t* chunk;      ///< chunk id: particles [8 id, 8 id + 8) of the tree order
  std::size_t count;
};

/// Where the hits of one particle go: j, r_ij (one array per axis) and r^2.
template <int D, class S>
struct Hits {
  std::uint32_t* j;
  std::array<S*, D> rij;
  S* r2;
};

/// The particles in tree order.
template <int D, class S>
struct Positions {
  std::array<const S*, D> x;
  const S* h;
  std::size_t n;
};

}  // namespace sph::detail
