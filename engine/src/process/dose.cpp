#include "dosator/process/dose.hpp"

#include "dosator/core/timestep.hpp"
#include "dosator/error.hpp"
#include "dosator/io/config.hpp"
#include "dosator/io/digest.hpp"
#include "dosator/io/hdf5.hpp"
#include "dosator/io/law_config.hpp"
#include "dosator/io/lock_file.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/io/test_hooks.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/process/bed_simulation.hpp"
#include "dosator/process/dose_checkpoint.hpp"
#include "dosator/process/dose_snapshots.hpp"
#include "dosator/process/memory_report.hpp"
#include "dosator/process/trace_recorder.hpp"
#include "dosator/version.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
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
  c.snapshot_at_bottom = r.boolean("output.snapshot_at_bottom", c.snapshot_at_bottom);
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

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

BedFile read_bed(const std::filesystem::path& path, const DoseConfig& c) {
  BedFile bed = read_bed_file(path);
  if (bed.model && *bed.model != to_string(c.model))
    std::fprintf(stderr, "dosator dose: warning: the bed was settled with the %s model, this run uses %s\n",
                 bed.model->c_str(), std::string(to_string(c.model)).c_str());
  return bed;
}

// The bed's box and floor (materials 0 particles, 1 floor) with the tube (material 2) as wall 1.
Simulation dose_simulation(const DoseConfig& c, const BedFile& bed, const TubeGeometry& g,
                           const MotionProfile& motion) {
  double r_min = 1e300;
  for (double r : bed.state.particles.radius)
    r_min = std::min(r_min, r);
  Material particles = c.material;
  particles.density = bed.density;
  const double speed = std::max(motion.v_hat, motion.speed) + 0.5; // tube speed plus settling-scale motion
  const TimeStepReport ts = time_step_report(c.model, particles, r_min, bed.density, speed, c.dt);
  check_time_step(ts, c.force_dt, c.source);

  SimulationSettings settings;
  settings.model = c.model;
  settings.dt = c.dt;
  settings.gravity = {0, 0, -9.81};
  settings.drag_rate = 0.0; // the settling drag belongs to bed creation only
  settings.skin = bed.state.list.skin;
  settings.threads = c.threads;
  Simulation sim =
      make_bed_simulation(bed.box_x, bed.box_y, settings, {particles, c.floor_material, c.tube_material});
  auto tube = std::make_unique<DosatorTube>(g, motion);
  tube->material = 2;
  tube->name = "tube";
  sim.add_wall(std::move(tube));
  sim.prepare();
  return sim;
}

struct ChamberContents {
  double mass = 0;      // [kg]
  double particles = 0; // counted as a double: it is a trace column
};

// The particles whose centre is inside the chamber (thesis: they make the dosed mass).
ChamberContents chamber_contents(const Particles& p, const DosatorTube& tube) {
  ChamberContents c;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (tube.in_chamber(p.position[i])) {
      c.mass += p.mass[i];
      c.particles += 1;
    }
  return c;
}

// One dosing run from the bed to the finished (or interrupted) trace.
class DoseRun {
public:
  DoseRun(const DoseConfig& c, const std::filesystem::path& bed_path, const std::filesystem::path& out,
          const DoseOptions& options);
  DoseRun(const DoseRun&) = delete; // the trace rows hold `this`
  DoseRun& operator=(const DoseRun&) = delete;
  DoseOutcome run();

private:
  static constexpr std::size_t floor_wall = 0, tube_wall = 1;

  void define_rows();
  void start();
  void resume();
  double slot_z(int slot) const { return sim_.wall_slot_force(tube_wall, slot).z; }
  void record(); // one trace sample
  void sample(long k, long total_steps);
  bool snapshot_due(long k, long total_steps) const;
  Trace trace() const;
  void save_checkpoint();
  void report_progress(long k, long total_steps, double end_time, Clock::time_point now);
  DoseOutcome finish(DoseOutcome outcome) const;

  const DoseConfig& c_;
  const DoseOptions& options_;
  std::filesystem::path out_;
  OutputLock lock_; // taken first: a second writer of `out_` stops before any work
  Clock::time_point start_ = Clock::now();
  double wall_before_ = 0; // wall time of earlier segments of a resumed run [s]
  BedFile bed_;
  MotionProfile motion_;
  TubeGeometry geometry_;
  Simulation sim_;
  const DosatorTube* tube_;
  DoseCheckpoint checkpoint_;
  SnapshotWriter snapshots_;
  TraceRecorder recorder_;
  ChamberContents chamber_;
  long bottom_step_ = -1; // output.snapshot_at_bottom: the step of the end of dipping, else -1
  Clock::time_point last_progress_ = start_;
  long progress_steps_ = 0;
};

DoseRun::DoseRun(const DoseConfig& c, const std::filesystem::path& bed_path, const std::filesystem::path& out,
                 const DoseOptions& options)
    : c_(c), options_(options), out_(out), lock_(out), bed_(read_bed(bed_path, c)),
      motion_(dose_motion(c, bed_.bed_height)), geometry_(place_tube(c, bed_)),
      sim_(dose_simulation(c, bed_, geometry_, motion_)),
      tube_(&dynamic_cast<const DosatorTube&>(sim_.wall(tube_wall))),
      checkpoint_{options.checkpoint.empty() ? std::filesystem::path(out.string() + ".checkpoint.h5")
                                             : options.checkpoint,
                  c.toml_text, std::filesystem::absolute(bed_path).string(), file_digest(bed_path)},
      snapshots_(c.snapshot_dir.empty() ? std::filesystem::path(out.string() + ".snapshots")
                                        : std::filesystem::path(c.snapshot_dir)) {
  lock_.remove_stale_temporaries(out_); // of runs killed while writing (we hold the lock: none is alive)
  lock_.remove_stale_temporaries(checkpoint_.file);
  memory_phase("dose: bed read, simulation made");
  define_rows();
  // The end of dipping: the first step at or after the motion's turning point (z = z_e, Eq. 27), the same
  // rounding as the step count of the whole run (run()).
  if (c.snapshot_at_bottom) bottom_step_ = static_cast<long>(std::ceil(motion_.bottom_time() / c.dt - 1e-9));
  if (options.resume)
    resume();
  else
    start();
  release_free_memory(); // of reading the bed (and the checkpoint): the checkpoints' peak is not above it
  memory_phase("dose: started");
}

// The trace's datasets, in this order (docs/file-formats.md).
void DoseRun::define_rows() {
  const double gap = c_.gap, h = bed_.bed_height, density = bed_.density;
  const double area = tube_->piston_area(), chamber_volume = tube_->chamber_volume();
  TraceRecorder& r = recorder_;
  r.add("t", "s", [this] { return sim_.time(); });
  r.add("z", "m", [this] { return tube_->lower_edge(); });
  r.add("z_rel", "1", [this, gap, h] { return (tube_->lower_edge() - gap) / (h - gap); }); // Eq. 24
  r.add("mass", "kg", [this] { return chamber_.mass; });
  r.add("rho_rel", "1",
        [this, chamber_volume, density] { return chamber_.mass / (chamber_volume * density); }); // Eq. 25
  // axial force of the particles on the piston / area
  r.add("pressure", "Pa", [this, area] { return slot_z(DosatorTube::piston) / area; });
  r.add("piston_force", "N", [this] { return slot_z(DosatorTube::piston); });
  r.add("inner_wall_force_z", "N", [this] { return slot_z(DosatorTube::inner_wall); });
  r.add("outer_wall_force_z", "N", [this] { return slot_z(DosatorTube::outer_wall); });
  r.add("rim_force_z", "N", [this] { return slot_z(DosatorTube::rim); });
  r.add("edge_force_z", "N",
        [this] { return slot_z(DosatorTube::inner_edge) + slot_z(DosatorTube::outer_edge); });
  r.add("tube_force_z", "N", [this] { return sim_.wall_force(tube_wall).z; });
  r.add("tube_force_radial", "N", [this] {
    const Vec3 total = sim_.wall_force(tube_wall);
    return std::hypot(total.x, total.y);
  });
  r.add("floor_force_z", "N", [this] { return sim_.wall_force(floor_wall).z; });
  r.add("particles_in_chamber", "1", [this] { return chamber_.particles; });
  r.add("contacts", "1", [this] { return static_cast<double>(sim_.contact_count()); });
  r.add("kinetic_energy", "J", [this] { return sim_.kinetic_energy(); });
}

// From the bed: the tube's contact slots added, time and steps at 0, forces of this run's model, no drag.
void DoseRun::start() {
  Simulation::State s = std::move(bed_.state);
  s.wall_history.resize(1 + DosatorTube::slot_count); // the tube's slots empty: no contact yet
  s.time = 0;
  s.steps = 0;
  sim_.restore(std::move(s));
  sim_.reevaluate_forces(); // no drag now, tube in place
}

void DoseRun::resume() {
  // The checkpoint's state replaces the bed's; only the bed's attributes are used on. Freed before the
  // checkpoint is read, so that the two states are not both in memory (a resume peaked ~320 B per particle
  // above a start: bench/RESULTS.md "Memory at peak").
  bed_.state = Simulation::State{};
  release_free_memory();
  ResumePoint p = read_checkpoint(checkpoint_);
  // The seal guards the bytes; this guards the meaning (particles move in a dose: no bed-height limit).
  check_particles(p.state.particles, bed_particle_limits(bed_, false), checkpoint_.file.string());
  sim_.restore(std::move(p.state));
  recorder_.restore(p.partial, checkpoint_.file);
  snapshots_.resume(sim_.time());
  if (auto w = p.partial.number_attributes.find("wall_seconds"); w != p.partial.number_attributes.end())
    wall_before_ = w->second;
}

void DoseRun::record() {
  chamber_ = chamber_contents(sim_.particles(), *tube_);
  recorder_.record();
}

// A snapshot after step k: every snapshot_every steps and at the end, and at the end of dipping if asked.
bool DoseRun::snapshot_due(long k, long total_steps) const {
  if (k == bottom_step_) return true;
  return c_.snapshot_every > 0 && (k % c_.snapshot_every == 0 || k == total_steps);
}

// After step k: a trace sample every output_every steps and at the end; the snapshots that are due.
void DoseRun::sample(long k, long total_steps) {
  if (k % c_.output_every == 0 || k == total_steps) record();
  if (snapshot_due(k, total_steps)) snapshots_.write(sim_, *tube_);
}

Trace DoseRun::trace() const {
  Trace t = recorder_.trace();
  t.text_attributes["config"] = c_.toml_text;
  t.text_attributes["program_version"] = version;
  t.text_attributes["bed"] = checkpoint_.bed;
  t.text_attributes["bed_digest"] = checkpoint_.bed_digest.hex();
  t.text_attributes["model"] = std::string(to_string(c_.model));
  if (bed_.config) t.text_attributes["bed_config"] = *bed_.config;
  t.number_attributes["dt"] = c_.dt;
  if (bed_.seed) t.number_attributes["seed"] = static_cast<double>(*bed_.seed);
  t.number_attributes["bed_height"] = bed_.bed_height;
  t.number_attributes["gap"] = c_.gap;
  t.number_attributes["z0"] = motion_.z0;
  if (bottom_step_ >= 0) { // where `dosator slice TRACE` finds the end of dipping (relative to the trace)
    t.number_attributes["bottom_snapshot_step"] = static_cast<double>(bottom_step_);
    const std::filesystem::path file = std::filesystem::absolute(snapshots_.particles_file(bottom_step_));
    const std::filesystem::path relative =
        file.lexically_relative(std::filesystem::absolute(out_).parent_path());
    t.text_attributes["bottom_snapshot"] = relative.empty() ? file.string() : relative.generic_string();
  }
  t.number_attributes["machine_speed"] = c_.machine_speed;
  t.number_attributes["inner_diameter"] = geometry_.inner_diameter;
  t.number_attributes["chamber_length"] = geometry_.chamber_length;
  t.number_attributes["wall_thickness"] = geometry_.wall_thickness;
  t.number_attributes["theta"] = motion_.theta;
  t.number_attributes["v_hat"] = motion_.v_hat;
  t.number_attributes["omega"] = motion_.omega;
  t.number_attributes["particle_density"] = bed_.density;
  t.number_attributes["particles"] = static_cast<double>(sim_.particles().size());
  t.number_attributes["box_x"] = bed_.box_x;
  t.number_attributes["box_y"] = bed_.box_y;
  t.number_attributes["steps"] = static_cast<double>(sim_.step_count());
  // Cost of the run so far, over all resumed segments (not compared by the regression gate).
  t.number_attributes["wall_seconds"] = wall_before_ + seconds_between(start_, Clock::now());
  t.number_attributes["threads"] = static_cast<double>(omp_get_max_threads());
  t.text_attributes["machine"] = machine_description();
  return t;
}

// The checkpoint alone is what --resume reads; the partial trace at `out_` (marked "partial" = 1) is a copy
// for the user, written after it, so that a kill between the two leaves a complete checkpoint.
void DoseRun::save_checkpoint() {
  Trace partial = trace();
  partial.number_attributes["partial"] = 1;
  // The rebuild's kept arrays and glibc's free pages handed back first: the checkpoint's buffers take their
  // place instead of adding to the run's memory peak (bench/RESULTS.md, "The rebuild's scratch kept").
  sim_.release_rebuild_scratch();
  h5::release_free_memory();
  memory_phase("dose: before checkpoint");
  write_checkpoint(checkpoint_, sim_, partial);
  memory_phase("dose: checkpoint written");
  test_kill_point("checkpoint-written");
  write_trace(out_, partial);
}

void DoseRun::report_progress(long k, long total_steps, double end_time, Clock::time_point now) {
  const double since = seconds_between(last_progress_, now);
  if (!options_.progress || !(since > options_.progress_seconds || k == total_steps)) return;
  const double n = static_cast<double>(sim_.particles().size());
  const double rate = n * static_cast<double>(k - progress_steps_) / std::max(since, 1e-9);
  const double eta = rate > 0 ? static_cast<double>(total_steps - k) * n / rate : 0;
  options_.progress({sim_.time(), end_time, tube_->lower_edge(), recorder_.column("mass").back(), rate, eta});
  last_progress_ = now;
  progress_steps_ = k;
}

DoseOutcome DoseRun::finish(DoseOutcome outcome) const {
  outcome.motion = motion_;
  outcome.trace = trace();
  outcome.final_mass = recorder_.column("mass").back();
  outcome.particles = sim_.particles().size();
  outcome.steps = sim_.step_count();
  outcome.wall_seconds = seconds_between(start_, Clock::now());
  if (!outcome.interrupted) {
    write_trace(out_, outcome.trace);
    std::error_code ec;
    std::filesystem::remove(checkpoint_.file, ec);
  }
  return outcome;
}

// Steps to the end of the motion plus settle_after; clocks and the stop flag are read every 64 steps.
DoseOutcome DoseRun::run() {
  const double end_time = motion_.duration() + c_.settle_after;
  const long total_steps = static_cast<long>(std::ceil(end_time / c_.dt - 1e-9));
  if (sim_.step_count() == 0) {
    record();
    if (c_.snapshot_every > 0 || bottom_step_ == 0) snapshots_.write(sim_, *tube_);
  }
  DoseOutcome outcome;
  auto last_checkpoint = Clock::now();
  last_progress_ = last_checkpoint;
  progress_steps_ = sim_.step_count();
  while (sim_.step_count() < total_steps) {
    sim_.step();
    const long k = sim_.step_count();
    sample(k, total_steps);
    if ((k & 63) != 0 && k != total_steps) continue;
    const auto now = Clock::now();
    if (options_.stop != nullptr && options_.stop->load()) {
      save_checkpoint();
      outcome.interrupted = true;
      break;
    }
    if (seconds_between(last_checkpoint, now) > 60.0 * c_.checkpoint_minutes) {
      save_checkpoint();
      last_checkpoint = now;
    }
    report_progress(k, total_steps, end_time, now);
  }
  // No step follows: the rebuild's arrays and glibc's free pages handed back before the trace's HDF5
  // buffers are taken, as before a checkpoint (bench/RESULTS.md, "Wall histories in 16 bits").
  sim_.release_rebuild_scratch();
  h5::release_free_memory();
  return finish(outcome);
}

} // namespace

// The tube's path (Eq. 26-30). z0 = h + 1 mm unless given.
MotionProfile dose_motion(const DoseConfig& c, double bed_height) {
  const double z0 = c.start_height > 0 ? c.start_height : bed_height + 1e-3;
  try {
    return c.profile == MotionKind::sinusoidal ? sinusoidal_motion(c.machine_speed, z0, c.gap, c.mean_speed)
                                               : constant_speed_motion(c.constant_speed, z0, c.gap);
  } catch (const InputError& e) {
    // The motion knows the numbers, not the file: name the run file and the keys that set them.
    throw InputError(c.source +
                     ": [process] gap = z_e, start_height = z0 (default: bed height + 1 mm): " + e.what());
  }
}

// The tube on the vertical axis through the centre of the bed's box, which it must fit.
TubeGeometry place_tube(const DoseConfig& c, const BedFile& bed) {
  TubeGeometry g = c.tube;
  g.axis_x = 0.5 * bed.box_x;
  g.axis_y = 0.5 * bed.box_y;
  // At the bottom the tube's top must stay above the bed surface (particles must not fall onto its open top).
  if (g.length == 0) g.length = std::max(g.chamber_length + 1e-3, bed.bed_height - c.gap + 2e-3);
  validate(g, c.source + ": [tube]");
  const double outer = 0.5 * g.inner_diameter + g.wall_thickness;
  if (2.0 * outer >= std::min(bed.box_x, bed.box_y))
    throw InputError(c.source + ": [tube] inner_diameter + 2 wall_thickness = " +
                     std::to_string(2e3 * outer) + " mm does not fit the bed's periodic box (" +
                     std::to_string(bed.box_x * 1e3) + " x " + std::to_string(bed.box_y * 1e3) + " mm)");
  return g;
}

DoseOutcome run_dose(const DoseConfig& c, const std::filesystem::path& bed_path,
                     const std::filesystem::path& out, const DoseOptions& options) {
  DoseRun run(c, bed_path, out, options);
  return run.run();
}

} // namespace dosator
