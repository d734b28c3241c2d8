#include "dosator/process/contact_runner.hpp"

#include "dosator/io/atomic_file.hpp"
#include "dosator/core/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace dosator {

ContactRunResult run_contact_case(const ContactCase& c, bool force_dt) {
  validate(c, "contact case");
  ContactRunResult result;
  const double r_min = c.partner == PartnerKind::particle ? std::min(c.radius, c.partner_radius) : c.radius;
  const double speed = std::sqrt(c.vz * c.vz + c.vx * c.vx) + std::fabs(c.omega_y) * c.radius +
                       std::sqrt(2.0 * c.gravity * std::max(c.gap, 0.0));
  result.time_step = time_step_report(c.model, c, r_min, c.density, speed, c.dt);
  check_time_step(result.time_step, force_dt, "contact case");

  Material material;
  static_cast<LawTables&>(material) = c; // the case's tables (only the case's law's is used)
  material.density = c.density;
  SimulationSettings settings;
  settings.model = c.model;
  settings.dt = c.dt;
  settings.gravity = {0.0, 0.0, -c.gravity};
  settings.threads = 1;
  Box box;
  box.periodic = {false, false, false};
  Simulation sim(box, settings, {material});
  const bool wall = c.partner == PartnerKind::wall;
  const double z0 = c.gap + c.radius + (wall ? 0.0 : c.partner_radius);
  sim.particles().add({0.0, 0.0, z0}, c.radius, c.density, 0, {c.vx, 0.0, c.vz}, {0.0, c.omega_y, 0.0});
  if (wall) sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
  else sim.particles().add({0.0, 0.0, 0.0}, c.partner_radius, c.density, 0, {}, {}, c.partner_fixed);
  sim.prepare();

  auto record = [&] {
    const Particles& p = sim.particles();
    const std::size_t i = p.id[0] == 0 ? 0 : 1; // spatial sorting may swap the two particles
    ContactTraceRow row{};
    row.t = sim.time();
    Vec3 n{0, 0, 1};
    ContactHistory h;
    if (wall) {
      row.delta_n = std::max(0.0, c.radius - p.position[i].z);
      h = sim.wall_history(0, 0, i);
    } else {
      const std::size_t j = 1 - i;
      const Vec3 d = p.position[i] - p.position[j];
      const double dist = norm(d);
      n = (1.0 / dist) * d;
      row.delta_n = std::max(0.0, p.radius[i] + p.radius[j] - dist);
      h = sim.pair_history(i, j);
    }
    const Vec3 f = p.force[i]; // contacts only: gravity is applied as an acceleration, drag is off
    row.f_n = dot(f, n);
    row.f_t = (f - row.f_n * n).x;
    row.delta_t = h.spring.x;
    row.v_z = p.velocity[i].z;
    row.v_x = p.velocity[i].x;
    row.omega_y = p.angular_velocity[i].y;
    result.rows.push_back(row);
  };
  const long steps = std::lround(c.duration / c.dt);
  result.rows.reserve(static_cast<std::size_t>(steps / c.output_every + 2));
  record();
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    if (k % c.output_every == 0) record();
  }
  return result;
}

void write_contact_trace_csv(const std::filesystem::path& path, const std::vector<ContactTraceRow>& rows) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "t,delta_n,f_n,v_z,delta_t,f_t,v_x,omega_y\n";
    char line[512];
    for (const ContactTraceRow& r : rows) {
      std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.t, r.delta_n,
                    r.f_n, r.v_z, r.delta_t, r.f_t, r.v_x, r.omega_y);
      out << line;
    }
  });
}

} // namespace dosator
