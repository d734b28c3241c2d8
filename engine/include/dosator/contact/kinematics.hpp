// What a contact kernel sees of a pair: geometry, effective properties and relative velocity.
// Sign conventions (used everywhere, documented in docs/conventions.md):
//  - `normal` is the unit vector from the partner (particle j or the wall) towards particle i;
//  - `overlap` delta_n = R_i + R_j - |x_i - x_j| (Eq. 2), or R_i - distance for a wall; > 0 in contact;
//  - `relative_velocity` is the velocity of i's contact point minus the partner's, so
//    v_n = relative_velocity . normal is negative while the pair approaches;
//  - the returned force acts on i; the partner receives its negative (Newton's third law).
#pragma once
#include "dosator/contact/lanes.hpp"
#include "dosator/core/vec3.hpp"

#include <cstdint>

namespace dosator {

// The kernels are templates over the lane type T (lanes.hpp): T = double is one contact (these names
// without "Of" are that instantiation), T = Lanes<...> is W contacts of the SIMD pair loop.
template <class T>
struct PairKinematicsOf {
  Vec3Of<T> normal;
  T overlap = 0.0;             // delta_n [m]
  Vec3Of<T> relative_velocity; // [m/s]
  T effective_radius = 0.0;    // R_eff [m], Eq. 7 (R_wall = infinity: R_eff = R_i)
  T effective_mass = 0.0;      // m_eff [kg], Eq. 8 (wall: m_eff = m_i)
};
using PairKinematics = PairKinematicsOf<double>;

// State a contact carries from step to step. Zero-initialised = a fresh contact.
template <class T>
struct ContactHistoryOf {
  Vec3Of<T> spring;  // tangential spring delta_t [m], in the current tangent plane
  T delta_max = 0.0; // Luding: largest overlap so far (NOTES item 3) [m]
  typename LaneTypes<T>::Flag
      sliding{}; // Luding `hold` slip variant: 1 while the spring is held at the dynamic level
};
using ContactHistory = ContactHistoryOf<double>;

template <class T>
struct ContactForceOf {
  Vec3Of<T> force;      // total contact force on i [N]
  Vec3Of<T> tangential; // its tangential part [N] (the torque on i is -a_i n x tangential)
  T normal_force = 0.0; // signed normal force on i along `normal` [N], > 0 repulsive
};
using ContactForce = ContactForceOf<double>;

// Relative velocity of i's contact point with respect to j's for lever arms a_i, a_j (the radii):
// v_i - v_j - (a_i w_i + a_j w_j) x n, with n from j to i. For a wall a_j = 0 and v_j the wall velocity.
template <class T>
DOSATOR_KERNEL Vec3Of<T> contact_relative_velocity_of(const Vec3Of<T>& v_i, const Vec3Of<T>& w_i, T a_i,
                                                      const Vec3Of<T>& v_j, const Vec3Of<T>& w_j, T a_j,
                                                      const Vec3Of<T>& n) {
  return v_i - v_j - cross(a_i * w_i + a_j * w_j, n);
}
inline Vec3 contact_relative_velocity(const Vec3& v_i, const Vec3& w_i, double a_i, const Vec3& v_j,
                                      const Vec3& w_j, double a_j, const Vec3& n) {
  return contact_relative_velocity_of<double>(v_i, w_i, a_i, v_j, w_j, a_j, n);
}

// Kinematics of particle i against particle j from their separation d = x_i - x_j (minimum image) and its
// length dist (Eq. 2, 7, 8): the one definition the pair loop and the benchmarks use.
template <class T>
DOSATOR_KERNEL PairKinematicsOf<T> pair_kinematics_of(const Vec3Of<T>& d, T dist, T r_i, T r_j, T m_i, T m_j,
                                                      const Vec3Of<T>& v_i, const Vec3Of<T>& w_i,
                                                      const Vec3Of<T>& v_j, const Vec3Of<T>& w_j) {
  PairKinematicsOf<T> k;
  k.normal = (1.0 / dist) * d;
  k.overlap = (r_i + r_j) - dist;
  k.effective_radius = r_i * r_j / (r_i + r_j);
  k.effective_mass = m_i * m_j / (m_i + m_j);
  k.relative_velocity = contact_relative_velocity_of<T>(v_i, w_i, r_i, v_j, w_j, r_j, k.normal);
  return k;
}
inline PairKinematics pair_kinematics(const Vec3& d, double dist, double r_i, double r_j, double m_i,
                                      double m_j, const Vec3& v_i, const Vec3& w_i, const Vec3& v_j,
                                      const Vec3& w_j) {
  return pair_kinematics_of<double>(d, dist, r_i, r_j, m_i, m_j, v_i, w_i, v_j, w_j);
}

} // namespace dosator
