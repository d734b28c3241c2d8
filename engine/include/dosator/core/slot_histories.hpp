// One wall contact slot's histories of every particle of a state (Simulation::State::wall_history[slot]),
// held only for the particles whose history is not zero bit for bit. A bed's floor touches ~2 % of its
// particles and a checkpoint's tube slots fewer: a state read from a file (or taken from a simulation) then
// holds 44 B per touching particle instead of 40 B per particle per slot (the dense [slot][particle] form
// this replaces; bench/RESULTS.md "Memory at peak"). Bit for bit (a -0.0 is held, not dropped), so a state
// read and written again is the same file.
#pragma once
#include "dosator/contact/kinematics.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace dosator {

// True when every bit of h's members is zero (as ContactHistory{}); padding is not looked at.
bool zero_bits(const ContactHistory& h);

class SlotHistories {
public:
  // No particles: Simulation::restore reads an empty slot as zero for every particle.
  SlotHistories() = default;
  // `particles` particles, all zero.
  explicit SlotHistories(std::size_t particles) : size_(particles) {}
  static SlotHistories from_dense(const std::vector<ContactHistory>& dense); // [particle]
  std::vector<ContactHistory> dense() const;                                 // [particle]

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // To `particles` particles: the entries of those beyond are dropped, new particles are zero.
  void resize(std::size_t particles);
  // Particle i's history, for i above every particle set so far (ascending) and below size(); nothing is
  // held when its bits are zero. Throws std::logic_error otherwise (a caller's bug, not bad input).
  void push_back(std::size_t i, const ContactHistory& h);
  // Particle i's history (zero when none is held): a binary search.
  ContactHistory operator[](std::size_t i) const;

  // The held entries, by ascending particle: their particles and histories (every other one is zero).
  const std::vector<std::uint32_t>& particles() const { return particle_; }
  const std::vector<ContactHistory>& histories() const { return history_; }
  std::vector<ContactHistory>::const_iterator begin() const { return history_.begin(); }
  std::vector<ContactHistory>::const_iterator end() const { return history_.end(); }
  // f(i, h) for each held entry with first <= i < first + count, by ascending i.
  template <class F>
  void for_each_in(std::size_t first, std::size_t count, F&& f) const {
    auto k = static_cast<std::size_t>(std::lower_bound(particle_.begin(), particle_.end(), first) -
                                      particle_.begin());
    for (; k < particle_.size() && particle_[k] < first + count; ++k)
      f(static_cast<std::size_t>(particle_[k]), history_[k]);
  }
  std::size_t bytes() const; // capacities

  // Bit for bit: the same particles, the same entries, the same bits of every member.
  friend bool operator==(const SlotHistories& a, const SlotHistories& b);

private:
  std::size_t size_ = 0;
  std::vector<std::uint32_t> particle_; // ascending
  std::vector<ContactHistory> history_; // [entry]: particle_[entry]'s history, never zero_bits
};

} // namespace dosator
