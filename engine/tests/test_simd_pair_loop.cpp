// The SIMD pair loop (pair_kernels.hpp) against the scalar one: every instruction set this CPU runs must
// give bitwise the forces, torques, motion and contact histories of the scalar path, step after step and
// across neighbour-list rebuilds. Both paths run the same ContactLaw template, and IEEE +, -, *, / and sqrt
// are correctly rounded in every unit, so any difference is a bug (an operation reordered, a select that
// does not reproduce its branch, a lane mixed up), not rounding: the comparison is exact. The runs are
// set up so that the lanes meet every branch of the kernels, and the test checks that they did.
#include "dosator/contact/contact_law.hpp"
#include "dosator/core/simulation.hpp"
#include "dosator/error.hpp"
#include "dosator/process/packing.hpp"
#include "packing_fixture.hpp"

#include <gtest/gtest.h>

#include <memory>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

using namespace dosator;
using dosator::test::differing;

namespace {

// The shared cohesive pair (packing_fixture.hpp) with Hertz constants that differ between the materials, so
// that some batches mix pair constants for both laws.
// `range` > 0: Hertz cohesion ranges of range and range / 4 (pair entries of range, 5/8 and 1/4 of it), so
// that the pair loop keeps pairs apart and some lanes lie beyond their own entry's range.
std::vector<Material> materials(SlipVariant variant, double range = 0.0) {
  std::vector<Material> m = test::cohesive_materials(variant);
  m[0].hertz.friction = 0.2;
  m[0].hertz.cohesion_range = range;
  m[1].hertz = m[0].hertz;
  m[1].hertz.youngs_modulus = 40e6;
  m[1].hertz.friction = 0.05;
  m[1].hertz.cohesion_range = 0.25 * range;
  return m;
}

// A dense random packing of 3,000 spheres (thesis PSD) in a periodic box, random materials, velocities
// of ~1 m/s and spins of ~1e4 rad/s: contacts load, unload, slide and separate within a few hundred steps,
// and the list is rebuilt several times.
// only_material >= 0: every particle of that material (one pair table entry: the path's own compactor).
std::unique_ptr<Simulation> packed(ContactModelKind model, SlipVariant variant, PairPath path,
                                   double range = 0.0, int only_material = -1) {
  static Box box;
  static const Particles packing = dense_random_packing(3000, thesis_size_distribution(), 0.6, 7, box);
  SimulationSettings s;
  s.model = model;
  s.dt = 5e-8;
  s.gravity = {0, 0, 0};
  auto sim = std::make_unique<Simulation>(box, s, materials(variant, range));
  sim->set_pair_path(path);
  test::add_moving_particles(*sim, packing, only_material);
  sim->prepare();
  return sim;
}

struct Branches {
  std::size_t sliding = 0, plastic = 0, cohesive = 0, fresh = 0, separated = 0;
  std::size_t in_range = 0, beyond_own_range = 0; // listed pairs apart within the list's / beyond their own
};

// How many listed contacts of `sim` are sliding, beyond the plastic limit (delta_max >= delta*_max), on
// the cohesive line (Luding: the elastic part of the normal force is -kc delta, recomputed with the
// kernel on a copy of the history).
void count_branches(const Simulation& sim, Branches& b) {
  const Particles& p = sim.particles();
  const NeighbourList& list = sim.neighbour_list();
  const auto& mats = sim.materials();
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i)
    for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
      const ContactHistory h = unpack(list.history[e]);
      const std::uint32_t j = list.partner[e];
      b.sliding += h.sliding;
      if (list.reach > 0.0) {
        const double gap = norm(minimum_image(p.position[i] - p.position[j], sim.box().half_length(),
                                              sim.box().full_length())) -
                           (p.radius[i] + p.radius[j]);
        const double own =
            HertzModel::mix(mats[p.material[i]].hertz, mats[p.material[j]].hertz, false, 1539.0)
                .cohesion_range;
        b.in_range += gap > 0.0 && gap < list.reach ? 1 : 0;
        b.beyond_own_range += gap > own && gap < list.reach ? 1 : 0;
      }
      if (sim.settings().model != ContactModelKind::luding) continue;
      const LudingPairParameters pp =
          LudingModel::mix(mats[p.material[i]].luding, mats[p.material[j]].luding, false, 1539.0);
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      if (h.delta_max > 0.0 && h.delta_max >= pp.plastic_limit_factor * r_eff) ++b.plastic;
      const Vec3 d =
          minimum_image(p.position[i] - p.position[j], sim.box().half_length(), sim.box().full_length());
      const double dist = norm(d);
      if (dist >= p.radius[i] + p.radius[j]) continue;
      PairKinematics k = pair_kinematics(d, dist, p.radius[i], p.radius[j], p.mass[i], p.mass[j], Vec3{},
                                         Vec3{}, Vec3{}, Vec3{});
      ContactHistory copy = h;
      TangentialInput t{};
      // v_n = 0: the elastic part plus f0. 1e-9 relative: f0 added and subtracted again (two roundings),
      // far below the distance of any other branch's force from the cohesive line.
      const double elastic = LudingNormal::evaluate(k, 0.0, pp, copy, t) - pp.f0;
      if (std::fabs(elastic + pp.kc * k.overlap) <= 1e-9 * pp.kc * k.overlap) ++b.cohesive;
    }
}

void expect_same_run(ContactModelKind model, SlipVariant variant, PairPath path, double range = 0.0,
                     int only_material = -1) {
  auto scalar = packed(model, variant, PairPath::scalar, range, only_material);
  auto simd = packed(model, variant, path, range, only_material);
  ASSERT_EQ(scalar->pair_loop().path, PairPath::scalar);
  ASSERT_EQ(simd->pair_loop().path, path);
  const std::string what = std::string(to_string(model)) + " on " + simd->pair_loop().description();
  Branches seen;
  const long builds0 = scalar->neighbour_list().builds;
  std::size_t touching_before = scalar->pair_contact_count();
  std::vector<PackedHistory> before;
  long builds_before = 0;
  for (int step = 1; step <= 300; ++step) {
    if (step % 25 == 0) {
      before = scalar->neighbour_list().history;
      builds_before = scalar->neighbour_list().builds;
    }
    scalar->step();
    simd->step();
    if (step % 25 != 0) continue;
    // Contacts that entered this step's evaluation with a zero stored spring (new contacts).
    if (scalar->neighbour_list().builds == builds_before)
      for (std::size_t e = 0; e < before.size(); ++e)
        if (before[e].spring == Vec3{} && !(scalar->neighbour_list().history[e].spring == Vec3{}))
          ++seen.fresh;
    const Particles &a = scalar->particles(), &b = simd->particles();
    ASSERT_EQ(differing(a.force, b.force), 0u) << what << ", step " << step;
    ASSERT_EQ(differing(a.torque, b.torque), 0u) << what << ", step " << step;
    ASSERT_EQ(differing(a.position, b.position), 0u) << what << ", step " << step;
    ASSERT_EQ(differing(a.angular_velocity, b.angular_velocity), 0u) << what << ", step " << step;
    ASSERT_EQ(differing(scalar->neighbour_list().history, simd->neighbour_list().history), 0u)
        << what << ", step " << step;
    ASSERT_EQ(scalar->pair_contact_count(), simd->pair_contact_count()) << what;
    count_branches(*scalar, seen);
    const std::size_t touching = scalar->pair_contact_count();
    seen.separated += touching < touching_before ? touching_before - touching : 0;
    touching_before = touching;
  }
  // The lanes met the edge cases (otherwise the comparison above would prove less than it claims).
  EXPECT_GE(scalar->neighbour_list().builds - builds0, 2) << what << ": rebuilds";
  EXPECT_GT(seen.sliding, 0u) << what;
  EXPECT_GT(seen.separated, 0u) << what;
  if (model == ContactModelKind::luding) {
    EXPECT_GT(seen.plastic, 0u) << what;
    EXPECT_GT(seen.cohesive, 0u) << what;
  }
  EXPECT_GT(seen.fresh, 0u) << what;
  if (range > 0.0) {
    EXPECT_EQ(scalar->neighbour_list().reach, range) << what;
    EXPECT_GT(seen.in_range, 0u) << what << ": pairs apart within the cohesion range";
    EXPECT_GT(seen.beyond_own_range, 0u) << what << ": lanes beyond their own entry's range";
  }
}

std::vector<PairPath> simd_paths() {
  std::vector<PairPath> paths;
  for (PairPath p : available_pair_paths())
    if (p != PairPath::scalar) paths.push_back(p);
  return paths;
}

} // namespace

TEST(SimdPairLoop, LudingIsBitwiseTheScalarLoop) {
  if (simd_paths().empty()) GTEST_SKIP() << "this build and CPU have no SIMD pair loop";
  for (PairPath path : simd_paths())
    expect_same_run(ContactModelKind::luding, SlipVariant::liggghts, path);
}

TEST(SimdPairLoop, LudingHoldVariantIsBitwiseTheScalarLoop) {
  if (simd_paths().empty()) GTEST_SKIP() << "this build and CPU have no SIMD pair loop";
  for (PairPath path : simd_paths())
    expect_same_run(ContactModelKind::luding, SlipVariant::hold, path);
}

TEST(SimdPairLoop, HertzIsBitwiseTheScalarLoop) {
  if (simd_paths().empty()) GTEST_SKIP() << "this build and CPU have no SIMD pair loop";
  for (PairPath path : simd_paths())
    expect_same_run(ContactModelKind::hertz, SlipVariant::liggghts, path);
}

// The cohesion range: pairs apart within reach enter the compacted arrays and the kernels' apart branch.
TEST(SimdPairLoop, HertzCohesionRangeIsBitwiseTheScalarLoop) {
  if (simd_paths().empty()) GTEST_SKIP() << "this build and CPU have no SIMD pair loop";
  for (PairPath path : simd_paths())
    expect_same_run(ContactModelKind::hertz, SlipVariant::liggghts, path, 2e-6);
}

// A bed of one particle material, the second of two (so its pair table entry is not the first): the
// path's own compactor (AVX-512) runs, and the evaluators read the table from that entry.
TEST(SimdPairLoop, OneMaterialIsBitwiseTheScalarLoop) {
  if (simd_paths().empty()) GTEST_SKIP() << "this build and CPU have no SIMD pair loop";
  for (PairPath path : simd_paths()) {
    expect_same_run(ContactModelKind::luding, SlipVariant::liggghts, path, 0.0, 1);
    expect_same_run(ContactModelKind::hertz, SlipVariant::liggghts, path, 2e-6, 1);
  }
}

// The later passes' prefetches: automatic above prefetch_later_bytes of pair data, on and off whatever the
// size; DOSATOR_PREFETCH_LATER names the mode or is rejected by name; a small packing stays below the size.
TEST(SimdPairLoop, PrefetchLaterChoiceAndEnvironment) {
  EXPECT_FALSE(prefetches_later(PrefetchLater::automatic, prefetch_later_bytes));
  EXPECT_TRUE(prefetches_later(PrefetchLater::automatic, prefetch_later_bytes + 1));
  EXPECT_TRUE(prefetches_later(PrefetchLater::on, 0));
  EXPECT_FALSE(prefetches_later(PrefetchLater::off, prefetch_later_bytes * 4));
  EXPECT_EQ(prefetch_later_bytes, std::size_t{64} << 20); // the size bench/RESULTS.md gives reasons for
  // The moving packing (3000 particles, rebuilds and separations within the steps) with and without them:
  // a hint only, so the same bits.
  std::unique_ptr<Simulation> off = packed(ContactModelKind::luding, SlipVariant::liggghts, PairPath::best);
  std::unique_ptr<Simulation> on = packed(ContactModelKind::luding, SlipVariant::liggghts, PairPath::best);
  EXPECT_FALSE(off->prefetches_later()) << "3000 particles are far below 64 MiB";
  on->set_prefetch_later(PrefetchLater::on);
  EXPECT_TRUE(on->prefetches_later());
  off->run(300);
  on->run(300);
  EXPECT_GT(on->neighbour_list().builds, 1u);
  EXPECT_EQ(test::differing_state(*on, *off), 0u);
  ::setenv("DOSATOR_PREFETCH_LATER", "on", 1);
  EXPECT_EQ(prefetch_later_from_environment(), PrefetchLater::on);
  ::setenv("DOSATOR_PREFETCH_LATER", "off", 1);
  EXPECT_EQ(prefetch_later_from_environment(), PrefetchLater::off);
  ::setenv("DOSATOR_PREFETCH_LATER", "", 1);
  EXPECT_EQ(prefetch_later_from_environment(), PrefetchLater::automatic);
  ::setenv("DOSATOR_PREFETCH_LATER", "always", 1);
  try {
    (void)prefetch_later_from_environment();
    ADD_FAILURE() << "DOSATOR_PREFETCH_LATER=always was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("DOSATOR_PREFETCH_LATER = 'always'"), std::string::npos) << e.what();
  }
  ::unsetenv("DOSATOR_PREFETCH_LATER");
}

// The path falls back to what the CPU runs, and DOSATOR_SIMD names a path or is rejected by name.
TEST(SimdPairLoop, PathChoiceAndEnvironment) {
  const std::vector<PairPath> paths = available_pair_paths();
  ASSERT_FALSE(paths.empty());
  EXPECT_EQ(paths.front(), PairPath::scalar);
  EXPECT_EQ(pair_kernels(PairPath::best).path, paths.back());
  EXPECT_EQ(pair_kernels(PairPath::scalar).description(), "scalar");
  for (PairPath p : paths)
    EXPECT_EQ(pair_kernels(p).path, p);
  ::setenv("DOSATOR_SIMD", "off", 1);
  EXPECT_EQ(pair_path_from_environment(), PairPath::scalar);
  ::setenv("DOSATOR_SIMD", "on", 1);
  EXPECT_EQ(pair_path_from_environment(), PairPath::best);
  ::setenv("DOSATOR_SIMD", "avx2", 1);
  EXPECT_EQ(pair_path_from_environment(), PairPath::avx2);
  ::setenv("DOSATOR_SIMD", "fast", 1);
  try {
    (void)pair_path_from_environment();
    ADD_FAILURE() << "DOSATOR_SIMD=fast was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("DOSATOR_SIMD = 'fast'"), std::string::npos) << e.what();
  }
  ::unsetenv("DOSATOR_SIMD");
}
