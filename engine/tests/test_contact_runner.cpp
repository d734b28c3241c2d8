// Single-contact runner (the full simulation path: Simulation, kernels, PlaneWall, Verlet integrator)
// against closed forms: Hertz elastic impact (NOTES.md "Hertz elastic impact"), Luding restitution
// (NOTES.md "Luding elasto-plastic", both chi < 1 and chi > 1) and the Hertz damping of NOTES item 1.
// These are the acceptance numbers: the measured errors are printed and recorded as properties.
#include "dosator/process/contact_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>

using namespace dosator;

namespace {

double sphere_mass(double r, double rho) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

void report(const std::string& name, double value) {
  ::testing::Test::RecordProperty(name, std::to_string(value));
  std::cout << "[ acceptance ] " << name << " = " << value << "\n";
}

// Contact duration from a trace that starts touching at t = 0: the last row with delta_n > 0, extended
// to delta_n = 0 with the separation speed (delta_n is clamped at 0 in the trace, so the crossing is
// interpolated with the slope -v_z of the free flight that follows).
double contact_duration(const ContactRunResult& r) {
  std::size_t last = 0;
  bool started = false;
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    if (r.rows[k].delta_n > 0.0) {
      started = true;
      last = k;
    } else if (started) {
      break;
    }
  }
  EXPECT_TRUE(started);
  EXPECT_LT(last + 1, r.rows.size()) << "the run must end after separation";
  const double v_sep = r.rows[last + 1].v_z;
  EXPECT_GT(v_sep, 0.0);
  return r.rows[last].t + r.rows[last].delta_n / v_sep;
}

double max_overlap(const ContactRunResult& r) {
  double m = 0.0;
  for (const ContactTraceRow& row : r.rows) m = std::max(m, row.delta_n);
  return m;
}

} // namespace

// Protects the Hertz law through the whole code path: delta_max = (15 m v^2 / (16 Y* sqrt(R)))^(2/5) and
// t_c = 2.94328 delta_max / v with Y* = Y/(2(1-nu^2)) (wall of the same material), R* = R, m* = m, at
// dt = t_c/1000. Velocity Verlet errors are O((dt/t_c)^2) ~ 1e-6, sampling the maximum O(1e-6): 1e-4.
TEST(ContactRunner, HertzElasticImpactMatchesClosedForm) {
  ContactCase c;
  c.model = ContactModelKind::hertz;
  c.hertz.restitution = 1.0;
  c.hertz.bond_number = 0.0;
  c.vz = -0.1;
  c.gap = 0.0;
  const double v = 0.1, r = c.radius, m = sphere_mass(r, c.density);
  const double nu = c.hertz.poisson_ratio;
  const double y_eff = c.hertz.youngs_modulus / (2.0 * (1.0 - nu * nu));
  const double delta_max = std::pow(15.0 * m * v * v / (16.0 * y_eff * std::sqrt(r)), 0.4);
  // 2.94328 = 2 int_0^1 dx / sqrt(1 - x^(5/2)) = (4/5) B(2/5, 1/2) = 0.8 sqrt(pi) Gamma(2/5) / Gamma(9/10)
  const double constant = 0.8 * std::sqrt(std::numbers::pi) * std::tgamma(0.4) / std::tgamma(0.9);
  EXPECT_NEAR(constant, 2.94328, 1e-5);
  const double t_c = 2.94328 * delta_max / v;
  c.dt = t_c / 1000.0;
  c.duration = 1.2 * t_c;
  c.output_every = 1;
  const ContactRunResult res = run_contact_case(c, false);
  const double err_delta = max_overlap(res) / delta_max - 1.0;
  const double err_tc = contact_duration(res) / t_c - 1.0;
  report("hertz_delta_max_rel_error", err_delta);
  report("hertz_t_c_rel_error", err_tc);
  EXPECT_LT(std::fabs(err_delta), 1e-4);
  EXPECT_LT(std::fabs(err_tc), 1e-4);
  // elastic: the rebound speed equals the impact speed (energy conserved to O(dt^2))
  EXPECT_NEAR(res.rows.back().v_z, v, 1e-4 * v);
}

namespace {

// Undamped, non-cohesive Luding wall impact: returns the rebound ratio |v_z after| / |v_z before|.
double luding_rebound(double vz, double& chi_out) {
  ContactCase c;
  c.model = ContactModelKind::luding;
  c.luding.kc = 0.0;
  c.luding.f0 = 0.0;
  c.luding.restitution = 1.0; // no damping
  c.vz = vz;
  const double m = sphere_mass(c.radius, c.density), k1 = c.luding.k1;
  const double delta_k1 = std::fabs(vz) * std::sqrt(m / k1); // maximum overlap on the k1 branch
  const double plastic_limit = c.luding.k2max / (c.luding.k2max - k1) * c.luding.phi_f * 2.0 * c.radius;
  chi_out = delta_k1 / plastic_limit;
  c.dt = 1e-8;                                                          // ~2000 steps per contact
  c.duration = 2.0 * std::numbers::pi * std::sqrt(m / k1);              // > loading + unloading time
  c.output_every = 100;
  const ContactRunResult res = run_contact_case(c, false);
  EXPECT_EQ(res.rows.back().delta_n, 0.0) << "the particle must have left the wall";
  return std::fabs(res.rows.back().v_z) / std::fabs(vz);
}

} // namespace

// Protects the Luding hysteresis energy balance for chi = delta_max/delta*_max < 1: e = sqrt(k1/k2) with
// k2 = k1 + (k2max - k1) chi (kc = f0 = 0, no damping). dt = 1e-8 is t_c/1250 of the k1 half period:
// O((dt/t_c)^2) plus the O(dt) error of catching delta_max and the branch switch: 1e-4.
TEST(ContactRunner, LudingRestitutionBelowPlasticLimit) {
  double chi = 0;
  const double e = luding_rebound(-0.5, chi);
  ASSERT_GT(chi, 0.2);
  ASSERT_LT(chi, 0.8);
  const double k1 = 100.0, k2 = k1 + (800.0 - k1) * chi;
  const double expected = std::sqrt(k1 / k2);
  const double err = e / expected - 1.0;
  report("luding_chi", chi);
  report("luding_e_expected", expected);
  report("luding_e_rel_error", err);
  EXPECT_LT(std::fabs(err), 1e-4);
}

// Protects the plastic-flow-limit branch through the runner: for chi > 1 loading follows k1 then the
// k2max line and e^2 = 1 - (1 - k1/k2max)/chi^2 (NOTES, kc = 0); same discretisation budget: 1e-4.
TEST(ContactRunner, LudingRestitutionBeyondPlasticLimit) {
  double chi = 0;
  const double e = luding_rebound(-2.0, chi);
  ASSERT_GT(chi, 1.2);
  const double expected = std::sqrt(1.0 - (1.0 - 100.0 / 800.0) / (chi * chi));
  const double err = e / expected - 1.0;
  report("luding_beyond_chi", chi);
  report("luding_beyond_e_rel_error", err);
  EXPECT_LT(std::fabs(err), 1e-4);
}

// Protects NOTES item 1: with the LIGGGHTS Hertz damping and tensile force allowed until delta_n = 0
// (the engine does not clamp) the restitution equals the input e, independent of the impact speed. The
// damping gamma_n ~ delta^(1/4) is not smooth at contact onset, so convergence is below second order
// (measured e/0.5 - 1 = -2.0e-4, -1.2e-4, -3.8e-5 at t_c/500, /1000, /4000): 1e-3 at t_c/1000.
TEST(ContactRunner, HertzDampedRestitutionEqualsInput) {
  for (double v : {0.1, 1.0}) {
    ContactCase c;
    c.model = ContactModelKind::hertz;
    c.hertz.restitution = 0.5;
    c.hertz.bond_number = 0.0;
    c.vz = -v;
    const double m = sphere_mass(c.radius, c.density), nu = c.hertz.poisson_ratio;
    const double y_eff = c.hertz.youngs_modulus / (2.0 * (1.0 - nu * nu));
    const double t_c = 2.94328 * std::pow(15.0 * m * v * v / (16.0 * y_eff * std::sqrt(c.radius)), 0.4) / v;
    c.dt = t_c / 1000.0;
    c.duration = 2.0 * t_c;
    c.output_every = 100;
    const ContactRunResult res = run_contact_case(c, false);
    const double e = res.rows.back().v_z / v;
    report("hertz_e0.5_v" + std::to_string(v) + "_rel_error", e / 0.5 - 1.0);
    EXPECT_NEAR(e, 0.5, 1e-3 * 0.5) << "v = " << v;
  }
}

// Protects the trace format: row 0 is the initial state at t = 0, one row per output_every steps, and the
// f_n column is the contact force (0 before touching, the Hertz spring at the first overlap).
TEST(ContactRunner, TraceRowsAndColumns) {
  ContactCase c;
  c.hertz.restitution = 1.0;
  c.hertz.bond_number = 0.0;
  c.gap = 1e-6;
  c.vz = -0.1;
  c.dt = 1e-8;
  c.duration = 2e-5;
  c.output_every = 10;
  const ContactRunResult res = run_contact_case(c, false);
  ASSERT_EQ(res.rows.size(), 2000u / 10u + 1u);
  EXPECT_EQ(res.rows[0].t, 0.0);
  EXPECT_EQ(res.rows[0].delta_n, 0.0);
  EXPECT_EQ(res.rows[0].f_n, 0.0);
  EXPECT_EQ(res.rows[0].v_z, -0.1);
  EXPECT_NEAR(res.rows[1].t, 10 * 1e-8, 1e-20);
  // the gap of 1 um closes after 1e-5 s (1000 steps): still free at row 99, touching at row 101
  EXPECT_EQ(res.rows[99].delta_n, 0.0);
  EXPECT_GT(res.rows[101].delta_n, 0.0);
  const double d = res.rows[101].delta_n, nu = 0.3;
  const double spring = 4.0 / 3.0 * (25e6 / (2.0 * (1.0 - nu * nu))) * std::sqrt(1e-4) * std::pow(d, 1.5);
  EXPECT_NEAR(res.rows[101].f_n, spring, 1e-12 * spring);
}
