// Dosator motion profile (thesis Section 2.4.2, Eq. 26-30, Table 1; NOTES.md item 5).
#include "dosator/error.hpp"
#include "dosator/process/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

using namespace dosator;

namespace {

constexpr double mm = 1e-3;

// Table 1 of the thesis, per machine speed: v_hat [mm/s] (2 decimals), omega [1/s] (2 decimals).
struct Table1Row {
  double n_cph, v_bar_mm, v_hat_mm, omega;
};
constexpr Table1Row table1[] = {{500, 71.5, 112.31, 1.75}, {1500, 214.5, 336.94, 5.24}, {2500, 357.5, 561.56, 8.73}};

} // namespace

// Protects Eq. 28-29 and the mean-speed law v_bar = 1.43e-4 m/s per cph: the table's v_bar exactly (to
// rounding, 1e-15 relative), v_hat and omega to half a unit of the table's last digit (0.005).
TEST(Motion, Table1AmplitudeAndFrequency) {
  for (const auto& row : table1) {
    const MotionProfile m = sinusoidal_motion(row.n_cph, 6 * mm, 0.6 * mm);
    EXPECT_NEAR(m.v_hat / (std::numbers::pi / 2), row.v_bar_mm * mm, 1e-15 * row.v_bar_mm * mm) << row.n_cph;
    EXPECT_NEAR(m.v_hat / mm, row.v_hat_mm, 0.005) << row.n_cph;
    EXPECT_NEAR(m.omega, row.omega, 0.005) << row.n_cph;
    EXPECT_EQ(m.kind, MotionKind::sinusoidal);
  }
}

// Protects the mean_speed override: v_hat = mean_speed pi/2 whatever n_cph; omega still from n_cph.
TEST(Motion, MeanSpeedOverride) {
  const MotionProfile m = sinusoidal_motion(1000, 6 * mm, 0.6 * mm, 0.2);
  EXPECT_DOUBLE_EQ(m.v_hat, 0.2 * std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(m.omega, 4 * std::numbers::pi * 1000 / 3600);
}

// Protects Eq. 30 (theta from z0, z_e), not Table 1's theta column (NOTES item 5): the nine cases of
// Table 1, z0 = h + 1 mm, against the NOTES values to their rounding (5e-5). theta is independent of n.
TEST(Motion, ThetaFromEq30MatchesNotes) {
  struct Case {
    double h, z_e, theta;
  };
  constexpr Case cases[] = {{5, 0.6, 5.8706},   {5, 0.2, 5.8554},   {5, 0.4, 5.8629},
                            {5, 0.8, 5.8784},   {5, 1.0, 5.8864},   {3.75, 0.6, 5.9221},
                            {7.5, 0.6, 5.7825}, {10, 0.6, 5.7067},  {12.5, 0.6, 5.6389}};
  for (const auto& c : cases)
    for (double n : {500.0, 1500.0, 2500.0}) {
      const MotionProfile m = sinusoidal_motion(n, (c.h + 1) * mm, c.z_e * mm);
      EXPECT_NEAR(m.theta, c.theta, 5e-5) << "h = " << c.h << " mm, z_e = " << c.z_e << " mm, n = " << n;
      EXPECT_GT(m.theta, std::numbers::pi);
      EXPECT_LT(m.theta, 2 * std::numbers::pi);
    }
}

// Protects the end points: z(0) = z0 (1e-15 relative), z(bottom_time) = z_e (cos at 2 pi, an O(eps^2)
// deviation: 1e-15 of z0), back at z0 at duration() = 2 bottom_time and resting there afterwards and
// before t = 0; the tube moves down at t = 0 (v = v_hat sin theta < 0) and is at rest at the bottom.
TEST(Motion, EndPoints) {
  for (double n : {500.0, 1500.0, 2500.0})
    for (double h : {3.75, 5.0, 12.5}) {
      const double z0 = (h + 1) * mm, ze = 0.6 * mm;
      const MotionProfile m = sinusoidal_motion(n, z0, ze);
      EXPECT_NEAR(m.z(0.0), z0, 1e-15 * z0);
      const double tb = m.bottom_time();
      EXPECT_NEAR(m.z(tb), ze, 1e-15 * z0);
      EXPECT_NEAR(m.velocity(tb), 0.0, 1e-14 * m.v_hat);
      EXPECT_DOUBLE_EQ(m.duration(), 2 * tb);
      // Just before the end the formula itself returns to z0 (continuity at the end).
      const double te = m.duration() * (1 - 1e-12);
      EXPECT_NEAR(m.z(te), z0, 1e-9 * z0);
      EXPECT_EQ(m.z(m.duration()), z0);
      EXPECT_EQ(m.z(10.0), z0);
      EXPECT_EQ(m.z(-1.0), z0);
      EXPECT_EQ(m.velocity(10.0), 0.0);
      EXPECT_EQ(m.velocity(-1.0), 0.0);
      EXPECT_LT(m.velocity(0.0), 0.0);
      EXPECT_NEAR(m.velocity(0.0), m.v_hat * std::sin(m.theta), 1e-15 * m.v_hat);
      // lowest point of the whole cycle
      for (int k = 0; k <= 1000; ++k) EXPECT_GE(m.z(m.duration() * k / 1000.0), ze * (1 - 1e-15));
    }
}

// Protects Eq. 26 as the derivative of Eq. 27: central difference (z(t+s) - z(t-s)) / 2s, whose error is
// |z'''| s^2/6 <= v_hat omega^2 s^2 / 6 plus rounding 2 eps z0 / (2 s) = eps z0 / s. With s = 1e-5 duration
// at 2500 cph: truncation ~ 0.56 * 76 * 9e-14 / 6 ~ 6e-13 m/s, rounding ~ 2.2e-16 * 6e-3 / 9.5e-7 ~ 1.4e-12
// m/s; tolerance 1e-10 m/s (a 5e-10 relative of v_hat), two orders of margin.
TEST(Motion, VelocityIsDerivativeOfPosition) {
  for (double n : {500.0, 2500.0}) {
    const MotionProfile m = sinusoidal_motion(n, 6 * mm, 0.6 * mm);
    const double s = 1e-5 * m.duration();
    for (int k = 1; k < 100; ++k) {
      const double t = m.duration() * k / 100.0;
      const double fd = (m.z(t + s) - m.z(t - s)) / (2 * s);
      EXPECT_NEAR(m.velocity(t), fd, 1e-10) << "n = " << n << ", t = " << t;
    }
  }
}

// Protects the durations quoted in NOTES item 5: 83-148 ms at 2500 cph, 414-738 ms at 500 cph for h from
// 3.75 to 12.5 mm (z_e = 0.6 mm), i.e. 2 (2 pi - theta) / omega, to the quoted rounding (0.5 ms).
TEST(Motion, DurationsMatchNotes) {
  const MotionProfile fast_lo = sinusoidal_motion(2500, 4.75 * mm, 0.6 * mm);
  const MotionProfile fast_hi = sinusoidal_motion(2500, 13.5 * mm, 0.6 * mm);
  const MotionProfile slow_lo = sinusoidal_motion(500, 4.75 * mm, 0.6 * mm);
  const MotionProfile slow_hi = sinusoidal_motion(500, 13.5 * mm, 0.6 * mm);
  EXPECT_NEAR(fast_lo.duration(), 0.083, 0.0005);
  EXPECT_NEAR(fast_hi.duration(), 0.148, 0.0005);
  EXPECT_NEAR(slow_lo.duration(), 0.414, 0.0005);
  EXPECT_NEAR(slow_hi.duration(), 0.738, 0.0005);
  for (double h : {5.0, 7.5, 10.0}) {
    const MotionProfile f = sinusoidal_motion(2500, (h + 1) * mm, 0.6 * mm);
    const MotionProfile s = sinusoidal_motion(500, (h + 1) * mm, 0.6 * mm);
    EXPECT_GT(f.duration(), fast_lo.duration());
    EXPECT_LT(f.duration(), fast_hi.duration());
    EXPECT_NEAR(s.duration(), 5 * f.duration(), 1e-12); // omega and v_hat both scale with n
  }
}

// Protects the constant-speed profile: linear down, linear up, exact turning point and rest outside.
TEST(Motion, ConstantSpeed) {
  const MotionProfile m = constant_speed_motion(0.1, 6 * mm, 0.6 * mm);
  EXPECT_EQ(m.kind, MotionKind::constant_speed);
  EXPECT_NEAR(m.bottom_time(), 0.054, 1e-16);
  EXPECT_NEAR(m.duration(), 0.108, 2e-16);
  EXPECT_EQ(m.z(0.0), 6 * mm);
  EXPECT_NEAR(m.z(0.01), 5 * mm, 1e-18);
  EXPECT_NEAR(m.z(m.bottom_time()), 0.6 * mm, 1e-18);
  EXPECT_NEAR(m.z(0.064), 1.6 * mm, 1e-17);
  EXPECT_EQ(m.z(1.0), 6 * mm);
  EXPECT_EQ(m.velocity(0.0), -0.1);
  EXPECT_EQ(m.velocity(0.05), -0.1);
  EXPECT_EQ(m.velocity(0.06), 0.1);
  EXPECT_EQ(m.velocity(0.2), 0.0);
  EXPECT_EQ(m.velocity(-0.01), 0.0);
}

TEST(Motion, Stationary) {
  const MotionProfile m = stationary_motion(2 * mm);
  EXPECT_EQ(m.duration(), 0.0);
  for (double t : {-1.0, 0.0, 0.5, 100.0}) {
    EXPECT_EQ(m.z(t), 2 * mm);
    EXPECT_EQ(m.velocity(t), 0.0);
  }
}

// Protects input validation: each bad value gives an InputError naming the parameter.
TEST(Motion, Validation) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] { sinusoidal_motion(0, 6 * mm, 0.6 * mm); }).find("n_cph"), std::string::npos);
  EXPECT_NE(message([] { sinusoidal_motion(-5, 6 * mm, 0.6 * mm); }).find("n_cph"), std::string::npos);
  EXPECT_NE(message([] { sinusoidal_motion(500, 0.5 * mm, 0.6 * mm); }).find("z0"), std::string::npos);
  EXPECT_NE(message([] { sinusoidal_motion(500, 6 * mm, -0.1 * mm); }).find("z_e"), std::string::npos);
  EXPECT_NE(message([] { sinusoidal_motion(500, NAN, 0.6 * mm); }).find("z0"), std::string::npos);
  // omega / v_hat = 15.54 1/m: the stroke 2 v_hat / omega is 128.7 mm; a 200 mm dip has no Eq. 30 phase.
  const std::string stroke = message([] { sinusoidal_motion(500, 0.2, 0.0); });
  EXPECT_NE(stroke.find("(z0 - z_e) omega / v_hat"), std::string::npos) << stroke;
  EXPECT_NE(stroke.find("<= 2"), std::string::npos) << stroke;
  EXPECT_NO_THROW(sinusoidal_motion(500, 0.128, 0.0)); // just inside the stroke
  EXPECT_NE(message([] { constant_speed_motion(0.0, 6 * mm, 0.6 * mm); }).find("speed"), std::string::npos);
  EXPECT_NE(message([] { constant_speed_motion(0.1, 0.6 * mm, 0.6 * mm); }).find("z0"), std::string::npos);
  EXPECT_NE(message([] { stationary_motion(-1.0); }).find("z"), std::string::npos);
}
