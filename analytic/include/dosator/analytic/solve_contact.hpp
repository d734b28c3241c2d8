// Reference solution of one single-contact case (dosator/contact_case.hpp) by SUNDIALS CVODE with root
// functions for every event. Independent of the engine's kernels: each law is re-derived here from the
// thesis (Sections 2.2-2.3) and NOTES.md items 1-4, and integrated in continuous time.
//
// Geometry and conventions (the same as `dosator contact`): the moving sphere i starts on the z axis at
// height gap + R_i (wall at z = 0) or gap + R_i + R_j (partner centred at the origin); motion stays in the
// x-z plane (spin about y). n points from the partner to i, delta_n = R_i + R_j - distance, v_n = (v_i -
// v_j).n, contact-point velocity v_i - v_j - (R_i w_i + R_j w_j) x n, torque -R n x F_t. The tangential
// spring is a scalar along t = (n_z, 0, -n_x) (for a wall t = +x): in the x-z plane the tangent plane
// restricted to the motion is one-dimensional, and d(xi)/dt = v_t . t is the continuous-time limit of
// "xi += v_t dt, projected onto the tangent plane".
//
// Continuous-time reading of the discrete laws (documented choices):
//  * Hertz (Eq. 1, 11-12, NOTES 1-2): tensile force not clamped, contact ends at delta_n = 0; F_0 only
//    while delta_n > 0, or, with a cohesion range s_c > 0, while delta_n >= -s_c (F_0 alone while apart:
//    a discrete state switched at the roots delta_n = -s_c, events range_start / range_end).
//    Coulomb: F_C = |k_n delta - gamma_n v_n|; at the limit the spring is held at
//    mu F_C / k_t ("slip" state) while it would grow beyond it, and sticks again at the root of
//    sigma v_t - d(mu F_C/k_t)/dt.
//  * Luding (NOTES 3): the branch (loading k1, un/reloading k2(delta_max), beyond the plastic flow limit
//    = the k2max line through delta*, cohesive line -kc delta) and delta_max are discrete states switched
//    only at roots. On the cohesive line LIGGGHTS resets delta_max := (k2 + kc)/(k2 - k1) delta each step;
//    its continuous limit is the fixed point of that map, a x^2 - a delta x - (k1 + kc) delta = 0 with
//    a = (k2max - k1)/delta*, applied when the overlap starts to grow again (event delta_max_reset).
//    k2max <= k1 means no plasticity (delta* = infinity, purely linear k1 spring).
//  * Luding tangential (NOTES 4): at k_t |xi| = mu_s F_C, SlipVariant::liggghts resets the spring to
//    mu_d F_C / k_t and it regrows at once (an instantaneous event: in continuous time the force saw-tooths
//    between mu_d and mu_s F_C); SlipVariant::hold (or mu_d == mu_s) keeps it in the slip state at the
//    mu_d level as for Hertz.
//  * partner_fixed: the partner never moves; its mass enters m_eff (damping) only, i moves with F / m_i.
#pragma once
#include "dosator/process/contact_case.hpp"

#include <string_view>
#include <vector>

namespace dosator::analytic {

enum class LudingBranch { none, loading, unloading, plastic, cohesive };
enum class TangentialState { none, stick, slip };
enum class EventKind {
  contact_start,
  contact_end,
  range_start,     // delta_n rises through -s_c (Hertz cohesion range): F_0 switches on while apart
  range_end,       // delta_n falls through -s_c: F_0 switches off
  overlap_maximum, // d(delta_n)/dt = 0 from + to - (a turning point; no state change for Hertz)
  luding_branch,   // from/to: LudingBranch
  delta_max_reset, // leaving the cohesive line (delta_max from the fixed point), always with luding_branch
  stick_to_slip,   // for the LIGGGHTS Luding variant: the instantaneous spring reset
  slip_to_stick
};
std::string_view to_string(LudingBranch b);
std::string_view to_string(TangentialState s);
std::string_view to_string(EventKind k);

struct Event {
  double t = 0.0;
  EventKind kind = EventKind::contact_start;
  LudingBranch from = LudingBranch::none; // luding_branch only
  LudingBranch to = LudingBranch::none;
  double delta_n = 0.0;   // overlap at the event
  double delta_max = 0.0; // Luding history after the event
  double v_n = 0.0;       // relative normal velocity (negative approaching)
  double v_t = 0.0;       // contact-point tangential velocity along t
  double f_n = 0.0;       // normal contact force (scalar along n) after the event
  double f_t_before = 0.0, f_t_after = 0.0; // tangential force along t before/after the event
};

// One trace row, the engine's columns (delta_t, f_t: x-components; f_n: z-component of the normal
// contact force on the moving particle; contact forces only) plus the partner's velocities.
struct Sample {
  double t, delta_n, f_n, v_z, delta_t, f_t, v_x, omega_y;
  double partner_v_z, partner_v_x, partner_omega_y;
};

struct Summary {
  int contacts = 0;                  // number of contact_start events (+1 if in contact at t = 0)
  double first_contact_start = -1.0; // -1: none
  double first_contact_end = -1.0;   // -1: contact never ended
  double contact_duration = 0.0;     // first contact, end - start
  double max_overlap = 0.0;          // over the whole run (turning points and samples)
  double force_at_max_overlap = 0.0; // normal force at that turning point
  double max_normal_force = 0.0;     // over samples and events
  double v_n_before = 0.0, v_n_after = 0.0; // relative normal velocity at first start / end
  double restitution = 0.0;          // -v_n_after / v_n_before (0 if the contact did not end)
  double v_z_after = 0.0, v_x_after = 0.0, omega_y_after = 0.0; // moving particle at first end
  bool in_contact_at_end = false;
  long rhs_evaluations = 0, steps = 0;
};

struct Trace {
  std::vector<Sample> samples; // t = k dt output_every, k = 0, 1, ... while t <= duration
  std::vector<Event> events;
  Summary summary;
};

struct SolveOptions {
  double rtol = 1e-10;
  double atol_factor = 1e-12; // absolute tolerance = factor * (overlap scale | velocity scale | ...)
  bool bdf = false;           // default Adams-Moulton (non-stiff oscillator); BDF on request
  long max_steps = 10'000'000;
  long max_events = 200'000;  // guard against Zeno-like event cascades (LIGGGHTS slip variant)
  bool record_overlap_maxima = true;
};

// Throws std::runtime_error on a CVODE failure or when max_events is exceeded.
Trace solve_contact(const ContactCase& c, const SolveOptions& opt = {});

// Gap (negative: initial overlap) at which the moving particle rests on its partner (wall or fixed
// particle) under c.gravity and the case's cohesion, found with GSL root finding (closed_form.hpp).
double equilibrium_gap(const ContactCase& c);

} // namespace dosator::analytic
