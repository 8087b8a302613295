#pragma once
// The innermost loops of the octree's grouped walk. The particles, in tree order, are cut into
// chunks of 8 consecutive ones (one AVX-512 vector of doubles), each with a bounding box. A
// group walk lists candidate chunks (with their periodic image shift s); for one particle i
// the filter then
//   1. culls the chunks whose image box lies beyond reach of x_i (box distance > reach + tol),
//   2. tests every particle j of the kept chunks exactly:
//        r_ij = (x_i - x_j) + s,   r^2 = |r_ij|^2,
//        gather:     r^2 < (support h_i)^2
//        symmetric:  r^2 < (support max(h_i, h_j))^2
//   and writes, for each hit in candidate order, its index j, the components of r_ij and r^2
//   to the arrays of Hits (structure of arrays); it returns the number of hits.
// Buffers: kept holds count + 16 entries, each array of Hits 8 * count + 16 (whole-vector
// stores).
// The AVX-512 path (double) culls eight chunks and tests eight particles per instruction and
// compresses the survivors; the portable path is the same algorithm in scalar code.
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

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

template <int D, class S, bool Sym, bool Periodic>
std::size_t select_portable(const std::array<S, D>& xi, S hi, S support, S tol, const ChunkList<D, S>& c,
                            const Positions<D, S>& pos, std::uint32_t* kept, const Hits<D, S>& out) {
  const S ri = support * hi, ri2 = ri * ri;
  std::size_t nk = 0;
  for (std::size_t k = 0; k < c.count; ++k) {
    S g2 = 0;
    for (int d = 0; d < D; ++d) {
      const S a = c.lo[d][k] - xi[d], b = xi[d] - c.hi[d][k];
      const S g = a > b ? (a > 0 ? a : 0) : (b > 0 ? b : 0);
      g2 += g * g;
    }
    const S r = (Sym ? (ri > c.reach[k] ? ri : c.reach[k]) : ri) + tol;
    kept[nk] = static_cast<std::uint32_t>(k);
    nk += g2 <= r * r;
  }
  std::size_t nh = 0;
  for (std::size_t q = 0; q < nk; ++q) {
    const std::uint32_t k = kept[q];
    const std::size_t base = chunk_size * c.chunk[k];
    const std::size_t lanes = pos.n - base < chunk_size ? pos.n - base : chunk_size;
    for (std::size_t l = 0; l < lanes; ++l) {
      S acc = 0;
      for (int d = 0; d < D; ++d) {
        S a = xi[d] - pos.x[d][base + l];
        if constexpr (Periodic) a += c.shift[d][k];
        out.rij[d][nh] = a;
        acc += a * a;
      }
      S lim = ri2;
      if constexpr (Sym) {
        const S hj = pos.h[base + l], rad = support * (hi > hj ? hi : hj);
        lim = rad * rad;
      }
      out.j[nh] = static_cast<std::uint32_t>(base + l);
      out.r2[nh] = acc;
      nh += acc < lim;
    }
  }
  return nh;
}

#if defined(__AVX512F__)
// max with an all-ones mask: the same instruction as _mm512_max_pd, whose undefined pass-through
// operand trips GCC 12's -Wmaybe-uninitialized.
inline __m512d max8(__m512d a, __m512d b) { return _mm512_maskz_max_pd(__mmask8(0xff), a, b); }

template <int D, bool Sym, bool Periodic>
std::size_t select_avx512(const std::array<double, D>& xi, double hi, double support, double tol,
                          const ChunkList<D, double>& c, const Positions<D, double>& pos, std::uint32_t* kept,
                          const Hits<D, double>& out) {
  const double ri = support * hi, rt = ri + tol;
  __m512d xv[D];
  for (int d = 0; d < D; ++d) xv[d] = _mm512_set1_pd(xi[d]);
  const __m512d zero = _mm512_setzero_pd(), riv = _mm512_set1_pd(ri), tolv = _mm512_set1_pd(tol);
  const __m512d reach2 = _mm512_set1_pd(rt * rt), ri2 = _mm512_set1_pd(ri * ri);
  const __m512d hiv = _mm512_set1_pd(hi), sup = _mm512_set1_pd(support);
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i lane64 = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
  // Local copies of the array pointers: the integer vector stores below may alias anything, so
  // pointers read through c or pos would be reloaded after every store.
  const double *lo[D], *hi_[D], *sh[D], *x[D];
  double* rij[D];
  for (int d = 0; d < D; ++d) {
    lo[d] = c.lo[d];
    hi_[d] = c.hi[d];
    sh[d] = c.shift[d];
    x[d] = pos.x[d];
    rij[d] = out.rij[d];
  }
  std::uint32_t* const jout = out.j;
  double* const r2 = out.r2;
  const double* const reach = c.reach;
  const double* const h = pos.h;
  const std::uint32_t* const chunk = c.chunk;
  const std::size_t count = c.count, n = pos.n;
  // 1. cull: sixteen chunk indices per compressed store, eight boxes per test.
  std::size_t nk = 0;
  for (std::size_t k = 0; k < count; k += 8) {
    const __mmask8 live = k + 8 <= count ? __mmask8(0xff) : __mmask8((1u << (count - k)) - 1);
    __m512d g2 = zero;
    for (int d = 0; d < D; ++d) {
      const __m512d a = _mm512_sub_pd(_mm512_maskz_loadu_pd(live, lo[d] + k), xv[d]);
      const __m512d b = _mm512_sub_pd(xv[d], _mm512_maskz_loadu_pd(live, hi_[d] + k));
      const __m512d g = max8(max8(a, b), zero);
      g2 = _mm512_fmadd_pd(g, g, g2);
    }
    __mmask8 keep;
    if constexpr (Sym) {
      const __m512d r = _mm512_add_pd(max8(riv, _mm512_maskz_loadu_pd(live, reach + k)), tolv);
      keep = _mm512_mask_cmp_pd_mask(live, g2, _mm512_mul_pd(r, r), _CMP_LE_OQ);
    } else {
      keep = _mm512_mask_cmp_pd_mask(live, g2, reach2, _CMP_LE_OQ);
    }
    const __m512i ids = _mm512_add_epi32(lane, _mm512_set1_epi32(static_cast<int>(k)));
    _mm512_storeu_si512(static_cast<void*>(kept + nk), _mm512_maskz_compress_epi32(__mmask16(keep), ids));
    nk += static_cast<std::size_t>(__builtin_popcount(keep));
  }
  // 2. exact test of the kept chunks' particles.
  std::size_t nh = 0;
  for (std::size_t q = 0; q < nk; ++q) {
    const std::uint32_t k = kept[q];
    const std::size_t base = chunk_size * chunk[k];
    const __mmask8 live = base + 8 <= n ? __mmask8(0xff) : __mmask8((1u << (n - base)) - 1);
    __m512d acc = zero, a[D];
    for (int d = 0; d < D; ++d) {
      a[d] = _mm512_sub_pd(xv[d], _mm512_maskz_loadu_pd(live, x[d] + base));
      if constexpr (Periodic) a[d] = _mm512_add_pd(a[d], _mm512_set1_pd(sh[d][k]));
      acc = d == 0 ? _mm512_mul_pd(a[d], a[d]) : _mm512_fmadd_pd(a[d], a[d], acc);
    }
    __mmask8 in;
    if constexpr (Sym) {
      const __m512d rad = _mm512_mul_pd(sup, max8(hiv, _mm512_maskz_loadu_pd(live, h + base)));
      in = _mm512_mask_cmp_pd_mask(live, acc, _mm512_mul_pd(rad, rad), _CMP_LT_OQ);
    } else {
      in = _mm512_mask_cmp_pd_mask(live, acc, ri2, _CMP_LT_OQ);
    }
    // Unconditional stores: a branch on `in` would be mispredicted about half the time. One
    // compress of the lane numbers, then a permute per output: a compress costs the shuffle
    // port twice what a permute does, and this loop is bound by that port.
    const __m512i sel = _mm512_maskz_compress_epi64(in, lane64);  // the hits' lanes, in order
    // (the all-ones masked forms: the unmasked ones' undefined pass-through trips GCC 12's
    // -Wmaybe-uninitialized, as for max8)
    const __mmask8 all = 0xff;
    _mm512_storeu_pd(r2 + nh, _mm512_maskz_permutexvar_pd(all, sel, acc));
    for (int d = 0; d < D; ++d) _mm512_storeu_pd(rij[d] + nh, _mm512_maskz_permutexvar_pd(all, sel, a[d]));
    const __m256i j =
        _mm256_add_epi32(_mm512_maskz_cvtepi64_epi32(all, sel), _mm256_set1_epi32(static_cast<int>(base)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(jout + nh), j);
    nh += static_cast<std::size_t>(__builtin_popcount(in));
  }
  return nh;
}
#endif

/// The hits of particle i among the candidate chunks (see the header comment).
template <int D, class S, bool Sym, bool Periodic>
std::size_t select_candidates(const std::array<S, D>& xi, S hi, S support, S tol, const ChunkList<D, S>& c,
                              const Positions<D, S>& pos, std::uint32_t* kept, const Hits<D, S>& out) {
#if defined(__AVX512F__)
  if constexpr (std::is_same_v<S, double>)
    return select_avx512<D, Sym, Periodic>(xi, hi, support, tol, c, pos, kept, out);
#endif
  return select_portable<D, S, Sym, Periodic>(xi, hi, support, tol, c, pos, kept, out);
}

}  // namespace sph::detail
