// Hertz normal law (thesis Eq. 7-15, damping of NOTES.md item 1, cohesion of item 2) against values
// derived here from the formulas.
#include "dosator/contact/contact_law.hpp"
#include "kernel_fixture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace dosator;
using namespace dosator::test;

namespace {

// Exact algebra on both sides (pow/sqrt/log are correctly rounded to within 1 ulp, ~10 operations):
// 1e-12 relative leaves 4 orders of margin and is 8+ orders below any formula error.
constexpr double kExact = 1e-12;

constexpr double kRho = 1539.0;

// Eq. 9 and Eq. 10 for materials a and b, written out.
const double kYeff = 1.0 / ((1.0 - 0.3 * 0.3) / 25e6 + (1.0 - 0.25 * 0.25) / 5e7);
const double kGeff = 1.0 / (2.0 * (2.0 - 0.3) * (1.0 + 0.3) / 25e6 + 2.0 * (2.0 - 0.25) * (1.0 + 0.25) / 5e7);

double beta(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

ContactForce evaluate(const HertzPairParameters& pp, double delta, double v_n, double r_eff = kReff) {
  PairKinematics k;
  k.normal = {0, 0, 1};
  k.overlap = delta;
  k.relative_velocity = {0, 0, v_n};
  k.effective_radius = r_eff;
  k.effective_mass = kMeff;
  ContactHistory h;
  return HertzLaw::evaluate(k, pp, h, 1e-8);
}

} // namespace

// Protects Eq. 9-10 mixing, the NOTES item 1 damping prefactor, the Eq. 15 cohesion coefficient and the
// mean/wall rules for e, mu, Bo; exact algebra -> 1e-12.
TEST(HertzParameters, MixingFollowsEq9Eq10) {
  const HertzPairParameters pp = mix_hertz(hertz_material_a(), hertz_material_b(), false, kRho);
  expect_rel(pp.youngs_eff, kYeff, kExact, "Y_eff Eq. 9");
  expect_rel(pp.shear_eff, kGeff, kExact, "G_eff Eq. 10");
  expect_rel(pp.friction, 0.4, kExact, "mean friction");
  // gamma_n = -2 sqrt(5/6) beta sqrt(S_n m), S_n = 2 Y sqrt(R delta) -> prefactor -2 sqrt(5/6) beta sqrt(2 Y)
  expect_rel(pp.normal_damping_factor, -2.0 * std::sqrt(5.0 / 6.0) * beta(0.525) * std::sqrt(2.0 * kYeff),
             kExact, "damping prefactor with mean e = 0.525");
  expect_rel(pp.tangential_damping_ratio, std::sqrt(8.0 * kGeff / (2.0 * kYeff)), kExact, "sqrt(S_t/S_n)");
  expect_rel(pp.cohesion_coefficient, 250.0 * kRho * 9.81 * 4.0 / 3.0 * std::numbers::pi, kExact,
             "Bo rho g 4/3 pi with mean Bo = 250");
  EXPECT_EQ(bond_reference_gravity, 9.81);

  // A wall partner (b) carries its own e, mu and Bo; the moduli still combine both materials.
  const HertzPairParameters pw = mix_hertz(hertz_material_a(), hertz_material_b(), true, kRho);
  expect_rel(pw.youngs_eff, kYeff, kExact, "wall Y_eff");
  expect_rel(pw.friction, 0.3, kExact, "wall friction");
  expect_rel(pw.normal_damping_factor, -2.0 * std::sqrt(5.0 / 6.0) * beta(0.6) * std::sqrt(2.0 * kYeff),
             kExact, "wall damping");
  expect_rel(pw.cohesion_coefficient, 100.0 * kRho * 9.81 * 4.0 / 3.0 * std::numbers::pi, kExact, "wall Bo");

  // beta(e = 1) = 0: no damping
  EXPECT_EQ(restitution_beta(1.0), 0.0);
  expect_rel(restitution_beta(0.5), beta(0.5), kExact, "beta(0.5)");
}

// Protects the elastic spring 4/3 Y_eff sqrt(R_eff) delta^1.5 (Eq. 11 times delta): e = 1, Bo = 0 means
// no damping and no cohesion, so the force is independent of v_n; exact -> 1e-12.
TEST(HertzKernel, ElasticSpring) {
  HertzParameters a = hertz_material_a(), b = hertz_material_b();
  a.restitution = b.restitution = 1.0;
  a.bond_number = b.bond_number = 0.0;
  const HertzPairParameters pp = mix_hertz(a, b, false, kRho);
  for (double delta : {1e-7, 2e-6, 1e-5}) {
    const double spring = 4.0 / 3.0 * kYeff * std::sqrt(kReff) * std::pow(delta, 1.5);
    expect_rel(evaluate(pp, delta, 0.0).normal_force, spring, kExact, "at rest");
    expect_rel(evaluate(pp, delta, -0.7).normal_force, spring, kExact, "approaching, e = 1");
  }
}

// Protects the full normal force F_n = k_n delta - gamma_n v_n + F_0 with the LIGGGHTS damping of NOTES
// item 1 (gamma_n grows as delta^(1/4)) and F_0 = -Bo rho g 4/3 pi R_eff^3; exact -> 1e-12.
TEST(HertzKernel, DampedCohesiveNormalForce) {
  const HertzPairParameters pp = mix_hertz(hertz_material_a(), hertz_material_b(), false, kRho);
  const double f0 = -250.0 * kRho * 9.81 * 4.0 / 3.0 * std::numbers::pi * kReff * kReff * kReff;
  for (double delta : {1e-7, 2e-6, 1e-5})
    for (double v : {-0.4, 0.0, 0.25}) {
      const double s_n = 2.0 * kYeff * std::sqrt(kReff * delta);
      const double gamma_n = -2.0 * std::sqrt(5.0 / 6.0) * beta(0.525) * std::sqrt(s_n * kMeff); // > 0
      ASSERT_GT(gamma_n, 0.0);
      const double spring = 4.0 / 3.0 * kYeff * std::sqrt(kReff) * std::pow(delta, 1.5);
      const ContactForce c = evaluate(pp, delta, v);
      expect_rel(c.normal_force, spring - gamma_n * v + f0, kExact, "F_n");
      EXPECT_EQ(c.force.z, c.normal_force);
    }
}

// Protects NOTES item 2: F_0 uses the reduced sphere R_eff^3, so a sphere at a wall (R_eff = R) has 8
// times the pull-off of two equal spheres (R_eff = R/2); 1e-9 covers the spring subtraction (1e-3 of F_0).
TEST(HertzKernel, CohesionScalesWithReducedSphere) {
  HertzParameters a = hertz_material_a();
  a.restitution = 1.0;
  const HertzPairParameters pp = mix_hertz(a, a, false, kRho), pw = mix_hertz(a, a, true, kRho);
  const double r = 1e-4, delta = 1e-9; // tiny overlap: the spring (~1e-3 of F_0) is subtracted exactly
  const double spring_pair = 4.0 / 3.0 * (25e6 / (2.0 * 0.91)) * std::sqrt(r / 2) * std::pow(delta, 1.5);
  const double spring_wall = 4.0 / 3.0 * (25e6 / (2.0 * 0.91)) * std::sqrt(r) * std::pow(delta, 1.5);
  const double f_pair = evaluate(pp, delta, 0.0, r / 2).normal_force - spring_pair;
  const double f_wall = evaluate(pw, delta, 0.0, r).normal_force - spring_wall;
  const double weight_reduced = kRho * 9.81 * 4.0 / 3.0 * std::numbers::pi * std::pow(r / 2, 3);
  expect_rel(f_pair, -400.0 * weight_reduced, 1e-9, "pair pull-off");
  expect_rel(f_wall / f_pair, 8.0, 1e-9, "wall / pair pull-off");
}

// Protects the cohesion range (hertz.cohesion_range, hertz.hpp): apart by up to s_c the pair feels F_0 alone
// (no spring, no damping, no tangential force, the spring history cleared), beyond it nothing; mixing is the
// mean for two particles and the wall's own value for a wall. Exact: F_0 is one product (1e-12).
TEST(HertzKernel, CohesionRangeActsApartUpToTheRange) {
  HertzParameters a = hertz_material_a(), b = hertz_material_b();
  a.cohesion_range = 2e-6;
  b.cohesion_range = 1e-6;
  const HertzPairParameters pp = mix_hertz(a, b, false, kRho);
  EXPECT_EQ(pp.cohesion_range, 1.5e-6);
  EXPECT_EQ(mix_hertz(a, b, true, kRho).cohesion_range, 1e-6) << "a wall carries its own range";
  EXPECT_EQ(interaction_range(pp), 1.5e-6);
  EXPECT_EQ(interaction_range(LudingPairParameters{}), 0.0) << "Luding acts in contact only";
  const double f0 = -250.0 * kRho * 9.81 * 4.0 / 3.0 * std::numbers::pi * kReff * kReff * kReff;
  for (double gap : {1e-9, 7e-7, 1.5e-6}) // inside, and at the edge (inclusive)
    for (double v : {-0.4, 0.25}) {
      PairKinematics k;
      k.normal = {0, 0, 1};
      k.overlap = -gap;
      k.relative_velocity = {0.3, -0.1, v}; // a tangential part, which must load nothing
      k.effective_radius = kReff;
      k.effective_mass = kMeff;
      ContactHistory h;
      h.spring = {1e-7, 2e-7, 0.0};
      h.sliding = 1;
      const ContactForce c = HertzLaw::evaluate(k, pp, h, 1e-8);
      expect_rel(c.normal_force, f0, kExact, "F_0 apart within the range");
      EXPECT_EQ(c.force.x, 0.0);
      EXPECT_EQ(c.force.y, 0.0);
      EXPECT_EQ(c.tangential.x, 0.0);
      EXPECT_EQ(h.spring.x, 0.0) << "the spring starts afresh at the next contact";
      EXPECT_EQ(h.spring.y, 0.0);
      EXPECT_EQ(h.sliding, 0);
    }
  PairKinematics far;
  far.normal = {0, 0, 1};
  far.overlap = -1.6e-6; // beyond this pair's range (a wider table entry may have kept it in the loop)
  far.effective_radius = kReff;
  far.effective_mass = kMeff;
  ContactHistory h;
  EXPECT_EQ(HertzLaw::evaluate(far, pp, h, 1e-8).normal_force, 0.0);
  // In contact the range changes nothing: the same bits as without it.
  HertzPairParameters p0 = pp;
  p0.cohesion_range = 0.0;
  for (double delta : {1e-9, 2e-6})
    EXPECT_EQ(evaluate(pp, delta, -0.3).normal_force, evaluate(p0, delta, -0.3).normal_force);
}
