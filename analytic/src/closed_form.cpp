// Closed-form references; see closed_form.hpp for the source of each formula.
#include "dosator/analytic/closed_form.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_gamma.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace dosator::analytic {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

// Brent root of f on [lo, hi] (f(lo) and f(hi) of opposite sign), GSL gsl_root_fsolver_brent.
double brent(const std::function<double(double)>& f, double lo, double hi) {
  gsl_function F;
  F.function = [](double x, void* p) { return (*static_cast<const std::function<double(double)>*>(p))(x); };
  F.params = const_cast<std::function<double(double)>*>(&f);
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, lo, hi);
  double root = lo;
  for (int iter = 0; iter < 200; ++iter) {
    gsl_root_fsolver_iterate(s);
    root = gsl_root_fsolver_root(s);
    const double a = gsl_root_fsolver_x_lower(s);
    const double b = gsl_root_fsolver_x_upper(s);
    if (gsl_root_test_interval(a, b, 0.0, 1e-15) == GSL_SUCCESS) break;
  }
  gsl_root_fsolver_free(s);
  return root;
}

} // namespace

double effective_radius(double r1, double r2) { return r2 <= 0.0 ? r1 : r1 * r2 / (r1 + r2); } // Eq. 7
double effective_mass(double m1, double m2) { return m2 <= 0.0 ? m1 : m1 * m2 / (m1 + m2); }  // Eq. 8

double effective_youngs(const HertzParameters& p) { // Eq. 9, 1/Y_eff = 2 (1 - nu^2)/Y
  return p.youngs_modulus / (2.0 * (1.0 - p.poisson_ratio * p.poisson_ratio));
}
double effective_shear(const HertzParameters& p) { // Eq. 10, 1/G_eff = 2 * 2 (2 - nu)(1 + nu)/Y
  return p.youngs_modulus / (4.0 * (2.0 - p.poisson_ratio) * (1.0 + p.poisson_ratio));
}

double sphere_mass(double density, double radius) { return density * 4.0 / 3.0 * pi * radius * radius * radius; }
double sphere_inertia(double density, double radius) { return 0.4 * sphere_mass(density, radius) * radius * radius; }

double hertz_beta(double e) { // NOTES item 1
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + pi * pi);
}

double hertz_cohesion_force(double bond_number, double density, double r_eff) { // Eq. 15, NOTES item 2
  return -bond_number * density * bond_reference_gravity * 4.0 / 3.0 * pi * r_eff * r_eff * r_eff;
}

double luding_damping(double k1, double m_eff, double e) { // Eq. 20 with k1 (NOTES item 3)
  if (e >= 1.0) return 0.0;
  const double q = pi / std::log(e);
  return std::sqrt(4.0 * m_eff * k1 / (1.0 + q * q));
}

double luding_plastic_limit_overlap(double k1, double k2max, double phi_f, double r_eff) { // Eq. 17
  if (k2max <= k1) return inf;
  return k2max / (k2max - k1) * phi_f * 2.0 * r_eff;
}

double hertz_contact_time_constant() { return 0.8 * gsl_sf_beta(0.4, 0.5); }

double hertz_contact_time_constant_quadrature() {
  // 2 int_0^1 (1 - x^2.5)^(-1/2) dx: integrable singularity at x = 1, QAGS extrapolates it.
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  gsl_function F;
  F.function = [](double x, void*) { return 1.0 / std::sqrt(1.0 - std::pow(x, 2.5)); };
  F.params = nullptr;
  double result = 0.0;
  double error = 0.0;
  gsl_integration_qags(&F, 0.0, 1.0, 0.0, 1e-13, 1000, w, &result, &error);
  gsl_integration_workspace_free(w);
  return 2.0 * result;
}

HertzImpact hertz_elastic_impact(double youngs_eff, double r_eff, double mass, double v) {
  HertzImpact h{};
  // Energy balance 1/2 m v^2 = 8/15 Y_eff sqrt(R_eff) delta_max^(5/2).
  h.delta_max = std::pow(15.0 * mass * v * v / (16.0 * youngs_eff * std::sqrt(r_eff)), 0.4);
  h.force_max = 4.0 / 3.0 * youngs_eff * std::sqrt(r_eff) * std::pow(h.delta_max, 1.5);
  h.contact_time = hertz_contact_time_constant() * h.delta_max / v;
  return h;
}

double hertz_equilibrium_overlap(double youngs_eff, double r_eff, double load, double f0) {
  // Closed form ((load - f0)/(4/3 Y sqrt R))^(2/3) is the bracket centre; Brent confirms the root of the
  // force balance itself (the form that generalises to other laws).
  const double a = 4.0 / 3.0 * youngs_eff * std::sqrt(r_eff);
  const double net = load - f0;
  if (net <= 0.0) throw std::invalid_argument("hertz_equilibrium_overlap: no compressive load");
  const double guess = std::pow(net / a, 2.0 / 3.0);
  return brent([&](double d) { return a * std::pow(d, 1.5) + f0 - load; }, 0.5 * guess, 2.0 * guess);
}

double hertz_range_impact_overlap(double youngs_eff, double r_eff, double mass, double approach_speed,
                                  double f0, double range) {
  // Work-energy theorem from delta_n = -s_c to the turning point: the Hertz spring stores
  // int_0^d 4/3 Y sqrt(R) x^1.5 dx = 8/15 Y sqrt(R) d^2.5; the constant attraction |F_0| does work over s_c +
  // d.
  const double b = 8.0 / 15.0 * youngs_eff * std::sqrt(r_eff);
  const double pull = std::fabs(f0);
  const double kinetic = 0.5 * mass * approach_speed * approach_speed;
  if (!(kinetic + pull * range > 0.0))
    throw std::invalid_argument("hertz_range_impact_overlap: no energy to store");
  auto balance = [&](double d) { return b * std::pow(d, 2.5) - pull * (range + d) - kinetic; };
  // balance(0) < 0; above hi = max of the roots of b d^2.5 = 2 pull d and of b d^2.5 = 2 (kinetic + pull s_c)
  // it is positive, since there b d^2.5 - pull d >= b d^2.5 / 2 >= kinetic + pull s_c.
  const double hi =
      std::max(std::pow(2.0 * pull / b, 2.0 / 3.0), std::pow(2.0 * (kinetic + pull * range) / b, 0.4));
  return brent(balance, 0.0, 1.000001 * hi);
}

double luding_equilibrium_overlap(const LudingParameters& p, double r_eff, double load) {
  const double ds = luding_plastic_limit_overlap(p.k1, p.k2max, p.phi_f, r_eff);
  const double net = load - p.f0;
  if (net <= 0.0) throw std::invalid_argument("luding_equilibrium_overlap: no compressive load");
  auto f = [&](double d) { // NOTES item 3: loading branch k1 delta, beyond delta* the k2max line
    const double hyst = d < ds ? p.k1 * d : p.k2max * (d - ds) + p.k1 * ds;
    return hyst + p.f0 - load;
  };
  double hi = net / p.k1 * 2.0 + 1e-300;
  return brent(f, 0.0, hi);
}

LinearSpringDashpot linear_spring_dashpot(double k, double gamma, double mass) {
  LinearSpringDashpot l{};
  const double eta = gamma / (2.0 * mass);
  l.omega = std::sqrt(k / mass - eta * eta);
  l.contact_time = pi / l.omega;
  l.restitution = std::exp(-eta * l.contact_time);
  return l;
}

double luding_restitution(double chi, double k1, double k2max, double kc) {
  double e2 = 0.0;
  if (chi <= 1.0) {
    const double k2 = k1 + (k2max - k1) * chi;
    e2 = k1 / k2 - kc * (k2 - k1) * (k2 - k1) / (k1 * k2 * (k2 + kc));
  } else {
    const double r = 1.0 - k1 / k2max;
    e2 = 1.0 - r / (chi * chi) - (kc / k1) * r * r * k2max / (k2max + kc) / (chi * chi);
  }
  return e2 > 0.0 ? std::sqrt(e2) : 0.0;
}

double luding_chi(double approach_speed, double mass, double k1, double delta_star) {
  return approach_speed * std::sqrt(mass / k1) / delta_star;
}

SlidingSphere sliding_sphere(double u0, double mu, double g, double radius, double t) {
  SlidingSphere s{};
  s.t_s = 2.0 * u0 / (7.0 * mu * g);
  s.u_final = 5.0 * u0 / 7.0;
  const double tt = std::min(t, s.t_s);
  s.u = u0 - mu * g * tt;
  s.omega = 5.0 * mu * g * tt / (2.0 * radius);
  return s;
}

ObliqueImpact gross_sliding_impact(double vx, double vz, double mu, double e, double radius, double omega) {
  ObliqueImpact o{};
  const double vt = vx - radius * omega;
  const double sgn = vt >= 0.0 ? 1.0 : -1.0;
  const double impulse = mu * (1.0 + e) * std::abs(vz); // friction impulse per unit mass
  o.vx_after = vx - sgn * impulse;
  o.omega_after = omega + 2.5 * sgn * impulse / radius;
  o.gross_sliding = std::abs(vt) > 3.5 * impulse;
  return o;
}

double tangential_stick_frequency(double k_t, double mass) { return std::sqrt(k_t / (2.0 / 7.0 * mass)); }

double tangential_first_slip_time(double k_t, double mass, double u0, double limit_force) {
  const double w = tangential_stick_frequency(k_t, mass);
  const double amplitude = k_t * std::abs(u0) / w; // max spring force in stick
  if (amplitude <= limit_force) return inf;
  return std::asin(limit_force / amplitude) / w;
}

} // namespace dosator::analytic
