// A test-only third contact law: the linear spring-dashpot (Cundall & Strack 1979), F_n = k delta - gamma
// v_n, with Coulomb friction on a spring k_t = 2/7 k. It shows what adding a law takes: this one header
// (parameters, normal sub-model, traits) and one entry in a list of laws (test_law_registry.cpp).
// Closed form (NOTES.md, "Public reference results"): omega = sqrt(k/m* - eta^2), eta = gamma/(2 m*),
// t_c = pi/omega, e = exp(-eta t_c).
#pragma once
#include "dosator/contact/law_traits.hpp"
#include "dosator/contact/tangential.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

namespace dosator::testing {

struct LinearParameters {
  double stiffness = 1000.0; // k [N/m]
  double damping = 1e-4;     // gamma [kg/s]
  double friction = 0.5;     // mu [-]
};

struct LinearPairParameters {
  double stiffness = 0, damping = 0, friction = 0;
  friend bool operator==(const LinearPairParameters&, const LinearPairParameters&) = default;
};

struct LinearNormal {
  using Parameters = LinearPairParameters;
  static double evaluate(const PairKinematics& k, double normal_velocity, const Parameters& p,
                         ContactHistory& /*history*/, TangentialInput& tangential) {
    const double fn = p.stiffness * k.overlap - p.damping * normal_velocity;
    tangential.stiffness = (2.0 / 7.0) * p.stiffness;
    tangential.damping = 0.0;
    tangential.mu_static = p.friction;
    tangential.mu_dynamic = p.friction;
    tangential.coulomb_force = std::fabs(fn);
    tangential.variant = SlipVariant::liggghts;
    return fn;
  }
};

struct LinearModel {
  static constexpr std::string_view name = "linear";
  using Parameters = LinearParameters;
  using Normal = LinearNormal;
  using PairParameters = LinearPairParameters;
  struct Slot {
    LinearParameters linear; // material.linear, the [linear] table
  };
  static constexpr auto slot = &Slot::linear;

  using N = NumberParameter<LinearParameters>;
  static constexpr auto numbers = std::to_array<N>({
      {"stiffness", "N/m", &LinearParameters::stiffness, Range::positive()},
      {"damping", "kg/s", &LinearParameters::damping, Range::non_negative()},
      {"friction", "-", &LinearParameters::friction, Range::non_negative()},
  });
  static constexpr std::array<ChoiceParameter<LinearParameters>, 0> choices{};

  // Wall partners carry their own table; two particles get the mean of each coefficient.
  static PairParameters mix(const Parameters& a, const Parameters& b, bool partner_is_wall,
                            double /*density*/) {
    if (partner_is_wall) return {b.stiffness, b.damping, b.friction};
    return {0.5 * (a.stiffness + b.stiffness), 0.5 * (a.damping + b.damping),
            0.5 * (a.friction + b.friction)};
  }

  // t_c = pi / omega of the damped oscillator; an overdamped pair (no rebound) gets the undamped half period.
  static CollisionTimes collision_times(const Parameters& p, const LightestPair& pair) {
    const double m = pair.effective_mass, eta = p.damping / (2.0 * m);
    const double omega2 = p.stiffness / m - eta * eta;
    CollisionTimes t;
    t.collision = std::numbers::pi / std::sqrt(omega2 > 0.0 ? omega2 : p.stiffness / m);
    return t;
  }
};

} // namespace dosator::testing
