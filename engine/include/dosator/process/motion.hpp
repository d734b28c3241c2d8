// Prescribed dosator motion: the height z(t) of the tube's lower edge above the floor (z = 0) during one
// dip into the powder bed and the withdrawal back to the start (thesis Section 2.4.2, Eq. 26-30).
//
// Sinusoidal profile (the thesis's model):
//   v(t) = v_hat sin(omega t + theta)                               (Eq. 26)
//   z(t) = z_e - v_hat/omega (cos(omega t + theta) - 1)             (Eq. 27)
//   v_hat = v_bar pi/2                                              (Eq. 28)
//   omega = 4 pi n, n the machine speed in capsules per second      (Eq. 29; two strokes per capsule)
//   theta = acos((z0 - z_e) omega / v_hat - 1) + pi                 (Eq. 30), so that z(0) = z0
// theta lies in [pi, 2 pi]: the tube starts at z0 moving down with v(0) = v_hat sin(theta) <= 0, reaches
// z_e at omega t + theta = 2 pi (bottom_time) with zero speed and is back at z0 at twice that time.
// The mean speed v_bar is 1.43e-4 m/s per capsule/hour (Table 1: 71.5 mm/s at 500 cph, exactly
// proportional at 1500 and 2500 cph), so omega / v_hat = 8 / (3600 * 1.43e-4) = 15.54 1/m whatever n.
// theta comes from Eq. 30, NOT from Table 1's theta column, which does not satisfy z(0) = z0 under Eq. 27
// (NOTES.md item 5). Example: h = 5 mm (z0 = 6 mm), z_e = 0.6 mm: theta = 5.8706, duration 473 ms at
// 500 cph, 94.6 ms at 2500 cph.
// The profile jumps from rest to v(0) at t = 0 and from v(2 bottom_time) back to rest at the end, as in
// the thesis. Before t = 0 and after duration() the tube rests at z0 (velocity 0).
//
// Constant-speed profile (a reference case): down at -speed to z_e, then up at +speed back to z0.
#pragma once

namespace dosator {

enum class MotionKind { sinusoidal, constant_speed };

// Mean dosator speed per machine speed [m/s per capsule/hour] (Table 1).
inline constexpr double mean_speed_per_cph = 1.43e-4;

struct MotionProfile {  // position of the tube's lower edge z(t) above the floor (z = 0)
  MotionKind kind = MotionKind::sinusoidal;
  double z0 = 0.0;      // start height (= bed height h + 1 mm) [m]
  double z_e = 0.0;     // lowest height (gap width) [m]
  double v_hat = 0.0;   // velocity amplitude [m/s] (Eq. 28), sinusoidal only
  double omega = 0.0;   // angular frequency [1/s] (Eq. 29), sinusoidal only
  double theta = 0.0;   // phase [-] (Eq. 30), sinusoidal only
  double speed = 0.0;   // |v| [m/s], constant_speed only; 0 = a tube at rest at z0 (stationary_motion)

  double z(double t) const;          // Eq. 27; z0 before t = 0 and after the cycle ends
  double velocity(double t) const;   // Eq. 26 (dz/dt); 0 before t = 0 and after the end
  double duration() const;           // time to dip and withdraw back to z0 [s]
  double bottom_time() const;        // time at which z = z_e [s]
};

// n_cph: machine speed [capsules/hour]. mean_speed > 0 overrides v_bar = 1.43e-4 n_cph m/s (mean_speed <= 0
// means "from n_cph"); v_hat = v_bar pi/2, omega = 4 pi n_cph/3600, theta from Eq. 30.
// Throws InputError unless n_cph > 0, z0 > z_e >= 0 (finite) and (z0 - z_e) omega / v_hat <= 2: the stroke
// of a sinusoid of amplitude v_hat and frequency omega is 2 v_hat / omega, it cannot cover a longer dip.
MotionProfile sinusoidal_motion(double n_cph, double z0, double z_e, double mean_speed = 0.0);
// Throws InputError unless speed > 0 and z0 > z_e >= 0 (finite).
MotionProfile constant_speed_motion(double speed, double z0, double z_e);
// A tube held at rest with its lower edge at z >= 0 (static tests, filling studies); duration 0.
MotionProfile stationary_motion(double z);

} // namespace dosator
