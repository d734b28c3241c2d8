// The slab loop of the pair forces without a barrier between its two phases (issue 15: 2 threads >= 1.85x).
//
// The pair rows are grouped in x-slabs (neighbour_list.cpp): a slab's rows write only its own and the next
// slab's particles, so the even slabs are independent of each other, then the odd ones. Each particle's sums
// run in a fixed order: the rows of the previous slab (odd slab s: even slab s-1 first; even slab s: its own
// rows first, then odd slab s-1), which is what makes the results bitwise the same for any thread count.
//
// The two-phase loop (an `omp for` per phase, a barrier between) splits 2k+1 slabs of a phase k+1 / k between
// two threads: with 17 slabs per phase the pair loop is bounded at 17/9 = 1.89x of one thread, the speed-up
// measured on the settled 75k bed (bench/RESULTS.md). Here a thread owns one contiguous range of slabs of
// both parities (cut at equal list entries: the pair work), runs its even slabs, then its odd ones; an odd
// slab waits only for its two even neighbours (a flag per slab), not for every thread. Each thread's share is
// then about half the work, whatever the parity of the count. The order of the sums per particle is the
// two-phase loop's: an odd slab starts after both even slabs it shares particles with have finished, and
// an even slab never runs beside an odd neighbour (odd slabs run only after their even neighbours). Same
// bits.
#pragma once

#include "dosator/core/neighbour_list.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <omp.h>
#include <thread>
#include <utility>
#include <vector>

namespace dosator {

class SlabPipeline {
public:
  SlabPipeline() = default;
  // Scratch only: a copy (of a Simulation, say) starts with flags of its own.
  SlabPipeline(const SlabPipeline&) {}
  SlabPipeline& operator=(const SlabPipeline&) { // a fresh pipeline, like a copy
    flags_.reset();
    flag_count_ = 0;
    epoch_ = 0;
    return *this;
  }
  ~SlabPipeline() = default;

  // Calls visit(s, thread) once for every slab s of `list` on the threads of a new OpenMP team and returns
  // the sum of what the calls return (the touching contacts).
  template <class Visit>
  std::size_t run(const NeighbourList& list, Visit&& visit) {
    const std::size_t slabs = list.slab_count();
    if (slabs == 0) return 0; // no list yet: nothing to visit
    if (slabs > flag_count_) {
      flags_ = std::make_unique<std::atomic<std::uint64_t>[]>(slabs);
      for (std::size_t s = 0; s < slabs; ++s)
        flags_[s].store(0, std::memory_order_relaxed);
      flag_count_ = slabs;
    }
    const std::uint64_t epoch = ++epoch_;
    std::size_t total = 0;
#pragma omp parallel reduction(+ : total)
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto threads = static_cast<std::size_t>(omp_get_num_threads());
      const auto [lo, hi] = range(list, t, threads);
      for (std::size_t s = lo + (lo % 2); s < hi; s += 2) // even slabs: no dependence
        total += finish(s, epoch, visit(s, t));
      for (int pass = 0; pass < 2; ++pass) // odd slabs: those inside the range first
        for (std::size_t s = lo + 1 - (lo % 2); s < hi; s += 2) {
          const std::size_t prev = s - 1, next = (s + 1) % slabs;
          const bool inside = prev >= lo && (next >= lo && next < hi);
          if (inside != (pass == 0)) continue;
          wait(prev, epoch);
          if (next != s) wait(next, epoch);
          total += finish(s, epoch, visit(s, t));
        }
    }
    return total;
  }

private:
  std::unique_ptr<std::atomic<std::uint64_t>[]> flags_; // flags_[s] == epoch: slab s is done in this run
  std::size_t flag_count_ = 0;
  std::uint64_t epoch_ = 0;

  std::size_t finish(std::size_t s, std::uint64_t epoch, std::size_t result) {
    flags_[s].store(epoch, std::memory_order_release); // publishes the slab's force writes
    return result;
  }

  void wait(std::size_t s, std::uint64_t epoch) const {
    // Spins briefly, then yields: a thread may share its core (more threads than cores, or a busy machine).
    for (unsigned spins = 0; flags_[s].load(std::memory_order_acquire) != epoch; ++spins)
      if (spins > 64) std::this_thread::yield();
  }

  // Thread t's slabs [lo, hi): contiguous, cut at the slab boundary nearest to t / threads of all list
  // entries (every thread computes the same cuts from the list alone).
  static std::pair<std::size_t, std::size_t> range(const NeighbourList& list, std::size_t t,
                                                   std::size_t threads) {
    const std::size_t slabs = list.slab_count();
    auto entries_before = [&](std::size_t s) -> std::size_t { return list.row_start[list.slab_start[s]]; };
    const std::size_t all = entries_before(slabs);
    auto cut = [&](std::size_t k) {
      if (k == 0) return std::size_t{0};
      if (k >= threads) return slabs;
      const std::size_t target = (all * k + threads / 2) / threads;
      std::size_t s = 0;
      while (s < slabs && entries_before(s + 1) <= target)
        ++s; // entries_before(s) <= target < entries_before(s + 1), or s = slabs
      if (s < slabs && entries_before(s + 1) - target < target - entries_before(s)) ++s;
      return s;
    };
    return {cut(t), cut(t + 1)};
  }
};

} // namespace dosator
