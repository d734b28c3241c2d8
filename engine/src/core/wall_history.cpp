#include "dosator/core/wall_history.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace dosator {

void WallHistories::reset(std::size_t slots, std::size_t particles) {
  if (slots < 1 || slots > max_slots)
    throw std::invalid_argument("WallHistories: " + std::to_string(slots) + " slots per entry (1 to " +
                                std::to_string(max_slots) + ")");
  slots_ = slots;
  entry_.assign(particles, none);
  pools_.resize((particles + block - 1) / block);
  for (Pool& pool : pools_) { // emptied, their storage kept: the offsets come out as in fresh pools
    pool.histories.clear();
    pool.free.clear();
  }
}

std::size_t WallHistories::entries() const {
  return static_cast<std::size_t>(
      std::count_if(entry_.begin(), entry_.end(), [](Offset e) { return e != none; }));
}

ContactHistory* WallHistories::find_or_add(std::size_t i) {
  if (entry_[i] != none) return find(i);
  Pool& pool = pools_[i / block];
  if (!pool.free.empty()) {
    entry_[i] = pool.free.back();
    pool.free.pop_back();
  } else {
    entry_[i] = static_cast<Offset>(pool.histories.size()); // < block * slots_ < none
    pool.histories.resize(pool.histories.size() + slots_);
  }
  return find(i);
}

void WallHistories::remove(std::size_t i) {
  if (entry_[i] == none) return;
  Pool& pool = pools_[i / block];
  std::fill_n(pool.histories.begin() + entry_[i], slots_, ContactHistory{}); // a reused entry starts at zero
  pool.free.push_back(entry_[i]);
  entry_[i] = none;
}

void WallHistories::gather(const std::vector<std::uint32_t>& order) {
  WallHistories spare;
  gather(order, spare);
}

void WallHistories::gather(const std::vector<std::uint32_t>& order, WallHistories& out) {
  const std::size_t n = order.size();
  out.slots_ = slots_;
  out.entry_.assign(n, none);
  out.pools_.resize((n + block - 1) / block);
  const std::size_t blocks = out.pools_.size();
  // Each output block's entries counted (in parallel), its pool allocated for them on this thread (as the
  // pools freed below were), then filled: one output block per iteration, its entries in the serial order,
  // so the pools come out the same for any thread count.
  std::vector<std::size_t> received(blocks, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::size_t k = b * block; k < std::min(n, (b + 1) * block); ++k)
      received[b] += entry_[order[k]] != none ? 1 : 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    Pool fresh;
    fresh.histories.reserve((received[b] + pool_room(received[b])) * slots_);
    std::swap(out.pools_[b], fresh);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::size_t k = b * block; k < std::min(n, (b + 1) * block); ++k) {
      const ContactHistory* h = find(order[k]);
      if (h != nullptr) std::copy_n(h, slots_, out.find_or_add(k));
    }
  std::swap(*this, out);
  std::vector<Pool>().swap(out.pools_); // the previous pools: the spare keeps the index only
}

void WallHistories::resize(std::size_t particles) {
  if (particles < size()) {
    std::vector<std::uint32_t> first(particles);
    for (std::size_t k = 0; k < particles; ++k)
      first[k] = static_cast<std::uint32_t>(k);
    gather(first);
    return;
  }
  entry_.resize(particles, none);
  pools_.resize((particles + block - 1) / block);
}

void WallHistories::assign(const SlotHistories* slots) {
  // A merge of the slots' entries by particle (at most 8 slots: Simulation::prepare), so that each
  // particle's entry is added in ascending order whichever of its slots holds something.
  std::vector<std::size_t> next(slots_, 0);
  for (;;) {
    std::size_t i = SIZE_MAX;
    for (std::size_t s = 0; s < slots_; ++s)
      if (next[s] < slots[s].particles().size()) i = std::min<std::size_t>(i, slots[s].particles()[next[s]]);
    if (i == SIZE_MAX) return;
    for (std::size_t s = 0; s < slots_; ++s) {
      if (next[s] >= slots[s].particles().size() || slots[s].particles()[next[s]] != i) continue;
      const ContactHistory& h = slots[s].histories()[next[s]++];
      if (holds_history(h)) find_or_add(i)[s] = h; // a -0.0 alone is zero (as the dense form read it)
    }
  }
}

SlotHistories WallHistories::slot(std::size_t s) const {
  SlotHistories h(size());
  for (std::size_t i = 0; i < size(); ++i)
    if (const ContactHistory* e = find(i)) h.push_back(i, e[s]);
  return h;
}

std::size_t WallHistories::bytes() const {
  return entry_.capacity() * sizeof(Offset) + pools_.capacity() * sizeof(Pool) + pool_bytes();
}

std::size_t WallHistories::pool_bytes() const {
  std::size_t b = 0;
  for (const Pool& p : pools_)
    b += p.histories.capacity() * sizeof(ContactHistory) + p.free.capacity() * sizeof(Offset);
  return b;
}

} // namespace dosator
