// The pair loop's evaluation step for AVX2 (4 doubles per vector), compiled with this instruction set
// (engine/CMakeLists.txt) and run only where the CPU has it (pair_kernels.cpp). The lane type's tag has
// internal linkage, so everything instantiated here is private to this unit (lanes.hpp).
#ifdef DOSATOR_PAIR_AVX2
#include "pair_evaluate.hpp"
#include "pair_prefetch.hpp"

#include <immintrin.h>

#include <array>

namespace dosator {
namespace {
using Vector = double __attribute__((vector_size(32)));
struct Target {
  using Index = std::uint32_t __attribute__((vector_size(16)));
  static Vector sqrt(Vector x) { return _mm256_sqrt_pd(x); }
  // Not _mm256_i32gather_pd: GCC 12 warns that its undefined pass-through source is used uninitialised.
  static Vector gather(const double* base, Index i) {
    const Vector all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    return _mm256_mask_i32gather_pd(Vector{}, base, reinterpret_cast<__m128i>(i), all, 8);
  }
  // AVX2 has no scatter: four stores, in lane order.
  static void scatter(double* base, Index i, Vector v) {
    for (int w = 0; w < 4; ++w)
      base[i[w]] = v[w];
  }
  // Records of Fields consecutive doubles at base + i[w]: out[f] lane w = base[i[w] + f]. Per four fields,
  // four masked loads (the fields past Fields are neither read nor able to fault) and a 4 x 4 transpose
  // (bench/RESULTS.md, "Records loaded whole").
  template <int Fields>
  static std::array<Vector, Fields> load_records(const double* base, Index i) {
    static_assert(Fields >= 1 && Fields <= 8);
    std::array<Vector, Fields> out;
    for (int h = 0; h < Fields; h += 4) {
      const __m256i mask = field_mask(Fields - h);
      std::array<Vector, 4> r;
      for (int w = 0; w < 4; ++w)
        r[w] = _mm256_maskload_pd(base + i[w] + h, mask);
      transpose(r);
      for (int f = h; f < Fields && f < h + 4; ++f)
        out[f] = r[f - h];
    }
    return out;
  }
  // The inverse: base[i[w] + f] = v[f] lane w, record by record in lane order (lanes that repeat an index
  // write equal values).
  template <int Fields>
  static void store_records(double* base, Index i, const std::array<Vector, Fields>& v) {
    for (int h = 0; h < Fields; h += 4) {
      const __m256i mask = field_mask(Fields - h);
      std::array<Vector, 4> r{};
      for (int f = h; f < Fields && f < h + 4; ++f)
        r[f - h] = v[f];
      transpose(r);
      for (int w = 0; w < 4; ++w)
        _mm256_maskstore_pd(base + i[w] + h, mask, r[w]);
    }
  }
  static __m256i field_mask(int fields) { // the first min(fields, 4) lanes
    return _mm256_setr_epi64x(fields > 0 ? -1 : 0, fields > 1 ? -1 : 0, fields > 2 ? -1 : 0,
                              fields > 3 ? -1 : 0);
  }
  // r[a] lane b <-> r[b] lane a: pairs, then halves.
  static void transpose(std::array<Vector, 4>& r) {
    const Vector t0 = _mm256_unpacklo_pd(r[0], r[1]); // a0 b0 a2 b2
    const Vector t1 = _mm256_unpackhi_pd(r[0], r[1]); // a1 b1 a3 b3
    const Vector t2 = _mm256_unpacklo_pd(r[2], r[3]); // c0 d0 c2 d2
    const Vector t3 = _mm256_unpackhi_pd(r[2], r[3]); // c1 d1 c3 d3
    r[0] = _mm256_permute2f128_pd(t0, t2, 0x20);      // a0 b0 c0 d0
    r[1] = _mm256_permute2f128_pd(t1, t3, 0x20);      // a1 b1 c1 d1
    r[2] = _mm256_permute2f128_pd(t0, t2, 0x31);      // a2 b2 c2 d2
    r[3] = _mm256_permute2f128_pd(t1, t3, 0x31);      // a3 b3 c3 d3
  }
};
using Lane = Lanes<Vector, Target>;

// The lane moves of the 4-lane compaction, for each mask m of kept lanes (bit w = lane w). AVX2 has no
// compress instruction: a permutation from a table does its work.
struct CompactTables {
  std::int32_t keep_doubles[16][8];  // vpermd indices: the kept doubles (two 32-bit halves each) in front
  std::uint8_t keep_indices[16][16]; // pshufb bytes: the kept uint32 lanes in front
  std::uint32_t kept_below[16];      // byte w: the bits of m below bit w
};
constexpr CompactTables compact_tables() {
  CompactTables t{};
  for (std::size_t m = 0; m < 16; ++m) {
    std::size_t n = 0;
    for (unsigned w = 0; w < 4; ++w) {
      t.kept_below[m] |= static_cast<std::uint32_t>(n << (8 * w));
      if ((m & (1u << w)) == 0) continue;
      t.keep_doubles[m][2 * n] = static_cast<std::int32_t>(2 * w);
      t.keep_doubles[m][2 * n + 1] = static_cast<std::int32_t>(2 * w + 1);
      for (unsigned b = 0; b < 4; ++b)
        t.keep_indices[m][4 * n + b] = static_cast<std::uint8_t>(4 * w + b);
      ++n;
    }
  }
  return t;
}
constexpr CompactTables tables = compact_tables();

__m128i keep_lanes(__m128i v, unsigned m) {
  return _mm_shuffle_epi8(v, _mm_loadu_si128(reinterpret_cast<const __m128i*>(tables.keep_indices[m])));
}
Vector keep_lanes(Vector v, unsigned m) {
  const __m256i order = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(tables.keep_doubles[m]));
  return _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(v), order));
}
void store4(std::uint32_t* p, __m128i v) {
  _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v);
}
std::uint32_t count(unsigned m) {
  return static_cast<std::uint32_t>(__builtin_popcount(m));
}

// minimum_image (box.hpp) on one axis of 4 separations: d > h: d - l; else d < -h: d + l (ordered
// comparisons, as the scalar ones: NaN is left as it is).
Vector minimum_image(Vector d, Vector h, Vector minus_h, Vector l) {
  const Vector above = _mm256_cmp_pd(d, h, _CMP_GT_OQ);
  const Vector below = _mm256_andnot_pd(above, _mm256_cmp_pd(d, minus_h, _CMP_LT_OQ));
  d = _mm256_blendv_pd(d, d - l, above);
  return _mm256_blendv_pd(d, d + l, below);
}

// Pass (1) where every pair uses one pair table entry (pair_kernels.hpp): the AVX-512 compactor's scheme
// (pair_avx512.cpp) on 4 lanes, the kept lanes moved to the front by table permutations; the scalar
// compaction's arithmetic in lanes, so the same bits.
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
  // Each entry's row: 4 lanes per row from its first entry on (the next row overwrites the lanes past it).
  for (std::uint32_t i = begin; i < end; ++i)
    for (std::uint32_t e = row_start[i]; e < row_start[i + 1]; e += 4)
      store4(row_of + (e - e0), _mm_set1_epi32(static_cast<int>(i)));
  std::uint32_t *const first = out.first, *const second = out.second;
  std::uint32_t *const entry = out.entry, *const separated = out.separated;
  double *const dx = out.dx, *const dy = out.dy, *const dz = out.dz;
  const Vector hx = Vector{} + in.half.x, hy = Vector{} + in.half.y, hz = Vector{} + in.half.z;
  const Vector mhx = Vector{} + -in.half.x, mhy = Vector{} + -in.half.y, mhz = Vector{} + -in.half.z;
  const Vector lx = Vector{} + in.full.x, ly = Vector{} + in.full.y, lz = Vector{} + in.full.z;
  const Vector range = Vector{} + in.range;
  const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
  std::uint32_t n = 0, apart = 0;
  std::size_t touching = 0;
  for (std::uint32_t k = 0; k < entries; k += 4) {
    const std::uint32_t e = e0 + k;
    for (std::uint32_t q = 0; q < 4; ++q) // one entry's prefetches per lane (pair_prefetch.hpp)
      pair_detail::prefetch_ahead<Target>(in, e + q);
    const std::uint32_t left = entries - k < 4 ? entries - k : 4;
    const __m128i valid = _mm_cmpgt_epi32(_mm_set1_epi32(static_cast<int>(left)), lane);
    // Lanes past the chunk: particle 0 (read, never kept).
    const __m128i i = _mm_maskload_epi32(reinterpret_cast<const int*>(row_of + k), valid);
    const __m128i j = _mm_maskload_epi32(reinterpret_cast<const int*>(partner + e), valid);
    const auto i4 = reinterpret_cast<Target::Index>(i), j4 = reinterpret_cast<Target::Index>(j);
    const std::array<Vector, 3> xi = Target::load_records<3>(&position->x, i4 * 3u);
    const std::array<Vector, 3> xj = Target::load_records<3>(&position->x, j4 * 3u);
    const Vector ri = Target::gather(radius, i4), rj = Target::gather(radius, j4);
    const Vector ex = minimum_image(xi[0] - xj[0], hx, mhx, lx);
    const Vector ey = minimum_image(xi[1] - xj[1], hy, mhy, ly);
    const Vector ez = minimum_image(xi[2] - xj[2], hz, mhz, lz);
    const Vector sum_r = ri + rj;
    const Vector dist2 = ex * ex + ey * ey + ez * ez;
    const Vector valid_lanes = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(valid));
    // !(dist2 >= sum_r^2): not-greater-or-equal, true where unordered (the scalar test, NaN included)
    auto kept = [&](Vector limit) {
      return static_cast<unsigned>(
          _mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(dist2, limit * limit, _CMP_NGE_UQ), valid_lanes)));
    };
    unsigned keep = kept(sum_r);
    if constexpr (Ranged) {
      touching += count(keep);
      keep = kept(sum_r + range);
    }
    const unsigned gone = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(valid))) & ~keep;
    const __m128i number = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(e)), lane);
    store4(first + n, keep_lanes(i, keep));
    store4(second + n, keep_lanes(j, keep));
    store4(entry + n, keep_lanes(number, keep));
    _mm256_storeu_pd(dx + n, keep_lanes(ex, keep));
    _mm256_storeu_pd(dy + n, keep_lanes(ey, keep));
    _mm256_storeu_pd(dz + n, keep_lanes(ez, keep));
    _mm256_storeu_pd(out.ri + n, keep_lanes(ri, keep));
    _mm256_storeu_pd(out.rj + n, keep_lanes(rj, keep));
    store4(separated + apart, keep_lanes(number, gone));
    const __m128i below = _mm_cvtepu8_epi32(_mm_cvtsi32_si128(static_cast<int>(tables.kept_below[keep])));
    store4(kept_before + k, _mm_add_epi32(below, _mm_set1_epi32(static_cast<int>(n))));
    n += count(keep);
    apart += count(gone);
  }
  kept_before[entries] = n;
  for (std::uint32_t r = begin; r < end; ++r)
    out.row_end[r - begin] = kept_before[row_start[r + 1] - e0];
  return {n, apart, Ranged ? touching : n};
}

PairCompaction compact_avx2(const PairCompactInput& in, std::uint32_t begin, std::uint32_t end,
                            const CompactArrays& out) {
  return in.range > 0.0 ? compact_rows<true>(in, begin, end, out) : compact_rows<false>(in, begin, end, out);
}
} // namespace

PairUnit pair_evaluators_avx2() {
  return {pair_detail::lane_evaluators<Lane>(), &compact_avx2};
}

} // namespace dosator
#endif
