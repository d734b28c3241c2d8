#include "dosator/core/wall_history.hpp"

#include <algorithm>

namespace dosator {

void WallHistories::reset(std::size_t slots, std::size_t particles) {
  slots_ = slots;
  entry_.assign(particles, none);
  pools_.assign((particles + block - 1) / block, Pool{});
}

std::size_t WallHistories::entries() const {
  return static_cast<std::size_t>(
      std::count_if(entry_.begin(), entry_.end(), [](std::uint32_t e) { return e != none; }));
}

ContactHistory* WallHistories::find_or_add(std::size_t i) {
  if (entry_[i] != none) return find(i);
  Pool& pool = pools_[i / block];
  if (!pool.free.empty()) {
    entry_[i] = pool.free.back();
    pool.free.pop_back();
  } else {
    entry_[i] = static_cast<std::uint32_t>(pool.histories.size());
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
  WallHistories out;
  const std::size_t n = order.size();
  out.reset(slots_, n);
  // One output block per iteration: its entries go into its own pool only, in the serial order, so the
  // pools come out the same for any thread count.
  const std::size_t blocks = out.pools_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::size_t k = b * block; k < std::min(n, (b + 1) * block); ++k) {
      const ContactHistory* h = find(order[k]);
      if (h != nullptr) std::copy_n(h, slots_, out.find_or_add(k));
    }
  *this = std::move(out);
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

void WallHistories::assign_dense(const std::vector<ContactHistory>* dense) {
  const std::size_t n = size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t s = 0; s < slots_; ++s)
      if (!dense[s].empty() && holds_history(dense[s][i])) find_or_add(i)[s] = dense[s][i];
}

std::vector<ContactHistory> WallHistories::dense_slot(std::size_t s) const {
  std::vector<ContactHistory> h(size());
  for (std::size_t i = 0; i < h.size(); ++i)
    if (const ContactHistory* e = find(i)) h[i] = e[s];
  return h;
}

std::size_t WallHistories::bytes() const {
  std::size_t b = entry_.capacity() * sizeof(std::uint32_t) + pools_.capacity() * sizeof(Pool);
  for (const Pool& p : pools_)
    b += p.histories.capacity() * sizeof(ContactHistory) + p.free.capacity() * sizeof(std::uint32_t);
  return b;
}

} // namespace dosator
