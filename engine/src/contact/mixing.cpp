#include "dosator/contact/hertz.hpp"
#include "dosator/contact/luding.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace dosator {

HertzPairParameters mix_hertz(const HertzParameters& a, const HertzParameters& b, bool partner_is_wall,
                              double density) {
  HertzPairParameters p;
  const double nu_a = a.poisson_ratio, nu_b = b.poisson_ratio;
  p.youngs_eff = 1.0 / ((1.0 - nu_a * nu_a) / a.youngs_modulus + (1.0 - nu_b * nu_b) / b.youngs_modulus); // Eq. 9
  p.shear_eff = 1.0 / (2.0 * (2.0 - nu_a) * (1.0 + nu_a) / a.youngs_modulus +
                       2.0 * (2.0 - nu_b) * (1.0 + nu_b) / b.youngs_modulus); // Eq. 10
  const double e = partner_is_wall ? b.restitution : 0.5 * (a.restitution + b.restitution);
  p.friction = partner_is_wall ? b.friction : 0.5 * (a.friction + b.friction);
  const double bond = partner_is_wall ? b.bond_number : 0.5 * (a.bond_number + b.bond_number);
  // gamma_n = -2 sqrt(5/6) beta sqrt(S_n m), S_n = 2 Y sqrt(R delta): factor = -2 sqrt(5/6) beta sqrt(2 Y).
  p.normal_damping_factor = -2.0 * std::sqrt(5.0 / 6.0) * restitution_beta(e) * std::sqrt(2.0 * p.youngs_eff);
  p.tangential_damping_ratio = std::sqrt(4.0 * p.shear_eff / p.youngs_eff);
  p.cohesion_coefficient = bond * density * bond_reference_gravity * (4.0 / 3.0) * std::numbers::pi;
  p.cohesion_range = partner_is_wall ? b.cohesion_range : 0.5 * (a.cohesion_range + b.cohesion_range);
  return p;
}

LudingPairParameters mix_luding(const LudingParameters& a, const LudingParameters& b, bool partner_is_wall) {
  LudingParameters m = b;
  if (!partner_is_wall) {
    m.k1 = 0.5 * (a.k1 + b.k1);
    m.k2max = 0.5 * (a.k2max + b.k2max);
    m.kc = 0.5 * (a.kc + b.kc);
    m.phi_f = 0.5 * (a.phi_f + b.phi_f);
    m.f0 = 0.5 * (a.f0 + b.f0);
    m.restitution = 0.5 * (a.restitution + b.restitution);
    m.mu_s = 0.5 * (a.mu_s + b.mu_s);
    m.mu_d = 0.5 * (a.mu_d + b.mu_d);
    m.f_k = 0.5 * (a.f_k + b.f_k);
    m.f_gamma = 0.5 * (a.f_gamma + b.f_gamma);
    // Symmetric in the pair: the stricter (holding) variant wins if either material asks for it.
    m.slip_variant = (a.slip_variant == SlipVariant::hold || b.slip_variant == SlipVariant::hold) ? SlipVariant::hold
                                                                                                 : SlipVariant::liggghts;
  }
  LudingPairParameters p;
  p.k1 = m.k1;
  p.k2max = m.k2max;
  p.kc = m.kc;
  p.plastic_limit_factor = m.k2max > m.k1 ? m.k2max / (m.k2max - m.k1) * m.phi_f * 2.0
                                          : std::numeric_limits<double>::infinity(); // Eq. 17
  p.f0 = m.f0;
  if (m.restitution < 1.0) {
    const double ratio = std::numbers::pi / std::log(m.restitution);
    p.damping_factor = std::sqrt(4.0 * m.k1 / (1.0 + ratio * ratio)); // Eq. 20 with k1 (NOTES item 3)
  }
  p.mu_s = m.mu_s;
  p.mu_d = m.mu_d;
  p.tangential_stiffness = m.f_k * m.k1;
  p.f_gamma = m.f_gamma;
  p.slip_variant = m.slip_variant;
  return p;
}

} // namespace dosator
