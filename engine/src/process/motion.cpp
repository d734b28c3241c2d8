#include "dosator/process/motion.hpp"

#include "dosator/error.hpp"
#include "dosator/contact/parameters.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace dosator {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

std::string g17(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void validate_heights(double z0, double z_e, std::string_view context) {
  require_non_negative(z_e, context, "z_e");
  if (!(z0 > z_e) || !std::isfinite(z0))
    throw InputError(std::string(context) + ": z0 = " + g17(z0) +
                     " is out of range: must be > z_e = " + g17(z_e) +
                     " and finite (the start height above the floor exceeds the gap width)");
}

} // namespace

double MotionProfile::bottom_time() const {
  if (kind == MotionKind::sinusoidal) return (two_pi - theta) / omega;
  return speed > 0.0 ? (z0 - z_e) / speed : 0.0;
}

double MotionProfile::duration() const { return 2.0 * bottom_time(); }

double MotionProfile::z(double t) const {
  if (!(t > 0.0) || !(t < duration())) return z0;
  if (kind == MotionKind::sinusoidal) return z_e - (v_hat / omega) * (std::cos(omega * t + theta) - 1.0);
  const double tb = bottom_time();
  return t < tb ? z0 - speed * t : z_e + speed * (t - tb);
}

double MotionProfile::velocity(double t) const {
  if (!(t >= 0.0) || !(t < duration())) return 0.0;
  if (kind == MotionKind::sinusoidal) return v_hat * std::sin(omega * t + theta);
  return t < bottom_time() ? -speed : speed;
}

MotionProfile sinusoidal_motion(double n_cph, double z0, double z_e, double mean_speed) {
  constexpr std::string_view ctx = "sinusoidal motion";
  require_positive(n_cph, ctx, "n_cph");
  if (!std::isfinite(mean_speed))
    throw InputError("sinusoidal motion: mean_speed = " + g17(mean_speed) +
                     " is out of range: must be finite (<= 0 means 1.43e-4 m/s per capsule/hour)");
  validate_heights(z0, z_e, ctx);
  MotionProfile m;
  m.kind = MotionKind::sinusoidal;
  m.z0 = z0;
  m.z_e = z_e;
  const double v_bar = mean_speed > 0.0 ? mean_speed : mean_speed_per_cph * n_cph; // Table 1
  m.v_hat = v_bar * (std::numbers::pi / 2.0);                                        // Eq. 28
  m.omega = 4.0 * std::numbers::pi * (n_cph / 3600.0);                               // Eq. 29
  const double ratio = (z0 - z_e) * m.omega / m.v_hat;
  if (!(ratio <= 2.0))
    throw InputError("sinusoidal motion: (z0 - z_e) omega / v_hat = " + g17(ratio) +
                     " is out of range: must be <= 2 (Eq. 30: the sinusoid of amplitude v_hat = " +
                     g17(m.v_hat) + " m/s and omega = " + g17(m.omega) + " 1/s has a stroke of 2 v_hat/omega = " +
                     g17(2.0 * m.v_hat / m.omega) + " m, shorter than the dip z0 - z_e = " + g17(z0 - z_e) +
                     " m; raise mean_speed or lower z0)");
  m.theta = std::acos(ratio - 1.0) + std::numbers::pi; // Eq. 30
  return m;
}

MotionProfile constant_speed_motion(double speed, double z0, double z_e) {
  constexpr std::string_view ctx = "constant-speed motion";
  require_positive(speed, ctx, "speed");
  validate_heights(z0, z_e, ctx);
  MotionProfile m;
  m.kind = MotionKind::constant_speed;
  m.z0 = z0;
  m.z_e = z_e;
  m.speed = speed;
  return m;
}

MotionProfile stationary_motion(double z) {
  require_non_negative(z, "stationary motion", "z");
  MotionProfile m;
  m.kind = MotionKind::constant_speed;
  m.z0 = z;
  m.z_e = z;
  m.speed = 0.0;
  return m;
}

} // namespace dosator
