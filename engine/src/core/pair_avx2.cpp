// The pair loop's evaluation step for AVX2 (4 doubles per vector), compiled with this instruction set
// (engine/CMakeLists.txt) and run only where the CPU has it (pair_kernels.cpp). The lane type's tag has
// internal linkage, so everything instantiated here is private to this unit (lanes.hpp).
#ifdef DOSATOR_PAIR_AVX2
#include "pair_evaluate.hpp"

#include <immintrin.h>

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
};
using Lane = Lanes<Vector, Target>;
} // namespace

std::array<PairEvaluator, ContactLaws::size> pair_evaluators_avx2() {
  return pair_detail::lane_evaluators<Lane>();
}

} // namespace dosator
#endif
