#include "dosator/core/slot_histories.hpp"

#include <bit>
#include <stdexcept>
#include <string>

namespace dosator {

namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Member by member (the struct's padding is not part of the value).
bool same_history_bits(const ContactHistory& a, const ContactHistory& b) {
  return same_bits(a.spring.x, b.spring.x) && same_bits(a.spring.y, b.spring.y) &&
         same_bits(a.spring.z, b.spring.z) && same_bits(a.delta_max, b.delta_max) && a.sliding == b.sliding;
}

} // namespace

bool zero_bits(const ContactHistory& h) {
  return same_history_bits(h, ContactHistory{});
}

SlotHistories SlotHistories::from_dense(const std::vector<ContactHistory>& dense) {
  SlotHistories s(dense.size());
  for (std::size_t i = 0; i < dense.size(); ++i)
    s.push_back(i, dense[i]);
  return s;
}

std::vector<ContactHistory> SlotHistories::dense() const {
  std::vector<ContactHistory> h(size_);
  for (std::size_t k = 0; k < particle_.size(); ++k)
    h[particle_[k]] = history_[k];
  return h;
}

void SlotHistories::resize(std::size_t particles) {
  const auto kept = static_cast<std::size_t>(std::lower_bound(particle_.begin(), particle_.end(), particles) -
                                             particle_.begin());
  particle_.resize(kept);
  history_.resize(kept);
  size_ = particles;
}

void SlotHistories::push_back(std::size_t i, const ContactHistory& h) {
  if (i >= size_ || (!particle_.empty() && i <= particle_.back()))
    throw std::logic_error("SlotHistories::push_back: particle " + std::to_string(i) +
                           " is not above the last one set and below " + std::to_string(size_));
  if (zero_bits(h)) return;
  particle_.push_back(static_cast<std::uint32_t>(i));
  history_.push_back(h);
}

ContactHistory SlotHistories::operator[](std::size_t i) const {
  const auto it = std::lower_bound(particle_.begin(), particle_.end(), i);
  if (it == particle_.end() || *it != i) return ContactHistory{};
  return history_[static_cast<std::size_t>(it - particle_.begin())];
}

std::size_t SlotHistories::bytes() const {
  return particle_.capacity() * sizeof(std::uint32_t) + history_.capacity() * sizeof(ContactHistory);
}

bool operator==(const SlotHistories& a, const SlotHistories& b) {
  if (a.size_ != b.size_ || a.particle_ != b.particle_) return false;
  for (std::size_t k = 0; k < a.history_.size(); ++k)
    if (!same_history_bits(a.history_[k], b.history_[k])) return false;
  return true;
}

} // namespace dosator
