// A pair's contact history as the neighbour list stores it: four doubles (32 B) instead of the five of
// ContactHistory (40 B, the last holding a one-byte flag and padding). The `sliding` flag is the sign bit
// of delta_max, which is free: delta_max is never negative (Luding, luding.hpp: the largest overlap so far,
// max(delta_max, delta) from 0 over overlaps delta > 0, or the cohesive root, > 0; Hertz leaves it 0).
// pack and unpack are therefore exact: unpack(pack(h)) is h bit for bit, and the kernels see the same
// values as with the five-double record. Why: the list holds one history per entry (3.3 per particle) and a
// rebuild carries one per touching pair (2.2 per particle), so 8 B less each is ~44 B per particle at the
// memory peak (bench/RESULTS.md, "32-byte histories"), and a 32-byte record never straddles a cache line.
// Walls keep ContactHistory (their histories are sparse: core/wall_history.hpp).
#pragma once
#include "dosator/contact/kinematics.hpp"

#include <cmath>

namespace dosator {

struct PackedHistory {
  Vec3 spring;                    // ContactHistory::spring
  double delta_max_sliding = 0.0; // |.| = ContactHistory::delta_max, sign bit = ContactHistory::sliding
};
static_assert(sizeof(PackedHistory) == 4 * sizeof(double));

inline PackedHistory pack(const ContactHistory& h) {
  return {h.spring, std::copysign(h.delta_max, h.sliding != 0 ? -1.0 : 1.0)};
}

inline ContactHistory unpack(const PackedHistory& p) {
  ContactHistory h;
  h.spring = p.spring;
  h.delta_max = std::fabs(p.delta_max_sliding);
  h.sliding = std::signbit(p.delta_max_sliding) ? 1 : 0;
  return h;
}

// True when p holds anything (as holds_history(unpack(p)); a zero history is the same as none).
inline bool holds_history(const PackedHistory& p) {
  return p.delta_max_sliding != 0.0 || std::signbit(p.delta_max_sliding) || !(p.spring == Vec3{});
}

} // namespace dosator
