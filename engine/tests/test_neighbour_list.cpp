// Neighbour list: equality with the O(N^2) reference on random packings, the slab ownership invariant the
// deterministic force loop relies on, validity between rebuilds, and contact history carried over a
// rebuild that reverses the pair's orientation.
#include "dosator/core/neighbour_list.hpp"
#include "dosator/core/simulation.hpp"
#include "dosator/error.hpp"
#include "dosator/process/packing.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>
#include <vector>

using namespace dosator;

namespace {

using PairSet = std::set<std::pair<std::uint64_t, std::uint64_t>>;

double draw_radius(Random& rng) {
  const SizeDistribution psd = thesis_size_distribution();
  double total = 0.0;
  for (double f : psd.number_fractions)
    total += f;
  double u = rng.uniform() * total;
  for (std::size_t k = 0; k < psd.diameters.size(); ++k) {
    if (u < psd.number_fractions[k]) return 0.5 * psd.diameters[k];
    u -= psd.number_fractions[k];
  }
  return 0.5 * psd.diameters.back();
}

// Uniform random centres (overlaps allowed: the list is pure geometry). On periodic axes a few centres
// lie up to 20 um outside the box, as they do between rebuilds, so that the wrap is exercised.
Particles random_particles(std::size_t n, const Box& box, const Vec3& open_extent, std::uint64_t seed) {
  Random rng(seed);
  Particles p;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = draw_radius(rng);
    Vec3 x;
    for (int a = 0; a < 3; ++a) {
      x[a] = box.periodic[a] ? box.lo[a] - 2e-5 + (box.length(a) + 4e-5) * rng.uniform()
                             : open_extent[a] * rng.uniform();
    }
    p.add(x, r, 1539.0);
  }
  return p;
}

PairSet list_pairs(const NeighbourList& list, const Particles& p, std::size_t& count) {
  PairSet s;
  count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
      const std::uint64_t a = p.id[i], b = p.id[list.partner[e]];
      s.insert({std::min(a, b), std::max(a, b)});
      ++count;
    }
  return s;
}

PairSet brute_pairs(const Particles& p, const Box& box, double skin) {
  PairSet s;
  for (const auto& [i, j] : brute_force_pairs(p, box, skin))
    s.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
  return s;
}

// Slab ownership: rows of slab s only name partners in slab s or the next one (cyclically on a periodic
// x ring, which then has an even count >= 4), so even slabs never share a particle, nor odd ones.
void check_slab_invariant(const NeighbourList& list, const Box& box, std::size_t n) {
  const std::size_t slabs = list.slab_count();
  ASSERT_GE(slabs, 1u);
  ASSERT_EQ(list.slab_start.front(), 0u);
  ASSERT_EQ(list.slab_start.back(), n);
  std::vector<std::size_t> slab_of(n);
  for (std::size_t s = 0; s < slabs; ++s)
    for (std::uint32_t i = list.slab_start[s]; i < list.slab_start[s + 1]; ++i)
      slab_of[i] = s;
  const bool ring = box.periodic[0] && slabs > 1;
  if (ring) {
    EXPECT_TRUE(slabs % 2 == 0 && slabs >= 4) << slabs << " slabs on a periodic ring";
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
      const std::size_t si = slab_of[i], sj = slab_of[list.partner[e]];
      const std::size_t next = ring ? (si + 1) % slabs : si + 1;
      ASSERT_TRUE(sj == si || sj == next) << "row in slab " << si << " names a partner in slab " << sj;
      ASSERT_NE(list.partner[e], i) << "self pair";
    }
}

} // namespace

// Protects the cell-list search: on random packings of the thesis PSD (3 seeds x 2 densities x 3 skins x
// 4 box widths, periodic x-y / open z) the listed pairs equal the brute-force pairs exactly (sets of ids,
// each pair listed once), and the slab invariant holds. Geometry with the same formula: no tolerance.
TEST(NeighbourList, EqualsBruteForceOnPeriodicRandomPackings) {
  omp_set_num_threads(1); // the list build is OpenMP-parallel; serial on the shared 2-core test machine
  int configurations = 0;
  for (std::uint64_t seed : {1u, 2u, 3u})
    for (double width : {8.5e-4, 1.05e-3, 1.3e-3, 2.0e-3}) // 3 to 9 cells of 220-280 um (odd -> even)
      for (double fraction : {0.15, 0.6})
        for (double skin : {0.0, 1e-5, 6e-5}) {
          Box box;
          box.lo = {-1e-4, 2e-4, 0.0};
          box.hi = {-1e-4 + width, 2e-4 + 1.1 * width, 1.0};
          box.periodic = {true, true, false};
          const double height = 8e-4;
          const double volume = width * 1.1 * width * height;
          const auto n = static_cast<std::size_t>(fraction * volume / 2.4e-12);
          Particles p = random_particles(n, box, {0, 0, height}, seed * 1000 + configurations);
          NeighbourList list;
          std::vector<std::uint32_t> new_to_old;
          rebuild_neighbour_list(p, box, skin, list, new_to_old);
          for (const Vec3& x : p.position) { // wrapped into the box
            ASSERT_GE(x.x, box.lo.x);
            ASSERT_LT(x.x, box.hi.x);
            ASSERT_GE(x.y, box.lo.y);
            ASSERT_LT(x.y, box.hi.y);
          }
          std::size_t count = 0;
          const PairSet listed = list_pairs(list, p, count);
          const PairSet reference = brute_pairs(p, box, skin);
          ASSERT_GT(reference.size(), 0u);
          EXPECT_EQ(count, listed.size()) << "a pair is listed twice";
          EXPECT_EQ(listed, reference) << "seed " << seed << " width " << width << " fraction " << fraction
                                       << " skin " << skin << " n " << n;
          check_slab_invariant(list, box, p.size());
          ++configurations;
        }
  EXPECT_EQ(configurations, 72);
}

// Protects the open-box grid (bounds from the particles, clipped stencil) and the fully periodic case.
TEST(NeighbourList, EqualsBruteForceInOpenAndFullyPeriodicBoxes) {
  omp_set_num_threads(1);
  for (std::uint64_t seed : {11u, 12u})
    for (double skin : {0.0, 2e-5})
      for (bool periodic : {false, true}) {
        Box box;
        box.lo = {0, 0, 0};
        box.hi = {1.2e-3, 1.0e-3, 1.1e-3};
        box.periodic = {periodic, periodic, periodic};
        Particles p = random_particles(900, box, box.hi, seed);
        NeighbourList list;
        std::vector<std::uint32_t> new_to_old;
        rebuild_neighbour_list(p, box, skin, list, new_to_old);
        std::size_t count = 0;
        const PairSet listed = list_pairs(list, p, count);
        const PairSet reference = brute_pairs(p, box, skin);
        ASSERT_GT(reference.size(), 100u);
        EXPECT_EQ(count, listed.size());
        EXPECT_EQ(listed, reference) << "seed " << seed << " skin " << skin << " periodic " << periodic;
        check_slab_invariant(list, box, p.size());
        // new_to_old is a permutation that maps the sorted particles to their former indices (ids here)
        std::vector<std::uint32_t> sorted = new_to_old;
        std::sort(sorted.begin(), sorted.end());
        for (std::size_t k = 0; k < sorted.size(); ++k)
          ASSERT_EQ(sorted[k], k);
        for (std::size_t k = 0; k < p.size(); ++k)
          ASSERT_EQ(p.id[k], new_to_old[k]);
      }
}

// Protects the Verlet criterion: between rebuilds (rebuild when a particle moved skin/2) every touching
// pair is in the list, at every step of a moving, colliding system.
TEST(NeighbourList, CoversAllContactsBetweenRebuilds) {
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {1.2e-3, 1.2e-3, 1.0};
  box.periodic = {true, true, false};
  SimulationSettings s;
  s.threads = 1; // serial: the 2-core test machine is shared (see Determinism for 2 threads)
  s.dt = 1e-7;
  s.gravity = {};
  s.skin = 1e-5;
  Simulation sim(box, s, {Material{}});
  Random rng(5);
  Particles init = random_particles(200, box, {0, 0, 6e-4}, 99);
  for (std::size_t k = 0; k < init.size(); ++k) {
    auto u = [&] { return 2.0 * rng.uniform() - 1.0; };
    sim.particles().add(init.position[k], init.radius[k], 1539.0, 0, 0.5 * Vec3{u(), u(), u()});
  }
  sim.prepare();
  std::size_t checked = 0;
  for (int step = 0; step < 120; ++step) {
    sim.step();
    const Particles& p = sim.particles();
    std::size_t count = 0;
    const PairSet listed = list_pairs(sim.neighbour_list(), p, count);
    for (const auto& pr : brute_pairs(p, box, 0.0)) {
      ASSERT_TRUE(listed.count(pr)) << "touching pair " << pr.first << "-" << pr.second << " missing at step "
                                    << step;
      ++checked;
    }
  }
  EXPECT_GT(sim.neighbour_list().builds, 3);
  EXPECT_GT(checked, 1000u);
}

namespace {

struct CarryRun {
  std::vector<Vec3> spring_a; // spring of A relative to B, per step
  std::vector<bool> a_first;  // A sorted before B, per step
  long builds = 0;
  Vec3 spring_b; // final spring of B relative to A
};

// Pair A-B in a settled Luding contact (delta = -f0/k1, F_n = 0), normal at 45 deg in the x-z plane,
// both carried along +x at 1 m/s with a relative tangential velocity along y. B is added first and both
// start in cell column 0, so B is sorted first; when B crosses into column 1, A is sorted first.
CarryRun run_carry(double skin, int steps) {
  const double L = std::ldexp(1.0, -9);
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {L, L, 1.0};
  box.periodic = {true, true, false};
  SimulationSettings s;
  s.threads = 1; // serial: the 2-core test machine is shared (see Determinism for 2 threads)
  s.dt = 1e-7;
  s.gravity = {};
  s.skin = skin;
  Simulation sim(box, s, {Material{}});
  const double r = 1e-4, delta = 1e-7; // k1 delta + f0 = 0 with the default k1 = 100, f0 = -1e-5
  const double c = (2.0 * r - delta) / std::sqrt(2.0);
  const Vec3 xb{2.3e-4, 1e-3, 5e-4}, xa = xb + Vec3{-c, 0.0, c};
  sim.particles().add(xb, r, 1539.0, 0, {1.0, -1e-3, 0.0}); // id 0 = B
  sim.particles().add(xa, r, 1539.0, 0, {1.0, 1e-3, 0.0});  // id 1 = A
  sim.prepare();
  CarryRun out;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    const Particles& p = sim.particles();
    const std::size_t ia = p.id[0] == 1 ? 0 : 1, ib = 1 - ia;
    out.spring_a.push_back(sim.pair_history(ia, ib).spring);
    out.a_first.push_back(ia < ib);
    if (k == steps - 1) out.spring_b = sim.pair_history(ib, ia).spring;
  }
  out.builds = sim.neighbour_list().builds;
  return out;
}

} // namespace

// Protects the history carry-over at a rebuild, including a rebuild that reverses the pair's (i, j)
// orientation (the stored spring must then be negated): the spring seen from A equals, bitwise, that of
// a run whose larger skin never rebuilds (one pair: both runs do the same arithmetic up to exact sign
// flips), and it has the sign of A's relative tangential motion (+y).
TEST(NeighbourList, HistorySurvivesRebuildWithOrientationFlip) {
  const int steps = 300;
  const CarryRun rebuilt = run_carry(2e-5, steps);   // rebuilds every 1e-5 m = 100 steps
  const CarryRun reference = run_carry(2e-4, steps); // no rebuild within 3e-5 m
  EXPECT_EQ(reference.builds, 1);
  EXPECT_GE(rebuilt.builds, 3);
  bool flipped = false;
  for (int k = 1; k < steps; ++k)
    flipped = flipped || rebuilt.a_first[k] != rebuilt.a_first[k - 1];
  EXPECT_TRUE(flipped) << "the test must exercise a rebuild that swaps the pair's order";
  for (int k = 0; k < steps; ++k)
    for (int a = 0; a < 3; ++a)
      ASSERT_EQ(rebuilt.spring_a[k][a], reference.spring_a[k][a]) << "step " << k;
  // After 10 steps (11 increments, counting the one at prepare()) the spring is ~ 11 dt * 2 mm/s along +y
  // (the tangential oscillation, period ~210 steps, has bent it by ~1.5% only).
  EXPECT_GT(rebuilt.spring_a[9].y, 0.8 * 11 * 1e-7 * 2e-3);
  EXPECT_LT(rebuilt.spring_a[9].y, 1.25 * 11 * 1e-7 * 2e-3);
  const Vec3 last = rebuilt.spring_a.back();
  for (int a = 0; a < 3; ++a)
    EXPECT_EQ(rebuilt.spring_b[a], -last[a]);
}

namespace {

// 1.3 x 1.1 mm, periodic in x and y (about 5 x 4 list cells at the thesis' sizes), open in z.
Box periodic_in_x_and_y() {
  Box box;
  box.lo = {0.0, 0.0, 0.0};
  box.hi = {1.3e-3, 1.1e-3, 1.0};
  box.periodic = {true, true, false};
  return box;
}

// History by (id of the row's particle, id of its partner).
using HistoryByIds = std::map<std::pair<std::uint64_t, std::uint64_t>, ContactHistory>;

bool is_zero(const ContactHistory& h) {
  return h.spring.x == 0.0 && h.spring.y == 0.0 && h.spring.z == 0.0 && h.delta_max == 0.0 && !h.sliding;
}

// Every listed pair's history as `list` and `p` hold them, by particle ids.
HistoryByIds histories_by_ids(const NeighbourList& list, const Particles& p) {
  HistoryByIds m;
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i)
    for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e)
      m[{p.id[i], p.id[list.partner[e]]}] = unpack(list.history[e]);
  return m;
}

struct CarryCounts {
  std::size_t carried = 0, flipped = 0, fresh = 0;
};

// Checks that every entry of the rebuilt `list` holds the history its pair had `before` (by ids), negated
// where the pair is now listed in its other particle's row, and zero for a pair that had none.
void expect_carried(const NeighbourList& list, const Particles& p, const HistoryByIds& before,
                    CarryCounts& n) {
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i)
    for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
      const std::uint64_t a = p.id[i], b = p.id[list.partner[e]];
      const ContactHistory h = unpack(list.history[e]);
      const auto same = before.find({a, b}), other = before.find({b, a});
      if (same != before.end() && !is_zero(same->second)) {
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(h.spring[c], same->second.spring[c]) << "entry " << e;
        ASSERT_EQ(h.delta_max, same->second.delta_max);
        ASSERT_EQ(h.sliding, same->second.sliding);
        ++n.carried;
      } else if (other != before.end() && !is_zero(other->second)) {
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(h.spring[c], -other->second.spring[c]) << "entry " << e;
        ASSERT_EQ(h.delta_max, other->second.delta_max);
        ASSERT_EQ(h.sliding, other->second.sliding);
        ++n.flipped;
      } else {
        ASSERT_TRUE(is_zero(h)) << "entry " << e << ": a pair without a history before";
        ++n.fresh;
      }
    }
}

} // namespace

// Protects the rebuild that refills the list's arrays in place (and keeps the carried pairs in the caller's
// storage): over rebuilds of a jiggled packing the list still equals the O(N^2) reference, every pair's
// history is the one it had before, found by particle ids (negated where the pair's orientation flipped),
// pairs new to the list start from zero, and once the entry count fits, the arrays are not reallocated
// (the storage the memory at peak depends on: bench/RESULTS.md, "Memory at peak, session 18").
TEST(NeighbourList, RebuildRefillsItsArraysInPlaceAndCarriesEveryHistory) {
  omp_set_num_threads(1);
  const Box box = periodic_in_x_and_y();
  const double skin = 1e-5;
  Particles p = random_particles(500, box, {0, 0, 8e-4}, 77);
  NeighbourList list;
  ListCarry carry;
  std::vector<std::uint32_t> new_to_old;
  rebuild_neighbour_list(p, box, skin, list, new_to_old, 0.0, &carry);
  Random rng(8);
  CarryCounts counts;
  std::size_t kept_storage = 0;
  for (int round = 0; round < 12; ++round) {
    for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i)
      for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e)
        if ((e + static_cast<std::uint32_t>(round)) % 3 == 0) { // a third get a history this round
          ContactHistory h;
          h.spring = {1e-9 * (e + 1), -2e-9 * (i + 1), 3e-9};
          h.delta_max = 1e-8 * (round + 1);
          h.sliding = (e % 2) != 0;
          list.history[e] = pack(h);
        } // and the rest keep what earlier rounds gave them
    const HistoryByIds before = histories_by_ids(list, p);
    for (Vec3& x : p.position) // under half the skin: no pair is lost
      x += 0.45 * skin / std::sqrt(3.0) *
           Vec3{2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1};
    const PackedHistory* history = list.history.data();
    const std::uint32_t* partner = list.partner.data();
    const std::size_t history_room = list.history.capacity(), partner_room = list.partner.capacity();
    rebuild_neighbour_list(p, box, skin, list, new_to_old, 0.0, &carry);
    if (list.history.size() <= history_room && list.partner.size() <= partner_room) {
      EXPECT_EQ(list.history.data(), history) << "round " << round;
      EXPECT_EQ(list.partner.data(), partner) << "round " << round;
      ++kept_storage;
    }
    std::size_t count = 0;
    ASSERT_EQ(list_pairs(list, p, count), brute_pairs(p, box, skin)) << "round " << round;
    expect_carried(list, p, before, counts);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(counts.carried, 1000u);
  EXPECT_GT(counts.flipped, 0u) << "the rounds must swap some pair's order";
  EXPECT_GT(counts.fresh, 1000u);
  EXPECT_GE(kept_storage, 6u) << "the arrays must stay in place once their size has settled";
}

// Protects the carry inside the list's own history array (bench/RESULTS.md, "The carry in place"): the
// packing mirrored in x (pair distances unchanged) is sorted the other way round, so the rows move and many
// kept records' new entries lie before them in the array, where a record moved without care overwrites one
// not yet read. Every history must arrive at its pair (flipped where its row changed), pairs without one
// must read zero, at 1 and 2 threads, and a good share of records must have moved back (else the case this
// test exists for did not occur).
TEST(NeighbourList, CarryInPlaceDeliversRecordsMovedBackAndForth) {
  const Box box = periodic_in_x_and_y();
  const double skin = 1e-5;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Particles p = random_particles(800, box, {0, 0, 8e-4}, 91);
    NeighbourList list;
    ListCarry carry;
    std::vector<std::uint32_t> new_to_old;
    rebuild_neighbour_list(p, box, skin, list, new_to_old, 0.0, &carry);
    std::size_t with_history = 0;
    for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i)
      for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e)
        if (e % 2 == 0) { // every second entry, so that the kept records are packed closer than the entries
          ContactHistory h;
          h.spring = {1e-9 * (e + 1), -3e-9 * (i + 1), 5e-10 * e};
          h.delta_max = 1e-8 * (e + 1);
          h.sliding = (e % 4) == 0;
          list.history[e] = pack(h);
          ++with_history;
        }
    const HistoryByIds before = histories_by_ids(list, p);
    for (Vec3& x : p.position)
      x.x = box.lo.x + box.hi.x - x.x;
    rebuild_neighbour_list(p, box, skin, list, new_to_old, 0.0, &carry);
    std::size_t count = 0;
    ASSERT_EQ(list_pairs(list, p, count), brute_pairs(p, box, skin)) << threads << " thread(s)";
    CarryCounts counts;
    expect_carried(list, p, before, counts);
    if (HasFatalFailure()) return;
    EXPECT_GT(counts.carried + counts.flipped, 9 * with_history / 10) << "mirroring keeps the pairs listed";
    EXPECT_GT(counts.flipped, with_history / 10) << threads << " thread(s)";
    EXPECT_GT(carry.backward.size(), with_history / 4)
        << threads << " thread(s), " << counts.carried << " carried, " << counts.flipped << " flipped";
  }
}

// Protects a refused rebuild (a periodic axis shorter than 3 cutoffs): it throws before the list is touched,
// so the caller still holds the list it had.
TEST(NeighbourList, ARefusedRebuildLeavesTheListAsItWas) {
  omp_set_num_threads(1);
  const Box box = periodic_in_x_and_y();
  Particles p = random_particles(300, box, {0, 0, 8e-4}, 5);
  NeighbourList list;
  std::vector<std::uint32_t> new_to_old;
  rebuild_neighbour_list(p, box, 1e-5, list, new_to_old);
  const NeighbourList before = list;
  Box short_box = box;
  short_box.hi.x = 5e-4; // 2 cutoffs of >= 2.5e-4
  EXPECT_THROW(rebuild_neighbour_list(p, short_box, 2e-5, list, new_to_old), InputError);
  EXPECT_EQ(list.builds, before.builds);
  EXPECT_EQ(list.skin, before.skin);
  EXPECT_EQ(list.row_start, before.row_start);
  EXPECT_EQ(list.partner, before.partner);
  EXPECT_EQ(list.slab_start, before.slab_start);
}

// Protects the default skin: a quarter of the smallest radius (a power-of-two factor: exact), 0 without
// particles.
TEST(NeighbourList, DefaultSkinIsAQuarterOfTheSmallestRadius) {
  EXPECT_EQ(default_skin({1e-4, 5e-5, 8e-5}), 0.25 * 5e-5);
  EXPECT_EQ(default_skin({}), 0.0);
}

// Protects the empty case: no particles give an empty list of one slab, even at zero skin in a periodic
// box (where the cutoff, 2 R_max + skin, is zero), and the list counts as built.
TEST(NeighbourList, NoParticlesGiveAnEmptyList) {
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {1e-3, 1e-3, 1e-3};
  box.periodic = {true, true, true};
  Particles p;
  NeighbourList list;
  std::vector<std::uint32_t> new_to_old{7};
  rebuild_neighbour_list(p, box, 0.0, list, new_to_old);
  EXPECT_EQ(list.pair_count(), 0u);
  EXPECT_EQ(list.slab_count(), 1u);
  EXPECT_EQ(list.row_start, std::vector<std::uint32_t>{0});
  EXPECT_TRUE(new_to_old.empty());
  EXPECT_EQ(list.builds, 1);
  EXPECT_FALSE(list.needs_rebuild(p));
}

// Protects the history-flip: a pair is stored once, in its owner's row; asked from the other side, the
// spring comes back negated and the rest unchanged; an unlisted pair has zero history. carry_history
// moves each pair's history to a list over a reordered particle set, oriented as that list stores it.
TEST(NeighbourList, PairHistoryFlipsTheSpringFromTheOtherSideAndCarriesOver) {
  omp_set_num_threads(1);
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {1, 1, 1};
  box.periodic = {false, false, false};
  Particles p; // a chain 0 - 1 - 2 along x, 0 and 2 out of reach
  for (int k = 0; k < 3; ++k)
    p.add({1.9e-4 * k, 0, 0}, 1e-4, 1539.0);
  NeighbourList list;
  std::vector<std::uint32_t> new_to_old;
  rebuild_neighbour_list(p, box, 0.0, list, new_to_old);
  ASSERT_EQ(list.pair_count(), 2u);
  for (std::uint32_t i = 0; i < 3;
       ++i) // stored spring of the owner i relative to its partner: (id_i + 1) (1, 2, 3)
    for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
      const double s = static_cast<double>(p.id[i] + 1);
      list.history[e] = pack({Vec3{s, 2 * s, 3 * s}, 4 * s, 1});
    }
  auto index_of_id = [](const Particles& q, std::uint64_t id) {
    return static_cast<std::uint32_t>(std::find(q.id.begin(), q.id.end(), id) - q.id.begin());
  };
  auto spring_seen_from = [&](const NeighbourList& l, const Particles& q, std::uint64_t a, std::uint64_t b) {
    return l.pair_history(index_of_id(q, a), index_of_id(q, b));
  };
  // Which particle owns a pair depends on the sort; the spring seen from a is + or - owner's.
  for (const auto& [a, b] : {std::pair<std::uint64_t, std::uint64_t>{0, 1}, {1, 2}}) {
    const ContactHistory ab = spring_seen_from(list, p, a, b), ba = spring_seen_from(list, p, b, a);
    EXPECT_EQ(ab.spring, -ba.spring);
    EXPECT_EQ(ab.delta_max, ba.delta_max);
    EXPECT_EQ(ab.sliding, 1);
    EXPECT_EQ(std::abs(ab.spring.x), ab.delta_max / 4);
  }
  const ContactHistory none = spring_seen_from(list, p, 0, 2);
  EXPECT_EQ(none.spring, Vec3{});
  EXPECT_EQ(none.delta_max, 0.0);

  // The same particles in reverse order, a fresh list (no history), then carried over.
  Particles reversed = p;
  std::vector<std::uint32_t> reverse{2, 1, 0};
  reversed.permute(reverse);
  NeighbourList fresh;
  std::vector<std::uint32_t> sort_order;
  rebuild_neighbour_list(reversed, box, 0.0, fresh, sort_order);
  std::vector<std::uint32_t> previous_index(3);
  for (std::size_t k = 0; k < 3; ++k)
    previous_index[k] = reverse[sort_order[k]];
  carry_history(list, previous_index, fresh);
  for (const auto& [a, b] : {std::pair<std::uint64_t, std::uint64_t>{0, 1}, {1, 0}, {1, 2}, {2, 1}, {0, 2}}) {
    const ContactHistory before = spring_seen_from(list, p, a, b),
                         after = spring_seen_from(fresh, reversed, a, b);
    EXPECT_EQ(after.spring, before.spring) << a << "-" << b;
    EXPECT_EQ(after.delta_max, before.delta_max);
    EXPECT_EQ(after.sliding, before.sliding);
  }
}
