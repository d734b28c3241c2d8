// The pair loop's evaluation step for AVX-512 (8 doubles per vector), compiled with this instruction set
// (engine/CMakeLists.txt) and run only where the CPU has it (pair_kernels.cpp). The lane type's tag has
// internal linkage, so everything instantiated here is private to this unit (lanes.hpp).
#ifdef DOSATOR_PAIR_AVX512
#include "pair_evaluate.hpp"

#include <immintrin.h>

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
};
using Lane = Lanes<Vector, Target>;
} // namespace

std::array<PairEvaluator, ContactLaws::size> pair_evaluators_avx512() {
  return pair_detail::lane_evaluators<Lane>();
}

} // namespace dosator
#endif
