// An outside program on the installed public API: the Hertz contact kernel (<dosator/contact/contact_law.hpp>)
// drives one elastic sphere-wall impact by velocity Verlet, and the peak force and contact time are compared
// with the closed form of dosator::analytic (Johnson 1985: F_max = 4/3 Y* sqrt(R*) delta_max^1.5,
// t_c = 2.94328 delta_max / v). With dt = t_c / 2000 the second-order integrator is far inside 1e-3.
#include <dosator/analytic/closed_form.hpp>
#include <dosator/contact/contact_law.hpp>
#include <dosator/version.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const double radius = 1e-3, density = 2500, youngs_eff = 1e8, speed = 0.5;
  const double mass = density * 4.0 / 3.0 * 3.141592653589793 * radius * radius * radius;
  const dosator::analytic::HertzImpact expected =
      dosator::analytic::hertz_elastic_impact(youngs_eff, radius, mass, speed);

  dosator::HertzPairParameters p; // elastic, frictionless, no cohesion: the Hertz spring alone
  p.youngs_eff = youngs_eff;
  p.shear_eff = youngs_eff;
  dosator::ContactHistory history;
  const double dt = expected.contact_time / 2000;
  double z = radius, v = -speed, force = 0, peak = 0, t = 0, t_in = -1, t_out = -1;
  auto evaluate = [&] {
    dosator::PairKinematics k;
    k.normal = {0, 0, 1};
    k.overlap = radius - z;
    k.relative_velocity = {0, 0, v};
    k.effective_radius = radius;
    k.effective_mass = mass;
    force = k.overlap > 0 ? dosator::HertzLaw::evaluate(k, p, history, dt).normal_force : 0.0;
  };
  evaluate();
  for (int step = 0; step < 10000 && t_out < 0; ++step) {
    v += 0.5 * dt * force / mass;
    z += dt * v;
    evaluate();
    v += 0.5 * dt * force / mass;
    t += dt;
    if (force > 0 && t_in < 0) t_in = t - dt;
    if (force <= 0 && t_in >= 0) t_out = t;
    if (force > peak) peak = force;
  }
  const double force_error = std::fabs(peak / expected.force_max - 1);
  const double time_error = std::fabs((t_out - t_in) / expected.contact_time - 1);
  std::printf("dosator %s: F_max %.6g N (closed form %.6g, error %.1e), t_c %.6g s (%.6g, error %.1e)\n",
              dosator::version, peak, expected.force_max, force_error, t_out - t_in, expected.contact_time,
              time_error);
  return force_error < 1e-3 && time_error < 2e-3 ? 0 : 1;
}
