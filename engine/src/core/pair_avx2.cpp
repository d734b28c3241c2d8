// The pair loop's evaluation step for AVX2 (4 doubles per vector), compiled with this instruction set
// (engine/CMakeLists.txt) and run only where the CPU has it (pair_kernels.cpp). The lane type's tag has
// internal linkage, so everything instantiated here is private to this unit (lanes.hpp).
#ifdef DOSATOR_PAIR_AVX2
#include "pair_evaluate.hpp"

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
} // namespace

PairUnit pair_evaluators_avx2() {
  return {pair_detail::lane_evaluators<Lane>(), nullptr};
}

} // namespace dosator
#endif
