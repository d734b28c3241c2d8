// The neighbour-list rebuild in parallel (neighbour_list.cpp, cell_grid.cpp, particles.cpp,
// wall_history.cpp, Simulation::rebuild): with 1, 2, 3, 5 and 8 threads (more than this machine's cores, on
// purpose: no result may depend on which thread runs first or how the points split into blocks) a rebuild
// must give bitwise the particle order, the list (row_start, partner, history, slabs) and the wall histories
// of 1 thread. The parallel counting sort, prefix sums and gathers do integer bookkeeping and copies only,
// so the comparison is exact: any difference is a particle placed out of its stable order, an entry lost or
// a history carried to the wrong pair.
#include "dosator/core/neighbour_list.hpp"
#include "dosator/core/simulation.hpp"
#include "dosator/core/walls.hpp"
#include "dosator/process/packing.hpp"
#include "packing_fixture.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

using namespace dosator;
using dosator::test::differing;

namespace {

const std::vector<int> thread_counts{1, 2, 3, 5, 8};

struct ThreadCount {
  int saved = omp_get_max_threads();
  explicit ThreadCount(int n) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(saved); }
};

// Number of particle fields (every element) that differ between a and b, ids included.
std::size_t differing_particles(const Particles& a, const Particles& b) {
  return differing(a.position, b.position) + differing(a.velocity, b.velocity) +
         differing(a.angular_velocity, b.angular_velocity) + differing(a.force, b.force) +
         differing(a.torque, b.torque) + differing(a.radius, b.radius) + differing(a.mass, b.mass) +
         (a.id == b.id ? 0 : 1) + (a.material == b.material ? 0 : 1);
}

// Number of places where two index arrays differ (a length difference counts once).
std::size_t mismatches(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  std::size_t n = a.size() == b.size() ? 0 : 1;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    n += a[k] == b[k] ? 0 : 1;
  return n;
}

void expect_same_list(const NeighbourList& a, const NeighbourList& b, const std::string& what) {
  EXPECT_EQ(mismatches(a.row_start, b.row_start), 0u) << what;
  EXPECT_EQ(mismatches(a.partner, b.partner), 0u) << what;
  EXPECT_EQ(mismatches(a.slab_start, b.slab_start), 0u) << what;
  EXPECT_EQ(differing(a.history, b.history), 0u) << what;
  EXPECT_EQ(differing(a.position_at_build, b.position_at_build), 0u) << what;
}

// 4,000 uniform random centres (4 sizes, 80 to 160 um) in a box periodic in x and y. The previous list,
// built on these particles (which sorts them), gets a non-zero history on two entries in three (one in three
// reads as untouched and is dropped), then every particle moves by up to 15 um per axis: the rebuild under
// test re-sorts them (a cell then gathers particles from several threads' blocks), wraps those that left the
// box (as between rebuilds) and carries the histories to pairs of new indices.
struct Scene {
  Box box;
  Particles particles;
  NeighbourList previous;
};

Scene scene() {
  Scene s;
  s.box.lo = {0, 0, 0};
  s.box.hi = {1.6e-3, 1.4e-3, 1.0};
  s.box.periodic = {true, true, false};
  Random rng(2026);
  const std::vector<double> radii{40e-6, 50e-6, 65e-6, 80e-6};
  for (int k = 0; k < 4000; ++k) {
    const Vec3 x{rng.uniform() * s.box.hi.x, rng.uniform() * s.box.hi.y, 8e-4 * rng.uniform()};
    s.particles.add(x, radii[static_cast<std::size_t>(4.0 * rng.uniform()) % 4], 1539.0);
  }
  std::vector<std::uint32_t> new_to_old;
  rebuild_neighbour_list(s.particles, s.box, 2e-5, s.previous, new_to_old);
  for (std::size_t e = 0; e < s.previous.history.size(); ++e) {
    if (e % 3 == 0) continue;
    const double v = 1e-9 * static_cast<double>(e + 1);
    ContactHistory h;
    h.spring = {v, -0.5 * v, 0.25 * v};
    h.delta_max = e % 2 == 0 ? v : 0.0;
    h.sliding = static_cast<decltype(h.sliding)>(e % 5 == 0 ? 1 : 0);
    s.previous.history[e] = pack(h);
  }
  for (Vec3& x : s.particles.position)
    x += 3e-5 * Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
  return s;
}

} // namespace

TEST(RebuildThreads, ListAndOrderAreBitwiseTheSameOnAnyThreadCount) {
  const Scene start = scene();
  ASSERT_GT(start.previous.pair_count(), 10000u);
  const auto outside = std::count_if(start.particles.position.begin(), start.particles.position.end(),
                                     [&](const Vec3& x) { return x.x < 0.0 || x.y >= start.box.hi.y; });
  ASSERT_GT(outside, 10);
  std::vector<Particles> particles;
  std::vector<NeighbourList> lists;
  std::vector<std::vector<std::uint32_t>> orders;
  for (int threads : thread_counts) {
    Scene s = start;
    const ThreadCount team(threads);
    std::vector<std::uint32_t> new_to_old;
    rebuild_neighbour_list(s.particles, s.box, 2e-5, s.previous, new_to_old);
    particles.push_back(s.particles);
    lists.push_back(s.previous);
    orders.push_back(new_to_old);
  }
  // The reference really reordered, wrapped and carried: a rebuild that does nothing would pass trivially.
  std::vector<std::uint32_t> identity(orders[0].size());
  std::iota(identity.begin(), identity.end(), 0u);
  EXPECT_NE(orders[0], identity);
  for (const Vec3& x : particles[0].position)
    ASSERT_TRUE(x.x >= 0.0 && x.x < start.box.hi.x && x.y >= 0.0 && x.y < start.box.hi.y);
  std::size_t carried = 0;
  for (const PackedHistory& h : lists[0].history)
    carried += holds_history(h) ? 1 : 0;
  EXPECT_GT(carried, 1000u);
  for (std::size_t r = 1; r < thread_counts.size(); ++r) {
    const std::string what = std::to_string(thread_counts[r]) + " threads against 1";
    EXPECT_EQ(mismatches(orders[r], orders[0]), 0u) << what;
    EXPECT_EQ(differing_particles(particles[r], particles[0]), 0u) << what;
    expect_same_list(lists[r], lists[0], what);
  }
}

namespace {

// 2,500 spheres of a dense random packing (thesis PSD, solid fraction 0.6; 3 pools of wall histories),
// periodic in x and y, moving at ~1 m/s (downwards), above a plane wall at the packing's bottom. A sphere
// that cuts the plane with its centre above it shrinks to touch it by 1 um (no other overlap grows), one with
// its centre less than 20 um above it is left out: the bottom layer starts on the wall, so wall histories
// form and, as spheres leave the wall again, are freed; the list is rebuilt every ~15 steps (skin 5 um) with
// the Luding contacts' histories carried over.
std::unique_ptr<Simulation> bed_on_plane(int threads) {
  static Box box;
  static const Particles packing = dense_random_packing(2500, thesis_size_distribution(), 0.6, 7, box);
  Box open_z = box;
  open_z.periodic[2] = false;
  Particles above;
  for (std::size_t k = 0; k < packing.size(); ++k) {
    const double height = packing.position[k].z - box.lo.z;
    if (height > 2e-5) above.add(packing.position[k], std::min(packing.radius[k], height + 1e-6), 1539.0);
  }
  SimulationSettings s;
  s.model = ContactModelKind::luding;
  s.dt = 1e-7;
  s.skin = 5e-6; // a rebuild every ~15 steps
  s.gravity = {0, 0, -9.81};
  const ThreadCount team(threads); // prepare() builds the first list
  auto sim = std::make_unique<Simulation>(open_z, s, test::cohesive_materials());
  sim->add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, box.lo.z}, Vec3{0, 0, 1}));
  test::add_moving_particles(*sim, above);
  for (Vec3& v : sim->particles().velocity)
    v.z = -std::abs(v.z); // onto the wall
  sim->prepare();
  return sim;
}

std::size_t wall_touching(const Simulation& sim) {
  std::size_t n = 0;
  for (const ContactHistory& h : sim.wall_slot_history(0))
    n += holds_history(h) ? 1 : 0;
  return n;
}

} // namespace

TEST(RebuildThreads, SimulationRebuildsAreBitwiseTheSameOnAnyThreadCount) {
  std::vector<std::unique_ptr<Simulation>> runs;
  for (int threads : thread_counts)
    runs.push_back(bed_on_plane(threads));
  const Simulation& reference = *runs[0];
  ASSERT_GT(reference.particles().size(), 2u * WallHistories::block); // pools split over the threads
  EXPECT_GT(wall_touching(reference), 50u);
  long compared_builds = 0, builds = reference.neighbour_list().builds;
  std::size_t least_touching = reference.particles().size();
  for (int step = 1; step <= 50; ++step) {
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const ThreadCount team(thread_counts[r]);
      runs[r]->step();
    }
    if (reference.neighbour_list().builds == builds) continue;
    builds = reference.neighbour_list().builds;
    ++compared_builds;
    least_touching = std::min(least_touching, wall_touching(reference));
    for (std::size_t r = 1; r < runs.size(); ++r) {
      const std::string what = std::to_string(thread_counts[r]) + " threads, step " + std::to_string(step);
      ASSERT_EQ(runs[r]->neighbour_list().builds, builds) << what;
      ASSERT_EQ(differing_particles(runs[r]->particles(), reference.particles()), 0u) << what;
      expect_same_list(runs[r]->neighbour_list(), reference.neighbour_list(), what);
      EXPECT_EQ(differing(runs[r]->wall_slot_history(0).dense(), reference.wall_slot_history(0).dense()), 0u)
          << what;
      EXPECT_EQ(runs[r]->wall_history_bytes(), reference.wall_history_bytes()) << what;
    }
  }
  EXPECT_GE(compared_builds, 3);
  EXPECT_GT(least_touching, 15u);
  std::size_t carried = 0;
  for (const PackedHistory& h : reference.neighbour_list().history)
    carried += holds_history(h) ? 1 : 0;
  EXPECT_GT(carried, 1000u);
}
