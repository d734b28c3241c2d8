// The gather schedule of the pair loop (pair_gather.hpp) against the slab schedule: with 1, 2, 3, 5 and 8
// threads (more than this machine's cores, on purpose: the schedule must not depend on which thread runs
// first), on the scalar path and on the widest SIMD path, every particle array and every contact history
// must be bitwise those of the slab schedule on 1 thread, step after step and across rebuilds. The gather
// schedule performs the slab loop's IEEE operations on the same operands in the same order per particle, so
// the comparison is exact: any difference is a contribution summed out of order, lost or counted twice.
#include "dosator/core/pair_gather.hpp"
#include "dosator/core/simulation.hpp"
#include "dosator/error.hpp"
#include "dosator/process/packing.hpp"
#include "packing_fixture.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

using namespace dosator;

namespace {

// A dense random packing of 5,000 spheres (about 10 blocks of rows) in a periodic box, velocities ~1 m/s,
// spins ~1e4 rad/s, and a little drag (so that the drag start value of each force is not zero). The box is
// periodic in x: the last slab's rows reach the first slab, whose particles then get contributions in the odd
// phase, after their own rows' (the case the split of the incoming index exists for).
// range > 0: the Hertz law with that cohesion range (pairs apart within it are evaluated) instead of Luding.
std::unique_ptr<Simulation> packed(PairPath path, PairSchedule schedule, std::size_t count = 5000,
                                   double range = 0.0) {
  static std::map<std::size_t, std::pair<Box, Particles>> packings;
  auto [at, fresh] = packings.try_emplace(count);
  if (fresh)
    at->second.second = dense_random_packing(count, thesis_size_distribution(), 0.6, 7, at->second.first);
  const Box& box = at->second.first;
  const Particles& packing = at->second.second;
  SimulationSettings s;
  s.model = range > 0.0 ? ContactModelKind::hertz : ContactModelKind::luding;
  s.dt = 5e-8;
  s.gravity = {0, 0, -9.81};
  s.drag_rate = 30.0;
  std::vector<Material> materials = test::cohesive_materials();
  for (Material& m : materials)
    m.hertz.cohesion_range = range;
  auto sim = std::make_unique<Simulation>(box, s, materials);
  sim->set_pair_path(path);
  sim->set_pair_schedule(schedule);
  test::add_moving_particles(*sim, packing);
  sim->prepare();
  return sim;
}

struct ThreadCount {
  int saved = omp_get_max_threads();
  explicit ThreadCount(int n) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(saved); }
};

void expect_gather_is_slabs(PairPath path, std::size_t count, std::size_t min_slabs, double range = 0.0) {
  auto reference = packed(path, PairSchedule::slabs, count, range);
  {
    const ThreadCount one(1);
    ASSERT_EQ(reference->parallel_schedule().kind, PairSchedule::slabs);
  }
  const std::vector<int> thread_counts{1, 2, 3, 5, 8};
  std::vector<std::unique_ptr<Simulation>> runs;
  for (std::size_t r = 0; r < thread_counts.size(); ++r)
    runs.push_back(packed(path, PairSchedule::gather, count, range));
  ASSERT_GE(reference->neighbour_list().slab_count(), min_slabs);
  const long builds0 = reference->neighbour_list().builds;
  std::size_t separated = 0, touching_before = reference->pair_contact_count();
  for (int step = 1; step <= 300; ++step) {
    {
      const ThreadCount one(1);
      reference->step();
    }
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const ThreadCount threads(thread_counts[r]);
      runs[r]->step();
    }
    separated += reference->pair_contact_count() < touching_before ? 1 : 0;
    touching_before = reference->pair_contact_count();
    if (step % 20 != 0 && step != 1) continue;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const std::string what = pair_kernels(path).description() + ", gather on " +
                               std::to_string(thread_counts[r]) + " threads, step " + std::to_string(step);
      ASSERT_EQ(test::differing_state(*reference, *runs[r]), 0u) << what;
    }
  }
  // The runs met rebuilds (the index is rebuilt with the list) and separating contacts.
  EXPECT_GE(reference->neighbour_list().builds - builds0, 2);
  EXPECT_GT(separated, 0u);
}

} // namespace

// 5,000 spheres: several slabs (the x-periodic wrap from the last slab to the first), about 10 blocks
// (more than 8 threads can share).
TEST(PairSchedule, GatherIsBitwiseTheSlabsOnTheScalarPath) {
  ASSERT_GE(packed(PairPath::scalar, PairSchedule::gather, 5000)->parallel_schedule().units, 8u);
  expect_gather_is_slabs(PairPath::scalar, 5000, 4);
}

TEST(PairSchedule, GatherIsBitwiseTheSlabsOnTheSimdPath) {
  const PairPath widest = available_pair_paths().back();
  if (widest == PairPath::scalar) GTEST_SKIP() << "this build and CPU have no SIMD pair loop";
  expect_gather_is_slabs(widest, 5000, 4);
}

// The Hertz cohesion range on both paths: the reach of the list and of the compaction, every thread count.
TEST(PairSchedule, GatherIsBitwiseTheSlabsWithACohesionRange) {
  for (const PairPath path : {PairPath::scalar, available_pair_paths().back()}) {
    ASSERT_EQ(packed(path, PairSchedule::slabs, 5000, 2e-6)->neighbour_list().reach, 2e-6);
    expect_gather_is_slabs(path, 5000, 4, 2e-6);
  }
}

// 150 spheres: a periodic ring of 3 cell columns is one slab (neighbour_list.cpp), whose rows reach every
// particle; one block.
TEST(PairSchedule, GatherIsBitwiseTheSlabsWithOneSlab) {
  ASSERT_EQ(packed(PairPath::scalar, PairSchedule::slabs, 150)->neighbour_list().slab_count(), 1u);
  expect_gather_is_slabs(PairPath::scalar, 150, 1);
  expect_gather_is_slabs(available_pair_paths().back(), 150, 1);
}
// Every list entry has one incoming position (a permutation), in its partner's range, in the slab loop's
// order, split around the partner's own row; the blocks cover the rows.
TEST(PairSchedule, IncomingIndexIsTheSlabLoopOrder) {
  auto sim = packed(PairPath::scalar, PairSchedule::gather);
  const NeighbourList& list = sim->neighbour_list();
  PairGather g;
  g.build(list);
  const std::size_t n = list.row_start.size() - 1;
  ASSERT_EQ(g.block_start.front(), 0u);
  ASSERT_EQ(g.block_start.back(), n);
  // The serial slab loop's visiting order: even slabs, then odd, rows and entries in order.
  std::vector<std::size_t> rank(list.partner.size());
  std::vector<std::size_t> row_rank(n);
  std::size_t next = 0;
  std::vector<std::uint32_t> row_of(list.partner.size());
  for (std::size_t phase = 0; phase < 2; ++phase)
    for (std::size_t s = phase; s < list.slab_count(); s += 2)
      for (std::uint32_t i = list.slab_start[s]; i < list.slab_start[s + 1]; ++i) {
        row_rank[i] = next++;
        for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
          rank[e] = next++;
          row_of[e] = i;
        }
      }
  std::vector<int> seen(list.partner.size(), 0);
  std::vector<std::uint32_t> entry_at(list.partner.size());
  for (std::uint32_t e = 0; e < list.partner.size(); ++e) {
    ASSERT_LT(g.position_of_entry[e], entry_at.size());
    entry_at[g.position_of_entry[e]] = e;
    ++seen[g.position_of_entry[e]]; // a permutation: every position once
  }
  for (std::uint32_t q = 0; q < n; ++q)
    for (std::uint32_t k = g.incoming_start[q]; k < g.incoming_start[q + 1]; ++k) {
      const std::uint32_t e = entry_at[k];
      ASSERT_EQ(list.partner[e], q);
      if (k > g.incoming_start[q]) {
        ASSERT_LT(rank[entry_at[k - 1]], rank[e]);
      }
      ASSERT_EQ(rank[e] < row_rank[q], k < g.incoming_split[q]) << "particle " << q << ", entry " << e;
      const std::uint16_t b = g.incoming_block[k];
      ASSERT_TRUE(row_of[e] >= g.block_start[b] && row_of[e] < g.block_start[b + 1]);
    }
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
}

// auto picks the slabs when the even phase has 2 slabs per thread, else gather; the variable is read by name.
TEST(PairSchedule, ChoiceAndEnvironment) {
  auto sim = packed(PairPath::scalar, PairSchedule::automatic);
  const std::size_t even = (sim->neighbour_list().slab_count() + 1) / 2;
  ASSERT_GE(even, 2u);
  {
    const ThreadCount few(static_cast<int>(even / 2)); // 2 x threads <= even
    EXPECT_EQ(sim->parallel_schedule().kind, PairSchedule::slabs);
    EXPECT_EQ(sim->parallel_schedule().description(), "slabs, " + std::to_string(even) + " per phase");
  }
  {
    const ThreadCount many(static_cast<int>(even / 2 + 1)); // 2 x threads > even
    EXPECT_EQ(sim->parallel_schedule().kind, PairSchedule::gather);
    EXPECT_EQ(sim->parallel_schedule().description(),
              "gather, " + std::to_string(sim->parallel_schedule().units) + " blocks");
  }
  ::setenv("DOSATOR_PAIR_SCHEDULE", "gather", 1);
  EXPECT_EQ(pair_schedule_from_environment(), PairSchedule::gather);
  ::setenv("DOSATOR_PAIR_SCHEDULE", "slabs", 1);
  EXPECT_EQ(pair_schedule_from_environment(), PairSchedule::slabs);
  ::setenv("DOSATOR_PAIR_SCHEDULE", "auto", 1);
  EXPECT_EQ(pair_schedule_from_environment(), PairSchedule::automatic);
  ::setenv("DOSATOR_PAIR_SCHEDULE", "tiles", 1);
  try {
    (void)pair_schedule_from_environment();
    ADD_FAILURE() << "DOSATOR_PAIR_SCHEDULE=tiles was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("DOSATOR_PAIR_SCHEDULE = 'tiles'"), std::string::npos) << e.what();
  }
  ::unsetenv("DOSATOR_PAIR_SCHEDULE");
}
