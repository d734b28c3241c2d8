// The LIGGGHTS deck of a single-contact case: the numbers it writes are the case's parameters mapped as
// issue 19 states (and LIGGGHTS' sources confirm, liggghts_deck.hpp), read back exactly (%.17g).
#include "dosator/verification/liggghts_deck.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>

namespace dv = dosator::verification;
using dosator::ContactCase;
using dosator::ContactModelKind;
using dosator::PartnerKind;

namespace {
// name -> value of every `fix ... property/global NAME KIND... VALUE` line (the value is the last word)
std::map<std::string, double> properties(const std::string& deck) {
  std::map<std::string, double> out;
  std::istringstream in(deck);
  for (std::string line; std::getline(in, line);) {
    std::istringstream w(line);
    std::string fix, id, group, style, name, last;
    if (!(w >> fix >> id >> group >> style >> name) || fix != "fix" || style != "property/global") continue;
    for (std::string x; w >> x;)
      last = x;
    out[name] = std::strtod(last.c_str(), nullptr);
  }
  return out;
}
// the words of the first line that starts with `prefix`
std::vector<std::string> line_with(const std::string& deck, const std::string& prefix) {
  std::istringstream in(deck);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) {
      std::istringstream w(line);
      std::vector<std::string> v;
      for (std::string x; w >> x;)
        v.push_back(x);
      return v;
    }
  return {};
}
ContactCase luding_case() {
  ContactCase c;
  c.model = ContactModelKind::luding;
  c.luding.k1 = 100;
  c.luding.k2max = 800;
  c.luding.kc = 33;
  c.luding.phi_f = 0.05;
  c.luding.f0 = -1e-5;
  c.luding.restitution = 0.8;
  c.luding.mu_s = 0.8;
  c.luding.mu_d = 0.3;
  c.luding.f_k = 0.8;
  c.luding.f_gamma = 0.2;
  return c;
}
} // namespace

TEST(LiggghtsDeck, LudingMaterialMappedAsTheIssueStates) {
  const ContactCase c = luding_case();
  const auto p = properties(dv::liggghts_deck(c, {"/tmp/x.data", "/tmp/x.dump", {}}));
  // issue 19: LoadingStiffness = k1, UnloadingStiffness = k2max/k1, coefficientAdhesionStiffness = kc/k1,
  // pullOffForce = f0 signed, FluidViscosity = mu_d/mu_s, FrictionViscosity = gamma_t/gamma_n = f_gamma,
  // coeffFrictionStiffness = kt/k1 = f_k
  ASSERT_EQ(p.size(), 10u);
  EXPECT_EQ(p.at("LoadingStiffness"), 100.0);
  EXPECT_EQ(p.at("UnloadingStiffness"), 800.0 / 100.0);
  EXPECT_EQ(p.at("coefficientAdhesionStiffness"), 33.0 / 100.0);
  EXPECT_EQ(p.at("coefficientPlasticityDepth"), 0.05);
  EXPECT_EQ(p.at("pullOffForce"), -1e-5);
  EXPECT_EQ(p.at("coefficientRestitution"), 0.8);
  EXPECT_EQ(p.at("coefficientFriction"), 0.8);
  EXPECT_EQ(p.at("FluidViscosity"), 0.3 / 0.8);
  EXPECT_EQ(p.at("FrictionViscosity"), 0.2);
  EXPECT_EQ(p.at("coeffFrictionStiffness"), 0.8);
}

TEST(LiggghtsDeck, HertzMaterialPerTypeAndPair) {
  ContactCase c;
  c.model = ContactModelKind::hertz;
  c.hertz.youngs_modulus = 4.8e10;
  c.hertz.poisson_ratio = 0.2;
  c.hertz.restitution = 0.5;
  c.hertz.friction = 0.092;
  c.hertz.bond_number = 0;
  const std::string deck = dv::liggghts_deck(c, {"/tmp/x.data", "/tmp/x.dump", {}});
  const auto p = properties(deck);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p.at("youngsModulus"), 4.8e10);
  EXPECT_EQ(p.at("poissonsRatio"), 0.2);
  EXPECT_EQ(p.at("coefficientRestitution"), 0.5);
  EXPECT_EQ(p.at("coefficientFriction"), 0.092);
  EXPECT_EQ(line_with(deck, "fix m1 ").at(5), "peratomtype"); // E and nu per atom type (Eq. 9-10 mix them)
  EXPECT_EQ(line_with(deck, "pair_style").at(3), "hertz");
}

TEST(LiggghtsDeck, SetUpIsTheRunnersGeometryAndMotion) {
  ContactCase c = luding_case();
  c.partner = PartnerKind::particle;
  c.partner_fixed = false;
  c.radius = 8e-5;
  c.partner_radius = 5e-5;
  c.gap = 1e-8;
  c.vz = -0.3;
  c.vx = 0.1;
  c.omega_y = 7.0;
  c.gravity = 9.81;
  c.dt = 1e-8;
  c.duration = 2.5e-6;
  const std::string deck = dv::liggghts_deck(c, {"/tmp/x.data", "/tmp/x.dump", false});
  // mover at gap + R_i + R_j above the partner at the origin (run_contact_case), its velocity and spin
  const dosator::LiggghtsData d = dv::liggghts_case_data(c);
  ASSERT_EQ(d.atoms.size(), 2u);
  EXPECT_TRUE(d.has_velocities);
  const dosator::LiggghtsAtom& m = d.atoms[0];
  EXPECT_EQ(m.id, 1);
  EXPECT_EQ(m.position.z, 1e-8 + 8e-5 + 5e-5);
  EXPECT_EQ(m.position.x, 0.0);
  EXPECT_EQ(m.diameter, 1.6e-4);
  EXPECT_EQ(m.density, c.density);
  EXPECT_EQ(m.velocity.x, 0.1);
  EXPECT_EQ(m.velocity.z, -0.3);
  EXPECT_EQ(m.angular_velocity.y, 7.0);
  const dosator::LiggghtsAtom& q = d.atoms[1];
  EXPECT_EQ(q.id, 2);
  EXPECT_EQ(q.diameter, 1e-4);
  EXPECT_EQ(q.position.z, 0.0);
  EXPECT_EQ(q.velocity.z, 0.0);
  // the box holds the run: both spheres and the mover's travel over the duration
  EXPECT_GT(d.hi.z, m.position.z + c.radius + (0.3 + 0.1 + 7.0 * c.radius) * c.duration);
  EXPECT_LT(d.lo.z, -c.partner_radius - 0.3 * c.duration);
  EXPECT_EQ(line_with(deck, "read_data").at(1), "/tmp/x.data");
  EXPECT_EQ(line_with(deck, "group free").size(), 5u); // both integrated: the partner is free
  EXPECT_EQ(std::strtod(line_with(deck, "fix gravity").at(4).c_str(), nullptr), 9.81);
  EXPECT_EQ(std::strtod(line_with(deck, "timestep").at(1).c_str(), nullptr), 1e-8);
  EXPECT_EQ(line_with(deck, "run").at(1), "250");
  EXPECT_EQ(line_with(deck, "pair_style").back(), "off"); // limitForce off asked for
  EXPECT_TRUE(line_with(deck, "fix floor").empty());      // no wall for a particle partner
}

TEST(LiggghtsDeck, FixedPartnerIsNotIntegratedAndWallHasTheParticlesType) {
  ContactCase c = luding_case();
  c.partner = PartnerKind::particle;
  EXPECT_EQ(line_with(dv::liggghts_deck(c, {"/tmp/x.data", "/tmp/x.dump", {}}), "group free").size(),
            4u); // id 1 only
  c.partner = PartnerKind::wall;
  const auto wall = line_with(dv::liggghts_deck(c, {"/tmp/x.data", "/tmp/x.dump", {}}), "fix floor");
  ASSERT_FALSE(wall.empty());
  EXPECT_EQ(wall.at(wall.size() - 4), "type");
  EXPECT_EQ(wall.at(wall.size() - 3), "1");
  EXPECT_EQ(wall.back(), "0.0");
  // a model setting goes after the wall definition (LIGGGHTS refuses it before 'primitive')
  const auto off = line_with(dv::liggghts_deck(c, {"/tmp/x.data", "/tmp/x.dump", false}), "fix floor");
  EXPECT_EQ(off.at(off.size() - 2), "limitForce");
  EXPECT_EQ(off.back(), "off");
}

TEST(LiggghtsDeck, WhatLiggghtsCannotExpressIsRefusedWithItsReason) {
  ContactCase h;
  h.model = ContactModelKind::hertz;
  h.hertz.bond_number = 400;
  EXPECT_FALSE(dv::liggghts_expressibility(h).expressible);
  EXPECT_NE(dv::liggghts_expressibility(h).reason.find("Bond"), std::string::npos);
  EXPECT_THROW(dv::liggghts_deck(h, {"/tmp/x.data", "/tmp/x.dump", {}}), std::invalid_argument);
  h.hertz.bond_number = 0;
  EXPECT_TRUE(dv::liggghts_expressibility(h).expressible);
  h.hertz.restitution = 0.05; // LIGGGHTS' range check: 0.05 < e <= 1 (Chung & Ooi test 3 has e = 0.05)
  EXPECT_FALSE(dv::liggghts_expressibility(h).expressible);
  EXPECT_NE(dv::liggghts_expressibility(h).reason.find("0.05 < coefficientRestitution"), std::string::npos);
  ContactCase l = luding_case();
  l.luding.slip_variant = dosator::SlipVariant::hold;
  EXPECT_FALSE(dv::liggghts_expressibility(l).expressible);
  EXPECT_NE(dv::liggghts_expressibility(l).reason.find("hold"), std::string::npos);
}

TEST(LiggghtsDeck, DumpPathsLiggghtsWouldSplitAreRefused) {
  const ContactCase c = luding_case();
  for (const char* bad : {"/tmp/a b.dump", "/tmp/a'b.dump", "/tmp/$x.dump", "/tmp/a#b.dump"})
    EXPECT_THROW(dv::liggghts_deck(c, {"/tmp/x.data", bad, {}}), std::invalid_argument) << bad;
  for (const char* bad : {"/tmp/a b.data", "/tmp/a&b.data"})
    EXPECT_THROW(dv::liggghts_deck(c, {bad, "/tmp/x.dump", {}}), std::invalid_argument) << bad;
}
