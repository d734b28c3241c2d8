#include "dosator/core/timestep.hpp"

#include "dosator/error.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace dosator {

TimeStepReport time_step_report(ContactModelKind model, const HertzParameters& hertz,
                                const LudingParameters& luding, double r_min, double density,
                                double characteristic_speed, double dt) {
  TimeStepReport r;
  r.dt = dt;
  const double m_min = density * (4.0 / 3.0) * std::numbers::pi * r_min * r_min * r_min;
  const double m_eff = 0.5 * m_min; // two of the lightest particles: lighter than a particle on a wall
  if (model == ContactModelKind::luding) {
    // Undamped half period on the stiffest branch (k2max): pi sqrt(m_eff / k2max).
    r.collision_time = std::numbers::pi * std::sqrt(m_eff / luding.k2max);
    r.limiting_fraction = dt / r.collision_time / max_collision_fraction;
  } else {
    const double nu = hertz.poisson_ratio, y = hertz.youngs_modulus;
    const double shear = y / (2.0 * (1.0 + nu));
    // Rayleigh time of the smallest particle (e.g. Li, Xu & Thornton 2005): pi R sqrt(rho/G)/(0.1631 nu + 0.8766).
    r.rayleigh_time = std::numbers::pi * r_min * std::sqrt(density / shear) / (0.1631 * nu + 0.8766);
    double fraction = dt / r.rayleigh_time / max_rayleigh_fraction;
    if (characteristic_speed > 0.0) {
      // Hertz impact of two smallest particles: t_c = 2.94328 delta_max / v,
      // delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985; NOTES.md).
      const double y_eff = 1.0 / (2.0 * (1.0 - nu * nu) / y);
      const double r_eff = 0.5 * r_min;
      const double v = characteristic_speed;
      const double delta_max = std::pow(15.0 * m_eff * v * v / (16.0 * y_eff * std::sqrt(r_eff)), 0.4);
      r.collision_time = 2.94328 * delta_max / v;
      fraction = std::max(fraction, dt / r.collision_time / max_collision_fraction);
    }
    r.limiting_fraction = fraction;
  }
  return r;
}

std::string TimeStepReport::describe() const {
  std::ostringstream s;
  s.precision(4);
  s << "dt = " << dt << " s";
  if (collision_time > 0) s << " = collision time / " << collision_time / dt << " (t_c = " << collision_time << " s)";
  if (rayleigh_time > 0) s << ", " << dt / rayleigh_time << " of the Rayleigh time (" << rayleigh_time << " s)";
  return s.str();
}

void check_time_step(const TimeStepReport& report, bool force, const std::string& context) {
  if (report.limiting_fraction <= 1.0 || force) return;
  std::ostringstream s;
  s.precision(6);
  s << context << (context.empty() ? "" : ": ") << "dt = " << report.dt << " is unsafe: " << report.describe()
    << "; allowed: dt <= collision time / " << 1.0 / max_collision_fraction;
  if (report.rayleigh_time > 0) s << " and dt <= " << max_rayleigh_fraction << " Rayleigh time";
  s << " (use --force-dt to run anyway)";
  throw InputError(s.str());
}

} // namespace dosator
