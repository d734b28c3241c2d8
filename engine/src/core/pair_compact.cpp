// Pass (1) of the SIMD pair loop one entry at a time (pair_kernels.hpp): the reference the AVX-512
// compactor (pair_avx512.cpp) gives the bits of, and the compaction of every other path.
#include "dosator/core/box.hpp"
#include "dosator/core/pair_kernels.hpp"
#include "pair_prefetch.hpp"

namespace dosator {
namespace {

struct Scalar {}; // this unit's tag for pair_prefetch.hpp

// Branch-free: every entry is written at the next position and kept by advancing the count, and its
// number written at the next separated position, kept there by advancing the other count. Ranged: the
// entries within in.range of touching are kept too, and `touching` counts the touching ones alone.
template <bool Ranged>
PairCompaction compact_rows(const PairCompactInput& in, std::uint32_t begin, std::uint32_t end,
                            const CompactArrays& out) {
  const std::size_t m = in.materials;
  std::uint32_t n = 0;
  const std::uint32_t first_entry = in.row_start[begin];
  const double range = in.range;
  std::size_t touching = 0;
  // The arrays as local pointers: fewer values for the loop to keep (it spilled its base pointers).
  const Vec3* const position = in.position;
  const double* const radius = in.radius;
  const std::uint32_t* const partner = in.partner;
  const std::uint32_t* const row_start = in.row_start;
  std::uint32_t *const first = out.first, *const second = out.second;
  std::uint32_t *const entry = out.entry, *const pair = out.pair, *const separated = out.separated;
  double *const dx = out.dx, *const dy = out.dy, *const dz = out.dz;
  double *const radius_i = out.ri, *const radius_j = out.rj;
  for (std::uint32_t i = begin; i < end; ++i) {
    const Vec3 xi = position[i];
    const double ri = radius[i];
    const auto row_material = static_cast<std::uint32_t>(m > 1 ? in.material[i] * m : 0);
    for (std::uint32_t e = row_start[i]; e < row_start[i + 1]; ++e) {
      const std::uint32_t j = partner[e];
      pair_detail::prefetch_ahead<Scalar>(in, e); // pair_prefetch.hpp
      const Vec3 d = minimum_image(xi - position[j], in.half, in.full);
      const double rj = radius[j];
      const double sum_r = ri + rj;
      const double dist2 = dot(d, d);
      bool touches = !(dist2 >= sum_r * sum_r); // the fused loop's test, NaN included
      if constexpr (Ranged) {
        touching += static_cast<std::size_t>(touches);
        const double reach = sum_r + range;
        touches = !(dist2 >= reach * reach);
      }
      first[n] = i;
      second[n] = j;
      entry[n] = e;
      if (m > 1) pair[n] = row_material + in.material[j];
      dx[n] = d.x;
      dy[n] = d.y;
      dz[n] = d.z;
      radius_i[n] = ri;
      radius_j[n] = rj;
      separated[e - first_entry - n] = e; // entries so far minus those kept
      n += static_cast<std::uint32_t>(touches);
    }
    out.row_end[i - begin] = n;
  }
  const std::uint32_t apart = row_start[end] - first_entry - n;
  return {n, apart, Ranged ? touching : n};
}

} // namespace

PairCompaction compact_rows_scalar(const PairCompactInput& in, std::uint32_t begin, std::uint32_t end,
                                   const CompactArrays& out) {
  return in.range > 0.0 ? compact_rows<true>(in, begin, end, out) : compact_rows<false>(in, begin, end, out);
}

} // namespace dosator
