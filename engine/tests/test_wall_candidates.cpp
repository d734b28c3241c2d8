// The wall loop's candidate lists (core/wall_candidates.hpp): a wall that translates is tested only
// against the particles it may reach before its list is made again. Protected here: the lists change
// nothing (bitwise the same state as testing every particle every step, which a wall reporting no
// translation still gets), also while the wall travels many skins between two rebuilds of the pair list,
// and the plane's bounding test is exactly its contact test.
#include "packing_fixture.hpp"

#include "dosator/core/simulation.hpp"
#include "dosator/process/motion.hpp"
#include "dosator/process/packing.hpp"
#include "dosator/process/tube.hpp"

#include <gtest/gtest.h>

#include <memory>

using namespace dosator;

namespace {

// Another wall as it is, except that it reports no translation: the wall loop then tests every particle
// every step (the loop as it was before the lists).
class Untranslated final : public Wall {
public:
  explicit Untranslated(std::unique_ptr<Wall> inner) : inner_(std::move(inner)) {
    material = inner_->material;
    name = inner_->name;
  }
  int max_contacts() const override { return inner_->max_contacts(); }
  bool may_touch(const Vec3& c, double r) const override { return inner_->may_touch(c, r); }
  bool contact(int slot, const Vec3& c, double r, WallContact& out) const override {
    return inner_->contact(slot, c, r, out);
  }
  void move_to(double t) override { inner_->move_to(t); }
  const Wall& inner() const { return *inner_; }

private:
  std::unique_ptr<Wall> inner_;
};

// A dense packing (3,000 spheres, thesis PSD, box periodic in x and y, the fixture's random velocities
// scaled to ~0.1 m/s), a floor starting 0.2 mm below it and rising at 1 m/s (it meets the lowest particles
// after ~2,000 steps), and a dosator tube (d = 0.8 mm, t = 0.2 mm, on the box's axis) whose rim starts
// 0.25 mm above the packing's top and dips at 8 m/s: it travels 1.2 mm in the 3,000 steps below, ~100
// skins of 12.5 um (the default skin of this PSD). The slow particles do not rebuild the pair list until
// the tube pushes them (step ~400), so the tube crosses many times the lists' margin between two rebuilds:
// the case the lists' own re-listing (WallCandidates::stale) is for; without it this test fails at step
// 500 (seen). Inside, the tube touches particles on its rim, both faces and the piston. lists = false wraps
// both walls in Untranslated.
struct Dip {
  std::unique_ptr<Simulation> sim;
  std::size_t floor = 0, tube = 0;
  double z0 = 0.0;
  explicit Dip(bool lists) {
    static Box cube;
    static const Particles packing = dense_random_packing(3000, thesis_size_distribution(), 0.6, 7, cube);
    Box box = cube;
    box.periodic = {true, true, false};
    SimulationSettings s;
    s.model = ContactModelKind::luding;
    s.dt = 5e-8;
    s.threads = 2;
    sim = std::make_unique<Simulation>(box, s, test::cohesive_materials());
    TubeGeometry g;
    g.inner_diameter = 0.8e-3;
    g.wall_thickness = 0.2e-3;
    g.chamber_length = 0.5e-3;
    g.length = 5e-3;
    g.axis_x = 0.5 * (box.lo.x + box.hi.x);
    g.axis_y = 0.5 * (box.lo.y + box.hi.y);
    z0 = box.hi.z + 0.25e-3;
    std::unique_ptr<Wall> plane =
        std::make_unique<PlaneWall>(Vec3{0, 0, box.lo.z - 0.2e-3}, Vec3{0, 0, 1}, Vec3{0, 0, 1.0});
    std::unique_ptr<Wall> dosator = std::make_unique<DosatorTube>(g, constant_speed_motion(8.0, z0, 0.0));
    if (!lists) {
      plane = std::make_unique<Untranslated>(std::move(plane));
      dosator = std::make_unique<Untranslated>(std::move(dosator));
    }
    floor = sim->add_wall(std::move(plane));
    tube = sim->add_wall(std::move(dosator));
    test::add_moving_particles(*sim, packing);
    for (Vec3& v : sim->particles().velocity)
      v = 0.1 * v;
    sim->prepare();
  }
  const DosatorTube& dosator() const {
    const Wall& w = sim->wall(tube);
    const auto* u = dynamic_cast<const Untranslated*>(&w);
    return dynamic_cast<const DosatorTube&>(u != nullptr ? u->inner() : w);
  }
};

// Values whose bits differ between the two runs' walls: slot forces and every particle's slot histories.
std::size_t differing_walls(const Simulation& a, const Simulation& b) {
  std::size_t n = 0;
  for (std::size_t w = 0; w < a.wall_count(); ++w)
    for (int s = 0; s < a.wall(w).max_contacts(); ++s) {
      n += test::differing(a.wall_slot_force(w, s), b.wall_slot_force(w, s));
      for (std::size_t i = 0; i < a.particles().size(); ++i)
        n += test::differing(a.wall_history(w, s, i), b.wall_history(w, s, i));
    }
  return n;
}

} // namespace

TEST(WallCandidates, ListsChangeNothingWhileTheTubeTravelsManySkins) {
  Dip listed(true), every(false);
  std::size_t most_wall_contacts = 0, steps_with_tube_force = 0;
  for (int k = 0; k < 3000; ++k) {
    listed.sim->step();
    every.sim->step();
    most_wall_contacts =
        std::max(most_wall_contacts, listed.sim->contact_count() - listed.sim->pair_contact_count());
    steps_with_tube_force += listed.sim->wall_force(listed.tube) != Vec3{} ? 1 : 0;
    if (k % 500 == 499) {
      ASSERT_EQ(test::differing_state(*listed.sim, *every.sim), 0u) << "step " << k + 1;
      ASSERT_EQ(differing_walls(*listed.sim, *every.sim), 0u) << "step " << k + 1;
      ASSERT_EQ(listed.sim->contact_count(), every.sim->contact_count()) << "step " << k + 1;
    }
  }
  // The case is the one the lists must survive: the tube moved far between rebuilds of the pair list
  // and then touched particles until the end; the floor held a layer.
  const double skin = listed.sim->neighbour_list().skin;
  EXPECT_GT((listed.z0 - listed.dosator().lower_edge()) / skin, 20.0);
  EXPECT_GT(steps_with_tube_force, 2000u);
  EXPECT_GT(most_wall_contacts, 100u);
  EXPECT_NE(listed.sim->wall_force(listed.floor), Vec3{});
}

// The plane's bounding test is its contact test: a particle is skipped exactly when contact() says no,
// also at the edge (overlap = 0, and the smallest positive overlaps).
TEST(WallCandidates, PlaneMayTouchIsExactlyItsContact) {
  const PlaneWall plane({0, 0, 1e-3}, {0, 0, 1});
  const double r = 80e-6;
  const double zs[] = {
      1e-3 + r, std::nextafter(1e-3 + r, 0.0), std::nextafter(1e-3 + r, 1.0), 1e-3, 1e-3 - r, 2e-3, 0.0};
  for (double z : zs) {
    WallContact out;
    const Vec3 c{0.3e-3, -0.2e-3, z};
    EXPECT_EQ(plane.may_touch(c, r), plane.contact(0, c, r, out)) << "z = " << z;
  }
}
