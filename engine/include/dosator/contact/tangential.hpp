// Tangential sub-model shared by both laws: a Coulomb-limited linear spring with viscous damping
// (thesis Eq. 3-6; Luding's static-to-dynamic jump of Section 3.1.4 / NOTES item 4 when mu_d < mu_s).
#pragma once
#include "dosator/contact/kinematics.hpp"
#include "dosator/contact/parameters.hpp"

namespace dosator {

template <class T>
struct TangentialInputOf {
  T stiffness = 0.0;                           // k_t [N/m]
  T damping = 0.0;                             // gamma_t [kg/s]
  T mu_static = 0.0;                           // sliding starts when k_t |delta_t| > mu_static F_C (Eq. 4)
  T mu_dynamic = 0.0;                          // force while sliding = mu_dynamic F_C (Hertz: = mu_static)
  T coulomb_force = 0.0;                       // F_C >= 0 [N]: the normal load the Coulomb criterion uses
  SlipVariant variant = SlipVariant::liggghts; // the same for every lane (one pair table entry)
};
using TangentialInput = TangentialInputOf<double>;

// Advances the spring by v_t dt after bringing it into the current tangent plane (magnitude kept,
// as LIGGGHTS does), applies the Coulomb limit and returns the tangential force on i. Branches are
// selects (lanes.hpp): each value below is what the branch that selects it computes.
template <class T>
DOSATOR_KERNEL Vec3Of<T> coulomb_spring(ContactHistoryOf<T>& h, const Vec3Of<T>& n, const Vec3Of<T>& v_t,
                                        double dt, const TangentialInputOf<T>& in) {
  using lane::any, lane::is_set, lane::select, lane::sqrt, lane::to_flag;
  // Rotate the stored spring into the plane normal to n. Rescaling to the old length keeps the stored
  // elastic energy when the contact plane turns (rigid-body rotation of the pair must not load it).
  Vec3Of<T> s = h.spring;
  const T old_len2 = dot(s, s);
  const MaskOf<T> stored = old_len2 > 0.0;
  if (any(stored)) {
    const Vec3Of<T> projected = s - dot(s, n) * n;
    const T new_len2 = dot(projected, projected);
    const Vec3Of<T> rescaled = projected * sqrt(old_len2 / new_len2);
    s = select(stored, select(new_len2 > 0.0, rescaled, projected), s);
  }
  s += dt * v_t; // Eq. 5
  const T spring_force2 = in.stiffness * in.stiffness * dot(s, s);
  const T static_limit = in.mu_static * in.coulomb_force;
  const T dynamic_limit = in.mu_dynamic * in.coulomb_force;
  MaskOf<T> slides = spring_force2 > static_limit * static_limit;
  if (in.variant == SlipVariant::hold)
    slides = slides | (is_set(h.sliding) & (spring_force2 > dynamic_limit * dynamic_limit)); // held
  // Sticking: Eq. 3.
  Vec3Of<T> force = -in.stiffness * s - in.damping * v_t;
  h.sliding = to_flag(slides);
  if (any(slides)) {
    // Sliding: Eq. 6 with the dynamic coefficient: the force sits at mu_d F_C against the spring and the
    // spring is truncated to match it (no damping in that step, as in LIGGGHTS); a zero spring gives zero.
    const T len = sqrt(dot(s, s));
    const MaskOf<T> stretched = len > 0.0;
    const Vec3Of<T> slide_force = (-dynamic_limit / len) * s;
    const Vec3Of<T> truncated = (-1.0 / in.stiffness) * slide_force;
    force = select(slides, select(stretched, slide_force, Vec3Of<T>{}), force);
    s = select(slides & stretched, truncated, s);
  }
  h.spring = s;
  return force;
}

} // namespace dosator
