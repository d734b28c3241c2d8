// Tangential sub-model shared by both laws: a Coulomb-limited linear spring with viscous damping
// (thesis Eq. 3-6; Luding's static-to-dynamic jump of Section 3.1.4 / NOTES item 4 when mu_d < mu_s).
#pragma once
#include "dosator/contact/kinematics.hpp"
#include "dosator/contact/parameters.hpp"

namespace dosator {

struct TangentialInput {
  double stiffness;     // k_t [N/m]
  double damping;       // gamma_t [kg/s]
  double mu_static;     // sliding starts when k_t |delta_t| > mu_static F_C (Eq. 4)
  double mu_dynamic;    // force while sliding = mu_dynamic F_C (Hertz: = mu_static)
  double coulomb_force; // F_C >= 0 [N]: the normal load the Coulomb criterion uses
  SlipVariant variant;
};

// Advances the spring by v_t dt after bringing it into the current tangent plane (magnitude kept,
// as LIGGGHTS does), applies the Coulomb limit and returns the tangential force on i.
inline Vec3 coulomb_spring(ContactHistory& h, const Vec3& n, const Vec3& v_t, double dt,
                           const TangentialInput& in) {
  // Rotate the stored spring into the plane normal to n. Rescaling to the old length keeps the stored
  // elastic energy when the contact plane turns (rigid-body rotation of the pair must not load it).
  Vec3 s = h.spring;
  const double old_len2 = dot(s, s);
  if (old_len2 > 0.0) {
    s -= dot(s, n) * n;
    const double new_len2 = dot(s, s);
    if (new_len2 > 0.0) s *= std::sqrt(old_len2 / new_len2);
  }
  s += dt * v_t; // Eq. 5
  const double spring_force2 = in.stiffness * in.stiffness * dot(s, s);
  const double static_limit = in.mu_static * in.coulomb_force;
  const double dynamic_limit = in.mu_dynamic * in.coulomb_force;
  const bool slips = spring_force2 > static_limit * static_limit;
  const bool held = in.variant == SlipVariant::hold && h.sliding != 0 &&
                    spring_force2 > dynamic_limit * dynamic_limit;
  Vec3 force;
  if (slips || held) {
    // Eq. 6 with the dynamic coefficient: the force sits at mu_d F_C against the spring and the spring is
    // truncated to match it (no damping in that step, as in LIGGGHTS).
    const double len = std::sqrt(dot(s, s));
    if (len > 0.0) {
      force = (-dynamic_limit / len) * s;
      s = (-1.0 / in.stiffness) * force;
    } else {
      force = {};
    }
    h.sliding = 1;
  } else {
    force = -in.stiffness * s - in.damping * v_t; // Eq. 3
    h.sliding = 0;
  }
  h.spring = s;
  return force;
}

} // namespace dosator
