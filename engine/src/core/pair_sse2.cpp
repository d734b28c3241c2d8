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
  using Index = std::uint32_t __attribute__((vector_size(8)));
  static Vector sqrt(Vector x) { return _mm_sqrt_pd(x); }
  // SSE2 has no gathers: two loads.
  static Vector gather(const double* base, Index i) { return Vector{base[i[0]], base[i[1]]}; }
  static void scatter(double* base, Index i, Vector v) {
    base[i[0]] = v[0];
    base[i[1]] = v[1];
  }
};
using Lane = Lanes<Vector, Target>;
} // namespace

PairUnit pair_evaluators_sse2() {
  return {pair_detail::lane_evaluators<Lane>(), nullptr};
}

} // namespace dosator
#endif
