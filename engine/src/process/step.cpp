#include "dosator/process/step.hpp"

#include "dosator/core/timestep.hpp"
#include "dosator/error.hpp"
#include "dosator/io/config.hpp"
#include "dosator/io/law_config.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/process/bed.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/process/dose.hpp"
#include "dosator/process/memory_report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <omp.h>
#include <utility>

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

ContactCounts counts(const Simulation& sim) {
  return {sim.pair_contact_count(), sim.contact_count() - sim.pair_contact_count()};
}

// A resting bed: settling-scale motion (0.5 m/s, as the dosing run assumes) unless something moves faster.
void check_step_time_step(const StepConfig& c, const Material& particles, const Particles& p) {
  double r_min = p.radius[0], v_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    r_min = std::min(r_min, p.radius[i]);
    v_max = std::max(v_max, std::sqrt(dot(p.velocity[i], p.velocity[i])));
  }
  const TimeStepReport ts =
      time_step_report(c.model, particles, r_min, particles.density, std::max(0.5, v_max), c.dt);
  check_time_step(ts, c.force_dt, "step");
}

// The bed's box and floor with this run's materials (the bed's density) and no drag.
Simulation step_simulation(const StepConfig& c, BedFile& bed) {
  Material particles = c.material;
  particles.density = bed.density;
  Material floor = c.floor_material;
  floor.density = bed.density;
  check_step_time_step(c, particles, bed.state.particles);
  SimulationSettings settings;
  settings.dt = c.dt;
  settings.gravity = {0, 0, -9.81};
  settings.drag_rate = 0.0; // the settling drag belongs to bed creation only
  settings.skin = bed.state.list.skin;
  settings.threads = c.threads;
  Simulation sim = make_bed_simulation(c.model, particles, floor, bed.box_x, bed.box_y, settings);
  memory_phase("step: simulation made");
  sim.restore(std::move(bed.state));
  memory_phase("step: state restored");
  sim.reevaluate_forces(); // this model, no drag; the springs do not advance
  return sim;
}

// Steps the bed's simulation; returns the advanced state when `keep` and not interrupted (else an empty one).
// The simulation lives only in here, so it is gone before the caller writes the file (whose image is as
// large again as the state).
Simulation::State run_steps(const StepConfig& c, BedFile& bed, bool keep, StepResult& r) {
  Simulation sim = step_simulation(c, bed);
  release_free_memory(); // of reading the bed: the writing's file image is not above it
  memory_phase("step: simulation ready");
  r.particles = sim.particles().size();
  r.threads = omp_get_max_threads();
  r.skin = sim.neighbour_list().skin;
  r.pair_loop = sim.pair_loop().description() +
                (sim.prefetches_later() ? ", later passes' partner data prefetched" : "");
  r.parallel = sim.parallel_schedule().description();
  r.before = counts(sim);

  const auto start = std::chrono::steady_clock::now();
  while (r.steps < c.steps && !r.interrupted) {
    const long n = std::min(stop_poll_steps, c.steps - r.steps);
    sim.run(n);
    memory_phase("step: stepped");
    r.steps += n;
    r.interrupted = c.stop != nullptr && c.stop->load();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.after = counts(sim);
  r.particle_steps_per_second =
      r.seconds > 0 ? static_cast<double>(r.particles) * static_cast<double>(r.steps) / r.seconds : 0.0;
  return keep && !r.interrupted ? std::move(sim).take_state() : Simulation::State{};
}

} // namespace

StepResult step_bed(const StepConfig& c, const std::filesystem::path& bed_path,
                    const std::filesystem::path& out) {
  if (c.steps < 0) throw InputError("step: --steps must be >= 0");
  require_positive(c.dt, "step", "dt");
  memory_phase("step: start");
  BedFile bed = read_bed_file(bed_path);
  memory_phase("step: bed read");
  if (bed.state.particles.size() == 0) throw InputError(bed_path.string() + ": the bed has no particles");

  StepResult r;
  r.bed_model = bed.model.value_or("");
  bed.state = run_steps(c, bed, !out.empty(), r);
  if (!out.empty() && !r.interrupted) {
    bed.model = std::string(to_string(c.model));
    bed.stepped_from = std::filesystem::absolute(bed_path).string();
    if (!c.toml_text.empty()) bed.step_overrides = c.toml_text;
    bed.dt = c.dt;
    write_bed_file(out, std::move(bed)); // freed as written: not beside the file's image
  }
  return r;
}

} // namespace dosator
