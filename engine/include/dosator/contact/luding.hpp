// Luding elasto-plastic adhesive normal sub-model (thesis Eq. 16-23 with the LIGGGHTS semantics of
// NOTES items 3-4, which the thesis ran; Eq. 19 as printed is wrong beyond the plastic flow limit).
#pragma once
#include "dosator/contact/kinematics.hpp"
#include "dosator/contact/law_traits.hpp"
#include "dosator/contact/tangential.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>

namespace dosator {

// Luding model, thesis Section 2.3 (Table 3 gives the calibrated values). Absolute values, SI: unlike
// LIGGGHTS, k2max and kc are stiffnesses, not ratios to k1, and mu_d is a coefficient, not mu_d/mu_s.
struct LudingParameters {
  double k1 = 100.0;    // loading stiffness [N/m]
  double k2max = 800.0; // maximum un/reloading stiffness [N/m]
  double kc = 33.0;     // cohesive (adhesion) stiffness [N/m]
  double phi_f = 0.05;  // plasticity depth [-], delta_0 = phi_f 2 R_eff (Eq. 16)
  double f0 = -1e-5;    // constant pull-off force [N], <= 0 (attractive)
  double restitution = 0.8;
  double mu_s = 0.8;    // static friction coefficient [-]
  double mu_d = 0.3;    // dynamic friction coefficient [-], <= mu_s
  double f_k = 0.8;     // k_t / k1 [-] (Eq. 22)
  double f_gamma = 0.2; // gamma_t / gamma_n [-] (Eq. 23)
  SlipVariant slip_variant = SlipVariant::liggghts;
};

struct LudingPairParameters {
  double k1 = 0, k2max = 0, kc = 0; // [N/m]
  // delta*_max = plastic_limit_factor R_eff = k2max/(k2max-k1) phi_f 2 R_eff (Eq. 17); +inf when k2max = k1
  double plastic_limit_factor = 0;
  double f0 = 0; // [N]
  double damping_factor =
      0; // gamma_n = damping_factor sqrt(m_eff) = sqrt(4 m_eff k1/(1+(pi/ln e)^2)), Eq. 20
  double mu_s = 0, mu_d = 0;
  double tangential_stiffness = 0; // k_t = f_k k1 (Eq. 22) [N/m]
  double f_gamma = 0;              // gamma_t = f_gamma gamma_n (Eq. 23)
  SlipVariant slip_variant = SlipVariant::liggghts;
  friend bool operator==(const LudingPairParameters&, const LudingPairParameters&) = default;
};

// Wall partners carry their own table (used as is); two particles of different materials get the
// arithmetic mean of each parameter so that the pair is symmetric.
LudingPairParameters mix_luding(const LudingParameters& a, const LudingParameters& b, bool partner_is_wall);

struct LudingNormal {
  using Parameters = LudingPairParameters;
  // Branches on the overlap are selects (lanes.hpp); branches on the pair constants alone are the same for
  // every lane and stay branches.
  template <class T>
  DOSATOR_KERNEL static T evaluate(const PairKinematicsOf<T>& k, T normal_velocity, const Parameters& p,
                                   ContactHistoryOf<T>& h, TangentialInputOf<T>& tangential) {
    using lane::abs, lane::any, lane::max, lane::min, lane::select, lane::sqrt;
    const T delta = k.overlap;
    const T plastic_limit = p.plastic_limit_factor * k.effective_radius; // delta*_max, Eq. 17
    T delta_max = max(h.delta_max, delta);
    // Beyond the plastic flow limit: load and unload on the k2max line through (delta*_max, k1 delta*_max).
    const T plastic = p.k2max * (delta - plastic_limit) + p.k1 * plastic_limit;
    const T k2 = p.k1 + (p.k2max - p.k1) * (delta_max / plastic_limit); // Eq. 18
    const T elastic =
        min(p.k1 * delta, k2 * (delta - delta_max) + p.k1 * delta_max); // Eq. 19, first two cases
    T f = select(delta_max >= plastic_limit, plastic, elastic);
    // Cohesive branch (Eq. 19, third case). delta_max moves so that the un/reloading line through it
    // meets the cohesive line at the current overlap, and a later reload leaves it continuously.
    // NOTES item 3 writes delta_max := (k2 + kc)/(k2 - k1) delta with the k2 of the *old* delta_max; but
    // k2 itself depends on delta_max (Eq. 18), so after that reset the line no longer passes through
    // (delta, -kc delta): a contact at rest leaves the cohesive line on the next step (a force jump of up
    // to ~20 % with Table 3's values). We solve k2(dm) (delta - dm) + k1 dm = -kc delta for dm with
    // k2(dm) = k1 + (k2max - k1) dm / delta*_max, the self-consistent root (the fixed point the LIGGGHTS
    // reset converges to, and the continuous limit used by analytic/):
    //   dm = (delta + sqrt(delta^2 + 4 (k1 + kc) delta delta*_max / (k2max - k1))) / 2.
    // On the k2max line (beyond the plastic limit) the line does not depend on delta_max; the cohesive
    // line is reached there only below the intersection, where the root is < delta*_max.
    const MaskOf<T> cohesive = f <= -p.kc * delta;
    if (any(cohesive)) {
      f = select(cohesive, -p.kc * delta, f);
      if (p.k2max > p.k1) {
        const T c = 4.0 * (p.k1 + p.kc) * delta * plastic_limit / (p.k2max - p.k1);
        const T root = min(0.5 * (delta + sqrt(delta * delta + c)), max(delta_max, plastic_limit));
        delta_max = select(cohesive, root, delta_max);
      }
    }
    h.delta_max = delta_max;
    const T gamma_n = p.damping_factor * sqrt(k.effective_mass);
    const T fn = f - gamma_n * normal_velocity + p.f0;
    tangential.stiffness = p.tangential_stiffness;
    tangential.damping = p.f_gamma * gamma_n;
    tangential.mu_static = p.mu_s;
    tangential.mu_dynamic = p.mu_d;
    tangential.coulomb_force = abs(fn + p.kc * delta - p.f0); // Eq. 21
    tangential.variant = p.slip_variant;
    return fn;
  }
};

// The Luding law's traits (law_traits.hpp), registered in laws.hpp.
struct LudingModel {
  static constexpr std::string_view name = "luding";
  using Parameters = LudingParameters;
  using Normal = LudingNormal;
  using PairParameters = LudingPairParameters;
  struct Slot {
    LudingParameters luding; // material.luding, the [luding] table
  };
  static constexpr auto slot = &Slot::luding;

  using N = NumberParameter<LudingParameters>;
  static constexpr auto numbers = std::to_array<N>({
      {"k1", "N/m", &LudingParameters::k1, Range::positive()},
      {"k2max", "N/m", &LudingParameters::k2max, Range::at_least("k1", "(0 < k1 <= k2max)")},
      {"kc", "N/m", &LudingParameters::kc, Range::non_negative()},
      {"phi_f", "-", &LudingParameters::phi_f, Range::closed(0.0, 1.0)},
      {"f0", "N", &LudingParameters::f0, Range::at_most(0.0, "(a pull-off force is attractive)")},
      {"restitution", "-", &LudingParameters::restitution, Range::open_closed(0.0, 1.0)},
      {"mu_s", "-", &LudingParameters::mu_s, Range::non_negative()},
      {"mu_d", "-", &LudingParameters::mu_d, Range::closed(0.0, "mu_s")},
      {"f_k", "-", &LudingParameters::f_k, Range::positive()},
      {"f_gamma", "-", &LudingParameters::f_gamma, Range::non_negative()},
  });
  static constexpr std::array<ChoiceParameter<LudingParameters>, 1> choices{{
      {"slip_variant", slip_variant_names,
       [](const LudingParameters& p) { return static_cast<std::size_t>(p.slip_variant); },
       [](LudingParameters& p, std::size_t k) { p.slip_variant = static_cast<SlipVariant>(k); }},
  }};

  static PairParameters mix(const Parameters& a, const Parameters& b, bool partner_is_wall,
                            double /*density*/) {
    return mix_luding(a, b, partner_is_wall);
  }

  static CollisionTimes collision_times(const Parameters& p, const LightestPair& pair) {
    CollisionTimes t;
    // Undamped half period on the stiffest branch (k2max): pi sqrt(m_eff / k2max).
    t.collision = std::numbers::pi * std::sqrt(pair.effective_mass / p.k2max);
    return t;
  }
};

} // namespace dosator
