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
  // Not _mm512_sqrt_pd: GCC 12 warns that its undefined pass-through source is used uninitialised.
  static Vector sqrt(Vector x) { return _mm512_mask_sqrt_pd(x, 0xFF, x); }
};
using Lane = Lanes<Vector, Target>;
} // namespace

std::array<PairEvaluator, ContactLaws::size> pair_evaluators_avx512() {
  return pair_detail::lane_evaluators<Lane>();
}

} // namespace dosator
#endif
