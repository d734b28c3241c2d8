// CVODE reference solver for one single-contact case. See solve_contact.hpp for conventions and the
// continuous-time reading of the laws; each formula below names its source.
#include "dosator/analytic/solve_contact.hpp"

#include "dosator/analytic/closed_form.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dosator::analytic {

std::string_view to_string(LudingBranch b) {
  switch (b) {
  case LudingBranch::none: return "none";
  case LudingBranch::loading: return "loading";
  case LudingBranch::unloading: return "unloading";
  case LudingBranch::plastic: return "plastic";
  case LudingBranch::cohesive: return "cohesive";
  }
  return "?";
}
std::string_view to_string(TangentialState s) {
  switch (s) {
  case TangentialState::none: return "none";
  case TangentialState::stick: return "stick";
  case TangentialState::slip: return "slip";
  }
  return "?";
}
std::string_view to_string(EventKind k) {
  switch (k) {
  case EventKind::contact_start: return "contact_start";
  case EventKind::contact_end: return "contact_end";
  case EventKind::range_start: return "range_start";
  case EventKind::range_end: return "range_end";
  case EventKind::overlap_maximum: return "overlap_maximum";
  case EventKind::luding_branch: return "luding_branch";
  case EventKind::delta_max_reset: return "delta_max_reset";
  case EventKind::stick_to_slip: return "stick_to_slip";
  case EventKind::slip_to_stick: return "slip_to_stick";
  }
  return "?";
}

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// State vector. Positions are relative to the contact so that the overlap carries no cancellation:
// rx = x_i - x_j, h = z_i - z_j - (R_i + R_j) (wall: z_i - R_i, the surface gap).
enum : int { RX, H, VXI, VZI, WI, VXJ, VZJ, WJ, S, NY };
// Root functions, all with direction -1 (a root is a crossing from + to -).
enum : int { G_CONTACT, G_TURN, G_BRANCH_A, G_BRANCH_B, G_TANG, G_RANGE, NR };

struct Kin {
  double nx = 0, nz = 1; // contact normal, partner -> i
  double tx = 1, tz = 0; // tangent t = (n_z, -n_x)
  double d = inf;        // centre distance (wall: infinite, n constant)
  double delta = 0;      // overlap (negative: gap)
  double vx = 0, vz = 0; // v_i - v_j
  double vn = 0;         // (v_i - v_j).n
  double vt = 0;         // contact-point velocity along t
};

struct Discrete {
  bool contact = false;
  bool in_range = false; // apart (delta_n < 0) within the Hertz cohesion range s_c: F_0 alone acts
  LudingBranch branch = LudingBranch::none;
  double delta_max = 0.0;
  TangentialState tang = TangentialState::none;
  double sigma = 1.0; // slip direction of the spring (sign of xi along t)
};

struct Loads {
  double fn = 0;   // normal contact force on i along n
  double x = 0;    // signed Coulomb argument, F_C = |x|
  double dxdt = 0; // its time derivative (for the slip -> stick root)
  double kt = 0, gt = 0; // tangential stiffness and damping
  double ft = 0;   // tangential force on i along t
  double level = 0, dlevel = 0; // slip spring level mu_d F_C / k_t and its rate (hold state)
};

class Solver {
public:
  Solver(const ContactCase& c, const SolveOptions& o) : c_(c), opt_(o) { setup(); }
  Trace run();

  static int rhs_cb(sunrealtype t, N_Vector y, N_Vector yd, void* self) {
    return static_cast<Solver*>(self)->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd));
  }
  static int root_cb(sunrealtype t, N_Vector y, sunrealtype* g, void* self) {
    static_cast<Solver*>(self)->roots(t, N_VGetArrayPointer(y), g);
    return 0;
  }

private:
  void setup();
  Kin kin(const double* y) const;
  Loads loads(const double* y, const Kin& k, const Discrete& s) const;
  double normal_accel(const Kin& k, double fn) const;
  int rhs(double t, const double* y, double* yd);
  void roots(double t, const double* y, double* g);
  void rhs_with(const double* y, const Discrete& s, double* yd) const;
  TangentialState choose_tangential(const double* y, Discrete& s) const;
  LudingBranch initial_branch(const double* y, const Kin& k, Discrete& s) const;
  double luding_f(double delta, const Discrete& s) const;
  double luding_fprime(const Discrete& s) const;
  double delta_max_from_cohesive(double delta) const;
  void handle(double t, double* y, const int* found, Trace& tr);
  void push(Trace& tr, Event e, const double* y);
  Sample sample(double t, const double* y) const;

  ContactCase c_;
  SolveOptions opt_;
  Discrete st_;
  bool wall_ = true, free_ = false, hertz_ = true;
  double ri_ = 0, rj_ = 0, rsum_ = 0, mi_ = 0, mj_ = 0, ii_ = 0, ij_ = 0, meff_ = 0, reff_ = 0, g_ = 0;
  // Hertz (Eq. 9-15, NOTES 1-2): k_n delta = a delta^1.5, gamma_n = cg delta^0.25, k_t = kk delta^0.5
  double ha_ = 0, hcg_ = 0, hkk_ = 0, hbeta_ = 0, hf0_ = 0;
  double hsc_ = 0; // cohesion range s_c: F_0 acts while delta_n >= -s_c (0: in contact only)
  // Luding (NOTES 3-4)
  double dstar_ = inf, lgam_ = 0, lkt_ = 0, lgt_ = 0;
  bool plastic_ = false;
  double mu_s_ = 0, mu_d_ = 0;
  bool hold_ = true;
  double dscale_ = 0, vscale_ = 0;
};

void Solver::setup() {
  wall_ = c_.partner == PartnerKind::wall;
  free_ = !wall_ && !c_.partner_fixed;
  hertz_ = c_.model == ContactModelKind::hertz;
  ri_ = c_.radius;
  rj_ = wall_ ? 0.0 : c_.partner_radius;
  rsum_ = ri_ + rj_;
  mi_ = sphere_mass(c_.density, ri_);
  ii_ = sphere_inertia(c_.density, ri_);
  mj_ = wall_ ? 0.0 : sphere_mass(c_.density, rj_);
  ij_ = wall_ ? 0.0 : sphere_inertia(c_.density, rj_);
  meff_ = effective_mass(mi_, wall_ ? 0.0 : mj_);     // Eq. 8 (wall: m_eff = m)
  reff_ = effective_radius(ri_, wall_ ? 0.0 : rj_);   // Eq. 7 (wall: R_eff = R)
  g_ = c_.gravity;
  const double m_inertial = free_ ? meff_ : mi_;

  if (hertz_) {
    const HertzParameters& p = c_.hertz;
    const double ye = effective_youngs(p);
    const double ge = effective_shear(p);
    hbeta_ = hertz_beta(p.restitution);
    ha_ = 4.0 / 3.0 * ye * std::sqrt(reff_);                    // Eq. 11: k_n = 4/3 Y sqrt(R delta)
    // NOTES 1: gamma_n = -2 sqrt(5/6) beta sqrt(S_n m_eff), S_n = 2 Y sqrt(R delta)
    hcg_ = -2.0 * std::sqrt(5.0 / 6.0) * hbeta_ * std::sqrt(2.0 * ye * std::sqrt(reff_) * meff_);
    hkk_ = 8.0 * ge * std::sqrt(reff_);                         // Eq. 12: k_t = 8 G sqrt(R delta)
    hf0_ = hertz_cohesion_force(p.bond_number, c_.density, reff_); // Eq. 15, NOTES 2
    hsc_ = p.cohesion_range;
    mu_s_ = mu_d_ = p.friction;
    hold_ = true;
  } else {
    const LudingParameters& p = c_.luding;
    plastic_ = p.k2max > p.k1;
    dstar_ = luding_plastic_limit_overlap(p.k1, p.k2max, p.phi_f, reff_); // Eq. 17
    lgam_ = luding_damping(p.k1, meff_, p.restitution);                   // Eq. 20 (NOTES 3)
    lkt_ = p.f_k * p.k1;                                                  // Eq. 22
    lgt_ = p.f_gamma * lgam_;                                             // Eq. 23
    mu_s_ = p.mu_s;
    mu_d_ = p.mu_d;
    hold_ = p.slip_variant == SlipVariant::hold || mu_d_ >= mu_s_;
  }

  // Scales for the absolute tolerances.
  const double v_imp = std::abs(c_.vz) + std::sqrt(2.0 * std::max(g_, 0.0) * std::max(c_.gap, 0.0));
  double d_imp = 0, d_st = 0, omega_n = 0;
  const double load = mi_ * std::abs(g_);
  if (hertz_) {
    const double ye = effective_youngs(c_.hertz);
    d_imp = hertz_elastic_impact(ye, reff_, m_inertial, std::max(v_imp, 1e-300)).delta_max;
    d_st = std::pow((load + std::abs(hf0_)) / ha_, 2.0 / 3.0);
  } else {
    d_imp = v_imp * std::sqrt(m_inertial / c_.luding.k1);
    d_st = (load + std::abs(c_.luding.f0)) / c_.luding.k1;
  }
  dscale_ = std::max({d_imp, d_st, -std::min(c_.gap, 0.0), 1e-12 * ri_});
  omega_n = hertz_ ? std::sqrt(1.5 * ha_ * std::sqrt(dscale_) / m_inertial) : std::sqrt(c_.luding.k1 / m_inertial);
  vscale_ = std::max({v_imp, std::abs(c_.vx), ri_ * std::abs(c_.omega_y), dscale_ * omega_n});
}

Kin Solver::kin(const double* y) const {
  Kin k;
  k.vx = y[VXI] - y[VXJ];
  k.vz = y[VZI] - y[VZJ];
  if (wall_) {
    k.delta = -y[H];
  } else {
    const double zc = rsum_ + y[H];
    k.d = std::hypot(y[RX], zc);
    k.nx = y[RX] / k.d;
    k.nz = zc / k.d;
    k.tx = k.nz;
    k.tz = -k.nx;
    // delta = R_i + R_j - d = -h - rx^2/(d + R_i + R_j + h), free of cancellation (Eq. 2).
    k.delta = -y[H] - y[RX] * y[RX] / (k.d + zc);
  }
  k.vn = k.vx * k.nx + k.vz * k.nz;
  const double w = ri_ * y[WI] + rj_ * y[WJ]; // (R_i w_i + R_j w_j) x n along t equals w
  k.vt = k.vx * k.tx + k.vz * k.tz - w;
  return k;
}

// d v_n / dt = (a_i - a_j).n + (|v_ij|^2 - v_n^2)/d  (the tangential force is normal to n).
double Solver::normal_accel(const Kin& k, double fn) const {
  double a = fn / mi_ + (free_ ? fn / mj_ : 0.0);
  if (!free_) a -= g_ * k.nz; // gravity on i only (on a free pair it cancels)
  if (!wall_) a += (k.vx * k.vx + k.vz * k.vz - k.vn * k.vn) / k.d;
  return a;
}

double Solver::luding_f(double delta, const Discrete& s) const { // NOTES 3, one branch at a time
  const LudingParameters& p = c_.luding;
  switch (s.branch) {
  case LudingBranch::loading: return p.k1 * delta;
  case LudingBranch::unloading: {
    const double k2 = p.k1 + (p.k2max - p.k1) * s.delta_max / dstar_; // Eq. 18
    return k2 * (delta - s.delta_max) + p.k1 * s.delta_max;
  }
  case LudingBranch::plastic: return p.k2max * (delta - dstar_) + p.k1 * dstar_;
  case LudingBranch::cohesive: return -p.kc * delta;
  case LudingBranch::none: break;
  }
  return 0.0;
}

double Solver::luding_fprime(const Discrete& s) const {
  const LudingParameters& p = c_.luding;
  switch (s.branch) {
  case LudingBranch::loading: return p.k1;
  case LudingBranch::unloading: return p.k1 + (p.k2max - p.k1) * s.delta_max / dstar_;
  case LudingBranch::plastic: return p.k2max;
  case LudingBranch::cohesive: return -p.kc;
  case LudingBranch::none: break;
  }
  return 0.0;
}

// Continuous limit of the LIGGGHTS reset delta_max := (k2 + kc)/(k2 - k1) delta on the cohesive line with
// k2 = k1 + a delta_max (Eq. 18), a = (k2max - k1)/delta*: positive root of a x^2 - a delta x - (k1+kc) delta.
double Solver::delta_max_from_cohesive(double delta) const {
  const LudingParameters& p = c_.luding;
  const double a = (p.k2max - p.k1) / dstar_;
  const double b = a * delta;
  return (b + std::sqrt(b * b + 4.0 * a * (p.k1 + p.kc) * delta)) / (2.0 * a);
}

Loads Solver::loads(const double* y, const Kin& k, const Discrete& s) const {
  Loads L;
  if (!s.contact) {
    if (s.in_range) L.fn = hf0_; // within the cohesion range: F_0 alone, no tangential force
    return L;
  }
  const double dl = std::max(k.delta, 0.0);
  const double ddot = -k.vn;
  double mu_lim = mu_d_;
  if (hertz_) {
    // Eq. 1 with Eq. 11 and NOTES 1: F_n = a delta^1.5 - cg delta^0.25 v_n + F_0 (not clamped).
    const double q = std::pow(dl, 0.25);
    const double gn = hcg_ * q;
    L.fn = ha_ * dl * std::sqrt(dl) - gn * k.vn + hf0_;
    L.x = ha_ * dl * std::sqrt(dl) - gn * k.vn; // F_C, the non-cohesive part
    L.kt = hkk_ * std::sqrt(dl);
    L.gt = -2.0 * std::sqrt(5.0 / 6.0) * hbeta_ * std::sqrt(L.kt * meff_); // NOTES 1, S_t = k_t
    if (s.tang == TangentialState::slip) {
      // level = mu |x| / k_t = mu |a delta - cg delta^-1/4 v_n| / kk, and its exact rate.
      const double dg = std::max(dl, 1e-300);
      const double lx = (ha_ * dl - hcg_ * k.vn / std::pow(dg, 0.25)) / hkk_;
      const double vdot = normal_accel(k, L.fn);
      const double dlx = (ha_ * ddot + 0.25 * hcg_ * std::pow(dg, -1.25) * ddot * k.vn -
                          hcg_ * std::pow(dg, -0.25) * vdot) / hkk_;
      L.level = mu_lim * std::abs(lx);
      L.dlevel = mu_lim * (lx >= 0.0 ? dlx : -dlx);
    }
  } else {
    const LudingParameters& p = c_.luding;
    const double f = luding_f(dl, s);
    L.fn = f - lgam_ * k.vn + p.f0;          // NOTES 3, F_0 = f0 while in contact
    L.x = f + p.kc * dl - lgam_ * k.vn;      // Eq. 21: F_n + kc delta - F_0
    L.kt = lkt_;
    L.gt = lgt_;
    if (s.tang == TangentialState::slip) {
      const double vdot = normal_accel(k, L.fn);
      const double dx = (luding_fprime(s) + p.kc) * ddot - lgam_ * vdot;
      L.level = mu_lim * std::abs(L.x) / L.kt;
      L.dlevel = mu_lim * (L.x >= 0.0 ? dx : -dx) / L.kt;
    }
  }
  if (s.tang == TangentialState::stick) {
    L.ft = -L.kt * y[S] - L.gt * k.vt;      // Eq. 3
  } else if (s.tang == TangentialState::slip) {
    L.ft = -s.sigma * mu_lim * std::abs(L.x); // Eq. 6 / NOTES 4: mu F_C along -xi, no damping
  }
  return L;
}

void Solver::rhs_with(const double* y, const Discrete& s, double* yd) const {
  const Kin k = kin(y);
  const Loads L = loads(y, k, s);
  yd[RX] = k.vx;
  yd[H] = k.vz;
  const double fx = L.fn * k.nx + L.ft * k.tx;
  const double fz = L.fn * k.nz + L.ft * k.tz;
  yd[VXI] = fx / mi_;
  yd[VZI] = fz / mi_ - g_;
  yd[WI] = -ri_ * L.ft / ii_; // torque -R_i n x F_t, y-component
  if (free_) {
    yd[VXJ] = -fx / mj_;
    yd[VZJ] = -fz / mj_ - g_;
    yd[WJ] = -rj_ * L.ft / ij_;
  } else {
    yd[VXJ] = yd[VZJ] = yd[WJ] = 0.0;
  }
  yd[S] = (s.contact && s.tang == TangentialState::stick) ? k.vt : 0.0; // d xi/dt = v_t (Eq. 5)
}

int Solver::rhs(double, const double* y, double* yd) {
  rhs_with(y, st_, yd);
  return 0;
}

void Solver::roots(double, const double* y, double* g) {
  const Kin k = kin(y);
  for (int i = 0; i < NR; ++i) g[i] = 1.0;
  if (!st_.contact) {
    g[G_CONTACT] = -k.delta;
    // Entering the range: delta + s_c rises through 0; leaving it: falls through 0.
    if (hsc_ > 0.0) g[G_RANGE] = st_.in_range ? k.delta + hsc_ : -(k.delta + hsc_);
    return;
  }
  g[G_CONTACT] = k.delta;
  g[G_TURN] = -k.vn; // d delta / dt
  if (!hertz_ && plastic_) {
    const LudingParameters& p = c_.luding;
    const double line = luding_f(k.delta, st_) + p.kc * k.delta; // distance above the cohesive line
    switch (st_.branch) {
    case LudingBranch::loading: g[G_BRANCH_A] = dstar_ - k.delta; break;
    case LudingBranch::unloading:
      g[G_BRANCH_A] = st_.delta_max - k.delta;
      g[G_BRANCH_B] = line;
      break;
    case LudingBranch::plastic: g[G_BRANCH_A] = line; break;
    case LudingBranch::cohesive: g[G_BRANCH_A] = k.vn; break;
    case LudingBranch::none: break;
    }
  }
  const Loads L = loads(y, k, st_);
  if (st_.tang == TangentialState::stick) {
    g[G_TANG] = mu_s_ * std::abs(L.x) - L.kt * std::abs(y[S]); // Eq. 4 with F_C
  } else if (st_.tang == TangentialState::slip) {
    g[G_TANG] = st_.sigma * k.vt - L.dlevel; // the free spring would shrink below the level
  }
}

// Tangential state at contact start or t = 0: a first-order look-ahead over a tiny time, so that the
// leading-order growth of k_t |xi| and mu_s F_C decides (both ~ t^1.5 for undamped Hertz, ~ t for Luding).
TangentialState Solver::choose_tangential(const double* y, Discrete& s) const {
  s.tang = TangentialState::stick;
  std::array<double, NY> yd{};
  rhs_with(y, s, yd.data());
  const Kin k0 = kin(y);
  const double rate = std::max({std::abs(k0.vn), std::abs(k0.vt), vscale_ * 1e-6});
  const double tau = 1e-9 * dscale_ / rate;
  std::array<double, NY> yp{};
  for (int i = 0; i < NY; ++i) yp[static_cast<size_t>(i)] = y[i] + tau * yd[static_cast<size_t>(i)];
  const Kin kp = kin(yp.data());
  Discrete sp = s;
  const Loads Lp = loads(yp.data(), kp, sp);
  const bool slip = Lp.kt * std::abs(yp[S]) > mu_s_ * std::abs(Lp.x) && std::abs(kp.vt) > 0.0;
  if (slip) {
    // LIGGGHTS variant slipping from the first instant: the continuous limit would be a Zeno cascade of
    // resets; LIGGGHTS itself then slips every step at the mu_d level, i.e. the hold state.
    s.tang = TangentialState::slip;
    s.sigma = kp.vt >= 0.0 ? 1.0 : -1.0;
  }
  return s.tang;
}

// Branch at contact start or t = 0, where delta_max = delta (NOTES 3: the largest overlap so far).
// Below delta_max the law is on the un/reloading line, so the branch is "unloading" as soon as the
// overlap is about to decrease. At rest (v_n = 0, e.g. released from an initial overlap, or resting and
// then loaded by a centripetal or tangential motion) the sign of d^2 delta/dt^2 = -dv_n/dt decides: the
// loading branch would only leave k1 at the G_TURN root v_n = 0, which CVODE does not report at t0
// (a root function that is zero at the initial time is not a crossing). Both lines give the same force at
// delta = delta_max, so the choice only matters for what follows.
LudingBranch Solver::initial_branch(const double* y, const Kin& k, Discrete& s) const {
  s.delta_max = std::max(k.delta, 0.0);
  if (!plastic_) return LudingBranch::loading;
  if (s.delta_max >= dstar_) return LudingBranch::plastic;
  if (s.delta_max <= 0.0) return LudingBranch::loading;
  if (k.vn != 0.0) return k.vn > 0.0 ? LudingBranch::unloading : LudingBranch::loading;
  Discrete probe = s;
  probe.contact = true;
  probe.branch = LudingBranch::loading;
  probe.tang = TangentialState::none; // the tangential force is normal to n: it does not enter dv_n/dt
  const double fn = loads(y, k, probe).fn;
  const double dvn = normal_accel(k, fn);
  // At an exact equilibrium (resting on a wall) dv_n/dt is round-off: keep the loading branch there.
  return dvn > 1e-10 * (std::abs(fn) / mi_ + std::abs(g_)) ? LudingBranch::unloading : LudingBranch::loading;
}

void Solver::push(Trace& tr, Event e, const double* y) {
  const Kin k = kin(y);
  const Loads L = loads(y, k, st_);
  e.delta_n = k.delta;
  e.delta_max = st_.delta_max;
  e.v_n = k.vn;
  e.v_t = k.vt;
  e.f_n = L.fn;
  tr.summary.max_normal_force = std::max(tr.summary.max_normal_force, L.fn);
  tr.events.push_back(e);
  if (static_cast<long>(tr.events.size()) > opt_.max_events)
    throw std::runtime_error("solve_contact: more than max_events events (Zeno-like cascade?)");
}

void Solver::handle(double t, double* y, const int* found, Trace& tr) {
  Kin k = kin(y);
  Summary& sm = tr.summary;
  if (!st_.contact) {
    if (found[G_RANGE] && !found[G_CONTACT]) {
      st_.in_range = !st_.in_range;
      push(tr, Event{t, st_.in_range ? EventKind::range_start : EventKind::range_end}, y);
      return;
    }
    if (!found[G_CONTACT]) return;
    st_.contact = true;
    st_.in_range = false;
    y[S] = 0.0;
    if (!hertz_) st_.branch = initial_branch(y, k, st_);
    choose_tangential(y, st_);
    ++sm.contacts;
    if (sm.first_contact_start < 0.0) {
      sm.first_contact_start = t;
      sm.v_n_before = k.vn;
    }
    push(tr, Event{t, EventKind::contact_start}, y);
    return;
  }
  if (found[G_CONTACT]) {
    push(tr, Event{t, EventKind::contact_end}, y);
    if (sm.first_contact_end < 0.0) {
      sm.first_contact_end = t;
      sm.contact_duration = t - std::max(sm.first_contact_start, 0.0);
      sm.v_n_after = k.vn;
      sm.restitution = sm.v_n_before != 0.0 ? -k.vn / sm.v_n_before : 0.0;
      sm.v_z_after = y[VZI];
      sm.v_x_after = y[VXI];
      sm.omega_y_after = y[WI];
    }
    st_ = Discrete{};
    st_.in_range = hsc_ > 0.0; // at delta_n = 0, inside the range
    y[S] = 0.0;
    return;
  }
  if (found[G_TURN] && opt_.record_overlap_maxima) {
    Event e{t, EventKind::overlap_maximum};
    push(tr, e, y);
    if (k.delta > sm.max_overlap) {
      sm.max_overlap = k.delta;
      sm.force_at_max_overlap = tr.events.back().f_n;
    }
  }
  if (!hertz_ && plastic_) {
    const LudingBranch from = st_.branch;
    LudingBranch to = from;
    bool reset = false;
    // A switch is taken only when the overlap moves the way the new branch needs (loading: delta
    // growing, cohesive: delta shrinking). Roots that start at zero right after a re-initialisation on a
    // branch intersection can cross by rounding alone; those are ignored (the branch stays valid).
    const bool growing = k.vn < 0.0;
    const bool shrinking = k.vn > 0.0;
    switch (from) {
    case LudingBranch::loading:
      if (found[G_BRANCH_A] && growing) to = LudingBranch::plastic;
      else if (found[G_TURN]) { to = LudingBranch::unloading; st_.delta_max = k.delta; }
      break;
    case LudingBranch::unloading:
      if (found[G_BRANCH_B] && shrinking) to = LudingBranch::cohesive;
      else if (found[G_BRANCH_A] && growing) { to = LudingBranch::loading; st_.delta_max = k.delta; }
      break;
    case LudingBranch::plastic:
      if (found[G_BRANCH_A] && shrinking) to = LudingBranch::cohesive;
      break;
    case LudingBranch::cohesive:
      if (found[G_BRANCH_A]) {
        const double dm = delta_max_from_cohesive(k.delta);
        reset = true;
        if (dm >= dstar_) { to = LudingBranch::plastic; st_.delta_max = dstar_; }
        else { to = LudingBranch::unloading; st_.delta_max = dm; }
      }
      break;
    case LudingBranch::none: break;
    }
    if (to != from) {
      // The tangential slip level depends on the branch (F_C); keep the spring continuous.
      st_.branch = to;
      Event e{t, EventKind::luding_branch};
      e.from = from;
      e.to = to;
      push(tr, e, y);
      if (reset) push(tr, Event{t, EventKind::delta_max_reset}, y);
      k = kin(y);
    }
  }
  if (found[G_TANG]) {
    const double before = loads(y, k, st_).ft;
    if (st_.tang == TangentialState::stick) {
      const double sig = y[S] >= 0.0 ? 1.0 : -1.0;
      if (hold_) {
        st_.tang = TangentialState::slip;
        st_.sigma = sig;
      } else {
        // NOTES 4, LIGGGHTS tan_luding: xi := mu_d F_C / k_t along xi, then free to regrow.
        y[S] = sig * mu_d_ * std::abs(loads(y, k, st_).x) / lkt_;
      }
      Event e{t, EventKind::stick_to_slip};
      e.f_t_before = before;
      e.f_t_after = loads(y, k, st_).ft;
      push(tr, e, y);
    } else if (st_.tang == TangentialState::slip) {
      y[S] = st_.sigma * loads(y, k, st_).level; // spring continuous at the slip level
      st_.tang = TangentialState::stick;
      Event e{t, EventKind::slip_to_stick};
      e.f_t_before = before;
      e.f_t_after = loads(y, k, st_).ft;
      push(tr, e, y);
    }
  }
}

Sample Solver::sample(double t, const double* y) const {
  const Kin k = kin(y);
  const Loads L = loads(y, k, st_);
  double xi = y[S];
  if (st_.tang == TangentialState::slip) xi = st_.sigma * L.level;
  Sample s{};
  s.t = t;
  s.delta_n = st_.contact ? std::max(k.delta, 0.0) : 0.0;
  s.f_n = L.fn * k.nz;
  s.v_z = y[VZI];
  s.delta_t = st_.contact ? xi * k.tx : 0.0;
  s.f_t = L.ft * k.tx;
  s.v_x = y[VXI];
  s.omega_y = y[WI];
  s.partner_v_z = y[VZJ];
  s.partner_v_x = y[VXJ];
  s.partner_omega_y = y[WJ];
  return s;
}

struct CvodeHandles {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, atol = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  ~CvodeHandles() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (atol) N_VDestroy(atol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("solve_contact: ") + what + " failed, flag " + std::to_string(flag));
}

Trace Solver::run() {
  Trace tr;
  CvodeHandles h;
  check(SUNContext_Create(nullptr, &h.ctx), "SUNContext_Create");
  h.y = N_VNew_Serial(NY, h.ctx);
  h.atol = N_VNew_Serial(NY, h.ctx);
  double* y = N_VGetArrayPointer(h.y);
  double* at = N_VGetArrayPointer(h.atol);
  for (int i = 0; i < NY; ++i) y[i] = 0.0;
  y[H] = c_.gap;
  y[VXI] = c_.vx;
  y[VZI] = c_.vz;
  y[WI] = c_.omega_y;
  const double pa = opt_.atol_factor * dscale_;
  const double va = opt_.atol_factor * vscale_;
  at[RX] = at[H] = at[S] = pa;
  at[VXI] = at[VZI] = at[VXJ] = at[VZJ] = va;
  at[WI] = va / ri_;
  at[WJ] = va / (rj_ > 0.0 ? rj_ : ri_);

  // Initial discrete state (contact from t = 0 when the gap is negative).
  {
    // A zero gap with approach counts as contact from t = 0 (CVODE reports no root at t0).
    const Kin k = kin(y);
    if (k.delta > 0.0 || (k.delta == 0.0 && k.vn < 0.0)) {
      st_.contact = true;
      if (!hertz_) st_.branch = initial_branch(y, k, st_);
      choose_tangential(y, st_);
      tr.summary.contacts = 1;
      tr.summary.first_contact_start = 0.0;
      tr.summary.v_n_before = k.vn;
      push(tr, Event{0.0, EventKind::contact_start}, y);
    } else {
      st_.in_range = hsc_ > 0.0 && k.delta >= -hsc_;
    }
  }

  h.mem = CVodeCreate(opt_.bdf ? CV_BDF : CV_ADAMS, h.ctx);
  if (!h.mem) throw std::runtime_error("solve_contact: CVodeCreate failed");
  check(CVodeInit(h.mem, &Solver::rhs_cb, 0.0, h.y), "CVodeInit");
  check(CVodeSVtolerances(h.mem, opt_.rtol, h.atol), "CVodeSVtolerances");
  check(CVodeSetUserData(h.mem, this), "CVodeSetUserData");
  h.a = SUNDenseMatrix(NY, NY, h.ctx);
  h.ls = SUNLinSol_Dense(h.y, h.a, h.ctx);
  check(CVodeSetLinearSolver(h.mem, h.ls, h.a), "CVodeSetLinearSolver");
  check(CVodeSetMaxNumSteps(h.mem, opt_.max_steps), "CVodeSetMaxNumSteps");
  check(CVodeRootInit(h.mem, NR, &Solver::root_cb), "CVodeRootInit");
  std::array<int, NR> dir{};
  dir.fill(-1);
  check(CVodeSetRootDirection(h.mem, dir.data()), "CVodeSetRootDirection");
  check(CVodeSetNoInactiveRootWarn(h.mem), "CVodeSetNoInactiveRootWarn");

  const double dt_out = c_.dt * static_cast<double>(std::max(c_.output_every, 1L));
  const long n_out = static_cast<long>(std::floor(c_.duration / dt_out * (1.0 + 1e-12)));
  tr.samples.reserve(static_cast<size_t>(n_out + 1));
  tr.samples.push_back(sample(0.0, y));
  double t = 0.0;
  std::array<int, NR> found{};
  long nfe_total = 0, nst_total = 0;
  auto accumulate = [&] {
    long nfe = 0, nst = 0;
    CVodeGetNumRhsEvals(h.mem, &nfe);
    CVodeGetNumSteps(h.mem, &nst);
    nfe_total += nfe;
    nst_total += nst;
  };
  auto advance = [&](double tout) {
    while (true) {
      if (tout - t <= 1e-13 * std::max(std::abs(tout), dt_out)) return; // an event landed on tout
      const int flag = CVode(h.mem, tout, h.y, &t, CV_NORMAL);
      if (flag == CV_ROOT_RETURN) {
        check(CVodeGetRootInfo(h.mem, found.data()), "CVodeGetRootInfo");
        handle(t, y, found.data(), tr);
        accumulate();
        check(CVodeReInit(h.mem, t, h.y), "CVodeReInit");
        continue;
      }
      check(flag, "CVode");
      return;
    }
  };
  for (long kk = 1; kk <= n_out; ++kk) {
    const double tout = static_cast<double>(kk) * dt_out;
    advance(tout);
    tr.samples.push_back(sample(tout, y));
  }
  if (c_.duration > t) advance(c_.duration);

  Summary& sm = tr.summary;
  for (const Sample& s : tr.samples) {
    sm.max_overlap = std::max(sm.max_overlap, s.delta_n);
    sm.max_normal_force = std::max(sm.max_normal_force, s.f_n);
  }
  sm.in_contact_at_end = st_.contact;
  accumulate();
  sm.rhs_evaluations = nfe_total;
  sm.steps = nst_total;
  return tr;
}

} // namespace

Trace solve_contact(const ContactCase& c, const SolveOptions& opt) {
  Solver s(c, opt);
  return s.run();
}

double equilibrium_gap(const ContactCase& c) {
  const bool wall = c.partner == PartnerKind::wall;
  const double r_eff = effective_radius(c.radius, wall ? 0.0 : c.partner_radius);
  const double load = sphere_mass(c.density, c.radius) * c.gravity;
  if (c.model == ContactModelKind::hertz) {
    const double f0 = hertz_cohesion_force(c.hertz.bond_number, c.density, r_eff);
    return -hertz_equilibrium_overlap(effective_youngs(c.hertz), r_eff, load, f0);
  }
  return -luding_equilibrium_overlap(c.luding, r_eff, load);
}

} // namespace dosator::analytic
