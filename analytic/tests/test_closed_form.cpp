// Closed forms against each other and against published numbers.
#include "dosator/analytic/closed_form.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace da = dosator::analytic;

TEST(ClosedForm, HertzContactTimeConstant) {
  // 4/5 B(2/5, 1/2) = 2.9432...; NOTES quotes 2.94328 (6 digits, hence 1e-5).
  EXPECT_NEAR(da::hertz_contact_time_constant(), 2.94328, 1e-5);
  // Beta function vs direct quadrature of 2 int (1 - x^2.5)^-1/2: both to ~1e-12, checked to 1e-10.
  EXPECT_NEAR(da::hertz_contact_time_constant_quadrature(), da::hertz_contact_time_constant(), 1e-10);
}

TEST(ClosedForm, ChungOoiTest1GlassSpheres) {
  // Chung & Ooi (2011) test 1: glass R = 10 mm, rho 2800, E 4.8e10, nu 0.2, +-10 m/s: F_max ~ 10.70 kN,
  // t_c ~ 40.4 us. The paper rounds to 3-4 digits: 3e-3 (the tolerance Kratos uses for this test).
  dosator::HertzParameters p;
  p.youngs_modulus = 4.8e10;
  p.poisson_ratio = 0.2;
  const double m = da::sphere_mass(2800.0, 0.01);
  const auto h = da::hertz_elastic_impact(da::effective_youngs(p), da::effective_radius(0.01, 0.01),
                                          da::effective_mass(m, m), 20.0);
  EXPECT_NEAR(h.force_max / 10.70e3, 1.0, 3e-3);
  EXPECT_NEAR(h.contact_time / 40.4e-6, 1.0, 3e-3);
}

TEST(ClosedForm, HertzEquilibriumOverlap) {
  // Brent root vs the explicit ((W - F0)/(4/3 Y sqrt R))^(2/3); Brent runs to 1e-15 in the interval.
  const double a = 4.0 / 3.0 * 1e7 * std::sqrt(1e-4);
  const double d = da::hertz_equilibrium_overlap(1e7, 1e-4, 1e-7, -2e-7);
  EXPECT_NEAR(d / std::pow(3e-7 / a, 2.0 / 3.0), 1.0, 1e-12);
}

TEST(ClosedForm, LudingRestitution) {
  const double k1 = 100, k2max = 800;
  // kc = 0, chi <= 1: e = sqrt(k1/k2) (Luding 2008).
  EXPECT_NEAR(da::luding_restitution(0.5, k1, k2max, 0.0), std::sqrt(k1 / 450.0), 1e-15);
  // The two branches of the formula meet at chi = 1 (with and without kc).
  for (double kc : {0.0, 33.0, 100.0}) {
    EXPECT_NEAR(da::luding_restitution(1.0, k1, k2max, kc), da::luding_restitution(1.0 + 1e-12, k1, k2max, kc),
                1e-9);
  }
  // Large kc: e^2 < 0, the pair sticks.
  EXPECT_EQ(da::luding_restitution(1.0, k1, k2max, 500.0), 0.0);
  // chi -> infinity: elastic beyond the plastic limit, e -> 1.
  EXPECT_NEAR(da::luding_restitution(1e6, k1, k2max, 33.0), 1.0, 1e-10);
}

TEST(ClosedForm, LinearSpringDashpotAndLudingDamping) {
  // Eq. 20 is built so that the linear spring-dashpot gives back e: exact up to rounding.
  const double m = 1e-8, k = 100.0;
  for (double e : {0.1, 0.5, 0.9}) {
    const auto l = da::linear_spring_dashpot(k, da::luding_damping(k, m, e), m);
    EXPECT_NEAR(l.restitution, e, 1e-13);
  }
  EXPECT_NEAR(da::linear_spring_dashpot(k, 0.0, m).contact_time, M_PI * std::sqrt(m / k), 1e-20);
}

TEST(ClosedForm, SlidingSphereAndObliqueImpact) {
  const auto s = da::sliding_sphere(1.0, 0.5, 9.81, 0.01, 10.0);
  EXPECT_DOUBLE_EQ(s.u, 5.0 / 7.0);
  EXPECT_NEAR(s.omega * 0.01, s.u, 1e-14); // rolling after t_s
  EXPECT_DOUBLE_EQ(s.t_s, 2.0 / (7.0 * 0.5 * 9.81));
  const auto o = da::gross_sliding_impact(1.0, -0.1, 0.1, 1.0, 1e-4);
  EXPECT_TRUE(o.gross_sliding);
  EXPECT_DOUBLE_EQ(o.vx_after, 1.0 - 0.02);
  EXPECT_DOUBLE_EQ(o.omega_after, 2.5 * 0.02 / 1e-4);
  EXPECT_FALSE(da::gross_sliding_impact(0.05, -0.1, 0.1, 1.0, 1e-4).gross_sliding);
}
