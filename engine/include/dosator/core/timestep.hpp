// Time-step safety: collision time of the stiffest, lightest pair and the Rayleigh time.
#pragma once
#include "dosator/contact/parameters.hpp"

#include <string>

namespace dosator {

struct TimeStepReport {
  double collision_time = 0;  // [s] stiffest, lightest pair (Luding: k2max; Hertz: at the characteristic speed)
  double rayleigh_time = 0;   // [s] Hertz only (0 for Luding)
  double dt = 0;
  double limiting_fraction = 0; // dt over the binding limit time (collision or Rayleigh)
  std::string describe() const;
};

// Safe limits: dt <= collision_time / 10 (Luding, Hertz) and dt <= 0.2 rayleigh_time (Hertz).
inline constexpr double max_collision_fraction = 0.1;
inline constexpr double max_rayleigh_fraction = 0.2;

// r_min: the smallest radius; density: particle density; characteristic_speed: the largest expected
// impact speed (Hertz collision time depends on it; <= 0 uses the Rayleigh time only).
// wall_present: a wall contact (R_eff = R, m_eff = m) is also considered.
TimeStepReport time_step_report(ContactModelKind model, const HertzParameters& hertz,
                                const LudingParameters& luding, double r_min, double density,
                                double characteristic_speed, double dt);

// Throws InputError naming `context`.dt when dt is above the safe fraction, unless `force`.
void check_time_step(const TimeStepReport& report, bool force, const std::string& context);

} // namespace dosator
