// The pair loop's evaluation step for AVX-512 (8 doubles per vector), compiled with this instruction set
// (engine/CMakeLists.txt) and run only where the CPU has it (pair_kernels.cpp). The lane type's tag has
// internal linkage, so everything instantiated here is private to this unit (lanes.hpp).
#ifdef DOSATOR_PAIR_AVX512
#include "pair_evaluate.hpp"

#include <immintrin.h>

#include <array>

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
} // namespace

std::array<PairEvaluator, ContactLaws::size> pair_evaluators_avx512() {
  return pair_detail::lane_evaluators<Lane>();
}

} // namespace dosator
#endif
