// Sparse wall contact histories (core/wall_history.hpp): only particles touching a wall hold an entry, and
// the values read are those of the dense [slot][particle] form they replace.
#include "dosator/core/simulation.hpp"
#include "dosator/core/wall_history.hpp"
#include "dosator/core/walls.hpp"
#include "dosator/error.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

using namespace dosator;

namespace {

ContactHistory history(double x) {
  ContactHistory h;
  h.spring = {x, -x, 0.5 * x};
  h.delta_max = 2 * x;
  h.sliding = 1;
  return h;
}

bool same(const ContactHistory& a, const ContactHistory& b) {
  return std::memcmp(&a.spring, &b.spring, sizeof(Vec3)) == 0 &&
         std::memcmp(&a.delta_max, &b.delta_max, sizeof(double)) == 0 && a.sliding == b.sliding;
}

} // namespace

// Entries come and go per particle, in any block; a freed entry is reused and reads as zero again.
TEST(WallHistories, EntriesAreAddedFoundFreedAndReusedAtZero) {
  WallHistories w;
  w.reset(3, 2500); // three blocks, the last one partial
  EXPECT_EQ(w.entries(), 0u);
  EXPECT_EQ(w.find(7), nullptr);
  w.find_or_add(7)[2] = history(1.0);
  w.find_or_add(2400)[0] = history(2.0);
  EXPECT_EQ(w.entries(), 2u);
  EXPECT_TRUE(same(w.find(7)[2], history(1.0)));
  EXPECT_TRUE(same(w.find(7)[0], ContactHistory{}));
  EXPECT_TRUE(same(w.find_or_add(7)[2], history(1.0))); // an existing entry is not replaced
  w.remove(7);
  EXPECT_EQ(w.find(7), nullptr);
  const ContactHistory* reused = w.find_or_add(8); // the same block: the freed entry
  for (int s = 0; s < 3; ++s)
    EXPECT_TRUE(same(reused[s], ContactHistory{}));
  EXPECT_EQ(w.entries(), 2u);
}

// A permutation and a compaction move the entries with their particles; dense slots show them in place.
TEST(WallHistories, GatherMovesEntriesWithTheirParticles) {
  WallHistories w;
  w.reset(2, 3000);
  w.find_or_add(0)[1] = history(1.0);
  w.find_or_add(2999)[0] = history(3.0);
  std::vector<std::uint32_t> order(3000);
  for (std::uint32_t k = 0; k < 3000; ++k)
    order[k] = 2999 - k; // reversed: entries cross blocks
  w.gather(order);
  EXPECT_TRUE(same(w.find(2999)[1], history(1.0)));
  EXPECT_TRUE(same(w.find(0)[0], history(3.0)));
  EXPECT_EQ(w.entries(), 2u);
  const SlotHistories slot0 = w.slot(0);
  ASSERT_EQ(slot0.size(), 3000u);
  EXPECT_EQ(slot0.particles(), std::vector<std::uint32_t>{0}); // only the non-zero history is held
  EXPECT_TRUE(same(slot0[0], history(3.0)));
  EXPECT_TRUE(same(slot0[1], ContactHistory{}));
  w.gather({0, 5}); // a compaction to two particles
  EXPECT_EQ(w.size(), 2u);
  EXPECT_EQ(w.entries(), 1u);
  EXPECT_TRUE(same(w.find(0)[0], history(3.0)));
}

// The rebuild's gather into a spare (Simulation keeps one): the same histories per particle as gather() from
// any spare (empty, or another wall's with more slots and entries); the spare comes back holding the
// gathered-from index and no pools, and the gathered pools have room for what they received (an eighth and
// 4 entries per pool more), not for the most the wall ever held: a wall that most particles have left
// keeps small pools.
TEST(WallHistories, GatherIntoASpareEqualsGatherKeepsTheIndexAndSizesThePools) {
  const auto filled = [](std::size_t slots, std::size_t particles, std::size_t every) {
    WallHistories w;
    w.reset(slots, particles);
    for (std::size_t i = 0; i < particles; i += every)
      w.find_or_add(i)[slots - 1] = history(static_cast<double>(i));
    w.remove(every); // a freed entry in the first pool
    return w;
  };
  std::vector<std::uint32_t> order(2500);
  for (std::uint32_t k = 0; k < 2500; ++k)
    order[k] = (k * 7u) % 2500u; // a permutation across blocks
  WallHistories expected = filled(2, 2500, 3);
  expected.gather(order);
  WallHistories empty, other = filled(3, 4000, 2);
  for (WallHistories* spare : {&empty, &other}) {
    WallHistories w = filled(2, 2500, 3);
    const std::size_t index_bytes = 2500 * 2; // 16-bit offsets
    w.gather(order, *spare);
    EXPECT_EQ(spare->size(), 2500u);
    EXPECT_EQ(spare->pool_bytes(), 0u);
    EXPECT_GE(spare->bytes(), index_bytes);
    ASSERT_EQ(w.size(), expected.size());
    EXPECT_EQ(w.entries(), expected.entries());
    for (std::size_t s = 0; s < 2; ++s) {
      const std::vector<ContactHistory> a = w.slot(s).dense(), b = expected.slot(s).dense();
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i)
        ASSERT_TRUE(same(a[i], b[i])) << "slot " << s << ", particle " << i;
    }
  }
  // 833 entries of 2 histories, then all but 4 removed: gathered, the pools (3 blocks) hold at most
  // 4 + 3 x 4 entries' room, however large they were.
  WallHistories w = filled(2, 2500, 3), spare;
  const std::size_t full = w.pool_bytes();
  for (std::size_t i = 0; i < 2500; i += 3)
    if (i % 750 != 0) w.remove(i);
  ASSERT_EQ(w.entries(), 4u);      // 0, 750, 1500, 2250
  EXPECT_GE(w.pool_bytes(), full); // removing frees no storage (the free lists grow)
  w.gather(order, spare);
  EXPECT_EQ(w.entries(), 4u);
  EXPECT_LE(w.pool_bytes(), (4 + 3 * 4) * 2 * sizeof(ContactHistory));
  EXPECT_GT(full, 10 * w.pool_bytes());
}

// Slots per entry: 1 to max_slots (a pool's 16-bit offsets), else refused.
TEST(WallHistories, SlotsOutsideOneToMaxAreRefused) {
  WallHistories w;
  EXPECT_THROW(w.reset(0, 10), std::invalid_argument);
  EXPECT_THROW(w.reset(WallHistories::max_slots + 1, 10), std::invalid_argument);
  w.reset(WallHistories::max_slots, 2 * WallHistories::block);
  for (std::size_t i = 0; i < WallHistories::block;
       ++i) // every particle of the first block: the largest offsets
    w.find_or_add(i)[WallHistories::max_slots - 1] = history(static_cast<double>(i + 1));
  for (std::size_t i = 0; i < WallHistories::block; ++i)
    ASSERT_TRUE(same(w.find(i)[WallHistories::max_slots - 1], history(static_cast<double>(i + 1)))) << i;
  EXPECT_EQ(w.find(WallHistories::block), nullptr);
}

// From dense: entries only where a history is not zero; an empty dense slot is zero everywhere.
TEST(WallHistories, DenseFormRoundTripsWithEntriesOnlyWhereNonZero) {
  std::vector<std::vector<ContactHistory>> dense(2);
  dense[0].resize(1500);
  dense[0][1200] = history(4.0);
  WallHistories w;
  w.reset(2, 1500);
  const SlotHistories slots[2] = {SlotHistories::from_dense(dense[0]), SlotHistories{}};
  w.assign(slots);
  EXPECT_EQ(w.entries(), 1u);
  const std::vector<ContactHistory> back = w.slot(0).dense();
  ASSERT_EQ(back.size(), dense[0].size());
  for (std::size_t i = 0; i < back.size(); ++i)
    EXPECT_TRUE(same(back[i], dense[0][i]));
  EXPECT_TRUE(w.slot(1).particles().empty());
  EXPECT_EQ(w.slot(1).size(), 1500u);
}

// A state's slot (core/slot_histories.hpp) holds the histories whose bits are not zero, by ascending
// particle: read back in place, zero elsewhere, dense and back unchanged, cut by resize, visited by range.
TEST(SlotHistories, HoldsTheNonZeroHistoriesByParticle) {
  SlotHistories s(10);
  s.push_back(1, ContactHistory{}); // zero bits: nothing held
  s.push_back(2, history(1.0));
  ContactHistory negative_zero;
  negative_zero.delta_max = -0.0; // numerically zero, but not its bits: held
  s.push_back(7, negative_zero);
  EXPECT_EQ(s.particles(), (std::vector<std::uint32_t>{2, 7}));
  EXPECT_TRUE(same(s[2], history(1.0)));
  EXPECT_TRUE(same(s[3], ContactHistory{}));
  EXPECT_TRUE(std::signbit(s[7].delta_max));
  EXPECT_THROW(s.push_back(5, history(2.0)), std::logic_error);  // not ascending
  EXPECT_THROW(s.push_back(10, history(2.0)), std::logic_error); // beyond the particles
  std::vector<std::size_t> visited;
  s.for_each_in(3, 5, [&](std::size_t i, const ContactHistory&) { visited.push_back(i); });
  EXPECT_EQ(visited, std::vector<std::size_t>{7});
  const std::vector<ContactHistory> dense = s.dense();
  ASSERT_EQ(dense.size(), 10u);
  EXPECT_TRUE(SlotHistories::from_dense(dense) == s);
  SlotHistories cut = s;
  cut.resize(7);
  EXPECT_EQ(cut.particles(), std::vector<std::uint32_t>{2});
  EXPECT_FALSE(cut == s);
}

// The simulation holds an entry for the particles touching a wall only: on the small bed a few touch the
// floor, so the floor's histories take about 5 B per particle (index and mask) plus one 40 B entry per
// touching particle (pools grow by doubling: 2x), far less than the dense 40 B per particle.
TEST(WallHistories, SimulationHoldsEntriesForTouchingParticlesOnly) {
  Simulation sim = test::small_bed();
  sim.run(200);
  const std::size_t n = sim.particles().size();
  std::size_t touching = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const ContactHistory& h = sim.wall_history(0, 0, i);
    touching += (h.delta_max != 0.0 || h.sliding != 0 || !(h.spring == Vec3{})) ? 1 : 0;
  }
  ASSERT_GT(touching, 0u);
  ASSERT_LT(2 * touching, n); // the bed's lowest layer of three
  const std::size_t bound = n * 5 + 2 * touching * sizeof(ContactHistory) + 256;
  EXPECT_LE(sim.wall_history_bytes(), bound);
  EXPECT_LT(sim.wall_history_bytes(), n * sizeof(ContactHistory));
  // The dense slot agrees with the per-particle reads.
  const std::vector<ContactHistory> dense = sim.wall_slot_history(0).dense();
  ASSERT_EQ(dense.size(), n);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_TRUE(same(dense[i], sim.wall_history(0, 0, i)));
}

// A restored state may leave a slot empty (no contact yet: the tube a dosing run adds to a bed): the same
// run as with that slot's zero histories written out, bit for bit; any other length is an error.
TEST(WallHistories, EmptySlotRestoresAsZeroHistories) {
  auto with_side_wall = [] {
    Simulation s = test::small_bed();
    s.add_wall(std::make_unique<PlaneWall>(Vec3{0.05e-3, 0, 0}, Vec3{1, 0, 0}));
    s.prepare();
    return s;
  };
  Simulation::State state = test::small_bed().state();
  const std::size_t n = state.particles.size();
  Simulation::State zeros = state, empty = state;
  zeros.wall_history.emplace_back(n);
  empty.wall_history.emplace_back();
  Simulation a = with_side_wall(), b = with_side_wall();
  a.restore(zeros);
  b.restore(empty);
  a.run(150);
  b.run(150);
  const Simulation::State sa = a.state(), sb = b.state();
  EXPECT_EQ(std::memcmp(sa.particles.position.data(), sb.particles.position.data(), n * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(sa.particles.velocity.data(), sb.particles.velocity.data(), n * sizeof(Vec3)), 0);
  std::size_t side = 0; // the side wall is touched: its new histories enter the comparison
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(same(sa.wall_history[1][i], sb.wall_history[1][i]));
    side += holds_history(sa.wall_history[1][i]) ? 1 : 0;
  }
  EXPECT_GT(side, 0u);
  Simulation::State bad = state;
  bad.wall_history.emplace_back(n - 1);
  Simulation c = with_side_wall();
  EXPECT_NE(test::thrown([&] { c.restore(bad); }).find("wall contact slot 1 has"), std::string::npos);
}
