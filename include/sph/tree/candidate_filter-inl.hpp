// The candidate filter of tree/candidate_filter.hpp, for one SIMD target: included once with the
// target the compiler flags select (static dispatch), or once per target by Highway's
// foreach_target.h (src/simd/candidate_filter_targets.cpp, run-time dispatch). Each inclusion
// defines sph::detail::<target namespace>::select_candidates.
//
// One vector holds at most one chunk (8 doubles with AVX-512, 4 with AVX2, 2 with SSE4 or NEON,
// 1 on the scalar fallback). The cull tests one vector of chunk boxes per step, the exact test
// one vector of particles, and the survivors are compressed into the outputs in order. r^2 is
// summed with separate multiplies and adds (no fused multiply-add), so that every target, and
// the scalar loop a reader would write, gives the same bits: the hits and their r^2 do not
// depend on the CPU that runs the binary.
#if defined(SPH_TREE_CANDIDATE_FILTER_INL_) == defined(HWY_TARGET_TOGGLE)
#ifdef SPH_TREE_CANDIDATE_FILTER_INL_
#undef SPH_TREE_CANDIDATE_FILTER_INL_
#else
#define SPH_TREE_CANDIDATE_FILTER_INL_
#endif

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <hwy/highway.h>

#include "sph/tree/candidate_chunks.hpp"

HWY_BEFORE_NAMESPACE();
namespace sph::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// Lanes of S this target's filter processes per instruction (at most chunk_size).
template <class S>
std::size_t lanes() {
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

/// The hits of particle i among the candidate chunks (tree/candidate_filter.hpp), on this target.
template <int D, class S, bool Sym, bool Periodic>
std::size_t select_candidates(const std::array<S, D>& xi, S hi, S support, S tol, const ChunkList<D, S>& c,
                              const Positions<D, S>& pos, std::uint32_t* kept, const Hits<D, S>& out) {
  const hn::CappedTag<S, chunk_size> d;
  const hn::Rebind<std::uint32_t, decltype(d)> du;
  using V = hn::Vec<decltype(d)>;
  const std::size_t width = lanes<S>();  // the lanes of d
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
  for (std::size_t k = 0; k < count; k += width) {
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
    for (std::size_t l = 0; l < chunk_size; l += width) {
      V sep[D], acc = zero;
      for (int a = 0; a < D; ++a) {
        sep[a] = hn::Sub(xv[a], hn::LoadU(d, xp[a] + l));
        if constexpr (Periodic) sep[a] = hn::Add(sep[a], hn::Set(d, sh[a][k]));
        acc = a == 0 ? hn::Mul(sep[a], sep[a]) : hn::Add(acc, hn::Mul(sep[a], sep[a]));  // no FMA: see above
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

}  // namespace HWY_NAMESPACE
}  // namespace sph::detail
HWY_AFTER_NAMESPACE();

#endif  // toggle
