// Contact history of the particles with one wall, held only by the particles that touch it: a particle in
// contact with any of the wall's slots has one entry (the histories of all the wall's slots side by side),
// every other particle has none (its histories are zero). A dosing run's tube has six slots, but only the
// particles near the tube touch it; a dense [slot][particle] array would hold 6 x 40 B for every particle.
//
// Entries live in pools per block of `block` particles, the blocks of Simulation's wall loop: one thread
// owns a block, so the parallel loop adds and frees entries without locks. The values are exactly those of
// the dense form (an absent entry reads as zero), so the results do not depend on the storage.
#pragma once
#include "dosator/contact/kinematics.hpp"
#include "dosator/core/slot_histories.hpp"

#include <cstdint>
#include <vector>

namespace dosator {

class WallHistories {
public:
  static constexpr std::size_t block = 1024; // particles per pool

  // `slots` histories per entry, `particles` particles, no entries (the storage kept where it suffices).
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
  // The same, gathered into `spare`'s storage (refilled in place), which then holds this one's previous
  // storage: a caller that gathers at every rebuild keeps one spare and allocates nothing once the sizes
  // have settled (bench/RESULTS.md, "The rebuild's scratch kept"). The same entries and pools as gather().
  void gather(const std::vector<std::uint32_t>& order, WallHistories& spare);
  // From a state's slots, after reset(): slots[s] = slot s of every particle for s < slots(), each of
  // size() particles or empty (zero for every particle); entries for the particles with a non-zero history
  // only, added by ascending particle (the pools as the wall loop would lay them out).
  void assign(const SlotHistories* slots);
  SlotHistories slot(std::size_t s) const; // slot s of every particle
  std::size_t bytes() const;               // capacities

private:
  static constexpr std::uint32_t none = UINT32_MAX;
  struct Pool {
    std::vector<ContactHistory> histories; // entries of slots_ histories each
    std::vector<std::uint32_t> free;       // offsets of freed entries, reused first
  };
  std::size_t slots_ = 0;
  std::vector<std::uint32_t> entry_; // [particle] offset in its block's pool, or none
  std::vector<Pool> pools_;          // [block]
};

// True when h holds anything (a zero history is the same as none).
inline bool holds_history(const ContactHistory& h) {
  return h.delta_max != 0.0 || h.sliding != 0 || !(h.spring == Vec3{});
}

} // namespace dosator
