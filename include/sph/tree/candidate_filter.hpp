#pragma once
// The innermost loops of the octree's grouped walk. The particles, in tree order, are cut into
// chunks of 8 consecutive ones, each with a bounding box. A group walk lists candidate chunks
// (with their periodic image shift s); for one particle i the filter then
//   1. culls the chunks whose image box lies beyond reach of x_i (box distance > reach + tol),
//   2. tests every particle j of the kept chunks exactly:
//        r_ij = (x_i - x_j) + s,   r^2 = |r_ij|^2,
//        gather:     r^2 < (support h_i)^2
//        symmetric:  r^2 < (support max(h_i, h_j))^2
//   and writes, for each hit in candidate order, its index j, the components of r_ij and r^2
//   to the arrays of Hits (structure of arrays); it returns the number of hits.
// Buffers: the chunk list's arrays hold a multiple of chunk_size entries (GroupScratch pads
// them with boxes out of reach), kept holds count + 16 entries, each array of Hits
// 8 * count + 16 (whole-vector stores).
//
// One source for every instruction set, written with Highway (github.com/google/highway) and
// compiled for the target the compiler flags select (static dispatch): 8 doubles per vector with
// AVX-512, 4 with AVX2, 2 with SSE4 or NEON, 1 on the scalar fallback; a vector never spans more
// than one chunk. Culling tests one vector of chunk boxes and testing one vector of particles
// per step, and the survivors are compressed into the outputs in order, so the hits are the same
// on every target (the lanes do the same arithmetic; see docs/performance.md on FMA).
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <hwy/highway.h>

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

namespace hn = hwy::HWY_NAMESPACE;

/// The instruction set the filter was compiled for ("AVX2", "SSE4", "NEON", "EMU128", ...).
inline const char* simd_target() { return hwy::TargetName(HWY_TARGET); }

/// Lanes of S the filter processes per instruction (at most chunk_size).
template <class S>
std::size_t simd_lanes() {
  return hn::Lanes(hn::CappedTag<S, chunk_size>());
}

/// Lane orders that move the lanes of an N-lane vector selected by a mask to its front, in order:
/// row b lists the set bits of b, then the rest (what a compress instruction does).
template <class TI, std::size_t N>
struct CompressOrder {
  alignas(64) TI lane[std::size_t{1} << N][N];
};
template <class TI, std::size_t N>
constexpr CompressOrder<TI, N> make_compress_order() {
  CompressOrder<TI, N> o{};
  for (std::size_t b = 0; b < (std::size_t{1} << N); ++b) {
    std::size_t k = 0;
    for (std::size_t l = 0; l < N; ++l)
      if (b >> l & 1) o.lane[b][k++] = static_cast<TI>(l);
    for (std::size_t l = 0; l < N; ++l)
      if (!(b >> l & 1)) o.lane[b][k++] = static_cast<TI>(l);
  }
  return o;
}
template <class TI, std::size_t N>
inline constexpr CompressOrder<TI, N> compress_order = make_compress_order<TI, N>();

/// Stores the lanes of v whose bit is set in `bits`, in order, at p (a whole vector is written);
/// returns their number. AVX-512 has the instruction; elsewhere a permutation from a table.
template <class DT, class V>
std::size_t compress_store(DT d, V v, unsigned bits, hn::TFromD<DT>* p) {
#if HWY_TARGET <= HWY_AVX3
  std::uint8_t b[8] = {static_cast<std::uint8_t>(bits)};
  return hn::CompressStore(v, hn::LoadMaskBits(d, b), d, p);
#else
  using TI = hwy::MakeSigned<hn::TFromD<DT>>;
  constexpr std::size_t N = hn::MaxLanes(DT());
  const hn::RebindToSigned<DT> di;
  hn::StoreU(hn::TableLookupLanes(v, hn::IndicesFromVec(d, hn::Load(di, compress_order<TI, N>.lane[bits]))), d, p);
  return static_cast<std::size_t>(__builtin_popcount(bits));
#endif
}

/// The lanes of a mask as bits (lane l in bit l).
template <class DT, class M>
unsigned mask_bits(DT d, M m) {
  std::uint8_t b[8] = {};
  hn::StoreMaskBits(d, m, b);
  return b[0];
}

/// The hits of particle i among the candidate chunks (see the header comment).
template <int D, class S, bool Sym, bool Periodic>
std::size_t select_candidates(const std::array<S, D>& xi, S hi, S support, S tol, const ChunkList<D, S>& c,
                              const Positions<D, S>& pos, std::uint32_t* kept, const Hits<D, S>& out) {
  const hn::CappedTag<S, chunk_size> d;
  const hn::Rebind<std::uint32_t, decltype(d)> du;
  using V = hn::Vec<decltype(d)>;
  const std::size_t lanes = hn::Lanes(d);
  const S ri = support * hi, rt = ri + tol;
  V xv[D];
  for (int a = 0; a < D; ++a) xv[a] = hn::Set(d, xi[a]);
  const V zero = hn::Zero(d), riv = hn::Set(d, ri), tolv = hn::Set(d, tol);
  const V reach2 = hn::Set(d, rt * rt), ri2 = hn::Set(d, ri * ri);
  const V hiv = hn::Set(d, hi), sup = hn::Set(d, support);
  const auto iota = hn::Iota(du, 0);
  // Local copies of the array pointers: the stores below may alias anything, so pointers read
  // through c or pos would be reloaded after every store.
  const S *lo[D], *hi_[D], *sh[D], *x[D];
  S* rij[D];
  for (int a = 0; a < D; ++a) {
    lo[a] = c.lo[a];
    hi_[a] = c.hi[a];
    sh[a] = c.shift[a];
    x[a] = pos.x[a];
    rij[a] = out.rij[a];
  }
  std::uint32_t* const jout = out.j;
  S* const r2 = out.r2;
  const S* const reach = c.reach;
  const S* const h = pos.h;
  const std::uint32_t* const chunk = c.chunk;
  const std::size_t count = c.count, n = pos.n;

  // 1. cull: one vector of chunk boxes per step (the lists are padded to whole chunks).
  std::size_t nk = 0;
  for (std::size_t k = 0; k < count; k += lanes) {
    V g2 = zero;
    for (int a = 0; a < D; ++a) {
      const V below = hn::Sub(hn::LoadU(d, lo[a] + k), xv[a]);
      const V above = hn::Sub(xv[a], hn::LoadU(d, hi_[a] + k));
      const V g = hn::Max(hn::Max(below, above), zero);
      g2 = hn::MulAdd(g, g, g2);
    }
    auto keep = hn::Le(g2, reach2);
    if constexpr (Sym) {
      const V r = hn::Add(hn::Max(riv, hn::LoadU(d, reach + k)), tolv);
      keep = hn::Le(g2, hn::Mul(r, r));
    }
    const auto ids = hn::Add(iota, hn::Set(du, static_cast<std::uint32_t>(k)));
    nk += compress_store(du, ids, mask_bits(d, keep), kept + nk);
  }

  // 2. exact test of the kept chunks' particles, one vector of them per step.
  constexpr S far = std::numeric_limits<S>::max();
  alignas(64) S tail_x[D][chunk_size], tail_h[chunk_size];
  std::size_t nh = 0;
  for (std::size_t q = 0; q < nk; ++q) {
    const std::uint32_t k = kept[q];
    const std::size_t base = chunk_size * chunk[k];
    const S* xp[D];
    const S* hp = h + base;
    for (int a = 0; a < D; ++a) xp[a] = x[a] + base;
    if (base + chunk_size > n) {  // the last, partial chunk: copied, the rest out of reach
      for (std::size_t l = 0; l < chunk_size; ++l) {
        const bool live = base + l < n;
        for (int a = 0; a < D; ++a) tail_x[a][l] = live ? x[a][base + l] : far;
        tail_h[l] = live ? h[base + l] : S(0);
      }
      for (int a = 0; a < D; ++a) xp[a] = tail_x[a];
      hp = tail_h;
    }
    for (std::size_t l = 0; l < chunk_size; l += lanes) {
      V sep[D], acc = zero;
      for (int a = 0; a < D; ++a) {
        sep[a] = hn::Sub(xv[a], hn::LoadU(d, xp[a] + l));
        if constexpr (Periodic) sep[a] = hn::Add(sep[a], hn::Set(d, sh[a][k]));
        acc = a == 0 ? hn::Mul(sep[a], sep[a]) : hn::MulAdd(sep[a], sep[a], acc);
      }
      auto in = hn::Lt(acc, ri2);
      if constexpr (Sym) {
        const V rad = hn::Mul(sup, hn::Max(hiv, hn::LoadU(d, hp + l)));
        in = hn::Lt(acc, hn::Mul(rad, rad));
      }
      const unsigned bits = mask_bits(d, in);
      compress_store(d, acc, bits, r2 + nh);
      for (int a = 0; a < D; ++a) compress_store(d, sep[a], bits, rij[a] + nh);
      const auto ids = hn::Add(iota, hn::Set(du, static_cast<std::uint32_t>(base + l)));
      nh += compress_store(du, ids, bits, jout + nh);
    }
  }
  return nh;
}

}  // namespace sph::detail
