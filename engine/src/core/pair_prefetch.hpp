// The software prefetches of pass (1) of the pair loop (pair_kernels.hpp), shared by the compactors
// (pair_compact.cpp, pair_avx2.cpp, pair_avx512.cpp). Private to dosator_core.
//
// The hardware does not follow the list's indirection, so pass (1) asks for a partner's data some entries
// ahead: what it reads itself (position, radius, the entry's history) and what the chunk's later passes
// read or write (PairPrefetch: velocity, angular velocity and mass for the evaluation, force and torque for
// the accumulation) where the caller asks for them (PrefetchLater, pair_kernels.hpp): beyond the last-level
// cache the partners of a row's next cell column come from memory, and without these every pass waited for
// them; in cache they cost ~2 % (bench/RESULTS.md, "The partners' data for all three passes"). A prefetch is
// a hint only: no value changes, so every path keeps its bits.
#pragma once
#include "dosator/core/pair_kernels.hpp"

#include <cstdint>

namespace dosator::pair_detail {

// Entries between the entry a compactor works on and the one it prefetches for (32, 48 and 96 measured
// alike at 1e6 particles on the AVX-512 path; 16, the distance before, left the later passes' data out).
inline constexpr std::uint32_t prefetch_distance = 32;

// For a compactor at entry e: the prefetches for the entry prefetch_distance on (the list's last entry
// near its end). Templated on the calling unit's own Tag type, so that each instruction-set unit has its own
// copy: one inline function for units of different targets could be linked as another unit's instructions
// (lanes.hpp).
template <class Tag>
[[gnu::always_inline]] inline void prefetch_ahead(const PairCompactInput& in, std::uint32_t e) {
  const std::uint32_t ahead = e + prefetch_distance < in.last_entry ? e + prefetch_distance : in.last_entry;
  const std::uint32_t j = in.partner[ahead];
  __builtin_prefetch(&in.position[j]);
  __builtin_prefetch(&in.radius[j]);
  __builtin_prefetch(&in.history[ahead], 1);
  if (in.later.velocity == nullptr) return; // not asked for (prefetches_later, pair_kernels.hpp)
  __builtin_prefetch(&in.later.velocity[j]);
  __builtin_prefetch(&in.later.angular_velocity[j]);
  __builtin_prefetch(&in.later.mass[j]);
  __builtin_prefetch(&in.later.force[j], 1);
  __builtin_prefetch(&in.later.torque[j], 1);
}

} // namespace dosator::pair_detail
