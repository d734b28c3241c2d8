// Reading a LAMMPS `dump custom` of a single-contact run back into our runner's rows.
#include "dosator/verification/liggghts_dump.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace dv = dosator::verification;
using dosator::ContactCase;
using dosator::PartnerKind;

namespace {
std::filesystem::path write(const std::string& name, const std::string& text) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p;
}
std::string frame(long step, const std::vector<std::string>& atoms,
                  const std::string& cols = "id x z vx vz omegay fx fz mass") {
  std::string s = "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ATOMS\n" +
                  std::to_string(atoms.size()) +
                  "\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n-1 1\nITEM: ATOMS " + cols + " \n";
  for (const auto& a : atoms)
    s += a + " \n";
  return s;
}
void expect_error(const std::string& name, const std::string& text, const std::string& what) {
  const auto p = write(name, text);
  try {
    dv::read_liggghts_dump(p);
    ADD_FAILURE() << "no error for " << name;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}
} // namespace

TEST(LiggghtsDump, WallRowsHoldContactForcesOnly) {
  ContactCase c;
  c.partner = PartnerKind::wall;
  c.radius = 1e-4;
  c.gravity = 9.81;
  c.dt = 1e-8;
  // step 0 in free flight (f = -m g), step 3 in contact (z = R - 1e-7)
  const auto p = write("wall.dump", frame(0, {"1 0 0.00010001 0.01 -0.1 0 0 -6.13125e-08 6.25e-09"}) +
                                        frame(3, {"1 2e-10 9.99e-05 0.01 -0.05 3 -1e-7 1e-4 6.25e-09"}));
  const auto d = dv::read_liggghts_dump(p);
  ASSERT_EQ(d.frames.size(), 2u);
  const auto rows = dv::liggghts_contact_rows(d, c, p);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].t, 0.0);
  EXPECT_EQ(rows[0].delta_n, 0.0);
  EXPECT_NEAR(rows[0].f_n, 0.0, 1e-22); // -m g + m g: no contact force in free flight
  EXPECT_DOUBLE_EQ(rows[1].t, 3e-8);
  EXPECT_NEAR(rows[1].delta_n, 1e-7, 1e-18);
  EXPECT_DOUBLE_EQ(rows[1].f_n, 1e-4 + 6.25e-09 * 9.81);
  EXPECT_DOUBLE_EQ(rows[1].f_t, -1e-7);
  EXPECT_EQ(rows[1].v_x, 0.01);
  EXPECT_EQ(rows[1].v_z, -0.05);
  EXPECT_EQ(rows[1].omega_y, 3.0);
  EXPECT_TRUE(std::isnan(rows[1].delta_t)); // the spring is not dumped
}

TEST(LiggghtsDump, ParticleRowsProjectOnTheCentreLine) {
  ContactCase c;
  c.partner = PartnerKind::particle;
  c.radius = c.partner_radius = 1.0;
  c.gravity = 0;
  c.dt = 1e-3;
  // centres 1.9 apart along (0.6, 0.8): overlap 0.1; force on 1 = 2 n + 0.5 t, t = (0.8, -0.6)
  const double fx = 2 * 0.6 + 0.5 * 0.8, fz = 2 * 0.8 - 0.5 * 0.6;
  char a[200];
  std::snprintf(a, sizeof a, "1 %.17g %.17g 0 0 0 %.17g %.17g 1", 0.6 * 1.9, 0.8 * 1.9, fx, fz);
  // atoms out of order on purpose: the reader keys them by id
  const auto p = write("pair.dump", frame(0, {"2 0 0 0 0 0 0 0 1", a}));
  const auto rows = dv::liggghts_contact_rows(dv::read_liggghts_dump(p), c, p);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].delta_n, 0.1, 1e-14);
  EXPECT_NEAR(rows[0].f_n, 2.0, 1e-14);
  EXPECT_NEAR(rows[0].f_t, 0.5 * 0.8, 1e-14); // x-component of the tangential force
}

TEST(LiggghtsDump, MalformedDumpsNameFileLineAndReason) {
  const std::string good = "1 0 1 0 0 0 0 0 1";
  expect_error("truncated.dump", frame(0, {good}).substr(0, 60), "truncated");
  expect_error("nan.dump", frame(0, {"1 0 abc 0 0 0 0 0 1"}), "not a finite number: 'abc'");
  expect_error("count.dump", frame(0, {"1 0 1 0 0 0 0 0"}), "expected 9 values");
  expect_error("order.dump", frame(1, {good}) + frame(1, {good}), "do not increase");
  expect_error("columns.dump", frame(0, {good}) + frame(1, {"1 0 1 0 0 0 0 1"}, "id x z vx vz omegay fx fz"),
               "columns changed");
  expect_error("garbage.dump", "hello\n", "expected 'ITEM: TIMESTEP'");
  expect_error("empty.dump", "", "no frame");
}

TEST(LiggghtsDump, MissingAtomOrColumnIsAnError) {
  ContactCase c;
  c.partner = PartnerKind::particle;
  const auto p = write("lost.dump", frame(0, {"1 0 1 0 0 0 0 0 1"})); // the partner left the box
  EXPECT_THROW(dv::liggghts_contact_rows(dv::read_liggghts_dump(p), c, p), std::runtime_error);
  const auto q = write("nomass.dump", frame(0, {"1 0 1 0 0 0 0 0"}, "id x z vx vz omegay fx fz"));
  c.partner = PartnerKind::wall;
  EXPECT_THROW(dv::liggghts_contact_rows(dv::read_liggghts_dump(q), c, q), std::runtime_error);
  EXPECT_THROW(dv::read_liggghts_dump(std::filesystem::path(::testing::TempDir()) / "no-such.dump"),
               std::runtime_error);
}
