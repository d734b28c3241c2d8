// The pair loop's evaluation step for AVX-512 (8 doubles per vector), compiled with this instruction set
// (engine/CMakeLists.txt) and run only where the CPU has it (pair_kernels.cpp). The lane type's tag has
// internal linkage, so everything instantiated here is private to this unit (lanes.hpp).
#ifdef DOSATOR_PAIR_AVX512
#include "pair_evaluate.hpp"
#include "pair_prefetch.hpp"

#include <immintrin.h>

#include <array>
#include <bit>

namespace dosator {
namespace {
using Vector = double __attribute__((vector_size(64)));
struct Target {
  using Index = std::uint32_t __attribute__((vector_size(32)));
  // Not _mm512_sqrt_pd: GCC 12 warns that its undefined pass-through source is used uninitialised.
  static Vector sqrt(Vector x) { return _mm512_mask_sqrt_pd(x, 0xFF, x); }
  static Vector gather(const double* base, Index i) {
    return _mm512_mask_i32gather_pd(Vector{}, 0xFF, reinterpret_cast<__m256i>(i), base, 8);
  }
  // Lanes that repeat an index write equal values (pair_evaluate.hpp), so the order does not matter.
  static void scatter(double* base, Index i, Vector v) {
    _mm512_i32scatter_pd(base, reinterpret_cast<__m256i>(i), v, 8);
  }
  // Records of Fields consecutive doubles at base + i[w]: out[f] lane w = base[i[w] + f]. Eight masked
  // loads (the lanes past Fields are neither read nor able to fault) and an 8 x 8 transpose: faster than
  // one gather per field on the CPUs measured (bench/RESULTS.md, "Records loaded whole").
  template <int Fields>
  static std::array<Vector, Fields> load_records(const double* base, Index i) {
    static_assert(Fields >= 1 && Fields <= 8);
    constexpr auto mask = static_cast<__mmask8>((1u << Fields) - 1u);
    std::array<Vector, 8> r;
    for (int w = 0; w < 8; ++w)
      r[w] = _mm512_maskz_loadu_pd(mask, base + i[w]);
    transpose(r);
    std::array<Vector, Fields> out;
    for (int f = 0; f < Fields; ++f)
      out[f] = r[f];
    return out;
  }
  // The inverse: base[i[w] + f] = v[f] lane w, record by record in lane order (lanes that repeat an index
  // write equal values).
  template <int Fields>
  static void store_records(double* base, Index i, const std::array<Vector, Fields>& v) {
    constexpr auto mask = static_cast<__mmask8>((1u << Fields) - 1u);
    std::array<Vector, 8> r{};
    for (int f = 0; f < Fields; ++f)
      r[f] = v[f];
    transpose(r);
    for (int w = 0; w < 8; ++w)
      _mm512_mask_storeu_pd(base + i[w], mask, r[w]);
  }
  // r[a] lane b <-> r[b] lane a: pairs, then pairs of pairs, then halves. (The masked forms with every lane
  // set: GCC 12 warns of the plain ones' undefined pass-through source, as for sqrt.)
  static void transpose(std::array<Vector, 8>& r) {
    std::array<Vector, 8> t;
    for (int k = 0; k < 8; k += 2) {
      t[k] = _mm512_mask_unpacklo_pd(r[k], 0xFF, r[k], r[k + 1]);     // a0 b0 a2 b2 a4 b4 a6 b6
      t[k + 1] = _mm512_mask_unpackhi_pd(r[k], 0xFF, r[k], r[k + 1]); // a1 b1 a3 b3 a5 b5 a7 b7
    }
    const __m512i low = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
    const __m512i high = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
    std::array<Vector, 8> u;
    for (int k = 0; k < 8; k += 4) {
      u[k] = _mm512_permutex2var_pd(t[k], low, t[k + 2]);         // a0 b0 c0 d0 a4 b4 c4 d4
      u[k + 1] = _mm512_permutex2var_pd(t[k + 1], low, t[k + 3]); // a1 b1 c1 d1 a5 b5 c5 d5
      u[k + 2] = _mm512_permutex2var_pd(t[k], high, t[k + 2]);    // a2 b2 c2 d2 a6 b6 c6 d6
      u[k + 3] = _mm512_permutex2var_pd(t[k + 1], high, t[k + 3]);
    }
    for (int k = 0; k < 4; ++k) { // lanes 0-3 of u[k], then of u[k + 4]; lanes 4-7 of each
      r[k] = _mm512_mask_shuffle_f64x2(u[k], 0xFF, u[k], u[k + 4], 0x44);
      r[k + 4] = _mm512_mask_shuffle_f64x2(u[k], 0xFF, u[k], u[k + 4], 0xEE);
    }
  }
};
using Lane = Lanes<Vector, Target>;

// 8 uint32 lanes at p, from the low half of v (a masked store: the 256-bit cast warns on GCC 12 as sqrt).
void store8(std::uint32_t* p, __m512i v) {
  _mm512_mask_storeu_epi32(p, 0xFF, v);
}
// The low 8 of 16 uint32 lanes.
Target::Index low_half(__m512i v) {
  using Index16 = std::uint32_t __attribute__((vector_size(64)));
  const auto w = reinterpret_cast<Index16>(v);
  return __builtin_shufflevector(w, w, 0, 1, 2, 3, 4, 5, 6, 7);
}
std::uint32_t count(__mmask8 m) {
  return static_cast<std::uint32_t>(__builtin_popcount(m));
}

// minimum_image (box.hpp) on one axis of 8 separations: d > h: d - l; else d < -h: d + l (ordered
// comparisons, as the scalar ones: NaN is left as it is).
Vector minimum_image(Vector d, Vector h, Vector minus_h, Vector l) {
  const __mmask8 above = _mm512_cmp_pd_mask(d, h, _CMP_GT_OQ);
  const auto below = static_cast<__mmask8>(_mm512_cmp_pd_mask(d, minus_h, _CMP_LT_OQ) & ~above);
  d = _mm512_mask_sub_pd(d, above, d, l);
  return _mm512_mask_add_pd(d, below, d, l);
}

// byte w of kept_below[m]: the bits of m below bit w (an exclusive prefix count of the 8 lanes' mask).
constexpr std::array<std::uint64_t, 256> kept_below_table() {
  std::array<std::uint64_t, 256> t{};
  for (unsigned m = 0; m < 256; ++m)
    for (unsigned w = 0; w < 8; ++w)
      t[m] |= static_cast<std::uint64_t>(std::popcount(m & ((1u << w) - 1u))) << (8 * w);
  return t;
}
constexpr std::array<std::uint64_t, 256> kept_below = kept_below_table();

// Pass (1) where every pair uses one pair table entry (pair_kernels.hpp): the scalar compaction's
// arithmetic in lanes (pair_compact.cpp: the same operations in the same order, so the same bits) over the
// chunk's entries 8 at a time regardless of rows (rows hold ~3 entries: per row, most lanes would idle),
// the kept ones moved to the front of the vector by vcompress (the register form; the memory form is slow
// on some CPUs) and stored whole at the next free position. Three loops: each entry's row (one vector
// store per row of up to 8 entries), the entries, then each row's running kept count.
template <bool Ranged>
PairCompaction compact_rows(const PairCompactInput& in, std::uint32_t begin, std::uint32_t end,
                            const CompactArrays& out) {
  const Vec3* const position = in.position;
  const double* const radius = in.radius;
  const std::uint32_t* const partner = in.partner;
  const std::uint32_t* const row_start = in.row_start;
  const std::uint32_t e0 = row_start[begin], entries = row_start[end] - e0;
  std::uint32_t* const row_of = out.row_of_entry;     // [e - e0]
  std::uint32_t* const kept_before = out.kept_before; // [e - e0]: entries kept before e
  // Each entry's row: 8 lanes per row from its first entry on (the next row overwrites the lanes past it).
  for (std::uint32_t i = begin; i < end; ++i)
    for (std::uint32_t e = row_start[i]; e < row_start[i + 1]; e += 8)
      store8(row_of + (e - e0), _mm512_set1_epi32(static_cast<int>(i)));
  std::uint32_t *const first = out.first, *const second = out.second;
  std::uint32_t *const entry = out.entry, *const separated = out.separated;
  double *const dx = out.dx, *const dy = out.dy, *const dz = out.dz;
  const Vector hx = Vector{} + in.half.x, hy = Vector{} + in.half.y, hz = Vector{} + in.half.z;
  const Vector mhx = Vector{} + -in.half.x, mhy = Vector{} + -in.half.y, mhz = Vector{} + -in.half.z;
  const Vector lx = Vector{} + in.full.x, ly = Vector{} + in.full.y, lz = Vector{} + in.full.z;
  const Vector range = Vector{} + in.range;
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  std::uint32_t n = 0, apart = 0;
  std::size_t touching = 0;
  for (std::uint32_t k = 0; k < entries; k += 8) {
    const std::uint32_t e = e0 + k;
    for (std::uint32_t q = 0; q < 8; ++q) // one entry's prefetches per lane (pair_prefetch.hpp)
      pair_detail::prefetch_ahead<Target>(in, e + q);
    const std::uint32_t left = entries - k;
    const auto valid = static_cast<__mmask8>(left >= 8 ? 0xFFu : (1u << left) - 1u);
    // Lanes past the chunk: particle 0 (read, never kept).
    const __m512i i = _mm512_maskz_loadu_epi32(valid, row_of + k);
    const __m512i j = _mm512_maskz_loadu_epi32(valid, partner + e);
    const Target::Index i8 = low_half(i), j8 = low_half(j);
    const std::array<Vector, 3> xi = Target::load_records<3>(&position->x, i8 * 3u);
    const std::array<Vector, 3> xj = Target::load_records<3>(&position->x, j8 * 3u);
    const Vector ri = Target::gather(radius, i8), rj = Target::gather(radius, j8);
    const Vector ex = minimum_image(xi[0] - xj[0], hx, mhx, lx);
    const Vector ey = minimum_image(xi[1] - xj[1], hy, mhy, ly);
    const Vector ez = minimum_image(xi[2] - xj[2], hz, mhz, lz);
    const Vector sum_r = ri + rj;
    const Vector dist2 = ex * ex + ey * ey + ez * ez;
    // !(dist2 >= sum_r^2): not-greater-or-equal, true where unordered (the scalar test, NaN included)
    auto keep = static_cast<__mmask8>(_mm512_cmp_pd_mask(dist2, sum_r * sum_r, _CMP_NGE_UQ) & valid);
    if constexpr (Ranged) {
      touching += count(keep);
      const Vector reach = sum_r + range;
      keep = static_cast<__mmask8>(_mm512_cmp_pd_mask(dist2, reach * reach, _CMP_NGE_UQ) & valid);
    }
    const auto gone = static_cast<__mmask8>(valid & ~keep);
    const __m512i number = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(e)), lane);
    store8(first + n, _mm512_maskz_compress_epi32(keep, i));
    store8(second + n, _mm512_maskz_compress_epi32(keep, j));
    store8(entry + n, _mm512_maskz_compress_epi32(keep, number));
    _mm512_storeu_pd(dx + n, _mm512_maskz_compress_pd(keep, ex));
    _mm512_storeu_pd(dy + n, _mm512_maskz_compress_pd(keep, ey));
    _mm512_storeu_pd(dz + n, _mm512_maskz_compress_pd(keep, ez));
    _mm512_storeu_pd(out.ri + n, _mm512_maskz_compress_pd(keep, ri));
    _mm512_storeu_pd(out.rj + n, _mm512_maskz_compress_pd(keep, rj));
    store8(separated + apart, _mm512_maskz_compress_epi32(gone, number));
    const __m512i below =
        _mm512_maskz_cvtepu8_epi32(0xFFFF, _mm_cvtsi64_si128(static_cast<long long>(kept_below[keep])));
    store8(kept_before + k, _mm512_add_epi32(below, _mm512_set1_epi32(static_cast<int>(n))));
    n += count(keep);
    apart += count(gone);
  }
  kept_before[entries] = n;
  for (std::uint32_t r = begin; r < end; ++r)
    out.row_end[r - begin] = kept_before[row_start[r + 1] - e0];
  return {n, apart, Ranged ? touching : n};
}

PairCompaction compact_avx512(const PairCompactInput& in, std::uint32_t begin, std::uint32_t end,
                              const CompactArrays& out) {
  return in.range > 0.0 ? compact_rows<true>(in, begin, end, out) : compact_rows<false>(in, begin, end, out);
}
} // namespace

PairUnit pair_evaluators_avx512() {
  return {pair_detail::lane_evaluators<Lane>(), &compact_avx512};
}

} // namespace dosator
#endif
