// The pair loop's evaluation step for SSE2 (2 doubles per vector), compiled with this instruction set
// (engine/CMakeLists.txt) and run only where the CPU has it (pair_kernels.cpp). The lane type's tag has
// internal linkage, so everything instantiated here is private to this unit (lanes.hpp).
#ifdef DOSATOR_PAIR_SSE2
#include "pair_evaluate.hpp"

#include <emmintrin.h>

namespace dosator {
namespace {
using Vector = double __attribute__((vector_size(16)));
struct Target {
  static Vector sqrt(Vector x) { return _mm_sqrt_pd(x); }
};
using Lane = Lanes<Vector, Target>;
} // namespace

std::array<PairEvaluator, ContactLaws::size> pair_evaluators_sse2() {
  return pair_detail::lane_evaluators<Lane>();
}

} // namespace dosator
#endif
