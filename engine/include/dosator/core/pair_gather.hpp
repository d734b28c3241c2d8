// The many-core schedule of the pair loop, "evaluate, then gather in the canonical order" (ARCHITECTURE.md,
// "Determinism across threads").
//
// The slab schedule (neighbour_list.hpp) runs the even x-slabs in parallel, then the odd ones: at most about
// half the slab count of threads can work. The gather schedule has no such bound and gives the same bits:
// pass A evaluates every touching contact (blocks of rows in parallel; each block stores its contacts' force
// on i and torque part r_j n x F_t, and each row's own partial sums in p.force / p.torque); pass B then sums,
// per particle in parallel, exactly what the serial two-phase slab loop would have added to it, in exactly
// its order: the drag start value, the contributions of rows in phases and rows before the particle's own
// row, its own row's partial sum, the contributions after it. IEEE additions in the same order on the same
// operands give the same bits, so the slab schedule, this one and any thread count agree bitwise.
#pragma once
#include "dosator/core/neighbour_list.hpp"
#include "dosator/core/particles.hpp"
#include "dosator/core/vec3.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dosator {

// automatic: slabs when the even phase has at least 2 slabs per thread (the slab schedule then balances and
// writes each force once), gather otherwise.
enum class PairSchedule { slabs, gather, automatic };

// DOSATOR_PAIR_SCHEDULE: unset or "auto" = automatic, "slabs", "gather"; InputError naming the variable and
// its value otherwise.
PairSchedule pair_schedule_from_environment();

// The schedule a step runs and its count of independent work units (slabs of one phase, or blocks of rows).
struct ParallelSchedule {
  PairSchedule kind = PairSchedule::slabs;
  std::size_t units = 0;
  std::string description() const; // "slabs, 19 per phase" or "gather, 64 blocks"
};

// One touching contact's result as pass A stores it: the force on i, and r_j (n x F_t), subtracted from j's
// torque. (Row i's own sums need no storage: pass A writes them into p.force[i] and p.torque[i].)
struct GatherContact {
  Vec3 force;
  Vec3 partner_torque;
};

// Per block of rows: its contacts in list order (pass A's output, reused from step to step).
struct GatherBlock {
  std::vector<GatherContact> contacts;
  std::uint32_t count = 0;
  // Room for `n` contacts (grows by an eighth beyond the need, not by doubling: these count per particle).
  GatherContact* reserve(std::size_t n);
};

inline constexpr std::uint32_t separated_entry = UINT32_MAX; // incoming_contact of a pair not touching

struct PairGather {
  // Blocks of rows (particle index ranges) with about this many list entries each; fixed for a list, so the
  // index below does not depend on the thread count.
  static constexpr std::uint32_t block_entries = 2048;
  std::vector<std::uint32_t> block_start; // block b: rows [block_start[b], block_start[b+1])
  // The entries whose partner is particle q, in the slab loop's order (phase of the row's slab, row, entry),
  // are the incoming positions [incoming_start[q] .. incoming_split[q]) before q's own row and
  // [incoming_split[q] .. incoming_start[q+1]) after it; position_of_entry maps an entry to its position,
  // incoming_block holds the block of each position's row.
  std::vector<std::uint32_t> incoming_start, incoming_split, position_of_entry;
  std::vector<std::uint16_t> incoming_block;
  // Pass A's output, by incoming position (so that pass B reads it in order): the contact's index in its
  // block, or separated_entry.
  std::vector<std::uint32_t> incoming_contact;
  std::vector<GatherBlock> blocks;
  bool current = false; // indexes the simulation's list (cleared when the list changes)

  std::size_t block_count() const { return block_start.empty() ? 0 : block_start.size() - 1; }
  // The index of `list` (once per neighbour-list rebuild; in parallel over target slabs, deterministic).
  void build(const NeighbourList& list);
  // Pass B: p.force[q] = -drag m v + the contributions in the slab loop's order, p.torque[q] likewise from
  // zero; reads the row sums pass A left in p.force / p.torque.
  void sum_into(Particles& p, double drag) const;
  // Bytes held by the arrays above (capacity), for the memory report.
  std::size_t bytes() const;
};

// The block partition of a list's rows (block_start), as PairGather::build makes it.
std::vector<std::uint32_t> gather_blocks(const std::vector<std::uint32_t>& row_start);

} // namespace dosator
