// The dosator tube as a wall (dosator_tube.hpp): each contact primitive's overlap and normal, the
// face/edge partition at the convex edges, the concave corner, spheres straddling the wall, motion,
// the chamber test, the ParaView mesh and a resting particle read through Simulation::wall_slot_force.
#include "dosator/process/tube.hpp"
#include "dosator/error.hpp"
#include "dosator/core/simulation.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

using namespace dosator;

namespace {

constexpr double mm = 1e-3;
constexpr double kR = 0.1 * mm; // test sphere radius

// d = 2 mm (r_i = 1 mm), t = 0.3 mm (r_o = 1.3 mm), cl = 2.5 mm, length 20 mm, off-origin axis.
TubeGeometry geometry() {
  TubeGeometry g;
  g.inner_diameter = 2 * mm;
  g.wall_thickness = 0.3 * mm;
  g.chamber_length = 2.5 * mm;
  g.length = 20 * mm;
  g.axis_x = 0.5 * mm;
  g.axis_y = -0.25 * mm;
  return g;
}
constexpr double kZb = 3 * mm; // lower edge of the stationary tube

DosatorTube stationary_tube() { return DosatorTube(geometry(), stationary_motion(kZb)); }

// Radial direction (0.6, 0.8): exact in binary to the last bit of the products used below.
constexpr double kCx = 0.6, kCy = 0.8;
// Point at radius r from the axis along (kCx, kCy), height zeta above the lower edge.
Vec3 at(double r, double zeta, double zb = kZb) {
  const TubeGeometry g = geometry();
  return {g.axis_x + r * kCx, g.axis_y + r * kCy, zb + zeta};
}

// Coordinates of order 1e-3 m carry rounding of ~1e-19 m, so distances are exact to ~1e-18 m. Tolerances:
// 1e-14 of the tube diameter (2e-17 m) for overlaps; 1e-14 for unit-normal components (ratios of such
// distances to distances >= 0.03 mm, i.e. errors of a few 1e-15 at most).
constexpr double kLenTol = 1e-14 * 2 * mm;
constexpr double kDirTol = 1e-14;

struct Hits {
  std::array<bool, DosatorTube::slot_count> touching{};
  std::array<WallContact, DosatorTube::slot_count> contact{};
  int count = 0;
};
Hits hits(const DosatorTube& tube, const Vec3& c, double radius = kR) {
  Hits h;
  for (int s = 0; s < tube.max_contacts(); ++s) {
    h.touching[s] = tube.contact(s, c, radius, h.contact[s]);
    h.count += h.touching[s] ? 1 : 0;
  }
  return h;
}

void expect_contact(const Hits& h, int slot, double overlap, const Vec3& normal, const char* what) {
  ASSERT_TRUE(h.touching[slot]) << what;
  EXPECT_NEAR(h.contact[slot].overlap, overlap, kLenTol) << what;
  EXPECT_NEAR(h.contact[slot].normal.x, normal.x, kDirTol) << what;
  EXPECT_NEAR(h.contact[slot].normal.y, normal.y, kDirTol) << what;
  EXPECT_NEAR(h.contact[slot].normal.z, normal.z, kDirTol) << what;
  EXPECT_NEAR(norm(h.contact[slot].normal), 1.0, 1e-15) << what;
}

} // namespace

// Protects each primitive's distance and normal, one sphere per slot at a hand-computed position, and
// that exactly that slot (and no other) reports it.
TEST(DosatorTube, EachSlotExactOverlapAndNormal) {
  const DosatorTube tube = stationary_tube();
  const double ri = 1 * mm, ro = 1.3 * mm, cl = 2.5 * mm;
  struct Case {
    const char* what;
    Vec3 centre;
    int slot;
    double overlap;
    Vec3 normal;
  };
  const Case cases[] = {
      // inner wall: 0.06 mm inside r_i, mid-chamber
      {"inner wall", at(ri - 0.06 * mm, 1 * mm), DosatorTube::inner_wall, 0.04 * mm, {-kCx, -kCy, 0}},
      // outer wall: 0.05 mm outside r_o, well above the edge
      {"outer wall", at(ro + 0.05 * mm, 5 * mm), DosatorTube::outer_wall, 0.05 * mm, {kCx, kCy, 0}},
      // rim: 0.07 mm below, mid-annulus
      {"rim", at(1.15 * mm, -0.07 * mm), DosatorTube::rim, 0.03 * mm, {0, 0, -1}},
      // piston: 0.08 mm below the face
      {"piston", at(0.5 * mm, cl - 0.08 * mm), DosatorTube::piston, 0.02 * mm, {0, 0, -1}},
      // inner edge: (dr, dz) = (-0.03, -0.04) mm, distance 0.05 mm (3-4-5)
      {"inner edge", at(ri - 0.03 * mm, -0.04 * mm), DosatorTube::inner_edge, 0.05 * mm,
       {-0.6 * kCx, -0.6 * kCy, -0.8}},
      // outer edge: (dr, dz) = (+0.03, -0.04) mm
      {"outer edge", at(ro + 0.03 * mm, -0.04 * mm), DosatorTube::outer_edge, 0.05 * mm,
       {0.6 * kCx, 0.6 * kCy, -0.8}},
  };
  for (const Case& c : cases) {
    const Hits h = hits(tube, c.centre);
    EXPECT_EQ(h.count, 1) << c.what;
    expect_contact(h, c.slot, c.overlap, c.normal, c.what);
    EXPECT_EQ(h.contact[c.slot].surface_velocity, (Vec3{0, 0, 0})) << c.what;
  }
}

// Protects the axis (r = 0): the piston contact is well defined there, and a sphere wider than the bore
// on the axis gets a deterministic inner-wall contact along +x instead of a NaN normal.
TEST(DosatorTube, OnTheAxis) {
  const DosatorTube tube = stationary_tube();
  const TubeGeometry g = geometry();
  const Hits p = hits(tube, {g.axis_x, g.axis_y, kZb + 2.5 * mm - 0.09 * mm});
  EXPECT_EQ(p.count, 1);
  expect_contact(p, DosatorTube::piston, 0.01 * mm, {0, 0, -1}, "piston on axis");
  const Hits w = hits(tube, {g.axis_x, g.axis_y, kZb + 1 * mm}, 1.2 * mm);
  EXPECT_EQ(w.count, 1);
  expect_contact(w, DosatorTube::inner_wall, 0.2 * mm, {-1, 0, 0}, "inner wall on axis");
}

// Protects the face/edge partition: along paths that cross each of the four face/edge boundaries,
// every position gives exactly one contact; at the boundary (+-1e-12 R either side) overlap agrees to
// 1e-12 R and the normal to 1e-10 (the edge normal tilts by eps/distance = 1e-12 R / 0.03 mm ~ 3e-12).
TEST(DosatorTube, ConvexEdgesContinuousAndExclusive) {
  const DosatorTube tube = stationary_tube();
  const double eps = 1e-12 * kR;
  struct Boundary {
    const char* what;
    int face, edge;
    // position as a function of s: s > 0 in the face region, s <= 0 in the edge region
    Vec3 (*path)(double s);
  };
  const Boundary boundaries[] = {
      {"inner wall / inner edge", DosatorTube::inner_wall, DosatorTube::inner_edge,
       [](double s) { return at(1 * mm - 0.03 * mm, s); }},
      {"rim / inner edge", DosatorTube::rim, DosatorTube::inner_edge,
       [](double s) { return at(1 * mm + s, -0.04 * mm); }},
      {"rim / outer edge", DosatorTube::rim, DosatorTube::outer_edge,
       [](double s) { return at(1.3 * mm - s, -0.04 * mm); }},
      {"outer wall / outer edge", DosatorTube::outer_wall, DosatorTube::outer_edge,
       [](double s) { return at(1.3 * mm + 0.03 * mm, s); }},
  };
  for (const Boundary& b : boundaries) {
    const Hits face = hits(tube, b.path(eps));
    const Hits edge = hits(tube, b.path(-eps));
    const Hits on = hits(tube, b.path(0.0));
    EXPECT_EQ(face.count, 1) << b.what;
    EXPECT_EQ(edge.count, 1) << b.what;
    EXPECT_EQ(on.count, 1) << b.what;
    ASSERT_TRUE(face.touching[b.face]) << b.what;
    ASSERT_TRUE(edge.touching[b.edge]) << b.what;
    ASSERT_TRUE(on.touching[b.edge]) << b.what << " (the boundary itself belongs to the edge)";
    const WallContact& f = face.contact[b.face];
    const WallContact& e = edge.contact[b.edge];
    EXPECT_NEAR(f.overlap, e.overlap, 1e-12 * kR) << b.what;
    EXPECT_NEAR(f.overlap, on.contact[b.edge].overlap, 1e-12 * kR) << b.what;
    EXPECT_NEAR(f.normal.x, e.normal.x, 1e-10) << b.what;
    EXPECT_NEAR(f.normal.y, e.normal.y, 1e-10) << b.what;
    EXPECT_NEAR(f.normal.z, e.normal.z, 1e-10) << b.what;
    // Sweep across the boundary: one contact everywhere, overlap 1-Lipschitz in the position.
    double previous = -1.0;
    for (int k = -50; k <= 50; ++k) {
      const double s = k * 0.4e-6; // +-20 um
      const Hits h = hits(tube, b.path(s));
      EXPECT_EQ(h.count, 1) << b.what << ", s = " << s;
      const int slot = s > 0 ? b.face : b.edge;
      ASSERT_TRUE(h.touching[slot]) << b.what << ", s = " << s;
      if (previous >= 0.0) {
        EXPECT_LE(std::fabs(h.contact[slot].overlap - previous), 0.4e-6 * (1 + 1e-9)) << s;
      }
      previous = h.contact[slot].overlap;
    }
  }
}

// Protects the concave corner (r_i, cl): the inner wall and the piston both act, nothing else.
TEST(DosatorTube, ConcaveCornerTouchesWallAndPiston) {
  const DosatorTube tube = stationary_tube();
  const Hits h = hits(tube, at(1 * mm - 0.05 * mm, 2.5 * mm - 0.06 * mm));
  EXPECT_EQ(h.count, 2);
  expect_contact(h, DosatorTube::inner_wall, 0.05 * mm, {-kCx, -kCy, 0}, "corner: inner wall");
  expect_contact(h, DosatorTube::piston, 0.04 * mm, {0, 0, -1}, "corner: piston");
}

// Protects the no-contact cases and the straddling rule: far away, mid-chamber, below the tube, above
// its top, centres inside the wall or the piston (a sphere pushed through) give nothing; a sphere
// reaching through the wall from inside touches only the inner wall, one outside only the outer wall.
TEST(DosatorTube, NoContactAndNoWrongSide) {
  const DosatorTube tube = stationary_tube();
  const TubeGeometry g = geometry();
  EXPECT_EQ(hits(tube, at(5 * mm, 1 * mm)).count, 0) << "far outside";
  EXPECT_EQ(hits(tube, at(0.4 * mm, 1.2 * mm)).count, 0) << "mid chamber";
  EXPECT_EQ(hits(tube, {g.axis_x, g.axis_y, kZb + 1.2 * mm}).count, 0) << "mid chamber on the axis";
  EXPECT_EQ(hits(tube, at(1.15 * mm, -0.2 * mm)).count, 0) << "below the rim";
  EXPECT_EQ(hits(tube, at(1.15 * mm, 21 * mm)).count, 0) << "above the top";
  EXPECT_EQ(hits(tube, at(1.15 * mm, 1 * mm), 0.3 * mm).count, 0) << "centre inside the wall";
  EXPECT_EQ(hits(tube, at(1.15 * mm, -0.01 * mm), 0.01 * mm).count, 0) << "just out of reach of the rim";
  EXPECT_EQ(hits(tube, at(0.3 * mm, 2.6 * mm)).count, 0) << "centre inside the piston";
  EXPECT_EQ(hits(tube, at(1.1 * mm, 2.6 * mm), 0.2 * mm).count, 0) << "centre inside wall above the chamber";
  // From inside, overlapping the wall by more than its thickness: only the inner wall, overlap < R.
  const Hits in = hits(tube, at(0.99 * mm, 1 * mm), 0.5 * mm);
  EXPECT_EQ(in.count, 1);
  expect_contact(in, DosatorTube::inner_wall, 0.49 * mm, {-kCx, -kCy, 0}, "through the wall from inside");
  // Outside, next to the outer wall: only the outer wall.
  const Hits out = hits(tube, at(1.38 * mm, 1 * mm));
  EXPECT_EQ(out.count, 1);
  expect_contact(out, DosatorTube::outer_wall, 0.02 * mm, {kCx, kCy, 0}, "outside");
  // A sphere below the chamber whose cap enters it touches only the inner edge, not the far piston.
  const Hits below = hits(tube, at(0.95 * mm, -0.03 * mm));
  EXPECT_EQ(below.count, 1);
  EXPECT_TRUE(below.touching[DosatorTube::inner_edge]);
}

// Protects in_chamber (strict: r < d/2, lower edge < z < lower edge + cl) and the volumes.
TEST(DosatorTube, ChamberTestAndVolumes) {
  const DosatorTube tube = stationary_tube();
  EXPECT_TRUE(tube.in_chamber(at(0.5 * mm, 1 * mm)));
  EXPECT_TRUE(tube.in_chamber(at(0.999 * mm, 0.001 * mm)));
  EXPECT_TRUE(tube.in_chamber(at(0.0, 2.499 * mm)));
  EXPECT_FALSE(tube.in_chamber(at(1.001 * mm, 1 * mm))) << "in the wall";
  EXPECT_FALSE(tube.in_chamber(at(2 * mm, 1 * mm))) << "outside";
  EXPECT_FALSE(tube.in_chamber(at(0.5 * mm, 2.6 * mm))) << "above the piston face";
  EXPECT_FALSE(tube.in_chamber(at(0.5 * mm, -0.001 * mm))) << "below the lower edge";
  const double area = std::numbers::pi * 1e-6; // pi d^2 / 4, d = 2 mm
  EXPECT_NEAR(tube.piston_area(), area, 1e-15 * area);
  EXPECT_NEAR(tube.chamber_volume(), area * 2.5 * mm, 1e-15 * area * 2.5 * mm);
  EXPECT_EQ(tube.lower_edge(), kZb);
  EXPECT_EQ(tube.inner_radius(), 1 * mm);
  EXPECT_NEAR(tube.outer_radius(), 1.3 * mm, 1e-18);
}

// Protects move_to: the lower edge follows motion.z(t), every slot moves with it, the surface velocity
// is (0, 0, motion.velocity(t)), and in_chamber follows the tube.
TEST(DosatorTube, MoveToMovesEverything) {
  const MotionProfile m = constant_speed_motion(0.1, 6 * mm, 0.6 * mm);
  DosatorTube tube(geometry(), m);
  EXPECT_EQ(tube.lower_edge(), 6 * mm);
  for (double t : {0.0, 0.02, 0.054, 0.07, 0.2}) {
    tube.move_to(t);
    const double zb = m.z(t), v = m.velocity(t);
    EXPECT_EQ(tube.lower_edge(), zb);
    EXPECT_EQ(tube.velocity(), v);
    const Hits r = hits(tube, at(1.15 * mm, -0.07 * mm, zb));
    EXPECT_EQ(r.count, 1);
    expect_contact(r, DosatorTube::rim, 0.03 * mm, {0, 0, -1}, "rim after move");
    EXPECT_EQ(r.contact[DosatorTube::rim].surface_velocity, (Vec3{0, 0, v}));
    const Hits e = hits(tube, at(1.33 * mm, -0.04 * mm, zb));
    expect_contact(e, DosatorTube::outer_edge, 0.05 * mm, {0.6 * kCx, 0.6 * kCy, -0.8}, "edge after move");
    EXPECT_EQ(e.contact[DosatorTube::outer_edge].surface_velocity, (Vec3{0, 0, v}));
    EXPECT_TRUE(tube.in_chamber(at(0.5 * mm, 1 * mm, zb)));
  }
  tube.move_to(0.02); // z = 4 mm, moving down
  EXPECT_FALSE(tube.in_chamber(at(0.5 * mm, 1 * mm, 6 * mm)));
  EXPECT_LT(tube.velocity(), 0.0);
}

// Protects geometry validation: each bad field is named.
TEST(DosatorTube, Validation) {
  const auto fails_naming = [](TubeGeometry g, const char* field) {
    try {
      DosatorTube tube(g, stationary_motion(kZb));
    } catch (const InputError& e) {
      return std::string(e.what()).find(field) != std::string::npos;
    }
    return false;
  };
  TubeGeometry g = geometry();
  g.inner_diameter = 0;
  EXPECT_TRUE(fails_naming(g, "inner_diameter"));
  g = geometry();
  g.wall_thickness = -1e-4;
  EXPECT_TRUE(fails_naming(g, "wall_thickness"));
  g = geometry();
  g.chamber_length = 0;
  EXPECT_TRUE(fails_naming(g, "chamber_length"));
  g = geometry();
  g.length = 2 * mm;
  EXPECT_TRUE(fails_naming(g, "length"));
  g = geometry();
  g.axis_y = NAN;
  EXPECT_TRUE(fails_naming(g, "axis_y"));
  EXPECT_DOUBLE_EQ(TubeGeometry{}.wall_thickness, 0.3e-3);
}

// Protects the ParaView mesh: counts, vertices on the surfaces, every triangle wound with its normal
// pointing out of the solid (into the particle space), and the rim's area equal to the polygonal annulus.
TEST(DosatorTube, SurfaceMesh) {
  const DosatorTube tube = stationary_tube();
  const TubeGeometry g = geometry();
  const int s = 24;
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  tube.surface_mesh(s, v, t);
  ASSERT_EQ(v.size(), static_cast<std::size_t>(4 * s + 1));
  ASSERT_EQ(t.size(), static_cast<std::size_t>(7 * s));
  const auto radius = [&](const Vec3& p) { return std::hypot(p.x - g.axis_x, p.y - g.axis_y); };
  const double ri = 1 * mm, ro = 1.3 * mm, cl = 2.5 * mm;
  int inner = 0, outer = 0, rim = 0, piston = 0;
  double rim_area = 0.0;
  for (const auto& tri : t) {
    for (int k : tri) ASSERT_TRUE(k >= 0 && k < static_cast<int>(v.size()));
    const Vec3 a = v[tri[0]], b = v[tri[1]], c = v[tri[2]];
    const Vec3 n = cross(b - a, c - a);
    const Vec3 centroid = (1.0 / 3.0) * (a + b + c);
    const Vec3 er{centroid.x - g.axis_x, centroid.y - g.axis_y, 0.0};
    const auto all_r = [&](double r) {
      return std::fabs(radius(a) - r) < 1e-15 && std::fabs(radius(b) - r) < 1e-15 && std::fabs(radius(c) - r) < 1e-15;
    };
    if (a.z == kZb && b.z == kZb && c.z == kZb) {
      ++rim;
      EXPECT_LT(n.z, 0.0) << "rim faces down";
      rim_area += 0.5 * norm(n);
    } else if (a.z == kZb + cl && b.z == kZb + cl && c.z == kZb + cl) {
      ++piston;
      EXPECT_LT(n.z, 0.0) << "piston faces down";
    } else if (all_r(ri)) {
      ++inner;
      EXPECT_LT(dot(n, er), 0.0) << "inner cylinder faces the axis";
    } else if (all_r(ro)) {
      ++outer;
      EXPECT_GT(dot(n, er), 0.0) << "outer cylinder faces out";
    } else {
      ADD_FAILURE() << "triangle on no surface";
    }
  }
  EXPECT_EQ(inner, 2 * s);
  EXPECT_EQ(outer, 2 * s);
  EXPECT_EQ(rim, 2 * s);
  EXPECT_EQ(piston, s);
  const double polygon = 0.5 * s * std::sin(2 * std::numbers::pi / s) * (ro * ro - ri * ri);
  EXPECT_NEAR(rim_area, polygon, 1e-12 * polygon);
  for (const Vec3& p : v) EXPECT_TRUE(p.z == kZb || p.z == kZb + cl || p.z == kZb + g.length);
  EXPECT_THROW(tube.surface_mesh(2, v, t), InputError);
}

namespace {

// One Luding particle (default Material) of radius 80 um, gravity reversed (+z) so that it rests against
// a downward-facing tube face; a floor plane at z = 0 as in a dosing run (never touched here).
struct OneParticle {
  Simulation sim;
  std::size_t floor = 0, tube = 0;
  double mass = 0.0;
  explicit OneParticle(const Vec3& x, const MotionProfile& motion = stationary_motion(kZb))
      : sim(open_box(), settings(), {Material{}}) {
    floor = sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
    tube = sim.add_wall(std::make_unique<DosatorTube>(geometry(), motion));
    sim.particles().add(x, 80e-6, Material{}.density);
    mass = sim.particles().mass[0];
  }
  static Box open_box() {
    Box b;
    b.periodic = {false, false, false};
    return b;
  }
  static SimulationSettings settings() {
    SimulationSettings s;
    s.model = ContactModelKind::luding;
    s.dt = 1e-7;
    s.gravity = {0, 0, 9.81};
    s.threads = 1;
    return s;
  }
};

} // namespace

// Protects the tube as an engine wall, slot by slot: a particle pushed by (reversed) gravity against the
// rim, resp. the piston face, settles (Luding damping rate gamma_n / 2m ~ 1.2e4 1/s; the pull-off force
// 1e-5 N, 300 m g, rings down by e^-36 in 3 ms) to rest with the slot force = +m g z (the particle pushes
// the wall up) to 1e-6 relative, all other slots and the floor at zero, and the tube's total = the slot.
TEST(DosatorTube, ParticleAtRestOnRimAndPiston) {
  struct Case {
    const char* what;
    Vec3 start;
    int slot;
  };
  const Case cases[] = {{"rim", at(1.15 * mm, -80e-6 - 1e-7), DosatorTube::rim},
                        {"piston", at(0.4 * mm, 2.5 * mm - 80e-6 - 1e-7), DosatorTube::piston}};
  for (const Case& c : cases) {
    OneParticle p(c.start);
    p.sim.run(30000);
    const double mg = p.mass * 9.81;
    const Vec3 f = p.sim.wall_slot_force(p.tube, c.slot);
    EXPECT_NEAR(f.z, mg, 1e-6 * mg) << c.what;
    EXPECT_NEAR(f.x, 0.0, 1e-9 * mg) << c.what;
    EXPECT_NEAR(f.y, 0.0, 1e-9 * mg) << c.what;
    for (int s = 0; s < DosatorTube::slot_count; ++s)
      if (s != c.slot) {
        EXPECT_EQ(p.sim.wall_slot_force(p.tube, s), (Vec3{0, 0, 0})) << c.what << " slot " << s;
      }
    EXPECT_EQ(p.sim.wall_force(p.floor), (Vec3{0, 0, 0})) << c.what;
    EXPECT_NEAR(p.sim.wall_force(p.tube).z, mg, 1e-6 * mg) << c.what;
    EXPECT_LT(norm(p.sim.particles().velocity[0]), 1e-9) << c.what;
  }
}

// Protects the Simulation driving the tube: after n steps the lower edge is at motion.z(n dt).
TEST(DosatorTube, SimulationMovesTheTube) {
  const MotionProfile m = sinusoidal_motion(2500, 6 * mm, 0.6 * mm);
  OneParticle p(at(5 * mm, 0.0, 10 * mm), m);
  p.sim.run(1000);
  const auto& tube = dynamic_cast<const DosatorTube&>(p.sim.wall(p.tube));
  EXPECT_EQ(tube.lower_edge(), m.z(p.sim.time()));
  EXPECT_EQ(tube.velocity(), m.velocity(p.sim.time()));
  EXPECT_LT(tube.lower_edge(), 6 * mm);
}
