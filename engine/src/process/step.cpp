#include "dosator/process/step.hpp"

#include "dosator/process/bed.hpp"
#include "dosator/io/config.hpp"
#include "dosator/process/dose.hpp"
#include "dosator/error.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/core/timestep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <omp.h>

namespace dosator {

StepConfig load_step_config(ContactModelKind model, const std::vector<std::string>& overrides) {
  StepConfig c;
  c.model = model;
  ConfigReader r(toml::table{}, c.source, overrides);
  read_material_tables(r, model, c.material, "");
  c.floor_material = c.material; // the floor has the particles' material unless its own table says otherwise
  read_material_tables(r, model, c.floor_material, "floor.");
  r.finish();
  for (const std::string& o : overrides)
    c.toml_text += "# --set " + o + "\n";
  return c;
}

namespace {

double bed_attribute(const std::map<std::string, double>& a, const std::string& name,
                     const std::filesystem::path& bed) {
  auto it = a.find(name);
  if (it == a.end())
    throw InputError(bed.string() + ": not a dosator bed (attribute '" + name + "' is missing)");
  return it->second;
}

ContactCounts counts(const Simulation& sim) {
  return {sim.pair_contact_count(), sim.contact_count() - sim.pair_contact_count()};
}

} // namespace

StepResult step_bed(const StepConfig& c, const std::filesystem::path& bed_path,
                    const std::filesystem::path& out) {
  if (c.steps < 0) throw InputError("step: --steps must be >= 0");
  require_positive(c.dt, "step", "dt");
  std::map<std::string, std::string> text;
  std::map<std::string, double> numbers;
  Simulation::State bed = read_state(bed_path, &text, &numbers);
  const double box_x = bed_attribute(numbers, "box_x", bed_path),
               box_y = bed_attribute(numbers, "box_y", bed_path);
  const double density = bed_attribute(numbers, "density", bed_path);
  if (bed.wall_history.size() != 1)
    throw InputError(bed_path.string() + ": a bed has exactly one wall (the floor); this file has " +
                     std::to_string(bed.wall_history.size()) + " wall contact slots");
  if (bed.particles.size() == 0) throw InputError(bed_path.string() + ": the bed has no particles");

  StepResult r;
  if (auto it = text.find("model"); it != text.end()) r.bed_model = it->second;
  double r_min = bed.particles.radius[0], v_max = 0;
  for (std::size_t i = 0; i < bed.particles.size(); ++i) {
    r_min = std::min(r_min, bed.particles.radius[i]);
    v_max = std::max(v_max, std::sqrt(dot(bed.particles.velocity[i], bed.particles.velocity[i])));
  }
  Material particles = c.material;
  particles.density = density;
  Material floor = c.floor_material;
  floor.density = density;
  // A resting bed: settling-scale motion (0.5 m/s, as the dosing run assumes) unless something moves faster.
  const TimeStepReport ts = time_step_report(c.model, particles.hertz, particles.luding, r_min, density,
                                             std::max(0.5, v_max), c.dt);
  check_time_step(ts, c.force_dt, "step");

  SimulationSettings settings;
  settings.dt = c.dt;
  settings.gravity = {0, 0, -9.81};
  settings.drag_rate = 0.0; // the settling drag belongs to bed creation only
  settings.skin = bed.list.skin;
  settings.threads = c.threads;
  Simulation sim = make_bed_simulation(c.model, particles, floor, box_x, box_y, settings);
  sim.restore(std::move(bed));
  sim.reevaluate_forces(); // this model, no drag; the springs do not advance
  r.particles = sim.particles().size();
  r.threads = omp_get_max_threads();
  r.skin = sim.neighbour_list().skin;
  r.before = counts(sim);

  const auto start = std::chrono::steady_clock::now();
  sim.run(c.steps);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.after = counts(sim);
  r.particle_steps_per_second =
      r.seconds > 0 ? static_cast<double>(r.particles) * static_cast<double>(c.steps) / r.seconds : 0.0;

  if (!out.empty()) {
    text["model"] = std::string(to_string(c.model));
    text["stepped_from"] = std::filesystem::absolute(bed_path).string();
    if (!c.toml_text.empty()) text["step_overrides"] = c.toml_text;
    text.erase("program_version"); // this program wrote the new state
    numbers["dt"] = c.dt;
    write_state(out, sim.state(), text, numbers);
  }
  return r;
}

} // namespace dosator
