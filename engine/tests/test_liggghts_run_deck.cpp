// The pieces of an exported LIGGGHTS deck (process/liggghts_deck.hpp): the tube's STL meshes, the material
// tables and the motion formulas.
#include "dosator/io/stl_file.hpp"
#include "dosator/process/liggghts_deck.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

namespace dosator {
namespace {

using test::thrown;

TubeGeometry ci_run1_tube() { // validation/runs/ci/run01_luding.toml in a 4 mm box
  TubeGeometry g;
  g.inner_diameter = 1.9e-3;
  g.wall_thickness = 0.3e-3;
  g.chamber_length = 1.25e-3;
  g.length = 3.4e-3;
  g.axis_x = g.axis_y = 2e-3;
  return g;
}

double facet_area(const StlFacet& f) {
  return 0.5 * norm(cross(f.vertices[1] - f.vertices[0], f.vertices[2] - f.vertices[0]));
}

Vec3 centroid(const StlFacet& f) {
  return (1.0 / 3.0) * (f.vertices[0] + f.vertices[1] + f.vertices[2]);
}

TEST(LiggghtsTubeMesh, PolygonSidesKeepTheAreaErrorBelowTheBound) {
  // 1 - sin(x)/x ~ x^2/6 with x = 2 pi/N: below 1e-3 from N > 2 pi / sqrt(6e-3) = 81.1 on.
  EXPECT_EQ(polygon_sides(1e-3), 82);
  EXPECT_LT(polygon_area_error(82), 1e-3);
  EXPECT_GE(polygon_area_error(81), 1e-3);
  // The piston disk's facets cover the polygon: its area against pi r^2 is the stated error.
  const TubeGeometry g = ci_run1_tube();
  const TubeMeshes m = tube_meshes(g, 1e-3, 82);
  double area = 0;
  for (const StlFacet& f : m.piston.facets)
    area += facet_area(f);
  const double circle = std::numbers::pi * 0.25 * g.inner_diameter * g.inner_diameter;
  EXPECT_NEAR(1.0 - area / circle, m.area_error, 1e-12); // sums of 82 rounded areas
  EXPECT_LT(1.0 - area / circle, 1e-3);
}

TEST(LiggghtsTubeMesh, SurfacesCloseExceptTheOpenTopAndAreWoundConsistently) {
  const TubeMeshes m = tube_meshes(ci_run1_tube(), 1e-3, 82);
  // Directed edges of all four meshes: an edge shared by two facets is walked once each way when the
  // windings agree (consistent normals), and every edge but the outer wall's top ring is shared.
  using Point = std::tuple<double, double, double>;
  const auto key = [](const Vec3& v) { return Point{v.x, v.y, v.z}; };
  std::map<std::pair<Point, Point>, int> directed;
  for (const StlSolid* s : {&m.inner_wall, &m.outer_wall, &m.rim, &m.piston})
    for (const StlFacet& f : s->facets)
      for (int k = 0; k < 3; ++k)
        ++directed[{key(f.vertices[static_cast<std::size_t>(k)]),
                    key(f.vertices[static_cast<std::size_t>((k + 1) % 3)])}];
  const double top = 1e-3 + ci_run1_tube().length;
  int open = 0;
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "an edge walked twice the same way: inconsistent winding";
    if (directed.count({edge.second, edge.first}) == 0) {
      ++open;
      EXPECT_EQ(std::get<2>(edge.first), top);
      EXPECT_EQ(std::get<2>(edge.second), top);
    }
  }
  EXPECT_EQ(open, 82); // the outer wall's top ring (the tube's top end has no contact in dosator either)
}

TEST(LiggghtsTubeMesh, NormalsPointIntoTheParticlesSpace) {
  const TubeGeometry g = ci_run1_tube();
  const TubeMeshes m = tube_meshes(g, 1e-3, 82);
  const auto radial = [&](const Vec3& p) { return Vec3{p.x - g.axis_x, p.y - g.axis_y, 0.0}; };
  for (const StlSolid* s : {&m.inner_wall, &m.outer_wall, &m.rim, &m.piston})
    for (const StlFacet& f : s->facets) {
      // The stored normal is the winding's (right-hand rule), of unit length.
      const Vec3 n = cross(f.vertices[1] - f.vertices[0], f.vertices[2] - f.vertices[0]);
      EXPECT_NEAR(dot(f.normal, n) / norm(n), 1.0, 1e-12) << s->name;
      const Vec3 out = radial(centroid(f));
      if (s == &m.inner_wall) {
        EXPECT_LT(dot(f.normal, out), 0.0); // towards the axis: the chamber
      } else if (s == &m.outer_wall) {
        EXPECT_GT(dot(f.normal, out), 0.0); // outwards: the bed around the tube
      } else {
        EXPECT_NEAR(f.normal.z, -1.0, 1e-15) << s->name; // rim and piston face down
      }
    }
  // Vertices on the true circles (inscribed polygons): r_i for the inner wall.
  for (const StlFacet& f : m.inner_wall.facets)
    for (const Vec3& v : f.vertices)
      EXPECT_NEAR(norm(radial(v)), 0.95e-3, 1e-15);
}

class StlFile : public test::ScratchDirTest {};

TEST_F(StlFile, RoundTripsAndRefusesMalformedFiles) {
  const TubeMeshes m = tube_meshes(ci_run1_tube(), 1e-3, 5);
  write_stl(dir / "rim.stl", m.rim);
  const StlSolid back = read_stl(dir / "rim.stl");
  EXPECT_EQ(back.name, "rim");
  ASSERT_EQ(back.facets.size(), m.rim.facets.size());
  for (std::size_t k = 0; k < back.facets.size(); ++k) {
    EXPECT_EQ(back.facets[k].normal, m.rim.facets[k].normal);
    EXPECT_EQ(back.facets[k].vertices, m.rim.facets[k].vertices); // %.17g
  }
  test::spit(dir / "bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 abc\n");
  EXPECT_NE(thrown([&] { read_stl(dir / "bad.stl"); }).find("bad.stl:4: 'abc' is not a number"),
            std::string::npos);
  test::spit(dir / "short.stl", "solid x\nfacet normal 0 0 1\nouter loop\n");
  EXPECT_NE(thrown([&] { read_stl(dir / "short.stl"); }).find("short.stl:3: the file ends"),
            std::string::npos);
}

// ---- materials --------------------------------------------------------------------------------------------

MaterialSet distinct_luding() {
  MaterialSet m;
  m.model = ContactModelKind::luding;
  m.source = "run.toml";
  m.particles.luding = {100.0, 800.0, 33.0, 0.05, -1e-5, 0.8, 0.8, 0.3, 0.8, 0.2, SlipVariant::liggghts};
  m.floor.luding = {130.0, 700.0, 0.0, 0.07, 0.0, 0.6, 0.5, 0.45, 0.9, 0.1, SlipVariant::liggghts};
  m.tube.luding = {90.0, 1000.0, 10.0, 0.03, -3e-6, 0.7, 0.3, 0.1, 0.7, 0.3, SlipVariant::liggghts};
  return m;
}

void expect_close(double got, double want, const char* what) { // k2max = (k2max/k1) k1: two roundings
  EXPECT_NEAR(got, want, 4e-16 * std::abs(want)) << what;
}

TEST(LiggghtsMaterials, LudingTablesRoundTripThroughTheDeck) {
  const MaterialSet m = distinct_luding();
  const LiggghtsMaterials lm = liggghts_materials(m, HertzCohesion::refuse, 80e-6, 1539.0);
  const std::vector<LiggghtsProperty> back = parse_property_lines(property_lines(lm));
  ASSERT_EQ(back.size(), 10u);
  const LudingParameters* ours[3] = {&m.particles.luding, &m.floor.luding, &m.tube.luding};
  for (int type = 1; type <= 3; ++type) {
    const LudingParameters& want = *ours[type - 1];
    const LudingParameters got = luding_from_properties(back, type);
    expect_close(got.k1, want.k1, "k1");
    expect_close(got.k2max, want.k2max, "k2max");
    expect_close(got.kc, want.kc, "kc");
    expect_close(got.phi_f, want.phi_f, "phi_f");
    expect_close(got.f0, want.f0, "f0");
    expect_close(got.restitution, want.restitution, "restitution");
    expect_close(got.mu_s, want.mu_s, "mu_s");
    expect_close(got.mu_d, want.mu_d, "mu_d");
    expect_close(got.f_k, want.f_k, "f_k");
    expect_close(got.f_gamma, want.f_gamma, "f_gamma");
  }
  // The pair (1,1) LIGGGHTS reads is the particle table, symmetric entries equal.
  for (const LiggghtsProperty& p : back)
    for (int i = 1; i <= 3; ++i)
      for (int j = 1; j <= 3; ++j)
        EXPECT_EQ(p.pair(i, j), p.pair(j, i)) << p.name;
  EXPECT_EQ(lm.options, "limitForce off"); // dosator never clamps (bench/liggghts_contact/README.md)
}

TEST(LiggghtsMaterials, HertzTablesRoundTripToTheSamePairConstants) {
  MaterialSet m;
  m.model = ContactModelKind::hertz;
  m.source = "run.toml";
  m.particles.hertz = {25e6, 0.3, 0.45, 0.5, 0.0};
  m.floor.hertz = {210e9, 0.29, 0.6, 0.3, 0.0};
  m.tube.hertz = {190e9, 0.27, 0.5, 0.2, 0.0};
  const std::vector<LiggghtsProperty> back =
      parse_property_lines(property_lines(liggghts_materials(m, HertzCohesion::refuse, 80e-6, 1539.0)));
  const HertzParameters particle = hertz_from_properties(back, 1);
  EXPECT_EQ(mix_hertz(particle, particle, false, 1539.0),
            mix_hertz(m.particles.hertz, m.particles.hertz, false, 1539.0));
  EXPECT_EQ(mix_hertz(particle, hertz_from_properties(back, 2), true, 1539.0),
            mix_hertz(m.particles.hertz, m.floor.hertz, true, 1539.0));
  EXPECT_EQ(mix_hertz(particle, hertz_from_properties(back, 3), true, 1539.0),
            mix_hertz(m.particles.hertz, m.tube.hertz, true, 1539.0));
}

TEST(LiggghtsMaterials, WhatLiggghtsCannotExpressIsRefusedByKey) {
  MaterialSet m;
  m.model = ContactModelKind::hertz;
  m.source = "run.toml";
  m.particles.hertz.bond_number = 0;
  m.floor.hertz.bond_number = 0;
  m.tube.hertz.bond_number = 250;
  const std::string e = thrown([&] { liggghts_materials(m, HertzCohesion::refuse, 80e-6, 1539.0); });
  EXPECT_NE(e.find("run.toml: tube.hertz.bond_number = 250"), std::string::npos) << e;
  EXPECT_NE(e.find("--hertz-cohesion"), std::string::npos) << e;
  const LiggghtsMaterials none = liggghts_materials(m, HertzCohesion::none, 80e-6, 1539.0);
  EXPECT_THROW(find_property(none.properties, "cohesionEnergyDensity"), std::out_of_range);
  ASSERT_FALSE(none.notes.empty()); // said, not silent
  MaterialSet l = distinct_luding();
  l.floor.luding.slip_variant = SlipVariant::hold;
  EXPECT_NE(thrown([&] {
              liggghts_materials(l, HertzCohesion::refuse, 80e-6, 1539.0);
            }).find("run.toml: floor.luding.slip_variant = \"hold\""),
            std::string::npos);
}

TEST(LiggghtsMaterials, SjkrMatchesTheBondCohesionAtTheRestingOverlap) {
  MaterialSet m;
  m.model = ContactModelKind::hertz;
  m.source = "run.toml";
  m.particles.hertz.bond_number = 400;
  m.floor.hertz.bond_number = 100;
  m.tube.hertz.bond_number = 0;
  const double r = 80e-6, rho = 1539.0;
  const LiggghtsMaterials lm = liggghts_materials(m, HertzCohesion::sjkr, r, rho);
  EXPECT_NE(lm.model.find("cohesion sjkr"), std::string::npos);
  const LiggghtsProperty& k = find_property(lm.properties, "cohesionEnergyDensity");
  // F0 = Bo rho g 4/3 pi R^3 (Eq. 15); SJKR gives k 2 pi R delta; at the delta where they are equal, the
  // Hertz spring 4/3 Y_eff sqrt(R) delta^1.5 (Eq. 11) must carry the same F0.
  const auto check = [&](int type, double bond, double r_eff, const HertzParameters& wall, bool is_wall) {
    const double f0 = bond * rho * 9.81 * 4.0 / 3.0 * std::numbers::pi * r_eff * r_eff * r_eff;
    const double delta = f0 / (k.pair(1, type) * 2.0 * std::numbers::pi * r_eff);
    const double y = mix_hertz(m.particles.hertz, wall, is_wall, rho).youngs_eff;
    EXPECT_NEAR(4.0 / 3.0 * y * std::sqrt(r_eff) * std::pow(delta, 1.5) / f0, 1.0, 1e-12) << type;
  };
  check(1, 400, 0.5 * r, m.particles.hertz, false);
  check(2, 100, r, m.floor.hertz, true);
  EXPECT_EQ(k.pair(1, 3), 0.0); // no cohesion with the tube
}

// A Hertz cohesion range (F0 apart, hertz.cohesion_range) has no LIGGGHTS counterpart: SJKR refuses it by key
// and value; --hertz-cohesion none drops the cohesion with it.
TEST(LiggghtsMaterials, SjkrRefusesACohesionRange) {
  MaterialSet m;
  m.model = ContactModelKind::hertz;
  m.source = "run.toml";
  m.particles.hertz.bond_number = 400;
  m.tube.hertz.cohesion_range = 2.5e-6;
  const std::string e = thrown([&] { liggghts_materials(m, HertzCohesion::sjkr, 80e-6, 1539.0); });
  EXPECT_NE(e.find("run.toml: tube.hertz.cohesion_range = 2.5e-06"), std::string::npos) << e;
  EXPECT_NO_THROW(liggghts_materials(m, HertzCohesion::none, 80e-6, 1539.0));
}

// ---- motion -----------------------------------------------------------------------------------------------

// A small evaluator of LIGGGHTS' formula grammar as the deck uses it (numbers, `time`, + - * /, unary minus,
// sin, cos, < <= > >= giving 1 or 0 and binding less tightly than + and -, parentheses): the test reads the
// formula text, not the code that wrote it.
class Formula {
public:
  Formula(std::string text, double time) : s_(std::move(text)), time_(time) {}
  double value() {
    const double v = comparison();
    EXPECT_EQ(pos_, s_.size()) << "unparsed: " << s_.substr(pos_);
    return v;
  }

private:
  bool eat(const std::string& t) {
    if (s_.compare(pos_, t.size(), t) != 0) return false;
    pos_ += t.size();
    return true;
  }
  double comparison() {
    const double a = sum();
    if (eat("<=")) return a <= sum() ? 1 : 0;
    if (eat(">=")) return a >= sum() ? 1 : 0;
    if (eat("<")) return a < sum() ? 1 : 0;
    if (eat(">")) return a > sum() ? 1 : 0;
    return a;
  }
  double sum() {
    double a = product();
    for (;;) {
      if (eat("+"))
        a += product();
      else if (eat("-"))
        a -= product();
      else
        return a;
    }
  }
  double product() {
    double a = unary();
    for (;;) {
      if (eat("*"))
        a *= unary();
      else if (eat("/"))
        a /= unary();
      else
        return a;
    }
  }
  double unary() {
    if (eat("-")) return -unary();
    if (eat("(")) {
      const double v = comparison();
      EXPECT_TRUE(eat(")"));
      return v;
    }
    if (eat("sin(")) return call(std::sin);
    if (eat("cos(")) return call(std::cos);
    if (eat("time")) return time_;
    std::size_t used = 0;
    const double v = std::stod(s_.substr(pos_), &used);
    pos_ += used;
    return v;
  }
  double call(double (*f)(double)) {
    const double v = f(comparison());
    EXPECT_TRUE(eat(")"));
    return v;
  }
  std::string s_;
  std::size_t pos_ = 0;
  double time_;
};

void expect_formulas_follow(const MotionProfile& m) {
  const std::string v = liggghts_velocity_formula(m), z = liggghts_position_formula(m);
  const double end = m.duration();
  for (int k = 0; k <= 1000; ++k) {
    const double t = 1.1 * end * k / 1000.0; // the whole cycle and rest after it
    // 1e-12 relative to the scale (v_hat or the speed; z0): the same expressions at %.17g constants.
    const double v_scale = std::max(m.v_hat, m.speed);
    EXPECT_NEAR(Formula(v, t).value(), m.velocity(t), 1e-12 * v_scale) << "t = " << t;
    EXPECT_NEAR(Formula(z, t).value(), m.z(t), 1e-12 * m.z0) << "t = " << t;
  }
}

TEST(LiggghtsMotion, SinusoidalFormulasAreEquations26And27) {
  expect_formulas_follow(sinusoidal_motion(2500, 2e-3, 0.6e-3)); // ci run 1: h = 1 mm bed, z0 = h + 1 mm
  expect_formulas_follow(sinusoidal_motion(500, 6e-3, 0.6e-3));  // thesis h = 5 mm, 500 cph
}

TEST(LiggghtsMotion, ConstantSpeedFormulasFollowTheProfile) {
  expect_formulas_follow(constant_speed_motion(0.1, 6e-3, 0.6e-3));
}

} // namespace
} // namespace dosator
