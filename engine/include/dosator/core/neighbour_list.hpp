// Verlet half list built from a cell list, with per-pair contact history aligned with it.
//
// Pairs are owned by "slabs" (cell columns along x) so that the force loop can run on several threads
// without atomics and still sum every particle's forces in an order that does not depend on the thread
// count: slab s owns pairs whose particles lie in slabs s and s+1; even slabs run concurrently, then odd.
// See ARCHITECTURE.md.
#pragma once
#include "dosator/contact/kinematics.hpp"
#include "dosator/core/box.hpp"
#include "dosator/core/cell_grid.hpp"
#include "dosator/core/packed_history.hpp"
#include "dosator/core/particles.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace dosator {

struct NeighbourList {
  // CSR rows: partners of particle i are partner[row_start[i] .. row_start[i+1]).
  std::vector<std::uint32_t> row_start;
  std::vector<std::uint32_t> partner;
  std::vector<PackedHistory> history; // aligned with `partner` (core/packed_history.hpp)
  // Particles of slab s are the index range [slab_start[s], slab_start[s+1]) after sorting.
  std::vector<std::uint32_t> slab_start;
  std::vector<Vec3> position_at_build;
  double skin = 0.0;
  // Listed are the pairs within R_i + R_j + reach + skin: reach is the separation up to which a law still
  // acts (a cohesion range, law_traits.hpp interaction_range; 0 = in contact only). The skin alone decides
  // the rebuild, so every pair within R_i + R_j + reach stays listed.
  double reach = 0.0;
  long builds = 0;

  std::size_t slab_count() const { return slab_start.empty() ? 0 : slab_start.size() - 1; }
  std::size_t pair_count() const { return partner.size(); }

  // True when some particle has moved more than half the skin since the last build (or none was built).
  bool needs_rebuild(const Particles& p) const;

  // History of pair (i, j) as seen from i (spring of i relative to j); zero if the pair is not listed.
  // The pair is stored once, in the row of whichever particle owns it: found in j's row, the stored
  // spring is j's relative to i and is returned negated (the history-flip).
  ContactHistory pair_history(std::uint32_t i, std::uint32_t j) const;
};

// What a rebuild keeps between calls to carry the histories over inside the list's own history array
// (rebuild_neighbour_list): the records with a history are moved to the array's front, then each to its
// entry in the new list, so no second array of histories is held (bench/RESULTS.md, "The carry in place").
// About 18 B per particle instead of the 94 B of a copy of the carried pairs. It also keeps the spatial
// sort's arrays (4 B per cell; the order is sorted into the caller's new_to_old), so that a rebuild allocates
// nothing once the sizes have settled: arrays allocated afresh at every rebuild left glibc's heap with
// resident holes twice their size (bench/RESULTS.md, "The rebuild's scratch kept").
struct ListCarry {
  std::vector<std::uint32_t> row_start; // kept records of old row i: [row_start[i], row_start[i + 1])
  std::vector<std::uint32_t> target;    // per kept record: its old partner, then its new entry (or none)
  std::vector<std::uint32_t> new_index; // particle k of the previous order is particle new_index[k] now
  std::vector<std::uint64_t> received;  // one bit per new entry: a kept record was placed there
  // Kept records whose new entry lies before them (e.g. a particle wrapped across the periodic x ends);
  // after a rebuild, those of that rebuild.
  std::vector<std::pair<std::uint32_t, PackedHistory>> backward;
  CellBins sort; // CellGrid::bin's arrays; its order is new_to_old's storage, lent during the sort
};

// The storage a list array of n entries gets when it must grow (rebuild_neighbour_list, read_state): room to
// spare, so that later rebuilds' slightly different lengths fit where it is, and a list read from a file
// (the bed's, a checkpoint's) grows nothing at its first rebuild. A grown history array holds the old
// beside the new while the carried records are copied (bench/RESULTS.md, "A restored list's room").
inline std::size_t list_capacity(std::size_t n) {
  return n + n / 8;
}

// Default Verlet skin: a quarter of the smallest radius (0 without particles).
double default_skin(const std::vector<double>& radius);

// Sorts particles spatially (cell order, x slowest) and rebuilds `list` for the sorted order, carrying
// the history of every pair still listed over from the previous list. `new_to_old` receives the
// permutation applied to the particles (callers permute per-particle state of their own with it).
// `list`'s arrays are refilled in place, the histories carried inside `list.history` itself; `carry`
// (optional) lends the rebuild's index arrays, so that a caller that rebuilds often allocates nothing once
// the sizes have settled.
// Throws InputError if a periodic axis is shorter than 3 cutoffs (2 R_max + reach + skin).
void rebuild_neighbour_list(Particles& particles, const Box& box, double skin, NeighbourList& list,
                            std::vector<std::uint32_t>& new_to_old, double reach = 0.0,
                            ListCarry* carry = nullptr);

// Sets the history of every pair of `list` to that of the same pair in `previous` (zero if not listed
// there), oriented as in `list`. Particle k of `list` is particle previous_index[k] of `previous`.
void carry_history(const NeighbourList& previous, const std::vector<std::uint32_t>& previous_index,
                   NeighbourList& list);

// Reference O(N^2) search used by the tests: all pairs with |x_i - x_j| < R_i + R_j + skin (minimum image).
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Particles& p, const Box& box,
                                                                       double skin);

} // namespace dosator
