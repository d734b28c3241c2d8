#include "dosator/process/dose.hpp"

#include "dosator/io/config.hpp"
#include "dosator/io/law_config.hpp"
#include "dosator/error.hpp"
#include "dosator/core/timestep.hpp"
#include "dosator/version.hpp"
#include "dosator/io/vtk_output.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <omp.h>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace dosator {

DoseConfig load_dose_config(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  ConfigReader r(file, overrides);
  DoseConfig c;
  c.source = file.string();
  c.toml_text = configuration_text(file, overrides);
  c.model = read_contact_model(r, c.model);
  read_material_tables(r, c.model, c.material, "");
  c.floor_material = c.material;
  read_material_tables(r, c.model, c.floor_material, "floor.");
  c.tube_material = c.material;
  read_material_tables(r, c.model, c.tube_material, "tube.");
  c.dt = r.number("dt", c.dt);
  require_positive(c.dt, r.source(), "dt");
  c.threads = static_cast<int>(r.integer("threads", c.threads));
  if (c.threads < 0) r.fail("threads", "must be >= 0 (0 = all cores)");

  const std::string ctx = r.context("process");
  c.machine_speed = r.number("process.machine_speed", c.machine_speed);
  require_positive(c.machine_speed, ctx, "machine_speed");
  c.gap = r.number("process.gap", c.gap);
  require_non_negative(c.gap, ctx, "gap");
  c.start_height = r.number("process.start_height", c.start_height);
  require_non_negative(c.start_height, ctx, "start_height");
  c.profile = r.choice("process.profile", "sinusoidal", {"sinusoidal", "constant_speed"}) == "sinusoidal"
                  ? MotionKind::sinusoidal
                  : MotionKind::constant_speed;
  c.constant_speed = r.number("process.constant_speed", c.constant_speed);
  if (c.profile == MotionKind::constant_speed) require_positive(c.constant_speed, ctx, "constant_speed");
  c.mean_speed = r.number("process.mean_speed", c.mean_speed);
  require_non_negative(c.mean_speed, ctx, "mean_speed");
  c.settle_after = r.number("process.settle_after", c.settle_after);
  require_non_negative(c.settle_after, ctx, "settle_after");

  c.tube.inner_diameter = r.number("tube.inner_diameter", 3.4e-3);
  c.tube.wall_thickness = r.number("tube.wall_thickness", c.tube.wall_thickness);
  c.tube.chamber_length = r.number("tube.chamber_length", 2.5e-3);
  c.tube.length = r.number("tube.length", 0.0);
  require_non_negative(c.tube.length, r.context("tube"), "length");

  c.output_every = r.integer("output.every", c.output_every);
  if (c.output_every < 1) r.fail("output.every", "must be >= 1 (steps)");
  c.snapshot_every = r.integer("output.snapshot_every", c.snapshot_every);
  if (c.snapshot_every < 0) r.fail("output.snapshot_every", "must be >= 0 (steps; 0 = no snapshots)");
  c.snapshot_dir = r.string("output.snapshot_dir", "");
  c.checkpoint_minutes = r.number("output.checkpoint_minutes", c.checkpoint_minutes);
  require_positive(c.checkpoint_minutes, r.context("output"), "checkpoint_minutes");
  r.finish();
  return c;
}

namespace {

// "AMD EPYC, 2 cores (host)": where a trace was computed, for the cost columns of reports.
std::string machine_description() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos && colon + 2 <= line.size()) model = line.substr(colon + 2);
      break;
    }
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores (" + host + ")";
}

double attribute(const std::map<std::string, double>& a, const std::string& name,
                 const std::filesystem::path& bed) {
  auto it = a.find(name);
  if (it == a.end())
    throw InputError(bed.string() + ": not a dosator bed (attribute '" + name + "' is missing)");
  return it->second;
}

struct Columns {
  std::vector<std::string> names, units;
  std::vector<std::vector<double>> values;
  void define(const std::string& name, const std::string& unit) {
    names.push_back(name);
    units.push_back(unit);
    values.emplace_back();
  }
};

} // namespace

DoseOutcome run_dose(const DoseConfig& c, const std::filesystem::path& bed_path,
                     const std::filesystem::path& out, const DoseOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  double wall_before = 0; // wall time of earlier segments of a resumed run [s]
  std::map<std::string, std::string> bed_text;
  std::map<std::string, double> bed_numbers;
  Simulation::State bed = read_state(bed_path, &bed_text, &bed_numbers);
  const double bed_height = attribute(bed_numbers, "bed_height", bed_path);
  const double box_x = attribute(bed_numbers, "box_x", bed_path),
               box_y = attribute(bed_numbers, "box_y", bed_path);
  const double density = attribute(bed_numbers, "density", bed_path);
  if (bed.wall_history.size() != 1)
    throw InputError(bed_path.string() + ": a bed has exactly one wall (the floor); this file has " +
                     std::to_string(bed.wall_history.size()) + " wall contact slots");
  if (bed_text.count("model") && bed_text["model"] != to_string(c.model))
    std::fprintf(stderr, "dosator dose: warning: the bed was settled with the %s model, this run uses %s\n",
                 bed_text["model"].c_str(), std::string(to_string(c.model)).c_str());

  // Geometry and motion (Eq. 26-30). z0 = h + 1 mm unless given.
  const double z0 = c.start_height > 0 ? c.start_height : bed_height + 1e-3;
  MotionProfile motion = c.profile == MotionKind::sinusoidal
                             ? sinusoidal_motion(c.machine_speed, z0, c.gap, c.mean_speed)
                             : constant_speed_motion(c.constant_speed, z0, c.gap);
  TubeGeometry g = c.tube;
  g.axis_x = 0.5 * box_x;
  g.axis_y = 0.5 * box_y;
  // At the bottom the tube's top must stay above the bed surface (particles must not fall onto its open top).
  if (g.length == 0) g.length = std::max(g.chamber_length + 1e-3, bed_height - c.gap + 2e-3);
  validate(g, c.source + ": [tube]");
  const double outer = 0.5 * g.inner_diameter + g.wall_thickness;
  if (2.0 * outer >= std::min(box_x, box_y))
    throw InputError(c.source + ": [tube] inner_diameter + 2 wall_thickness = " +
                     std::to_string(2e3 * outer) + " mm does not fit the bed's periodic box (" +
                     std::to_string(box_x * 1e3) + " x " + std::to_string(box_y * 1e3) + " mm)");

  double r_min = 1e300, r_max = 0;
  for (double r : bed.particles.radius) {
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
  Material particles = c.material;
  particles.density = density;
  const double speed = std::max(motion.v_hat, motion.speed) + 0.5; // tube speed plus settling-scale motion
  const TimeStepReport ts =
      time_step_report(c.model, particles.hertz, particles.luding, r_min, density, speed, c.dt);
  check_time_step(ts, c.force_dt, c.source);

  SimulationSettings settings;
  settings.model = c.model;
  settings.dt = c.dt;
  settings.gravity = {0, 0, -9.81};
  settings.drag_rate = 0.0; // the settling drag belongs to bed creation only
  settings.skin = bed.list.skin;
  settings.threads = c.threads;
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {box_x, box_y, 0};
  box.periodic = {true, true, false};
  Simulation sim(box, settings, {particles, c.floor_material, c.tube_material});
  auto floor = std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1});
  floor->material = 1;
  floor->name = "floor";
  sim.add_wall(std::move(floor));
  auto tube_owner = std::make_unique<DosatorTube>(g, motion);
  tube_owner->material = 2;
  tube_owner->name = "tube";
  DosatorTube* tube = tube_owner.get();
  sim.add_wall(std::move(tube_owner));
  sim.prepare();

  const std::filesystem::path checkpoint = options.checkpoint.empty()
                                               ? std::filesystem::path(out.string() + ".checkpoint.h5")
                                               : options.checkpoint;
  Columns cols;
  cols.define("t", "s");
  cols.define("z", "m");
  cols.define("z_rel", "1");
  cols.define("mass", "kg");
  cols.define("rho_rel", "1");
  cols.define("pressure", "Pa");
  cols.define("piston_force", "N");
  cols.define("inner_wall_force_z", "N");
  cols.define("outer_wall_force_z", "N");
  cols.define("rim_force_z", "N");
  cols.define("edge_force_z", "N");
  cols.define("tube_force_z", "N");
  cols.define("tube_force_radial", "N");
  cols.define("floor_force_z", "N");
  cols.define("particles_in_chamber", "1");
  cols.define("contacts", "1");
  cols.define("kinetic_energy", "J");

  if (options.resume) {
    std::map<std::string, std::string> ck_text;
    Simulation::State s = read_state(checkpoint, &ck_text, nullptr);
    if (ck_text["config"] != c.toml_text || ck_text["bed"] != std::filesystem::absolute(bed_path).string())
      throw InputError(checkpoint.string() +
                       ": the checkpoint was written by a different configuration or bed; "
                       "start without --resume");
    const long saved_steps = s.steps;
    sim.restore(std::move(s));
    const Trace partial = read_trace(out);
    auto it = partial.number_attributes.find("steps");
    if (it == partial.number_attributes.end() || static_cast<long>(it->second) != saved_steps)
      throw InputError(out.string() + ": the partial trace does not belong to the checkpoint " +
                       checkpoint.string() + " (different step count); start without --resume");
    for (std::size_t k = 0; k < cols.names.size(); ++k)
      cols.values[k] = partial.column(cols.names[k]);
    if (auto w = partial.number_attributes.find("wall_seconds"); w != partial.number_attributes.end())
      wall_before = w->second;
  } else {
    Simulation::State s = std::move(bed);
    s.wall_history.resize(1 + DosatorTube::slot_count, std::vector<ContactHistory>(s.particles.size()));
    s.time = 0;
    s.steps = 0;
    sim.restore(std::move(s));
    sim.reevaluate_forces(); // no drag now, tube in place
  }

  const double area = tube->piston_area();
  const double chamber_volume = tube->chamber_volume();
  auto record = [&] {
    const Particles& p = sim.particles();
    double mass = 0;
    double in_chamber = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (tube->in_chamber(p.position[i])) {
        mass += p.mass[i];
        in_chamber += 1;
      }
    const double z = tube->lower_edge();
    const Vec3 piston = sim.wall_slot_force(1, DosatorTube::piston);
    const Vec3 total = sim.wall_force(1);
    const double v[] = {sim.time(),
                        z,
                        (z - c.gap) / (bed_height - c.gap), // Eq. 24
                        mass,
                        mass / (chamber_volume * density), // Eq. 25
                        piston.z / area, // axial force of the particles on the piston / area
                        piston.z,
                        sim.wall_slot_force(1, DosatorTube::inner_wall).z,
                        sim.wall_slot_force(1, DosatorTube::outer_wall).z,
                        sim.wall_slot_force(1, DosatorTube::rim).z,
                        sim.wall_slot_force(1, DosatorTube::inner_edge).z +
                            sim.wall_slot_force(1, DosatorTube::outer_edge).z,
                        total.z,
                        std::hypot(total.x, total.y),
                        sim.wall_force(0).z,
                        in_chamber,
                        static_cast<double>(sim.contact_count()),
                        sim.kinetic_energy()};
    for (std::size_t k = 0; k < cols.names.size(); ++k)
      cols.values[k].push_back(v[k]);
  };
  auto make_trace = [&] {
    Trace t;
    for (std::size_t k = 0; k < cols.names.size(); ++k)
      t.add(cols.names[k], cols.values[k], cols.units[k]);
    t.text_attributes["config"] = c.toml_text;
    t.text_attributes["program_version"] = version;
    t.text_attributes["bed"] = std::filesystem::absolute(bed_path).string();
    t.text_attributes["model"] = std::string(to_string(c.model));
    if (bed_text.count("config")) t.text_attributes["bed_config"] = bed_text["config"];
    t.number_attributes["dt"] = c.dt;
    if (bed_numbers.count("seed")) t.number_attributes["seed"] = bed_numbers["seed"];
    t.number_attributes["bed_height"] = bed_height;
    t.number_attributes["gap"] = c.gap;
    t.number_attributes["z0"] = z0;
    t.number_attributes["machine_speed"] = c.machine_speed;
    t.number_attributes["inner_diameter"] = g.inner_diameter;
    t.number_attributes["chamber_length"] = g.chamber_length;
    t.number_attributes["wall_thickness"] = g.wall_thickness;
    t.number_attributes["theta"] = motion.theta;
    t.number_attributes["v_hat"] = motion.v_hat;
    t.number_attributes["omega"] = motion.omega;
    t.number_attributes["particle_density"] = density;
    t.number_attributes["particles"] = static_cast<double>(sim.particles().size());
    t.number_attributes["box_x"] = box_x;
    t.number_attributes["box_y"] = box_y;
    t.number_attributes["steps"] = static_cast<double>(sim.step_count());
    // Cost of the run so far, over all resumed segments (not compared by the regression gate).
    t.number_attributes["wall_seconds"] =
        wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    t.number_attributes["threads"] = static_cast<double>(omp_get_max_threads());
    t.text_attributes["machine"] = machine_description();
    return t;
  };
  auto save_checkpoint = [&] {
    write_state(checkpoint, sim.state(),
                {{"config", c.toml_text}, {"bed", std::filesystem::absolute(bed_path).string()}}, {});
    write_trace(out, make_trace()); // a valid partial trace
  };

  const std::filesystem::path snapshots = c.snapshot_dir.empty()
                                              ? std::filesystem::path(out.string() + ".snapshots")
                                              : std::filesystem::path(c.snapshot_dir);
  std::unique_ptr<PvdCollection> pvd;
  auto snapshot = [&] {
    if (!pvd) {
      std::filesystem::create_directories(snapshots);
      pvd = std::make_unique<PvdCollection>(snapshots);
    }
    char name[64];
    std::snprintf(name, sizeof name, "particles_%09ld.vtu", sim.step_count());
    write_particles_vtu(snapshots / name, sim.particles());
    pvd->add_particles(sim.time(), snapshots / name);
    std::vector<Vec3> vertices;
    std::vector<std::array<int, 3>> triangles;
    tube->surface_mesh(48, vertices, triangles);
    std::snprintf(name, sizeof name, "tube_%09ld.vtu", sim.step_count());
    write_mesh_vtu(snapshots / name, vertices, triangles);
    pvd->add_tube(sim.time(), snapshots / name);
  };

  const double end_time = motion.duration() + c.settle_after;
  const long total_steps = static_cast<long>(std::ceil(end_time / c.dt - 1e-9));
  if (sim.step_count() == 0) {
    record();
    if (c.snapshot_every > 0) snapshot();
  }
  DoseOutcome outcome;
  outcome.motion = motion;
  auto last_checkpoint = std::chrono::steady_clock::now();
  auto last_progress = last_checkpoint;
  long progress_steps = sim.step_count();
  double rate = 0;
  while (sim.step_count() < total_steps) {
    sim.step();
    const long k = sim.step_count();
    if (k % c.output_every == 0 || k == total_steps) record();
    if (c.snapshot_every > 0 && (k % c.snapshot_every == 0 || k == total_steps)) snapshot();
    if ((k & 63) != 0 && k != total_steps) continue; // clocks and flags are read every 64 steps
    const auto now = std::chrono::steady_clock::now();
    if (options.stop != nullptr && options.stop->load()) {
      save_checkpoint();
      outcome.interrupted = true;
      break;
    }
    if (std::chrono::duration<double>(now - last_checkpoint).count() > 60.0 * c.checkpoint_minutes) {
      save_checkpoint();
      last_checkpoint = now;
    }
    const double since = std::chrono::duration<double>(now - last_progress).count();
    if (options.progress && (since > options.progress_seconds || k == total_steps)) {
      rate = static_cast<double>(sim.particles().size()) * static_cast<double>(k - progress_steps) /
             std::max(since, 1e-9);
      DoseProgress pr{sim.time(),
                      end_time,
                      tube->lower_edge(),
                      cols.values[3].back(),
                      rate,
                      rate > 0 ? static_cast<double>(total_steps - k) *
                                     static_cast<double>(sim.particles().size()) / rate
                               : 0};
      options.progress(pr);
      last_progress = now;
      progress_steps = k;
    }
  }
  outcome.trace = make_trace();
  outcome.final_mass = cols.values[3].back();
  outcome.particles = sim.particles().size();
  outcome.steps = sim.step_count();
  outcome.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!outcome.interrupted) {
    write_trace(out, outcome.trace);
    std::error_code ec;
    std::filesystem::remove(checkpoint, ec);
  }
  return outcome;
}

} // namespace dosator
