#include "dosator/contact_runner.hpp"

#include <gtest/gtest.h>

TEST(Smoke, HertzWallBounce) {
  dosator::ContactCase c;
  c.hertz.restitution = 1.0;
  c.hertz.bond_number = 0.0;
  c.dt = 1e-9;
  c.duration = 3e-5; // analytic t_c = 2.12e-5 s
  auto r = dosator::run_contact_case(c, false);
  EXPECT_NEAR(r.rows.back().v_z, 0.1, 1e-6);
}
