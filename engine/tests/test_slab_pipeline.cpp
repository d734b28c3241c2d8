// The slab loop without a barrier between its phases (core/slab_pipeline.hpp). Two kinds of check:
// - on synthetic lists, the schedule's contract: every slab is visited exactly once per run, by one thread;
//   an odd slab only after both even slabs it shares particles with (s - 1 and s + 1, cyclically) have
//   finished; an even slab never while an odd neighbour runs; each thread's slabs are one contiguous block;
//   with 1 to 8 threads (more than this machine's cores, on purpose), slab counts 1 to 34 and skewed work;
// - on a packing, the slab schedule's forces, torques, positions and histories with 2, 3, 5 and 8 threads
//   bitwise those of 1 thread, step after step and across rebuilds, on the scalar and the widest SIMD path.
#include "dosator/core/simulation.hpp"
#include "dosator/core/slab_pipeline.hpp"
#include "dosator/process/packing.hpp"
#include "packing_fixture.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace dosator;

namespace {

struct ThreadCount {
  int saved = omp_get_max_threads();
  explicit ThreadCount(int n) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(saved); }
};

// A list of `slabs` slabs with `rows[s]` particles each and `entries` list entries per particle in slab s
// (only row_start and slab_start matter to the schedule).
NeighbourList synthetic_list(const std::vector<std::uint32_t>& rows,
                             const std::vector<std::uint32_t>& entries) {
  NeighbourList list;
  list.slab_start.push_back(0);
  list.row_start.push_back(0);
  for (std::size_t s = 0; s < rows.size(); ++s) {
    for (std::uint32_t i = 0; i < rows[s]; ++i)
      list.row_start.push_back(list.row_start.back() + entries[s]);
    list.slab_start.push_back(list.slab_start.back() + rows[s]);
  }
  return list;
}

// One run of the pipeline on `list` with `threads` threads, checking the contract of the header.
void expect_contract(SlabPipeline& pipeline, const NeighbourList& list, int threads,
                     const std::string& what) {
  const std::size_t slabs = list.slab_count();
  std::vector<std::atomic<int>> running(slabs), visits(slabs), finished(slabs);
  std::vector<int> owner(slabs, -1);
  std::atomic<int> violations{0};
  const ThreadCount count(threads);
  const std::size_t total = pipeline.run(list, [&](std::size_t s, std::size_t thread) {
    visits[s].fetch_add(1);
    owner[s] = static_cast<int>(thread);
    running[s].store(1);
    const std::size_t prev = (s + slabs - 1) % slabs, next = (s + 1) % slabs;
    if (s % 2 == 1) { // an odd slab: both even neighbours finished
      if (finished[prev].load() == 0 || finished[next].load() == 0) violations.fetch_add(1);
    } else if (slabs > 1) { // an even slab: no odd neighbour running
      if ((prev % 2 == 1 && running[prev].load() == 1) || (next % 2 == 1 && running[next].load() == 1))
        violations.fetch_add(1);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50)); // long enough for the threads to overlap
    running[s].store(0);
    finished[s].store(1);
    return std::size_t{s + 1};
  });
  EXPECT_EQ(violations.load(), 0) << what;
  EXPECT_EQ(total, slabs * (slabs + 1) / 2) << what; // the sum of what the visits returned
  for (std::size_t s = 0; s < slabs; ++s)
    EXPECT_EQ(visits[s].load(), 1) << what << ", slab " << s;
  // Each thread's slabs are contiguous: the owner never returns to an earlier thread along x.
  for (std::size_t s = 1; s < slabs; ++s)
    EXPECT_LE(owner[s - 1], owner[s]) << what << ", slab " << s;
}

} // namespace

TEST(SlabPipeline, EverySlabOnceAndOddSlabsAfterTheirEvenNeighbours) {
  SlabPipeline pipeline; // reused across runs, as in a simulation (the epochs must keep runs apart)
  for (std::size_t slabs : {1u, 2u, 3u, 4u, 5u, 7u, 16u, 17u, 34u}) {
    std::vector<std::uint32_t> rows(slabs), entries(slabs);
    for (std::size_t s = 0; s < slabs; ++s) {
      rows[s] = 10 + static_cast<std::uint32_t>((s * 7) % 5); // uneven rows
      entries[s] = s < slabs / 3 ? 1 : 4;                     // a third of the box nearly empty of pairs
    }
    const NeighbourList list = synthetic_list(rows, entries);
    for (int threads : {1, 2, 3, 5, 8})
      for (int repeat = 0; repeat < 3; ++repeat)
        expect_contract(pipeline, list, threads,
                        std::to_string(slabs) + " slabs, " + std::to_string(threads) + " threads");
  }
}

// The block cut follows the list entries, not the slab count (the cut's arithmetic worked by hand below).
TEST(SlabPipeline, BlocksAreCutAtEqualListEntries) {
  SlabPipeline pipeline;
  auto first_slab_of_thread_1 = [&](const NeighbourList& list) {
    const ThreadCount two(2);
    std::vector<int> owner(list.slab_count(), -1);
    pipeline.run(list, [&](std::size_t s, std::size_t thread) {
      owner[s] = static_cast<int>(thread);
      return std::size_t{0};
    });
    std::size_t s = 0;
    while (s < owner.size() && owner[s] == 0)
      ++s;
    return s;
  };
  // 10 slabs of 10 particles; 1 entry per particle in slabs 0-5, 9 in slabs 6-9: 420 entries, half 210.
  // The boundaries before slabs 7 and 8 hold 150 and 240 entries; 240 is nearer: thread 1 starts at slab 8
  // (a cut by slab count would start it at slab 5, with 60 of the 420 entries on thread 0).
  std::vector<std::uint32_t> rows(10, 10), entries(10, 1);
  for (std::size_t s = 6; s < 10; ++s)
    entries[s] = 9;
  EXPECT_EQ(first_slab_of_thread_1(synthetic_list(rows, entries)), 8u);
  // 17 slabs of 30 entries: half is 255, between the boundaries before slabs 8 (240) and 9 (270), equally
  // near; the lower one is taken: 8 slabs on thread 0, 9 on thread 1.
  EXPECT_EQ(first_slab_of_thread_1(
                synthetic_list(std::vector<std::uint32_t>(17, 10), std::vector<std::uint32_t>(17, 3))),
            8u);
}

namespace {

std::unique_ptr<Simulation> packed(PairPath path) {
  static Box box;
  static const Particles packing = dense_random_packing(5000, thesis_size_distribution(), 0.6, 7, box);
  SimulationSettings s;
  s.model = ContactModelKind::luding;
  s.dt = 5e-8;
  s.gravity = {0, 0, -9.81};
  s.drag_rate = 30.0;
  auto sim = std::make_unique<Simulation>(box, s, test::cohesive_materials());
  sim->set_pair_path(path);
  sim->set_pair_schedule(PairSchedule::slabs);
  test::add_moving_particles(*sim, packing);
  sim->prepare();
  return sim;
}

void expect_slabs_bitwise_on_any_thread_count(PairPath path) {
  auto reference = packed(path);
  const std::vector<int> thread_counts{2, 3, 5, 8};
  std::vector<std::unique_ptr<Simulation>> runs;
  for (std::size_t r = 0; r < thread_counts.size(); ++r)
    runs.push_back(packed(path));
  ASSERT_GE(reference->neighbour_list().slab_count(), 4u);
  const long builds0 = reference->neighbour_list().builds;
  for (int step = 1; step <= 200; ++step) {
    {
      const ThreadCount one(1);
      reference->step();
    }
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const ThreadCount threads(thread_counts[r]);
      runs[r]->step();
    }
    if (step % 20 != 0 && step != 1) continue;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const std::string what = pair_kernels(path).description() + ", slabs on " +
                               std::to_string(thread_counts[r]) + " threads, step " + std::to_string(step);
      ASSERT_EQ(test::differing_state(*reference, *runs[r]), 0u) << what;
    }
  }
  EXPECT_GE(reference->neighbour_list().builds - builds0, 2); // across rebuilds
}

} // namespace

TEST(SlabPipeline, SlabScheduleIsBitwiseOneThreadOnTheScalarPath) {
  expect_slabs_bitwise_on_any_thread_count(PairPath::scalar);
}

TEST(SlabPipeline, SlabScheduleIsBitwiseOneThreadOnTheSimdPath) {
  const PairPath widest = available_pair_paths().back();
  if (widest == PairPath::scalar) GTEST_SKIP() << "this build and CPU have no SIMD pair loop";
  expect_slabs_bitwise_on_any_thread_count(widest);
}
