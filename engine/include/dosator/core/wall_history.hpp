// Contact history of the particles with one wall, held only by the particles that touch it: a particle in
// contact with any of the wall's slots has one entry (the histories of all the wall's slots side by side),
// every other particle has none (its histories are zero). A dosing run's tube has six slots, but only the
// particles near the tube touch it; a dense [slot][particle] array would hold 6 x 40 B for every particle.
//
// Entries live in pools per block of `block` particles, the blocks of Simulation's wall loop: one thread
// owns a block, so the parallel loop adds and frees entries without locks. The values are exactly those of
// the dense form (an absent entry reads as zero), so the results do not depend on the storage.
// An entry's offset in its pool is held in 16 bits (2 B per particle and wall instead of 4): a pool holds at
// most one entry of at most max_slots histories for each of its block's particles.
#pragma once
#include "dosator/contact/kinematics.hpp"
#include "dosator/core/slot_histories.hpp"

#include <cstdint>
#include <vector>

namespace dosator {

class WallHistories {
public:
  static constexpr std::size_t block = 1024; // particles per pool
  static constexpr std::size_t max_slots = 63; // block * max_slots offsets fit below `none` (16 bits)

  // `slots` histories per entry (1 to max_slots, else std::invalid_argument), `particles` particles, no
  // entries (the storage kept where it suffices).
  void reset(std::size_t slots, std::size_t particles);
  // To `particles` particles, keeping the entries of the first ones (new particles hold none).
  void resize(std::size_t particles);
  std::size_t slots() const { return slots_; }
  std::size_t size() const { return entry_.size(); }
  std::size_t entries() const; // particles holding an entry

  // The slots() histories of particle i; nullptr when it holds none (all zero). Valid until the next add().
  ContactHistory* find(std::size_t i) {
    return entry_[i] == none ? nullptr : &pools_[i / block].histories[entry_[i]];
  }
  const ContactHistory* find(std::size_t i) const {
    return entry_[i] == none ? nullptr : &pools_[i / block].histories[entry_[i]];
  }
  // Particle i's histories, an entry of zero histories added when it holds none. Only the thread that
  // works on i's block may call it (or remove) while others work on other blocks.
  ContactHistory* find_or_add(std::size_t i);
  // Frees particle i's entry; its histories must be zero (separated slots are reset by the wall loop).
  void remove(std::size_t i);

  // Particle k afterwards is particle order[k] before (a permutation, or a compaction with fewer).
  void gather(const std::vector<std::uint32_t>& order);
  // The same, the index gathered into `spare`'s (refilled in place), which then holds this one's previous
  // index and no pools: a caller that gathers at every rebuild keeps one spare, so the 2 B per particle
  // index is not allocated anew each time (bench/RESULTS.md, "The rebuild's scratch kept"). The gathered
  // pools are allocated for the entries they receive, with room (pool_room), and the previous ones freed:
  // kept, two sets of pools would each keep the most the tube ever touched (bench/RESULTS.md, "Wall
  // histories in 16 bits"). The same entries and pools as gather().
  void gather(const std::vector<std::uint32_t>& order, WallHistories& spare);
  // From a state's slots, after reset(): slots[s] = slot s of every particle for s < slots(), each of
  // size() particles or empty (zero for every particle); entries for the particles with a non-zero history
  // only, added by ascending particle (the pools as the wall loop would lay them out).
  void assign(const SlotHistories* slots);
  SlotHistories slot(std::size_t s) const; // slot s of every particle
  std::size_t bytes() const;               // capacities
  std::size_t pool_bytes() const;          // the pools' capacities (histories and free lists)

private:
  using Offset = std::uint16_t;
  static constexpr Offset none = UINT16_MAX;
  static_assert(block * max_slots < none, "a pool's offsets must fit below none");
  struct Pool {
    std::vector<ContactHistory> histories; // entries of slots_ histories each
    std::vector<Offset> free;              // offsets of freed entries, reused first
  };
  // Entries a gathered pool has room for beyond those it receives: the wall loop adds a few per step as
  // particles reach the wall, and a rebuild every ~100 steps sizes the pools again.
  static std::size_t pool_room(std::size_t entries) { return entries / 8 + 4; }
  std::size_t slots_ = 0;
  std::vector<Offset> entry_;        // [particle] offset in its block's pool, or none
  std::vector<Pool> pools_;          // [block]
};

// True when h holds anything (a zero history is the same as none).
inline bool holds_history(const ContactHistory& h) {
  return h.delta_max != 0.0 || h.sliding != 0 || !(h.spring == Vec3{});
}

} // namespace dosator
