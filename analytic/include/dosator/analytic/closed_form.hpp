// Closed-form reference results for single contacts (independent of the engine's kernels).
// Every function names its source: thesis equation, NOTES.md item or paper. SI units throughout.
#pragma once
#include "dosator/contact/hertz.hpp"
#include "dosator/contact/luding.hpp"

namespace dosator::analytic {

// ---- effective quantities -------------------------------------------------------------------

// Eq. 7 (R_eff) and Eq. 8 (m_eff). A wall is r2 = infinity / m2 = infinity: pass r2 <= 0 / m2 <= 0.
double effective_radius(double r1, double r2);
double effective_mass(double m1, double m2);
// Eq. 9 / Eq. 10 with both bodies of the same material (the wall has the particle's material).
double effective_youngs(const HertzParameters& p);
double effective_shear(const HertzParameters& p);
// Solid sphere: m = rho 4/3 pi R^3, I = 2/5 m R^2.
double sphere_mass(double density, double radius);
double sphere_inertia(double density, double radius);

// NOTES item 1 (LIGGGHTS normal_model_hertz.h): beta = ln e / sqrt(ln^2 e + pi^2); 0 for e = 1.
double hertz_beta(double restitution);
// NOTES item 2 / Eq. 15: F_0 = -Bo rho g_ref 4/3 pi R_eff^3 with g_ref = 9.81 (bond_reference_gravity).
double hertz_cohesion_force(double bond_number, double density, double r_eff);
// NOTES item 3 / Eq. 20: gamma_n = sqrt(4 m_eff k1 / (1 + (pi/ln e)^2)); 0 for e = 1.
double luding_damping(double k1, double m_eff, double restitution);
// NOTES item 3 / Eq. 17: delta*_max = k2max/(k2max-k1) phi_f 2 R_eff (infinity when k2max <= k1).
double luding_plastic_limit_overlap(double k1, double k2max, double phi_f, double r_eff);

// ---- Hertz elastic impact (NOTES "Public reference results"; Johnson, Contact Mechanics, 11.1) ----
struct HertzImpact {
  double delta_max;    // (15 m v^2 / (16 Y_eff sqrt(R_eff)))^(2/5)
  double force_max;    // 4/3 Y_eff sqrt(R_eff) delta_max^1.5
  double contact_time; // hertz_contact_time_constant() delta_max / v
};
// `mass` is the inertial mass of the relative motion: m_eff for two free bodies and a wall, the moving
// particle's own mass m_i against a fixed partner particle (its mass enters only the damping).
HertzImpact hertz_elastic_impact(double youngs_eff, double r_eff, double mass, double approach_speed);
// t_c v / delta_max = 2 int_0^1 dx / sqrt(1 - x^(5/2)) = 4/5 B(2/5, 1/2) = 2.94328..., GSL gsl_sf_beta.
double hertz_contact_time_constant();
// The same constant by adaptive quadrature (GSL QAGS, algebraic end-point singularity), a cross-check.
double hertz_contact_time_constant_quadrature();

// Largest overlap of an undamped Hertz impact with a constant cohesion F_0 <= 0 that acts from the
// separation s_c on (the cohesion range, hertz.hpp): energy balance from the range's edge,
// 1/2 m v^2 + |F_0| (s_c + delta) = 8/15 Y_eff sqrt(R_eff) delta^(5/2), solved with GSL Brent.
// `approach_speed` is the speed at which the pair reaches delta_n = -s_c.
double hertz_range_impact_overlap(double youngs_eff, double r_eff, double mass, double approach_speed,
                                  double f0, double range);

// ---- equilibrium overlaps under a static load (weight m g), found with GSL Brent root finding ----
// Hertz: 4/3 Y_eff sqrt(R_eff) delta^1.5 + F_0 = load (F_0 <= 0 is the cohesion of Eq. 15).
double hertz_equilibrium_overlap(double youngs_eff, double r_eff, double load, double f0 = 0.0);
// Luding on the loading branch: k1 delta + f0 = load below delta*, the k2max line beyond it (NOTES 3).
double luding_equilibrium_overlap(const LudingParameters& p, double r_eff, double load);

// ---- linear spring-dashpot (NOTES "Public reference results") ----
struct LinearSpringDashpot {
  double omega;        // sqrt(k/m - eta^2), eta = gamma/(2m)
  double contact_time; // pi/omega
  double restitution;  // exp(-eta t_c)
};
LinearSpringDashpot linear_spring_dashpot(double k, double gamma, double mass);

// ---- Luding elasto-plastic restitution, no damping, f0 = 0 (NOTES "Public reference results") ----
// chi = delta_max/delta*_max with delta_max the overlap the k1 branch alone would reach (v sqrt(m/k1)).
// Returns 0 when e^2 <= 0 (the pair sticks). k2max > k1 required.
double luding_restitution(double chi, double k1, double k2max, double kc);
// chi for an impact at `approach_speed` with inertial mass `mass`.
double luding_chi(double approach_speed, double mass, double k1, double delta_star);

// ---- sphere sliding on a rough floor (NOTES; e.g. Brilliantov & Poeschel, or any dynamics text) ----
struct SlidingSphere {
  double u;       // centre velocity: u0 - mu g t while sliding, 5/7 u0 after
  double omega;   // 5 mu g t / (2 r) while sliding, 5 u0 / (7 r) after (rolling, omega r = u)
  double t_s;     // 2 u0 / (7 mu g)
  double u_final; // 5 u0 / 7
};
// u0 > 0 along +x, no initial spin; omega is the y-spin (rolling towards +x has omega_y > 0).
SlidingSphere sliding_sphere(double u0, double mu, double g, double radius, double t);

// ---- gross-sliding oblique impact on a wall (NOTES; Maw, Barber & Fawcett 1976, Wu et al. 2003) ----
struct ObliqueImpact {
  double vx_after;     // vx - mu (1+e) |vz| sign(v_t)
  double omega_after;  // omega + 5/2 mu (1+e) |vz| sign(v_t) / r
  bool gross_sliding;  // the closed form holds: |v_t| > 7/2 mu (1+e) |vz| (no reversal of the slip)
};
// v_t = vx - r omega is the initial contact-point slip; vz is the normal approach velocity (< 0).
ObliqueImpact gross_sliding_impact(double vx, double vz, double mu, double e, double radius,
                                   double omega = 0.0);

// ---- tangential spring in stick on a resting contact (constant k_t, no damping) ----
// Wall contact, solid sphere: the contact point moves as a harmonic oscillator with the reduced
// tangential mass m_t = 2/7 m (1/m_t = 1/m + R^2/I), v_t(t) = u0 cos(w t), delta_t = u0/w sin(w t),
// w = sqrt(k_t / m_t). Time at which k_t delta_t first reaches `limit_force`; infinity if it never does.
double tangential_stick_frequency(double k_t, double mass);
double tangential_first_slip_time(double k_t, double mass, double u0, double limit_force);

} // namespace dosator::analytic
