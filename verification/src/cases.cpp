// The case table shared by the gate (tests/) and the report. Parameters: thesis Tables 2-3 (engine
// defaults) for the model cases, NOTES.md "Public reference results" for Chung & Ooi (2011).
#include "dosator/verification/verification.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dosator::verification {

namespace a = dosator::analytic;
using std::numbers::pi;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// ---------------- engine observables (from every-step rows) ----------------
double mass_i(const ContactCase& c) { return a::sphere_mass(c.density, c.radius); }
double mass_j(const ContactCase& c) { return a::sphere_mass(c.density, c.partner_radius); }
bool free_pair(const ContactCase& c) { return c.partner == PartnerKind::particle && !c.partner_fixed; }
double r_eff(const ContactCase& c) {
  return c.partner == PartnerKind::wall ? c.radius : a::effective_radius(c.radius, c.partner_radius);
}
// inertial mass of the relative normal motion (fixed partner: m_i; NOTES / closed_form.hpp)
double inertial_mass(const ContactCase& c) { return free_pair(c) ? a::effective_mass(mass_i(c), mass_j(c)) : mass_i(c); }

// relative normal velocity (head-on, n = +z); free partner from momentum conservation (starts at rest)
double v_n(const ContactCase& c, const ContactTraceRow& r) {
  if (!free_pair(c)) return r.v_z;
  const double q = mass_i(c) / mass_j(c);
  return r.v_z + q * (r.v_z - c.vz);
}

struct Contact {
  long first = -1, last = -1; // rows in contact
  bool ended = false;
};
Contact first_contact(const std::vector<ContactTraceRow>& rows) {
  Contact k;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].delta_n > 0.0) {
      if (k.first < 0) k.first = static_cast<long>(i);
      k.last = static_cast<long>(i);
    } else if (k.first >= 0) {
      k.ended = true;
      break;
    }
  }
  return k;
}
const ContactTraceRow& after(const Run& r) {
  const Contact k = first_contact(r.rows);
  if (!k.ended) throw std::runtime_error("engine: the contact did not end");
  return r.rows[static_cast<std::size_t>(k.last + 1)];
}
double contact_time(const Run& r) {
  const Contact k = first_contact(r.rows);
  if (!k.ended) return inf;
  const ContactTraceRow& s = r.rows[static_cast<std::size_t>(k.first)];
  const ContactTraceRow& e = r.rows[static_cast<std::size_t>(k.last)];
  // the overlap is linear in time at both ends to O(dt^2): extrapolate to delta_n = 0
  const double ts = s.t - s.delta_n / std::max(-v_n(r.c, s), 1e-300);
  const double te = e.t + e.delta_n / std::max(v_n(r.c, e), 1e-300);
  return te - ts;
}
// parabolic peak through the largest sample and its neighbours; returns (offset in steps, peak)
std::pair<double, double> parabola_peak(const std::vector<ContactTraceRow>& rows, double ContactTraceRow::*col,
                                        long lo, long hi) {
  long m = lo;
  for (long i = lo; i <= hi; ++i)
    if (rows[static_cast<std::size_t>(i)].*col > rows[static_cast<std::size_t>(m)].*col) m = i;
  if (m == 0 || m + 1 >= static_cast<long>(rows.size())) return {0.0, rows[static_cast<std::size_t>(m)].*col};
  const double y0 = rows[static_cast<std::size_t>(m - 1)].*col, y1 = rows[static_cast<std::size_t>(m)].*col,
               y2 = rows[static_cast<std::size_t>(m + 1)].*col;
  const double d = y0 - 2 * y1 + y2;
  if (d >= 0.0) return {0.0, y1};
  return {static_cast<double>(m) + 0.5 * (y0 - y2) / d, y1 - (y0 - y2) * (y0 - y2) / (8 * d)};
}
double delta_max(const Run& r) {
  const Contact k = first_contact(r.rows);
  return parabola_peak(r.rows, &ContactTraceRow::delta_n, std::max(k.first, 0L), k.last < 0 ? 0 : k.last).second;
}
double force_max(const Run& r) {
  const Contact k = first_contact(r.rows);
  return parabola_peak(r.rows, &ContactTraceRow::f_n, std::max(k.first, 0L), k.last < 0 ? 0 : k.last).second;
}
double restitution(const Run& r) { return v_n(r.c, after(r)) / -v_n(r.c, r.rows.front()); }
// The relative normal speed at the end of the run over that at its start (both in free flight when the
// run ends beyond a cohesion range).
double exit_speed_ratio(const Run& r) {
  return v_n(r.c, r.rows.back()) / -v_n(r.c, r.rows.front());
}

// ---- force jumps at contact start/end (velocity Verlet = leapfrog v_{n+1/2} = v_{n-1/2} + dt F(x_n)/m)
// A force that jumps by F_J when the contact opens or closes at t* inside a step is integrated as if it
// acted over the whole half-open kick interval [t_n - dt/2, t_n + dt/2) of the first (last) sample x_n in
// contact. With the crossing phase phi = (t_n - t*)/dt at the start, phi' = (t* - t_n)/dt at the end
// (both in [0, 1]), the engine's impulse exceeds the exact one by F_J dt (1/2 - phi) at the start and by
// F_J dt (1/2 - phi') at the end: a first-order error whose coefficient changes sign with the phase,
// which on the grid dt0/2^k moves like a doubling map. The phases are measured from the engine's own
// rows: in free flight before contact delta_n(t_n) = v_in (t_n - t*), and the end extrapolates to
// delta = 0 as contact_time() does.
struct CrossingPhases {
  double start = 0, end = 0, v_in = 0;
};
CrossingPhases crossing_phases(const Run& r) {
  const Contact k = first_contact(r.rows);
  if (k.first < 1 || !k.ended) throw std::runtime_error("engine: no complete contact after free flight");
  const ContactTraceRow& before = r.rows[static_cast<std::size_t>(k.first - 1)];
  const ContactTraceRow& s = r.rows[static_cast<std::size_t>(k.first)];
  const ContactTraceRow& e = r.rows[static_cast<std::size_t>(k.last)];
  CrossingPhases p;
  p.v_in = -v_n(r.c, before);
  p.start = s.delta_n / (p.v_in * r.c.dt);
  p.end = e.delta_n / (std::max(v_n(r.c, e), 1e-300) * r.c.dt);
  return p;
}
// Hertz cohesion, no damping: F_0 (attractive, |F_0| = Bo m_R g) switches on at the start and off at the
// end. The in-contact force (Hertz spring + constant F_0) is conservative, so a change dv of the approach
// speed leaves the contact as the same change of the exit speed (e = 1): the exit speed error is
// |F_0|/m dt (phi_end - phi_start) (attraction adds approach speed at the start, removes exit speed at
// the end). Hence the a priori bound |e - 1| <= |F_0| dt / (m v_in) (|phi_end - phi_start| < 1), and the
// phase-corrected restitution below, whose remaining error is the smooth (reversible) part.
double hertz_f0_over_m(const ContactCase& c) {
  return std::fabs(a::hertz_cohesion_force(c.hertz.bond_number, c.density, r_eff(c))) / inertial_mass(c);
}
double restitution_f0_phase_corrected(const Run& r) {
  const CrossingPhases p = crossing_phases(r);
  return restitution(r) - hertz_f0_over_m(r.c) * r.c.dt * (p.end - p.start) / p.v_in;
}

// max over the common sample times of |engine - reference| / max|reference|
double trace_error(const Run& r, double ContactTraceRow::*ce, double a::Sample::*cr, double t_max = inf) {
  double scale = 0, err = 0;
  for (const auto& s : r.ref.samples) scale = std::max(scale, std::fabs(s.*cr));
  for (std::size_t k = 0; k < r.ref.samples.size(); ++k) {
    const std::size_t i = k * static_cast<std::size_t>(r.stride);
    if (i >= r.rows.size() || r.ref.samples[k].t > t_max) break;
    err = std::max(err, std::fabs(r.rows[i].*ce - r.ref.samples[k].*cr));
  }
  return scale > 0 ? err / scale : err;
}

double slip_velocity(const ContactCase& c, const ContactTraceRow& r) { return r.v_x - c.radius * r.omega_y; }
// first time the contact-point slip velocity reaches zero (gross sliding -> rolling), linear interpolation
double rolling_time(const Run& r) {
  for (std::size_t i = 1; i < r.rows.size(); ++i) {
    const double a0 = slip_velocity(r.c, r.rows[i - 1]), a1 = slip_velocity(r.c, r.rows[i]);
    if (a0 > 0 && a1 <= 0) return r.rows[i - 1].t + a0 / (a0 - a1) * (r.rows[i].t - r.rows[i - 1].t);
  }
  return inf;
}
double vx_at_rolling(const Run& r) {
  for (std::size_t i = 1; i < r.rows.size(); ++i) {
    const double a0 = slip_velocity(r.c, r.rows[i - 1]), a1 = slip_velocity(r.c, r.rows[i]);
    if (a0 > 0 && a1 <= 0) {
      const double w = a0 / (a0 - a1);
      return r.rows[i - 1].v_x + w * (r.rows[i].v_x - r.rows[i - 1].v_x);
    }
  }
  return inf;
}
// End of hold sliding (Luding, slip_variant = hold): the engine keeps the spring at the dynamic level
// l = mu_d F_C / k_t while |xi + v_t dt| > l(t + dt), i.e. while sigma v_t > dl/dt; CVODE's slip_to_stick
// root is the same condition in continuous time (solve_contact.cpp, G_TANG in slip). Evaluated from the
// rows: F_C = |F_n + kc delta - f0| (Eq. 21; f_n is the normal force), dl/dt by central differences, and
// the contact-point slip velocity v_t = v.t - R_i omega_y with the normal of the current position: on a
// wall n = z; on the fixed sphere at the origin n = (x, z)/(R_i + R_j - delta), x = int v_x dt
// (trapezoid, O(dt^2)). On a sphere neither v_x - R omega (tilt n_x) nor v_t = 0 (the level falls with
// the normal load as the particle moves over the top) is this event: they differ from it by 1.3e-3 and
// 1.2e-3 of t_s in luding_jump_hold_fixed.
double hold_end_time(const Run& r) {
  const ContactCase& c = r.c;
  const std::size_t n = r.rows.size();
  const bool wall = c.partner == PartnerKind::wall;
  std::vector<double> vt(n), level(n);
  double x = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const ContactTraceRow& w = r.rows[i];
    if (i > 0) x += 0.5 * c.dt * (r.rows[i - 1].v_x + w.v_x);
    double nx = 0, nz = 1;
    if (!wall) {
      nx = x / (c.radius + c.partner_radius - w.delta_n);
      nz = std::sqrt(1.0 - nx * nx);
    }
    vt[i] = w.v_x * nz - w.v_z * nx - c.radius * w.omega_y;
    level[i] = c.luding.mu_d * std::fabs(w.f_n + c.luding.kc * w.delta_n - c.luding.f0) /
               (c.luding.f_k * c.luding.k1);
  }
  const double sigma = vt[0] >= 0 ? 1.0 : -1.0;
  auto g = [&](std::size_t i) { return sigma * vt[i] - (level[i + 1] - level[i - 1]) / (2.0 * c.dt); };
  for (std::size_t i = 2; i + 1 < n; ++i) {
    const double g0 = g(i - 1), g1 = g(i);
    if (g0 > 0 && g1 <= 0) return r.rows[i - 1].t + g0 / (g0 - g1) * c.dt;
  }
  return inf;
}
// angular momentum about the contact point (wall / fixed partner below the centre): m v_x R + I omega = m u0 R
double momentum_invariant(const Run& r) {
  double e = 0;
  for (const auto& x : r.rows) e = std::max(e, std::fabs(x.v_x + 0.4 * r.c.radius * x.omega_y - r.c.vx));
  return e / std::fabs(r.c.vx);
}
// first slip (Luding jump mu_s -> mu_d): the first step whose |f_t| falls by more than half the jump
double first_slip_time(const Run& r) {
  for (std::size_t i = 1; i < r.rows.size(); ++i)
    if (std::fabs(r.rows[i].f_t) < 0.8 * std::fabs(r.rows[i - 1].f_t)) return r.rows[i].t - 0.5 * r.c.dt;
  return inf;
}
double peak_ft(const Run& r) {
  double m = 0;
  for (const auto& x : r.rows) m = std::max(m, std::fabs(x.f_t));
  return m;
}
double mean_ft_window(const Run& r, double t0, double t1) {
  double s = 0;
  long n = 0;
  for (const auto& x : r.rows)
    if (x.t >= t0 && x.t <= t1) s += std::fabs(x.f_t), ++n;
  return n ? s / static_cast<double>(n) : 0.0;
}
double ref_mean_ft_window(const a::Trace& t, double t0, double t1) {
  double s = 0;
  long n = 0;
  for (const auto& x : t.samples)
    if (x.t >= t0 && x.t <= t1) s += std::fabs(x.f_t), ++n;
  return n ? s / static_cast<double>(n) : 0.0;
}
double ref_event_time(const a::Trace& t, a::EventKind k) {
  for (const auto& e : t.events)
    if (e.kind == k) return e.t;
  throw std::runtime_error("reference: no " + std::string(a::to_string(k)) + " event");
}

// ---------------- quantity builders ----------------
using RefFn = std::function<double(const ContactCase&, const a::Trace&)>;
Quantity q(std::string name, std::function<double(const Run&)> eng, RefFn ref, const OrderBand& band, std::string src,
           RefFn scale = {}) {
  Quantity x;
  x.name = std::move(name);
  x.engine = std::move(eng);
  x.reference = std::move(ref);
  x.scale = std::move(scale);
  x.band = band;
  x.reference_source = std::move(src);
  return x;
}
Quantity tr(const std::string& name, double ContactTraceRow::*ce, double a::Sample::*cr, const OrderBand& band) {
  Quantity x;
  x.name = "trace " + name + " (max err / max |ref|)";
  x.engine = [ce, cr](const Run& r) { return trace_error(r, ce, cr); };
  x.band = band;
  x.reference_source = "CVODE trace";
  x.trace_error = true;
  return x;
}
const RefFn ref_dmax = [](const ContactCase&, const a::Trace& t) { return t.summary.max_overlap; };
const RefFn ref_fmax = [](const ContactCase&, const a::Trace& t) { return t.summary.max_normal_force; };
const RefFn ref_tc = [](const ContactCase&, const a::Trace& t) { return t.summary.contact_duration; };
const RefFn ref_e = [](const ContactCase&, const a::Trace& t) { return t.summary.restitution; };
const RefFn ref_vx = [](const ContactCase&, const a::Trace& t) { return t.summary.v_x_after; };
const RefFn ref_w = [](const ContactCase&, const a::Trace& t) { return t.summary.omega_y_after; };
double vx_after(const Run& r) { return after(r).v_x; }
double w_after(const Run& r) { return after(r).omega_y; }

a::HertzImpact hertz_cf(const ContactCase& c) {
  return a::hertz_elastic_impact(a::effective_youngs(c.hertz), r_eff(c), inertial_mass(c), std::fabs(c.vz));
}

void hertz_impact_quantities(Case& k, const OrderBand& band, bool closed_form, double cap = inf) {
  if (closed_form) {
    k.quantities.push_back(q("delta_max", delta_max, [](const ContactCase& c, const a::Trace&) { return hertz_cf(c).delta_max; },
                             band, "closed form (Hertz impact)"));
    k.quantities.push_back(q("F_max", force_max, [](const ContactCase& c, const a::Trace&) { return hertz_cf(c).force_max; },
                             band, "closed form (Hertz impact)"));
    k.quantities.push_back(q("contact time", contact_time,
                             [](const ContactCase& c, const a::Trace&) { return hertz_cf(c).contact_time; }, band,
                             "closed form 2.94328 delta_max/v"));
  } else {
    k.quantities.push_back(q("delta_max", delta_max, ref_dmax, band, "CVODE"));
    k.quantities.push_back(q("F_max", force_max, ref_fmax, band, "CVODE"));
    k.quantities.push_back(q("contact time", contact_time, ref_tc, band, "CVODE"));
  }
  for (auto& x : k.quantities) x.cap = cap;
}

// dt0 = t_c / n0 from the reference contact time (CVODE), output every 4 steps at dt0... at least 1
ContactCase with_dt(ContactCase c, double t_c, double n0, double duration, long every = 1) {
  c.dt = t_c / n0;
  c.duration = std::ceil(duration / (c.dt * static_cast<double>(every))) * c.dt * static_cast<double>(every);
  c.output_every = every;
  return c;
}

ContactCase hertz_base(PartnerKind p, bool fixed) {
  ContactCase c;
  c.model = ContactModelKind::hertz;
  c.partner = p;
  c.partner_fixed = fixed;
  c.hertz.restitution = 1.0;
  c.hertz.bond_number = 0.0;
  c.vz = -0.1;
  c.gap = 1e-8;
  return c;
}
ContactCase luding_base(PartnerKind p, bool fixed) {
  ContactCase c;
  c.model = ContactModelKind::luding;
  c.partner = p;
  c.partner_fixed = fixed;
  c.luding.kc = 0.0;
  c.luding.f0 = 0.0;
  c.luding.restitution = 1.0;
  c.gap = 1e-8;
  return c;
}
double luding_speed_for_chi(const ContactCase& c, double chi) {
  const double ds = a::luding_plastic_limit_overlap(c.luding.k1, c.luding.k2max, c.luding.phi_f, r_eff(c));
  return chi * ds * std::sqrt(c.luding.k1 / inertial_mass(c));
}
double luding_tc_estimate(const ContactCase& c) { return pi * std::sqrt(inertial_mass(c) / c.luding.k1); }

std::string partner_name(const ContactCase& c) {
  if (c.partner == PartnerKind::wall) return "wall";
  return c.partner_fixed ? "fixed particle" : "free particle";
}
std::string partner_tag(const ContactCase& c) {
  if (c.partner == PartnerKind::wall) return "wall";
  return c.partner_fixed ? "fixed" : "free";
}

// ---------------- the model cases ----------------
void normal_cases(std::vector<Case>& out) {
  struct P { PartnerKind p; bool fixed; };
  for (const P pp : {P{PartnerKind::wall, true}, P{PartnerKind::particle, true}, P{PartnerKind::particle, false}}) {
    // ---- Hertz (1) elastic bounce
    {
      ContactCase c = hertz_base(pp.p, pp.fixed);
      const double tc = hertz_cf(c).contact_time;
      Case k{"hertz_bounce_" + partner_tag(c), "normal", "Hertz elastic impact, " + partner_name(c) + ", no damping",
             with_dt(c, tc, 25, 1.3 * tc, 1), {}, "normal"};
      hertz_impact_quantities(k, smooth, true);
      k.quantities.push_back(q("restitution", restitution, [](auto&, auto&) { return 1.0; }, reversible, "e = 1 (elastic)"));
      k.quantities.push_back(tr("f_n", &ContactTraceRow::f_n, &a::Sample::f_n, smooth));
      k.quantities.push_back(tr("v_z", &ContactTraceRow::v_z, &a::Sample::v_z, smooth));
      out.push_back(std::move(k));
    }
    // ---- Hertz (3) damping e = 0.5 (NOTES 1: unclamped tensile force => e comes back as set)
    {
      ContactCase c = hertz_base(pp.p, pp.fixed);
      c.hertz.restitution = 0.5;
      const double tc = hertz_cf(c).contact_time;
      Case k{"hertz_damped_" + partner_tag(c), "normal", "Hertz impact with damping e = 0.5, " + partner_name(c),
             with_dt(c, tc, 25, 1.3 * tc, 1), {}, "normal"};
      if (pp.p == PartnerKind::wall || !pp.fixed)
        k.quantities.push_back(q("restitution", restitution, [](const ContactCase& x, auto&) { return x.hertz.restitution; },
                                 hertz_damped, "e as set (NOTES 1)"));
      else // fixed partner: its mass enters the damping (m_eff) but not the inertia, so e != e_set
        k.quantities.push_back(q("restitution", restitution, ref_e, hertz_damped, "CVODE (fixed partner: m_eff in gamma_n only)"));
      k.quantities.push_back(q("contact time", contact_time, ref_tc, hertz_damped, "CVODE"));
      k.quantities.push_back(q("delta_max", delta_max, ref_dmax, hertz_damped, "CVODE"));
      k.quantities.push_back(tr("v_z", &ContactTraceRow::v_z, &a::Sample::v_z, hertz_damped));
      out.push_back(std::move(k));
    }
    // ---- Luding (1) bounce below and beyond the plastic limit (closed-form e), (3) damping
    for (double chi : {0.5, 2.0}) {
      ContactCase c = luding_base(pp.p, pp.fixed);
      c.vz = -luding_speed_for_chi(c, chi);
      const double tc = luding_tc_estimate(c);
      Case k{"luding_bounce_chi" + std::string(chi < 1 ? "05_" : "2_") + partner_tag(c), "normal",
             "Luding impact chi = " + std::string(chi < 1 ? "0.5" : "2") + ", " + partner_name(c) + ", no damping",
             with_dt(c, tc, 25, 1.6 * tc, 1), {}, "normal"};
      k.quantities.push_back(q("restitution", restitution,
                               [chi](const ContactCase& x, auto&) {
                                 return a::luding_restitution(chi, x.luding.k1, x.luding.k2max, x.luding.kc);
                               },
                               event, "closed form (NOTES Luding e)"));
      k.quantities.push_back(q("delta_max", delta_max, ref_dmax, event, "CVODE"));
      k.quantities.push_back(q("contact time", contact_time, ref_tc, event, "CVODE"));
      k.quantities.push_back(tr("f_n", &ContactTraceRow::f_n, &a::Sample::f_n, event));
      k.quantities.push_back(tr("v_z", &ContactTraceRow::v_z, &a::Sample::v_z, event));
      out.push_back(std::move(k));
    }
    {
      ContactCase c = luding_base(pp.p, pp.fixed);
      c.vz = -luding_speed_for_chi(c, 0.5);
      c.luding.restitution = 0.5;
      const double tc = luding_tc_estimate(c);
      Case k{"luding_damped_" + partner_tag(c), "normal", "Luding impact chi = 0.5 with damping e = 0.5, " + partner_name(c),
             with_dt(c, tc, 25, 4 * tc, 1), {}, "normal"};
      k.quantities.push_back(q("restitution", restitution, ref_e, damped, "CVODE"));
      // The damping force -gamma_n v_n does not vanish at delta = 0: F_n jumps by F_J = gamma_n v_in (+ f0)
      // when the contact opens (58 % of the peak force here). Its leapfrog impulse error changes the
      // approach speed by -F_J/m dt (1/2 - phi_start) (see CrossingPhases), which moves the contact time by
      // dtc/dv_in times that: a first-order term whose coefficient changes sign with the phase, as large as
      // the smooth first-order (half-step damping) term. The raw contact time therefore has no fittable
      // order (0.5-0.7 on dt0/2^k, with sign changes; it converges: 3e-7 at dt0/4096). Gated instead: the
      // contact time minus that phase term, dtc/dv_in from the reference (central difference), which
      // leaves the smooth first-order error (measured order 0.89-0.95).
      const double gamma = a::luding_damping(
          c.luding.k1, a::effective_mass(mass_i(c), pp.p == PartnerKind::wall ? 0.0 : mass_j(c)),
          c.luding.restitution);
      const double jump = (gamma * std::fabs(c.vz) + c.luding.f0) / inertial_mass(c);
      const double dtc_dv = [&] {
        const double h = 1e-5 * std::fabs(c.vz);
        ContactCase fast = k.c, slow = k.c;
        fast.vz -= h;
        slow.vz += h;
        return (a::solve_contact(fast).summary.contact_duration -
                a::solve_contact(slow).summary.contact_duration) /
               (2 * h);
      }();
      k.quantities.push_back(q(
          "contact time (start-jump phase removed)",
          [jump, dtc_dv](const Run& r) {
            const CrossingPhases p = crossing_phases(r);
            return contact_time(r) - dtc_dv * (-jump * r.c.dt * (0.5 - p.start));
          },
          ref_tc, damped, "CVODE"));
      k.quantities.push_back(tr("v_z", &ContactTraceRow::v_z, &a::Sample::v_z, damped));
      out.push_back(std::move(k));
    }
    if (!pp.fixed) continue; // free pairs: bounce and damping above; the rest needs a resting partner
    // ---- (2) low impact speed: stays in contact, no damping (gravity, from the equilibrium overlap)
    for (bool luding : {false, true}) {
      ContactCase c = luding ? luding_base(pp.p, pp.fixed) : hertz_base(pp.p, pp.fixed);
      c.gravity = 9.81;
      if (luding) c.luding.f0 = -1e-5;
      c.vz = 0.0;
      c.gap = a::equilibrium_gap(c);
      const double m = mass_i(c), d_eq = -c.gap;
      const double kstiff = luding ? c.luding.k1 : 1.5 * (m * 9.81 - 0.0) / d_eq; // Hertz: dF/dd = 3/2 F/d
      const double w = std::sqrt(kstiff / m);
      c.vz = -0.5 * w * d_eq;
      const double period = 2 * pi / w;
      Case k{std::string(luding ? "luding" : "hertz") + "_stays_" + partner_tag(c), "normal",
             std::string(luding ? "Luding" : "Hertz") + " low-speed impact from rest under gravity, stays in contact (" +
                 partner_name(c) + ", no damping)",
             with_dt(c, period, 25, 3 * period, 1), {}, "normal"};
      const OrderBand b = luding ? event : smooth;
      k.quantities.push_back(tr("f_n", &ContactTraceRow::f_n, &a::Sample::f_n, b));
      k.quantities.push_back(tr("v_z", &ContactTraceRow::v_z, &a::Sample::v_z, b));
      k.quantities.push_back(q("delta_max", delta_max, ref_dmax, b, "CVODE"));
      out.push_back(std::move(k));
    }
    // ---- (4) cohesion
    {
      ContactCase c = hertz_base(pp.p, pp.fixed);
      c.hertz.bond_number = 400;
      const double tc = hertz_cf(c).contact_time;
      Case k{"hertz_cohesion_" + partner_tag(c), "normal", "Hertz impact with cohesion Bo = 400, " + partner_name(c),
             with_dt(c, tc, 25, 1.5 * tc, 1), {}, "normal"};
      // F_0 switches on/off with the contact: a force jump inside a step, O(dt) event errors
      hertz_impact_quantities(k, event, false);
      // e: first order with a phase-dependent coefficient (|F_0|/m dt (phi_end - phi_start), see
      // hertz_f0_over_m); judged by its a priori one-step bound at every level, and the phase-corrected
      // e by the reversible order (its remaining error is the smooth part of an elastic bounce).
      k.quantities.push_back(q("restitution", restitution, ref_e, event, "CVODE (= 1)"));
      k.quantities.back().step_bound = [](const ContactCase& x) {
        return hertz_f0_over_m(x) * x.dt / std::fabs(x.vz);
      };
      k.quantities.push_back(q(
          "restitution (F_0 crossing phases removed)", restitution_f0_phase_corrected,
          [](auto&, auto&) { return 1.0; }, reversible, "e = 1 (Hertz spring + constant F_0: conservative)"));
      k.quantities.push_back(tr("f_n", &ContactTraceRow::f_n, &a::Sample::f_n, event));
      out.push_back(std::move(k));
    }
    // ---- (4b) cohesion range (hertz.cohesion_range, a project option): F_0 from delta_n = -s_c on
    {
      ContactCase c = hertz_base(pp.p, pp.fixed);
      c.hertz.bond_number = 400;
      c.hertz.cohesion_range = 1e-6; // 1 % of R: the approach speed grows from 0.1 to 0.134 m/s (wall)
      c.gap = 1.5 * c.hertz.cohesion_range;
      const double tc = hertz_cf(c).contact_time;
      // free flight and the range, both ways (the range shortens them), then the contact
      const double duration = 2.0 * c.gap / std::fabs(c.vz) + 1.5 * tc;
      Case k{"hertz_cohesion_range_" + partner_tag(c),
             "normal",
             "Hertz impact with cohesion Bo = 400 acting from a separation s_c = 1 um, " + partner_name(c),
             with_dt(c, tc, 25, duration, 1),
             {},
             "normal"};
      // F_0 switches on and off at delta_n = -s_c inside a step (O(dt) event errors); at delta_n = 0 the
      // force is continuous (F_0 on both sides). delta_max: the work-energy balance from the range's edge.
      k.quantities.push_back(q(
          "delta_max", delta_max,
          [](const ContactCase& x, const a::Trace&) {
            return a::hertz_range_impact_overlap(
                a::effective_youngs(x.hertz), r_eff(x), inertial_mass(x), std::fabs(x.vz),
                a::hertz_cohesion_force(x.hertz.bond_number, x.density, r_eff(x)), x.hertz.cohesion_range);
          },
          event, "closed form (energy balance from -s_c, GSL Brent)"));
      k.quantities.push_back(q("contact time", contact_time, ref_tc, event, "CVODE"));
      // Spring + constant F_0 over [-s_c, delta]: conservative, so the pair leaves the range as fast as it
      // came; each crossing of -s_c moves the speed by at most |F_0|/m dt (the bound of hertz_cohesion_*).
      k.quantities.push_back(q(
          "exit speed / approach speed", exit_speed_ratio, [](auto&, auto&) { return 1.0; }, event,
          "1 (Hertz spring + constant F_0 over the range: conservative)"));
      k.quantities.back().step_bound = [](const ContactCase& x) {
        return hertz_f0_over_m(x) * x.dt / std::fabs(x.vz);
      };
      k.quantities.push_back(tr("f_n", &ContactTraceRow::f_n, &a::Sample::f_n, event));
      out.push_back(std::move(k));
    }
    for (double chi : {0.5, 2.0}) {
      ContactCase c = luding_base(pp.p, pp.fixed);
      c.luding.kc = 33;
      c.vz = -luding_speed_for_chi(c, chi);
      const double tc = luding_tc_estimate(c);
      Case k{"luding_kc_chi" + std::string(chi < 1 ? "05_" : "2_") + partner_tag(c), "normal",
             "Luding impact with kc = 33 N/m, chi = " + std::string(chi < 1 ? "0.5" : "2") + ", " + partner_name(c),
             with_dt(c, tc, 25, 2.0 * tc, 1), {}, "normal"};
      k.quantities.push_back(q("restitution", restitution,
                               [chi](const ContactCase& x, auto&) {
                                 return a::luding_restitution(chi, x.luding.k1, x.luding.k2max, x.luding.kc);
                               },
                               event, "closed form (NOTES Luding e with kc)"));
      k.quantities.push_back(q("contact time", contact_time, ref_tc, event, "CVODE"));
      k.quantities.push_back(tr("f_n", &ContactTraceRow::f_n, &a::Sample::f_n, event));
      out.push_back(std::move(k));
    }
    {
      ContactCase c = luding_base(pp.p, pp.fixed);
      c.luding.kc = 33;
      c.luding.f0 = -1e-6;
      c.vz = -luding_speed_for_chi(c, 1.0);
      const double tc = luding_tc_estimate(c);
      Case k{"luding_kc_f0_" + partner_tag(c), "normal", "Luding impact with kc = 33 N/m and f0 = -1e-6 N (sticks), " + partner_name(c),
             with_dt(c, tc, 25, 4.0 * tc, 1), {}, "normal"};
      k.quantities.push_back(q("delta_max", delta_max, ref_dmax, event, "CVODE"));
      k.quantities.push_back(tr("f_n", &ContactTraceRow::f_n, &a::Sample::f_n, event));
      k.quantities.push_back(tr("v_z", &ContactTraceRow::v_z, &a::Sample::v_z, event));
      out.push_back(std::move(k));
    }
  }
}

// resting at the equilibrium overlap under gravity (+ cohesion), given a tangential velocity u0
ContactCase resting(ContactCase c, double u0) {
  c.gravity = 9.81;
  c.vz = 0.0;
  c.vx = u0;
  c.gap = a::equilibrium_gap(c);
  return c;
}
double hertz_static_load(const ContactCase& c) {
  return mass_i(c) * c.gravity - a::hertz_cohesion_force(c.hertz.bond_number, c.density, r_eff(c));
}

void tangential_cases(std::vector<Case>& out) {
  for (PartnerKind p : {PartnerKind::wall, PartnerKind::particle}) {
    // Hertz, cohesion Bo = 400, no damping: stick and gross sliding -> rolling
    ContactCase h = hertz_base(p, true);
    h.hertz.bond_number = 400;
    h = resting(h, 0.0);
    const double d_eq = -h.gap;
    const double kt = 8 * a::effective_shear(h.hertz) * std::sqrt(r_eff(h) * d_eq);
    const double m = mass_i(h);
    const double w = a::tangential_stick_frequency(kt, m);
    const double limit = h.hertz.friction * hertz_static_load(h);
    const double u_stick = limit * w / kt; // amplitude at which the spring would reach the Coulomb limit
    const RefFn eq = [](const ContactCase& c, const a::Trace&) { return -a::equilibrium_gap(c); };
    auto final_delta = [](const Run& r) { return r.rows.back().delta_n; };
    {
      ContactCase c = resting(h, 0.3 * u_stick);
      const double period = 2 * pi / w;
      Case k{"hertz_stick_" + partner_tag(c), "tangential",
             "Hertz: resting (gravity + Bo = 400) on the " + partner_name(c) + ", tangential kick 0.3 of the stick limit",
             with_dt(c, period, 25, 3 * period, 1), {}, "tangential"};
      k.quantities.push_back(tr("f_t", &ContactTraceRow::f_t, &a::Sample::f_t, smooth));
      k.quantities.push_back(tr("v_x", &ContactTraceRow::v_x, &a::Sample::v_x, smooth));
      k.quantities.push_back(tr("omega_y", &ContactTraceRow::omega_y, &a::Sample::omega_y, smooth));
      if (p == PartnerKind::wall) { // on a sphere the particle rolls off-axis: neither holds exactly
        k.quantities.push_back(q("equilibrium overlap", final_delta, eq, exact, "GSL root (closed form)"));
        k.quantities.push_back(q("m v R + I omega invariant", momentum_invariant, [](auto&, auto&) { return 0.0; }, exact,
                                 "angular momentum about the contact point", [](auto&, auto&) { return 1.0; }));
      }
      out.push_back(std::move(k));
    }
    {
      const double u0 = 10 * u_stick;
      ContactCase c = resting(h, u0);
      const double ts = 2 * u0 / (7 * limit / m);
      const double period = 2 * pi / w;
      Case k{"hertz_slide_roll_" + partner_tag(c), "tangential",
             "Hertz: resting on the " + partner_name(c) + ", gross sliding (10x stick limit) until rolling",
             with_dt(c, period, 25, 1.5 * ts, 1), {}, "tangential"};
      k.quantities.push_back(q("rolling time t_s", rolling_time,
                               [](const ContactCase&, const a::Trace& t) { return ref_event_time(t, a::EventKind::slip_to_stick); },
                               event, "CVODE slip_to_stick (closed form 2u0/(7 mu g') + transient)"));
      k.quantities.push_back(tr("v_x", &ContactTraceRow::v_x, &a::Sample::v_x, event));
      k.quantities.push_back(tr("omega_y", &ContactTraceRow::omega_y, &a::Sample::omega_y, event));
      if (p == PartnerKind::wall) {
        k.quantities.push_back(q("v_x at rolling = 5/7 u0", vx_at_rolling, [](const ContactCase& x, auto&) { return 5.0 / 7.0 * x.vx; },
                                 event, "closed form 5/7 u0"));
        k.quantities.push_back(q("m v R + I omega invariant", momentum_invariant, [](auto&, auto&) { return 0.0; }, exact,
                                 "angular momentum about the contact point", [](auto&, auto&) { return 1.0; }));
        k.quantities.push_back(q("equilibrium overlap", final_delta, eq, exact, "GSL root (closed form)"));
      }
      out.push_back(std::move(k));
    }
    // Luding static-to-dynamic jump (hold variant verified; liggghts characterised in sliding_dt_study)
    {
      ContactCase c = luding_base(p, true);
      c.luding.kc = 33;
      c.luding.f0 = -1e-5;
      c.luding.slip_variant = SlipVariant::hold;
      c = resting(c, 0.0);
      const double fc = (c.luding.k1 + c.luding.kc) * (-c.gap);
      const double kt2 = c.luding.f_k * c.luding.k1;
      const double w2 = a::tangential_stick_frequency(kt2, mass_i(c));
      const double u0 = 4 * c.luding.mu_s * fc * w2 / kt2;
      c = resting(c, u0);
      const double ts = 2 * u0 / (7 * c.luding.mu_d * fc / mass_i(c));
      const double period = 2 * pi / w2;
      Case k{"luding_jump_hold_" + partner_tag(c), "tangential",
             "Luding (hold): resting on the " + partner_name(c) + " (gravity, kc, f0), kicked to sliding: mu_s -> mu_d jump, rolling",
             with_dt(c, period, 25, 1.5 * ts, 1), {}, "tangential"};
      const double t_first = a::tangential_first_slip_time(kt2, mass_i(c), u0, c.luding.mu_s * fc);
      const double w0 = 3 * t_first, w1 = 0.8 * ts;
      k.quantities.push_back(q(
          "rolling time t_s (end of hold sliding)", hold_end_time,
          [](const ContactCase&, const a::Trace& t) {
            return ref_event_time(t, a::EventKind::slip_to_stick);
          },
          event, "CVODE slip_to_stick"));
      k.quantities.push_back(tr("v_x", &ContactTraceRow::v_x, &a::Sample::v_x, event));
      k.quantities.push_back(tr("omega_y", &ContactTraceRow::omega_y, &a::Sample::omega_y, event));
      if (p == PartnerKind::wall) {
        k.quantities.push_back(q("first slip time", first_slip_time,
                                 [t_first](auto&, auto&) { return t_first; }, event, "closed form (stick oscillator, m_t = 2/7 m)"));
        k.quantities.push_back(q("static peak |f_t| = mu_s F_C", peak_ft, [fc](const ContactCase& x, auto&) { return x.luding.mu_s * fc; },
                                 event, "closed form mu_s (k1+kc) delta_eq"));
        // The slip is detected at the first step past it, so the last stick sample lies up to one step
        // before: |err| <= max |dF_t/dt| dt / (mu_s F_C) = k_t u0 dt / (mu_s F_C) = 4 w dt (u0 = 4 mu_s F_C w/k_t).
        k.quantities.back().step_bound = [w2](const ContactCase& x) { return 4.0 * w2 * x.dt; };
        k.quantities.push_back(q("sliding |f_t| (mean) = mu_d F_C", [w0, w1](const Run& r) { return mean_ft_window(r, w0, w1); },
                                 [fc](const ContactCase& x, auto&) { return x.luding.mu_d * fc; }, exact,
                                 "closed form mu_d (k1+kc) delta_eq"));
        k.quantities.push_back(q("v_x at rolling = 5/7 u0", vx_at_rolling, [](const ContactCase& x, auto&) { return 5.0 / 7.0 * x.vx; },
                                 event, "closed form 5/7 u0"));
        k.quantities.push_back(q("m v R + I omega invariant", momentum_invariant, [](auto&, auto&) { return 0.0; }, exact,
                                 "angular momentum about the contact point", [](auto&, auto&) { return 1.0; }));
        k.quantities.push_back(q("equilibrium overlap", final_delta, eq, exact, "GSL root (closed form)"));
      } else {
        k.quantities.push_back(q("first slip time", first_slip_time,
                                 [](const ContactCase&, const a::Trace& t) { return ref_event_time(t, a::EventKind::stick_to_slip); },
                                 event, "CVODE stick_to_slip"));
      }
      out.push_back(std::move(k));
    }
  }
}

// ---------------- Chung & Ooi (2011) ----------------
HertzParameters mat(double E, double nu, double e, double mu) {
  HertzParameters h;
  h.youngs_modulus = E;
  h.poisson_ratio = nu;
  h.restitution = e;
  h.friction = mu;
  h.bond_number = 0.0;
  return h;
}
// A rigid plane: our wall has the particle's material (Eq. 9-10 with both bodies alike); doubling E gives
// exactly Y_eff = E/(1-nu^2) and G_eff = G/(2-nu), the rigid-plane values.
ContactCase co_wall(HertzParameters h, double rho, double R, double vz, double vx, double w) {
  ContactCase c;
  c.model = ContactModelKind::hertz;
  c.partner = PartnerKind::wall;
  h.youngs_modulus *= 2.0;
  c.hertz = h;
  c.density = rho;
  c.radius = c.partner_radius = R;
  c.vz = vz;
  c.vx = vx;
  c.omega_y = w;
  c.gap = 1e-9 * R;
  return c;
}
ContactCase co_pair(const HertzParameters& h, double rho, double R, double R2, double vz, double vx, double w) {
  ContactCase c = co_wall(h, rho, R, vz, vx, w);
  c.hertz.youngs_modulus *= 0.5;
  c.partner = PartnerKind::particle;
  c.partner_fixed = false;
  c.partner_radius = R2;
  return c;
}

void oblique_quantities(Case& k, bool closed) {
  const ContactCase& c = k.c;
  const auto g = a::gross_sliding_impact(c.vx, c.vz, c.hertz.friction, c.hertz.restitution, c.radius, c.omega_y);
  const bool use_cf = closed && g.gross_sliding && c.hertz.restitution == 1.0;
  k.quantities.push_back(q("restitution (normal)", restitution, ref_e, c.hertz.restitution < 1 ? hertz_damped : reversible, "CVODE"));
  const double vscale = std::hypot(c.vx, c.vz) + c.radius * std::fabs(c.omega_y);
  const RefFn vs = [vscale](auto&, auto&) { return vscale; };
  const RefFn ws = [vscale](const ContactCase& x, auto&) { return vscale / x.radius; };
  const OrderBand b = event; // stick/slip transitions inside the contact
  if (use_cf) {
    k.quantities.push_back(q("v_x after", vx_after, [g](auto&, auto&) { return g.vx_after; }, b,
                             "closed form v_x - mu(1+e)v_z", vs));
    k.quantities.push_back(q("omega after", w_after, [g](auto&, auto&) { return g.omega_after; }, b,
                             "closed form 5/2 mu(1+e)v_z/r", ws));
  } else {
    k.quantities.push_back(q("v_x after", vx_after, ref_vx, b, "CVODE", vs));
    k.quantities.push_back(q("omega after", w_after, ref_w, b, "CVODE", ws));
  }
  // Tests 4-8: the paper's rebound quantities, judged by the strictest published standard (Kratos' 1e-3 of
  // test 3) rather than by an order fit (see verification.hpp, benchmark_standard).
  for (Quantity& x : k.quantities) {
    x.cap = 1e-3;
    x.benchmark_standard = true;
  }
}

void chung_ooi_cases(std::vector<Case>& out) {
  const double kratos1 = 3e-3, kratos3 = 1e-3;
  // Test 1: two identical spheres, +-10 m/s (relative 20 m/s), glass and limestone
  struct M { const char* name; double rho, E, nu; };
  for (const M m : {M{"glass", 2800, 4.8e10, 0.20}, M{"limestone", 2500, 2e10, 0.25}}) {
    ContactCase c = co_pair(mat(m.E, m.nu, 1.0, 0.0), m.rho, 0.01, 0.01, -20.0, 0, 0);
    const double tc = hertz_cf(c).contact_time;
    Case k{std::string("co1_") + m.name, "Chung & Ooi 1",
           std::string("Test 1: two identical ") + m.name + " spheres R = 10 mm, v = +-10 m/s (paper, glass: F_max 10.70 kN, t_c 40.4 us)",
           with_dt(c, tc, 25, 1.3 * tc, 1), {}, m.name[0] == 'g' ? "normal" : ""};
    hertz_impact_quantities(k, smooth, true, kratos1);
    out.push_back(std::move(k));
  }
  // Test 2: sphere on a rigid plane, Al alloy R = 0.1 m, 0.2 m/s
  {
    ContactCase c = co_wall(mat(7e10, 0.3, 1.0, 0.0), 2699, 0.1, -0.2, 0, 0);
    const double tc = hertz_cf(c).contact_time;
    Case k{"co2_al_alloy", "Chung & Ooi 2", "Test 2: Al alloy sphere R = 0.1 m on a rigid plane, 0.2 m/s",
           with_dt(c, tc, 25, 1.3 * tc, 1), {}, ""};
    hertz_impact_quantities(k, smooth, true);
    out.push_back(std::move(k));
  }
  // Test 3: restitution sweep, Al oxide R = 2.5 mm, 3.9 m/s, rigid plane
  for (double e : {0.05, 0.25, 0.5, 0.75, 0.9, 1.0}) {
    ContactCase c = co_wall(mat(3.8e11, 0.23, e, 0.0), 4000, 2.5e-3, -3.9, 0, 0);
    const double tc = hertz_cf(c).contact_time;
    char id[32];
    std::snprintf(id, sizeof id, "co3_e%03d", static_cast<int>(std::lround(e * 100)));
    Case k{id, "Chung & Ooi 3", "Test 3: Al oxide R = 2.5 mm on a rigid plane at 3.9 m/s, e = " + std::to_string(e).substr(0, 4),
           with_dt(c, tc, 100, 3 * tc, 1), {}, ""};
    Quantity x = q("restitution", restitution, [](const ContactCase& y, auto&) { return y.hertz.restitution; },
                   e < 1 ? hertz_damped : reversible, "e as set (NOTES 1, unclamped)");
    x.cap = kratos3;
    x.benchmark_standard = true;
    k.quantities.push_back(x);
    out.push_back(std::move(k));
  }
  // Test 4: oblique impact at 3.9 m/s, Al oxide R = 2.5 mm, e = 0.98, mu = 0.092
  for (double deg : {5.0, 20.0, 45.0, 70.0, 85.0}) {
    const double th = deg * pi / 180;
    ContactCase c = co_wall(mat(3.8e11, 0.23, 0.98, 0.092), 4000, 2.5e-3, -3.9 * std::cos(th), 3.9 * std::sin(th), 0);
    const double tc = hertz_cf(c).contact_time;
    Case k{"co4_" + std::to_string(static_cast<int>(deg)) + "deg", "Chung & Ooi 4",
           "Test 4: oblique impact 3.9 m/s at " + std::to_string(static_cast<int>(deg)) + " deg (Al oxide, e 0.98, mu 0.092)",
           with_dt(c, tc, 50, 1.3 * tc, 1), {}, deg == 20.0 ? "tangential" : ""};
    oblique_quantities(k, true);
    out.push_back(std::move(k));
  }
  // Test 5: normal 5 m/s, tangential 0.1 ... 70 m/s, steel and polyethylene R = 10 um, mu = 0.3 (elastic)
  for (const M m : {M{"steel", 7850, 2.08e11, 0.3}, M{"polyethylene", 1400, 1e9, 0.4}}) {
    for (double vt : {0.1, 1.0, 10.0, 70.0}) {
      ContactCase c = co_wall(mat(m.E, m.nu, 1.0, 0.3), m.rho, 1e-5, -5.0, vt, 0);
      const double tc = hertz_cf(c).contact_time;
      char id[48];
      std::snprintf(id, sizeof id, "co5_%s_vt%g", m.name, vt);
      std::string sid = id;
      std::replace(sid.begin(), sid.end(), '.', 'p');
      Case k{sid, "Chung & Ooi 5", std::string("Test 5: ") + m.name + " R = 10 um, v_n 5 m/s, v_t " + std::to_string(vt).substr(0, 4) + " m/s",
             with_dt(c, tc, 50, 1.3 * tc, 1), {}, ""};
      oblique_quantities(k, true);
      out.push_back(std::move(k));
    }
  }
  // Tests 6-8: 0.2 m/s normal, spin, R = 0.1 m, mu = 0.4, e = 0.5 (Al alloy)
  for (double w : {1.0, 4.0, 20.0}) {
    ContactCase c = co_wall(mat(7e10, 0.3, 0.5, 0.4), 2699, 0.1, -0.2, 0, w);
    const double tc = hertz_cf(c).contact_time;
    Case k{"co6_w" + std::to_string(static_cast<int>(w)), "Chung & Ooi 6",
           "Test 6: sphere-plane, v_n 0.2 m/s, spin " + std::to_string(static_cast<int>(w)) + " rad/s",
           with_dt(c, tc, 50, 1.3 * tc, 1), {}, ""};
    oblique_quantities(k, false);
    out.push_back(std::move(k));
  }
  for (double R2 : {0.1, 0.05}) {
    for (double w : {1.0, 20.0}) {
      ContactCase c = co_pair(mat(7e10, 0.3, 0.5, 0.4), 2699, 0.1, R2, -0.2, 0, w);
      const double tc = hertz_cf(c).contact_time;
      const bool same = R2 == 0.1;
      Case k{std::string(same ? "co7" : "co8") + "_w" + std::to_string(static_cast<int>(w)),
             same ? "Chung & Ooi 7" : "Chung & Ooi 8",
             std::string(same ? "Test 7: two identical spheres" : "Test 8: spheres R 0.1 / 0.05 m") +
                 ", v_n 0.2 m/s, spin " + std::to_string(static_cast<int>(w)) + " rad/s on the moving sphere",
             with_dt(c, tc, 50, 1.3 * tc, 1), {}, ""};
      oblique_quantities(k, false);
      out.push_back(std::move(k));
    }
  }
}

} // namespace

std::vector<Case> all_cases() {
  std::vector<Case> out;
  normal_cases(out);
  tangential_cases(out);
  chung_ooi_cases(out);
  // the report plots a selection (thesis Fig. 7-10 style); every case is in the table
  const std::vector<std::string> plotted = {"hertz_bounce_wall", "hertz_damped_wall", "hertz_cohesion_wall",
                                            "luding_bounce_chi05_wall", "luding_bounce_chi2_wall", "luding_kc_chi05_wall",
                                            "luding_kc_chi2_wall", "luding_stays_wall", "hertz_stick_wall",
                                            "hertz_slide_roll_wall", "luding_jump_hold_wall", "co1_glass", "co4_20deg"};
  for (Case& k : out)
    if (std::find(plotted.begin(), plotted.end(), k.id) == plotted.end()) k.plot.clear();
  return out;
}

std::vector<SlidingStudy> sliding_dt_study() {
  std::vector<SlidingStudy> out;
  for (SlipVariant v : {SlipVariant::liggghts, SlipVariant::hold}) {
    ContactCase c = luding_base(PartnerKind::wall, true);
    c.luding.kc = 33;
    c.luding.f0 = -1e-5;
    c.luding.slip_variant = v;
    c = resting(c, 0.0);
    const double fc = (c.luding.k1 + c.luding.kc) * (-c.gap);
    const double kt = c.luding.f_k * c.luding.k1;
    const double w = a::tangential_stick_frequency(kt, mass_i(c));
    const double u0 = 4 * c.luding.mu_s * fc * w / kt;
    c = resting(c, u0);
    const double ts = 2 * u0 / (7 * c.luding.mu_d * fc / mass_i(c));
    const double t_first = a::tangential_first_slip_time(kt, mass_i(c), u0, c.luding.mu_s * fc);
    c = with_dt(c, 2 * pi / w, 25, 0.5 * ts, 1);
    SlidingStudy s;
    s.id = "luding_sliding_" + std::string(to_string(v));
    s.variant = std::string(to_string(v));
    s.mu_s_over_mu_d = c.luding.mu_s / c.luding.mu_d;
    const double t0 = 3 * t_first, t1 = 0.45 * ts;
    const double unit = c.luding.mu_d * fc;
    const a::Trace ref = a::solve_contact(c);
    s.reference_mean = ref_mean_ft_window(ref, t0, t1) / unit;
    for (int l = 0; l < 3; ++l) {
      ContactCase cl = c;
      cl.dt = c.dt / static_cast<double>(1 << l);
      const auto rows = run_contact_case(cl, true).rows;
      const Run r{cl, rows, 1, ref};
      s.dt[l] = cl.dt;
      s.mean_ft[l] = mean_ft_window(r, t0, t1) / unit;
    }
    out.push_back(s);
  }
  return out;
}

} // namespace dosator::verification
