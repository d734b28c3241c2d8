// Hertz normal sub-model (thesis Eq. 7-15 with the damping of NOTES item 1, the LIGGGHTS form the thesis
// ran).
#pragma once
#include "dosator/contact/kinematics.hpp"
#include "dosator/contact/law_traits.hpp"
#include "dosator/contact/tangential.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

namespace dosator {

// Reference gravitational acceleration for the Bond-number cohesion of Eq. 15 (m/s^2). It is a material
// constant here, deliberately independent of the simulation's gravity setting, so that switching gravity
// off in a single-contact test does not switch cohesion off.
inline constexpr double bond_reference_gravity = 9.81;

// Hertz model, thesis Section 2.2 (Table 2 gives the calibrated values).
struct HertzParameters {
  double youngs_modulus = 25e6; // Y [Pa]
  double poisson_ratio = 0.3;   // nu [-]
  double restitution = 0.45;    // e [-], 1 = no damping
  double friction = 0.5;        // mu [-], Coulomb coefficient (static = dynamic)
  // Bo [-], constant cohesion F0 = -Bo rho g 4/3 pi R_eff^3 (Eq. 15, NOTES item 2)
  double bond_number = 400.0;
  // s_c [m]: F0 also acts on a pair apart by up to s_c (delta_n >= -s_c); 0 = Eq. 15 as printed, F0 in
  // contact only. A project option, not the thesis' (calibration README, "A cohesion range").
  double cohesion_range = 0.0;
};

// Constants of one material pair, computed once (mixing of Eq. 9-10).
struct HertzPairParameters {
  double youngs_eff = 0;               // Y_eff [Pa], Eq. 9
  double shear_eff = 0;                // G_eff [Pa], Eq. 10
  double normal_damping_factor = 0;    // gamma_n = factor sqrt(m_eff sqrt(R_eff delta_n)) [sqrt(Pa)]
  double tangential_damping_ratio = 0; // gamma_t / gamma_n = sqrt(S_t / S_n) = sqrt(4 G_eff / Y_eff)
  double friction = 0;
  double cohesion_coefficient = 0; // F_0 = -cohesion_coefficient R_eff^3 [N/m^3] = Bo rho g 4/3 pi (Eq. 15)
  double cohesion_range = 0;       // s_c [m]: F_0 acts while delta_n >= -s_c (0: in contact only)
  friend bool operator==(const HertzPairParameters&, const HertzPairParameters&) = default;
};

// Mixed constants. Y_eff and G_eff combine both materials (Eq. 9-10). The scalar coefficients (e, mu, Bo,
// s_c) are taken from `partner` when `partner_is_wall` (the wall carries its own table), else averaged so
// that the pair is symmetric. `density` is the particle density entering the cohesion of Eq. 15.
HertzPairParameters mix_hertz(const HertzParameters& a, const HertzParameters& b, bool partner_is_wall,
                              double density);

// LIGGGHTS damping prefactor beta = ln(e) / sqrt(ln^2 e + pi^2) (NOTES item 1); 0 for e = 1.
inline double restitution_beta(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

struct HertzNormal {
  using Parameters = HertzPairParameters;
  // Returns the normal force and fills the tangential inputs that depend on the normal state.
  template <class T>
  DOSATOR_KERNEL static T evaluate(const PairKinematicsOf<T>& k, T normal_velocity, const Parameters& p,
                                   ContactHistoryOf<T>& /*history*/, TangentialInputOf<T>& tangential) {
    using lane::abs, lane::max, lane::select, lane::sqrt;
    // delta_n < 0 reaches the law only within a cohesion range s_c > 0 (the pair loop's reach): there the
    // spring and its damping are zero (max(delta_n, 0) leaves every touching lane's value as it is). The
    // branch on s_c is the same for every lane; s_c = 0 runs Eq. 15 as printed, without the selects.
    const bool ranged = p.cohesion_range > 0.0;
    const T overlap = ranged ? max(k.overlap, T(0.0)) : k.overlap;
    const T sqrt_rd = sqrt(k.effective_radius * overlap);
    const T spring = (4.0 / 3.0) * p.youngs_eff * sqrt_rd * overlap; // k_n delta_n, Eq. 11
    // gamma_n = -2 sqrt(5/6) beta sqrt(S_n m_eff), S_n = 2 Y_eff sqrt(R delta) (NOTES item 1).
    const T gamma_n = p.normal_damping_factor * sqrt(k.effective_mass * sqrt_rd);
    const T r3 = k.effective_radius * k.effective_radius * k.effective_radius;
    // Eq. 15, acting while delta_n >= -s_c; a pair of another table entry further apart than its own s_c
    // (kept by a wider entry's reach) gets none.
    T f0 = -p.cohesion_coefficient * r3;
    if (ranged) f0 = select(k.overlap >= -p.cohesion_range, f0, T(0.0));
    const T repulsive = spring - gamma_n * normal_velocity;    // Eq. 1 without F_0
    tangential.stiffness = 8.0 * p.shear_eff * sqrt_rd;        // k_t = S_t, Eq. 12
    tangential.damping = p.tangential_damping_ratio * gamma_n; // NOTES item 1
    tangential.mu_static = p.friction;
    tangential.mu_dynamic = p.friction;
    // Coulomb load: the non-cohesive part of the normal force, as Eq. 21 does for the Luding model
    // (cohesion presses the surfaces together and so adds to the frictional strength).
    tangential.coulomb_force = abs(repulsive);
    tangential.variant = SlipVariant::liggghts;
    return repulsive + f0;
  }
};

// The Hertz law's traits (law_traits.hpp), registered in laws.hpp.
struct HertzModel {
  static constexpr std::string_view name = "hertz";
  using Parameters = HertzParameters;
  using Normal = HertzNormal;
  using PairParameters = HertzPairParameters;
  struct Slot {
    HertzParameters hertz; // material.hertz, the [hertz] table
  };
  static constexpr auto slot = &Slot::hertz;

  using N = NumberParameter<HertzParameters>;
  static constexpr auto numbers = std::to_array<N>({
      {"youngs_modulus", "Pa", &HertzParameters::youngs_modulus, Range::positive()},
      // nu < 0.5 keeps Y_eff finite (Eq. 9); nu > -1 keeps G_eff positive (Eq. 10).
      {"poisson_ratio", "-", &HertzParameters::poisson_ratio, Range::open(-1.0, 0.5)},
      {"restitution", "-", &HertzParameters::restitution, Range::open_closed(0.0, 1.0)},
      {"friction", "-", &HertzParameters::friction, Range::non_negative()},
      {"bond_number", "-", &HertzParameters::bond_number, Range::non_negative()},
      {"cohesion_range", "m", &HertzParameters::cohesion_range, Range::non_negative()},
  });
  static constexpr std::array<ChoiceParameter<HertzParameters>, 0> choices{};

  static PairParameters mix(const Parameters& a, const Parameters& b, bool partner_is_wall, double density) {
    return mix_hertz(a, b, partner_is_wall, density);
  }

  static CollisionTimes collision_times(const Parameters& p, const LightestPair& pair) {
    CollisionTimes t;
    const double nu = p.poisson_ratio, y = p.youngs_modulus;
    const double shear = y / (2.0 * (1.0 + nu));
    // Rayleigh time of the smallest particle (e.g. Li, Xu & Thornton 2005):
    // pi R sqrt(rho/G) / (0.1631 nu + 0.8766).
    t.rayleigh = std::numbers::pi * pair.radius * std::sqrt(pair.density / shear) / (0.1631 * nu + 0.8766);
    if (pair.speed > 0.0) {
      // Hertz impact of two smallest particles: t_c = 2.94328 delta_max / v,
      // delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985; NOTES.md).
      const double y_eff = 1.0 / (2.0 * (1.0 - nu * nu) / y);
      const double v = pair.speed;
      const double delta_max = std::pow(
          15.0 * pair.effective_mass * v * v / (16.0 * y_eff * std::sqrt(pair.effective_radius)), 0.4);
      t.collision = 2.94328 * delta_max / v;
    }
    return t;
  }
};

} // namespace dosator
