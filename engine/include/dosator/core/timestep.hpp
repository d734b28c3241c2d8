// Time-step safety: the collision time and, where the law has one, the Rayleigh time of the lightest pair.
#pragma once
#include "dosator/contact/laws.hpp"

#include <algorithm>
#include <numbers>
#include <string>

namespace dosator {

struct TimeStepReport {
  // [s] two of the lightest particles of the particle material (Luding: on the k2max branch; Hertz: at
  // the characteristic speed, 0 when it is <= 0). See each law's collision_times.
  double collision_time = 0;
  double rayleigh_time = 0; // [s] of the smallest particle; 0 when the law has none (Luding)
  double dt = 0;
  // dt over the largest safe step of the binding limit, i.e. the larger of dt / (0.1 collision_time)
  // and dt / (0.2 rayleigh_time); above 1 the step is unsafe.
  double limiting_fraction = 0;
  std::string describe() const;
};

// Safe limits: dt <= collision_time / 10 and dt <= 0.2 rayleigh_time (where the law has them).
inline constexpr double max_collision_fraction = 0.1;
inline constexpr double max_rayleigh_fraction = 0.2;

// The report of law Model for particles of material `p`: r_min the smallest radius, density the particle
// density, characteristic_speed the largest expected impact speed (<= 0: unknown).
template <class Model>
TimeStepReport law_time_step_report(const typename Model::Parameters& p, double r_min, double density,
                                    double characteristic_speed, double dt) {
  TimeStepReport r;
  r.dt = dt;
  const double m_min = density * (4.0 / 3.0) * std::numbers::pi * r_min * r_min * r_min;
  LightestPair pair;
  pair.radius = r_min;
  pair.density = density;
  pair.effective_radius = 0.5 * r_min;
  pair.effective_mass = 0.5 * m_min; // two of the lightest particles: lighter than a particle on a wall
  pair.speed = characteristic_speed;
  const CollisionTimes t = Model::collision_times(p, pair);
  r.collision_time = t.collision;
  r.rayleigh_time = t.rayleigh;
  if (t.rayleigh > 0.0) r.limiting_fraction = dt / t.rayleigh / max_rayleigh_fraction;
  if (t.collision > 0.0)
    r.limiting_fraction = std::max(r.limiting_fraction, dt / t.collision / max_collision_fraction);
  return r;
}

// The report of the run's law for the particle material.
TimeStepReport time_step_report(ContactModelKind model, const LawTables& particles, double r_min,
                                double density, double characteristic_speed, double dt);
// Throws InputError naming `context`.dt when dt is above the safe fraction, unless `force`.
void check_time_step(const TimeStepReport& report, bool force, const std::string& context);

} // namespace dosator
