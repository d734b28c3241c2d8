// CVODE reference solutions against every closed form. CVODE runs at rtol 1e-10 with absolute
// tolerances 1e-12 of the overlap/velocity scale; events are located by root finding to ~1e-15 relative
// in time. Tolerances below are stated with their reason.
#include "dosator/analytic/analytic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace da = dosator::analytic;
using dosator::ContactCase;
using dosator::ContactModelKind;
using dosator::PartnerKind;

namespace {

ContactCase hertz_case(PartnerKind partner, bool fixed = true) {
  ContactCase c;
  c.model = ContactModelKind::hertz;
  c.partner = partner;
  c.partner_fixed = fixed;
  c.hertz.restitution = 1.0;
  c.hertz.bond_number = 0.0;
  c.vz = -0.1;
  c.gap = 1e-7;
  c.dt = 1e-8;
  c.output_every = 10;
  c.duration = 3e-5;
  return c;
}

// A 1 mm sphere (2500 kg/m3, Y = 1 GPa, e = 1, mu = 0.3, bond number `bond`) resting on a wall under
// gravity at its equilibrium gap: the start of the sliding and sticking cases.
ContactCase resting_hertz_sphere(double bond) {
  ContactCase c;
  c.model = ContactModelKind::hertz;
  c.partner = PartnerKind::wall;
  c.radius = 1e-3;
  c.density = 2500;
  c.hertz.youngs_modulus = 1e9;
  c.hertz.restitution = 1.0;
  c.hertz.friction = 0.3;
  c.hertz.bond_number = bond;
  c.gravity = 9.81;
  c.gap = da::equilibrium_gap(c);
  return c;
}

ContactCase luding_case(PartnerKind partner, double kc, double chi) {
  ContactCase c;
  c.model = ContactModelKind::luding;
  c.partner = partner;
  c.luding.kc = kc;
  c.luding.f0 = 0.0;
  c.luding.restitution = 1.0;
  const double r_eff = da::effective_radius(c.radius, partner == PartnerKind::wall ? 0.0 : c.partner_radius);
  const double ds = da::luding_plastic_limit_overlap(c.luding.k1, c.luding.k2max, c.luding.phi_f, r_eff);
  const double m = da::sphere_mass(c.density, c.radius); // fixed partner: i moves with F/m_i
  c.vz = -chi * ds * std::sqrt(c.luding.k1 / m);
  c.gap = 1e-8;
  c.dt = 1e-7;
  c.output_every = 10;
  c.duration = 1e-4;
  return c;
}

int count(const da::Trace& t, da::EventKind k) {
  int n = 0;
  for (const auto& e : t.events)
    n += e.kind == k;
  return n;
}

} // namespace

// (1) Hertz elastic impact, wall / fixed particle / two free particles: delta_max, F_max, t_c and e = 1.
// 1e-8 relative: CVODE's global error at rtol 1e-10 over one contact is ~1e-9; the turning point and
// the contact ends are roots of smooth functions.
TEST(SolveContact, HertzElasticImpact) {
  for (int variant = 0; variant < 3; ++variant) {
    ContactCase c = hertz_case(variant == 0 ? PartnerKind::wall : PartnerKind::particle, variant != 2);
    const double mi = da::sphere_mass(c.density, c.radius);
    const double mass = variant == 2 ? da::effective_mass(mi, mi) : mi;
    const double r_eff = variant == 0 ? c.radius : da::effective_radius(c.radius, c.partner_radius);
    const auto ref = da::hertz_elastic_impact(da::effective_youngs(c.hertz), r_eff, mass, std::abs(c.vz));
    const auto tr = da::solve_contact(c);
    SCOPED_TRACE(variant);
    EXPECT_EQ(tr.summary.contacts, 1);
    EXPECT_NEAR(tr.summary.max_overlap / ref.delta_max, 1.0, 1e-8);
    EXPECT_NEAR(tr.summary.force_at_max_overlap / ref.force_max, 1.0, 1e-8);
    EXPECT_NEAR(tr.summary.contact_duration / ref.contact_time, 1.0, 1e-8);
    EXPECT_NEAR(tr.summary.restitution, 1.0, 1e-8);
    // The engine's output times: t_k = k dt output_every, k = 0 .. duration/(dt output_every).
    ASSERT_EQ(tr.samples.size(), 301u);
    EXPECT_NEAR(tr.samples[150].t, 150 * 1e-7, 1e-20);
  }
}

// Chung & Ooi (2011) test 1 (two free glass spheres at +-10 m/s): to the paper's 3-4 digits.
TEST(SolveContact, ChungOoiTest1) {
  ContactCase c = hertz_case(PartnerKind::particle, false);
  c.radius = c.partner_radius = 0.01;
  c.density = 2800;
  c.hertz.youngs_modulus = 4.8e10;
  c.hertz.poisson_ratio = 0.2;
  c.vz = -20.0;
  c.gap = 1e-5;
  c.dt = 1e-7;
  c.duration = 6e-5;
  const auto tr = da::solve_contact(c);
  EXPECT_NEAR(tr.summary.max_normal_force / 10.70e3, 1.0, 3e-3);
  EXPECT_NEAR(tr.summary.contact_duration / 40.4e-6, 1.0, 3e-3);
}

// (2) Low energy, no damping: the particle stays in contact. Undamped Hertz with a constant F_0 is
// conservative, so an impact from outside always bounces off again (F_0 does no net work); the case that
// stays starts inside (gap = -delta_eq/2 at rest, gravity and cohesion Bo = 10) and oscillates about
// delta_eq. Energy 1/2 m v^2 + 2/5 a delta^2.5 + (F_0 - m g) delta is conserved to 1e-7 of m g delta_eq
// (~2e-8 of the energy terms: the integration error at rtol 1e-10 over ~5 oscillations).
TEST(SolveContact, HertzStaysInContact) {
  for (PartnerKind partner : {PartnerKind::wall, PartnerKind::particle}) {
    ContactCase c = hertz_case(partner);
    c.gravity = 9.81;
    c.hertz.bond_number = 10.0;
    const double d_eq = -da::equilibrium_gap(c);
    c.vz = 0.0;
    c.gap = -0.5 * d_eq;
    c.dt = 1e-7;
    c.duration = 4e-4;
    const auto tr = da::solve_contact(c);
    SCOPED_TRACE(partner == PartnerKind::wall);
    EXPECT_TRUE(tr.summary.in_contact_at_end);
    EXPECT_EQ(count(tr, da::EventKind::contact_end), 0);
    EXPECT_GE(count(tr, da::EventKind::overlap_maximum), 4);
    const double m = da::sphere_mass(c.density, c.radius);
    const double r_eff =
        partner == PartnerKind::wall ? c.radius : da::effective_radius(c.radius, c.partner_radius);
    const double a = 4.0 / 3.0 * da::effective_youngs(c.hertz) * std::sqrt(r_eff);
    const double f0 = da::hertz_cohesion_force(c.hertz.bond_number, c.density, r_eff);
    auto energy = [&](const da::Sample& s) {
      return 0.5 * m * s.v_z * s.v_z + 0.4 * a * std::pow(s.delta_n, 2.5) + (f0 - m * c.gravity) * s.delta_n;
    };
    const double e0 = energy(tr.samples.front());
    for (const auto& s : tr.samples)
      EXPECT_NEAR(energy(s), e0, 1e-7 * m * c.gravity * d_eq);
  }
}

// (2b) Hertz with a cohesion range s_c (F_0 from delta_n = -s_c on, no damping), wall and fixed particle:
// the events come in the order range_start, contact_start, overlap_maximum, contact_end, range_end, at
// delta_n = -s_c, 0, 0, -s_c; the largest overlap is the work-energy balance of the closed form (an
// independent root of its own equation) and the pair leaves the range at its approach speed (the motion is
// conservative). Solved at rtol 1e-12: the exit speed's global error is then 5e-10 relative (2e-8 at the
// default 1e-10, proportional to rtol: the range triples the integrated time of (1)); 1e-8 and 1e-9 below.
TEST(SolveContact, HertzCohesionRangeImpact) {
  for (PartnerKind partner : {PartnerKind::wall, PartnerKind::particle}) {
    ContactCase c = hertz_case(partner);
    c.hertz.bond_number = 400.0;
    c.hertz.cohesion_range = 1e-6;
    c.gap = 1.5e-6;
    c.duration = 8e-5;
    da::SolveOptions tight;
    tight.rtol = 1e-12;
    const auto tr = da::solve_contact(c, tight);
    SCOPED_TRACE(partner == PartnerKind::wall);
    std::vector<da::EventKind> kinds;
    for (const auto& e : tr.events)
      kinds.push_back(e.kind);
    const std::vector<da::EventKind> expected{da::EventKind::range_start, da::EventKind::contact_start,
                                              da::EventKind::overlap_maximum, da::EventKind::contact_end,
                                              da::EventKind::range_end};
    ASSERT_EQ(kinds, expected);
    EXPECT_NEAR(tr.events[0].delta_n, -1e-6, 1e-8 * 1e-6);
    EXPECT_NEAR(tr.events[4].delta_n, -1e-6, 1e-8 * 1e-6);
    const double r_eff =
        partner == PartnerKind::wall ? c.radius : da::effective_radius(c.radius, c.partner_radius);
    const double f0 = da::hertz_cohesion_force(c.hertz.bond_number, c.density, r_eff);
    EXPECT_NEAR(tr.events[0].f_n, f0, 1e-12 * std::fabs(f0)) << "F_0 alone inside the range";
    const double m = da::sphere_mass(c.density, c.radius); // fixed partner: i moves with F/m_i
    const double d_max = da::hertz_range_impact_overlap(da::effective_youngs(c.hertz), r_eff, m, 0.1, f0,
                                                        c.hertz.cohesion_range);
    EXPECT_NEAR(tr.summary.max_overlap, d_max, 1e-8 * d_max);
    // |v_z| at the range's edges: the approach speed, in and out.
    EXPECT_NEAR(tr.events[0].v_n, -0.1, 1e-9 * 0.1);
    EXPECT_NEAR(tr.events[4].v_n, 0.1, 1e-9 * 0.1);
    EXPECT_NEAR(tr.samples.back().v_z, 0.1, 1e-9 * 0.1);
    // Faster at contact than at the range's edge: 1/2 v^2 grows by |F_0| s_c / m.
    EXPECT_NEAR(-tr.events[1].v_n, std::sqrt(0.01 + 2.0 * std::fabs(f0) * 1e-6 / m), 1e-9 * 0.1);
  }
}

// (3) Hertz with damping, NOTES item 1: tensile force allowed until delta = 0. Wall and free pair
// (inertial mass = m_eff): e comes back as the input e to the accuracy of the LIGGGHTS damping formula.
TEST(SolveContact, HertzDampedRestitution) {
  for (int variant = 0; variant < 2; ++variant) {
    ContactCase c = hertz_case(variant == 0 ? PartnerKind::wall : PartnerKind::particle, variant == 0);
    c.hertz.restitution = 0.5;
    const auto tr = da::solve_contact(c);
    SCOPED_TRACE(variant);
    // Converges to 1e-11 at rtol 1e-13 (so NOTES item 1's "exactly e" holds); 1e-7 at the default rtol.
    EXPECT_NEAR(tr.summary.restitution, 0.5, 1e-7);
  }
}

// Luding without plasticity (k2max = k1) is a linear spring-dashpot: e and t_c to 1e-8.
TEST(SolveContact, LudingLinearSpringDashpot) {
  for (int variant = 0; variant < 2; ++variant) {
    ContactCase c = luding_case(variant == 0 ? PartnerKind::wall : PartnerKind::particle, 0.0, 0.5);
    c.luding.k2max = c.luding.k1;
    c.luding.restitution = 0.5;
    const double mi = da::sphere_mass(c.density, c.radius);
    const double m_eff = variant == 0 ? mi : da::effective_mass(mi, mi);
    const auto ref = da::linear_spring_dashpot(c.luding.k1, da::luding_damping(c.luding.k1, m_eff, 0.5), mi);
    const auto tr = da::solve_contact(c);
    SCOPED_TRACE(variant);
    EXPECT_NEAR(tr.summary.restitution / ref.restitution, 1.0, 1e-8);
    EXPECT_NEAR(tr.summary.contact_duration / ref.contact_time, 1.0, 1e-8);
    if (variant == 0) {
      EXPECT_NEAR(tr.summary.restitution, 0.5, 1e-8); // wall: m_eff = m
    }
  }
}

// Luding elasto-plastic restitution e(chi, kc), NOTES formula (no damping, f0 = 0), wall and fixed
// particle, chi < 1 and chi > 1, kc = 0 and kc > 0. The law is piecewise linear, so CVODE is exact up to
// its tolerance: 1e-8. chi = 0.8 with kc = 33 has e^2 < 0 (the formula's "stick"): the particle must
// stay in contact, cycling between the cohesive line and a k2 line after a delta_max reset.
TEST(SolveContact, LudingRestitutionChi) {
  for (PartnerKind partner : {PartnerKind::wall, PartnerKind::particle}) {
    for (double kc : {0.0, 33.0}) {
      for (double chi : {0.3, 0.8, 1.5, 3.0}) {
        const ContactCase c = luding_case(partner, kc, chi);
        const double e = da::luding_restitution(chi, c.luding.k1, c.luding.k2max, kc);
        const auto tr = da::solve_contact(c);
        SCOPED_TRACE(testing::Message()
                     << "wall " << (partner == PartnerKind::wall) << " kc " << kc << " chi " << chi);
        if (e == 0.0) {
          EXPECT_TRUE(kc == 33.0 && chi == 0.8);
          EXPECT_TRUE(tr.summary.in_contact_at_end);
          EXPECT_EQ(count(tr, da::EventKind::contact_end), 0);
          EXPECT_GE(count(tr, da::EventKind::delta_max_reset), 1);
          continue;
        }
        EXPECT_NEAR(tr.summary.restitution, e, 1e-8);
        // Branch sequence: loading -> unloading (chi < 1) or plastic (chi > 1) -> cohesive -> end.
        EXPECT_EQ(count(tr, da::EventKind::luding_branch), 2);
        const da::LudingBranch second = chi > 1.0 ? da::LudingBranch::plastic : da::LudingBranch::unloading;
        int seen = 0;
        for (const auto& ev : tr.events) {
          if (ev.kind != da::EventKind::luding_branch) continue;
          if (seen == 0) {
            EXPECT_EQ(ev.to, second);
          } else if (seen == 1) {
            EXPECT_EQ(ev.to, da::LudingBranch::cohesive);
          }
          ++seen;
        }
      }
    }
  }
}

// kc large (500) near chi = 1: e^2 < 0 already on the k2 line, which the particle never leaves (it
// oscillates elastically below delta_max without reaching the cohesive line).
TEST(SolveContact, LudingSticksOnK2Line) {
  const ContactCase c = luding_case(PartnerKind::wall, 500.0, 1.0 - 1e-3);
  EXPECT_EQ(da::luding_restitution(1.0 - 1e-3, c.luding.k1, c.luding.k2max, 500.0), 0.0);
  const auto tr = da::solve_contact(c);
  EXPECT_TRUE(tr.summary.in_contact_at_end);
  EXPECT_EQ(count(tr, da::EventKind::contact_end), 0);
}

// Released at rest from an initial overlap delta0 (= delta_max, no damping, no cohesion): the overlap
// decreases from t = 0, so the law of NOTES 3 puts the contact on the un/reloading line
// f = k2 (delta - delta0) + k1 delta0, k2 = k1 + (k2max - k1) delta0/delta*_max (Eq. 18). That line
// releases 1/2 k1^2 delta0^2 / k2 before f reaches 0 (then force-free, kc = 0), so the particle leaves
// with v = k1 delta0 / sqrt(m k2); staying on the k1 line would give delta0 sqrt(k1/m), sqrt(k2/k1) = 1.76
// times more (delta0 = 0.3 delta*_max). (The branch at t = 0 must not hang on v_n = 0: CVODE reports no root
// at t0, so a loading branch chosen at rest would never see the overlap maximum.) 1e-8: smooth roots at rtol
// 1e-10.
TEST(SolveContact, LudingReleasedFromRestUnloadsOnK2Line) {
  for (bool wall : {true, false}) {
    ContactCase c = luding_case(wall ? PartnerKind::wall : PartnerKind::particle, 0.0, 0.5);
    const double r_eff = da::effective_radius(c.radius, wall ? 0.0 : c.partner_radius);
    const double ds = da::luding_plastic_limit_overlap(c.luding.k1, c.luding.k2max, c.luding.phi_f, r_eff);
    const double d0 = 0.3 * ds;
    c.vz = 0.0;
    c.gap = -d0;
    const double m = da::sphere_mass(c.density, c.radius);
    const double k2 = c.luding.k1 + (c.luding.k2max - c.luding.k1) * d0 / ds;
    const auto tr = da::solve_contact(c);
    SCOPED_TRACE(wall ? "wall" : "fixed particle");
    ASSERT_EQ(count(tr, da::EventKind::contact_end), 1);
    EXPECT_NEAR(tr.summary.v_z_after / (c.luding.k1 * d0 / std::sqrt(m * k2)), 1.0, 1e-8);
  }
}

// Sphere sliding on a rough wall until rolling sets in (Hertz, no damping so that the stick phase is a
// pure spring): u = u0 - mu g t, omega = 5 mu g t/(2r), t_s = 2 u0/(7 mu g), u(t_s) = 5 u0/7, with
// g -> F_C/m (F_C = m g - F_0 with cohesion). Stiff contact (Y = 1e9, R = 1 mm). The only departure from
// the rigid-body closed form is the spring build-up at the start, t_1 = mu F_C/(k_t u0) (7e-8 s against
// t_s = 1e-2 s without cohesion), which delays the motion by ~t_1/2: tolerances t_1 on t_s,
// mu g t_1 on u and 5/2 mu g t_1 on omega r. After t_s the undamped tangential spring oscillates with
// velocity amplitude 2/7 mu F_C w/k_t, the bound on the final velocity.
TEST(SolveContact, HertzSlidingSphere) {
  for (double bond : {0.0, 10.0}) {
    ContactCase c = resting_hertz_sphere(bond);
    c.vz = 0.0;
    c.vx = 0.1;
    const double m = da::sphere_mass(c.density, c.radius);
    const double f_c =
        m * c.gravity - da::hertz_cohesion_force(bond, c.density, c.radius); // non-cohesive part
    const double g_eff = f_c / m;
    const auto ref = da::sliding_sphere(c.vx, c.hertz.friction, g_eff, c.radius, 1.0);
    c.dt = ref.t_s / 1000;
    c.output_every = 10;
    c.duration = 1.3 * ref.t_s;
    const double kt = 8.0 * da::effective_shear(c.hertz) * std::sqrt(c.radius * -c.gap);
    const double t1 = c.hertz.friction * f_c / (kt * c.vx);
    const auto tr = da::solve_contact(c);
    SCOPED_TRACE(bond);
    EXPECT_EQ(count(tr, da::EventKind::contact_end), 0);
    ASSERT_EQ(count(tr, da::EventKind::stick_to_slip), 1);
    ASSERT_EQ(count(tr, da::EventKind::slip_to_stick), 1);
    for (const auto& e : tr.events) {
      if (e.kind != da::EventKind::slip_to_stick) continue;
      EXPECT_NEAR(e.t, ref.t_s, t1);
      EXPECT_NEAR(e.v_t, 0.0, 1e-9);
    }
    for (const auto& s : tr.samples) {
      if (s.t >= 0.99 * ref.t_s || s.t == 0.0) continue;
      const auto r = da::sliding_sphere(c.vx, c.hertz.friction, g_eff, c.radius, s.t);
      EXPECT_NEAR(s.v_x, r.u, c.hertz.friction * g_eff * t1);
      EXPECT_NEAR(s.omega_y * c.radius, r.omega * c.radius, 2.5 * c.hertz.friction * g_eff * t1);
      EXPECT_NEAR(s.f_t, -c.hertz.friction * f_c, 1e-9 * f_c);
    }
    const double amp = 2.0 / 7.0 * c.hertz.friction * f_c * da::tangential_stick_frequency(kt, m) / kt;
    EXPECT_NEAR(tr.samples.back().v_x, ref.u_final, 1.5 * amp + c.hertz.friction * g_eff * t1);
  }
}

// Stick (no slip) on a resting contact: the contact point is a harmonic oscillator, v_x(t) =
// u0 (1 - 2/7 (1 - cos w t)), w = sqrt(k_t/(2/7 m)). Exact for a constant k_t: 1e-7 u0.
TEST(SolveContact, HertzStick) {
  ContactCase c = resting_hertz_sphere(0.0);
  const double m = da::sphere_mass(c.density, c.radius);
  const double kt = 8.0 * da::effective_shear(c.hertz) * std::sqrt(-c.gap * c.radius);
  const double w = da::tangential_stick_frequency(kt, m);
  c.vz = 0.0;
  c.vx = 0.5 * c.hertz.friction * m * c.gravity * w / kt; // half the amplitude that would slip
  c.dt = 1e-2 / w;
  c.output_every = 10;
  c.duration = 40.0 / w;
  const auto tr = da::solve_contact(c);
  EXPECT_EQ(count(tr, da::EventKind::stick_to_slip), 0);
  for (const auto& s : tr.samples)
    EXPECT_NEAR(s.v_x, c.vx * (1.0 - 2.0 / 7.0 * (1.0 - std::cos(w * s.t))), 1e-7 * c.vx);
}

// Luding static-to-dynamic jump (NOTES item 4): resting at the equilibrium overlap with cohesion (kc, f0),
// no damping; the first slip happens when k_t xi = mu_s F_C, F_C = m g - f0 + kc delta, and the force
// drops to mu_d F_C. The stick phase is an exact oscillator: 1e-8.
TEST(SolveContact, LudingStaticToDynamic) {
  for (auto variant : {dosator::SlipVariant::liggghts, dosator::SlipVariant::hold}) {
    ContactCase c;
    c.model = ContactModelKind::luding;
    c.partner = PartnerKind::wall;
    c.luding.restitution = 1.0;
    c.luding.slip_variant = variant;
    c.gravity = 9.81;
    c.gap = da::equilibrium_gap(c);
    c.vz = 0.0;
    c.vx = 0.1;
    c.dt = 1e-8;
    c.output_every = 100;
    c.duration = variant == dosator::SlipVariant::hold ? 6e-5 : 3e-6;
    const double m = da::sphere_mass(c.density, c.radius);
    const double f_c = m * c.gravity - c.luding.f0 + c.luding.kc * (-c.gap);
    const double kt = c.luding.f_k * c.luding.k1;
    const double t1 = da::tangential_first_slip_time(kt, m, c.vx, c.luding.mu_s * f_c);
    const auto tr = da::solve_contact(c);
    SCOPED_TRACE(static_cast<int>(variant));
    const da::Event* first = nullptr;
    for (const auto& e : tr.events)
      if (e.kind == da::EventKind::stick_to_slip) {
        first = &e;
        break;
      }
    ASSERT_NE(first, nullptr);
    EXPECT_NEAR(first->t / t1, 1.0, 1e-8);
    EXPECT_NEAR(first->f_t_before / (-c.luding.mu_s * f_c), 1.0, 1e-8);
    EXPECT_NEAR(first->f_t_after / (-c.luding.mu_d * f_c), 1.0, 1e-8);
    if (variant == dosator::SlipVariant::hold) {
      // Held at mu_d F_C the contact point decelerates at 7/2 mu_d F_C/m and sticks (rolls) when v_t = 0:
      // t_roll = t1 + v_t(t1) m / (7/2 mu_d F_C), v_t(t1) = u0 cos(w t1). Exact (constant force): 1e-8.
      const double w = da::tangential_stick_frequency(kt, m);
      const double t_roll = t1 + c.vx * std::cos(w * t1) * m / (3.5 * c.luding.mu_d * f_c);
      ASSERT_EQ(count(tr, da::EventKind::slip_to_stick), 1);
      for (const auto& e : tr.events) {
        if (e.kind == da::EventKind::slip_to_stick) {
          EXPECT_NEAR(e.t / t_roll, 1.0, 1e-8);
        }
      }
    } else {
      // LIGGGHTS reset: the spring regrows from mu_d F_C/k_t, so further resets follow (saw-tooth).
      EXPECT_GE(count(tr, da::EventKind::stick_to_slip), 2);
    }
  }
}

// Oblique impact in gross sliding (Hertz, no damping so that F_C = F_n throughout): v_x' = v_x -
// 2 mu |v_z|, omega' = 5 mu |v_z| / r. The friction impulse is mu times the normal impulse, exact: 1e-7.
TEST(SolveContact, ObliqueGrossSliding) {
  ContactCase c = hertz_case(PartnerKind::wall);
  c.hertz.friction = 0.1;
  c.vx = 1.0;
  const auto ref = da::gross_sliding_impact(c.vx, c.vz, 0.1, 1.0, c.radius);
  ASSERT_TRUE(ref.gross_sliding);
  const auto tr = da::solve_contact(c);
  EXPECT_EQ(count(tr, da::EventKind::slip_to_stick), 0);
  EXPECT_NEAR((tr.summary.v_x_after - c.vx) / (ref.vx_after - c.vx), 1.0, 1e-7);
  EXPECT_NEAR(tr.summary.omega_y_after / ref.omega_after, 1.0, 1e-7);
  EXPECT_NEAR(tr.summary.restitution, 1.0, 1e-8);
}

// Two free particles of different size, oblique with spin, damped, with cohesion: total linear momentum
// is conserved to the integration accuracy (1e-9 of the initial momentum scale).
TEST(SolveContact, FreePairConservesMomentum) {
  for (ContactModelKind model : {ContactModelKind::hertz, ContactModelKind::luding}) {
    ContactCase c;
    c.model = model;
    c.partner = PartnerKind::particle;
    c.partner_fixed = false;
    c.partner_radius = 2e-4;
    c.vz = -0.5;
    c.vx = 0.2;
    c.omega_y = 500.0;
    c.gap = 1e-7;
    c.dt = 1e-8;
    c.output_every = 20;
    c.duration = 6e-5;
    c.hertz.bond_number = 10.0;
    const double mi = da::sphere_mass(c.density, c.radius);
    const double mj = da::sphere_mass(c.density, c.partner_radius);
    const auto tr = da::solve_contact(c);
    SCOPED_TRACE(static_cast<int>(model));
    EXPECT_GE(tr.summary.contacts, 1);
    const double p0 = mi * std::hypot(c.vx, c.vz);
    for (const auto& s : tr.samples) {
      EXPECT_NEAR(mi * s.v_x + mj * s.partner_v_x, mi * c.vx, 1e-9 * p0);
      EXPECT_NEAR(mi * s.v_z + mj * s.partner_v_z, mi * c.vz, 1e-9 * p0);
    }
  }
}
