#include "dosator/core/timestep.hpp"

#include "dosator/error.hpp"

#include <sstream>

namespace dosator {

TimeStepReport time_step_report(ContactModelKind model, const LawTables& particles, double r_min,
                                double density, double characteristic_speed, double dt) {
  return visit_contact_model(model, [&]<class Model>(LawTag<Model>) {
    return law_time_step_report<Model>(law_parameters<Model>(particles), r_min, density, characteristic_speed,
                                       dt);
  });
}

std::string TimeStepReport::describe() const {
  std::ostringstream s;
  s.precision(4);
  s << "dt = " << dt << " s";
  if (collision_time > 0)
    s << " = collision time / " << collision_time / dt << " (t_c = " << collision_time << " s)";
  if (rayleigh_time > 0)
    s << ", " << dt / rayleigh_time << " of the Rayleigh time (" << rayleigh_time << " s)";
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
