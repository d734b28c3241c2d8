#include "dosator/process/bed.hpp"

#include "dosator/process/dose.hpp"
#include "dosator/process/dose_checkpoint.hpp"

#include "dosator/core/cell_grid.hpp"
#include "dosator/core/timestep.hpp"
#include "dosator/error.hpp"
#include "dosator/io/config.hpp"
#include "dosator/io/law_config.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/io/test_hooks.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>
#include <utility>

namespace dosator {

BedConfig load_bed_config(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  ConfigReader r(file, overrides);
  BedConfig c;
  c.source = file.string();
  c.toml_text = configuration_text(file, overrides);
  read_model_and_materials(r, c.model, c.material, c.floor_material, "floor");
  c.box_x = r.number("box.size_x", c.box_x);
  c.box_y = r.number("box.size_y", c.box_y);
  require_positive(c.box_x, r.context("box"), "size_x");
  require_positive(c.box_y, r.context("box"), "size_y");
  constexpr long max_tiles = 64; // tile_bed's limit
  for (auto [key, tiles] : {std::pair{"box.tiles_x", &c.tiles_x}, std::pair{"box.tiles_y", &c.tiles_y}}) {
    const long v = r.integer(key, *tiles);
    if (v < 1 || v > max_tiles) r.fail(key, "must be 1 to " + std::to_string(max_tiles));
    *tiles = static_cast<int>(v);
  }
  c.size_distribution.diameters = r.number_array("particles.diameters", c.size_distribution.diameters);
  c.size_distribution.number_fractions =
      r.number_array("particles.number_fractions", c.size_distribution.number_fractions);
  {
    const auto& d = c.size_distribution.diameters;
    const auto& f = c.size_distribution.number_fractions;
    if (d.empty() || d.size() != f.size())
      r.fail("particles.number_fractions", "must have one entry per diameter in particles.diameters");
    double sum = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      require_positive(d[k], r.context("particles"), "diameters[" + std::to_string(k) + "]");
      require_non_negative(f[k], r.context("particles"), "number_fractions[" + std::to_string(k) + "]");
      sum += f[k];
    }
    if (!(sum > 0)) r.fail("particles.number_fractions", "must not all be zero");
    // A tiled bed's cell (settling_cell) must hold a packing's correlations (bed.hpp, min_cell_diameters).
    const double d_max = *std::max_element(d.begin(), d.end());
    for (auto [key, tiles, side] : {std::tuple{"box.tiles_x", c.tiles_x, c.box_x / c.tiles_x},
                                    std::tuple{"box.tiles_y", c.tiles_y, c.box_y / c.tiles_y}}) {
      if (tiles == 1 || side >= min_cell_diameters * d_max) continue;
      std::ostringstream why;
      why << "gives a settling cell of " << side << " m, less than " << min_cell_diameters
          << " largest particle diameters (" << min_cell_diameters * d_max << " m): use fewer tiles";
      r.fail(key, why.str());
    }
  }
  c.height = r.number("bed.height", c.height);
  require_positive(c.height, r.context("bed"), "height");
  c.count = r.integer("bed.count", c.count);
  if (c.count < 0) r.fail("bed.count", "must be >= 0 (0 = estimate from bed.height)");
  c.fill_factor = r.number("bed.fill_factor", c.fill_factor);
  require_range(c.fill_factor, 1.0, true, 10.0, true, r.context("bed"), "fill_factor");
  c.insertion_solid_fraction = r.number("bed.insertion_solid_fraction", c.insertion_solid_fraction);
  require_range(c.insertion_solid_fraction, 0.0, false, 0.36, true, r.context("bed"),
                "insertion_solid_fraction");
  c.settling_velocity = r.number("bed.settling_velocity", c.settling_velocity);
  require_positive(c.settling_velocity, r.context("bed"), "settling_velocity");
  c.settle_rms_speed = r.number("bed.settle_rms_speed", c.settle_rms_speed);
  require_positive(c.settle_rms_speed, r.context("bed"), "settle_rms_speed");
  c.max_settle_time = r.number("bed.max_settle_time", c.max_settle_time);
  require_positive(c.max_settle_time, r.context("bed"), "max_settle_time");
  c.check_every = r.integer("bed.check_every", c.check_every);
  if (c.check_every < 1) r.fail("bed.check_every", "must be >= 1");
  c.checkpoint_minutes = r.number("output.checkpoint_minutes", c.checkpoint_minutes);
  require_positive(c.checkpoint_minutes, r.context("output"), "checkpoint_minutes");
  c.dt = r.number("dt", c.dt);
  require_positive(c.dt, r.source(), "dt");
  const long seed = r.integer("seed", static_cast<long>(c.seed));
  if (seed < 0) r.fail("seed", "must be >= 0");
  c.seed = static_cast<std::uint64_t>(seed);
  c.threads = static_cast<int>(r.integer("threads", c.threads));
  if (c.threads < 0) r.fail("threads", "must be >= 0 (0 = all cores)");
  r.finish();
  return c;
}

double sphere_volume_below(double zc, double r, double z) {
  if (z <= zc - r) return 0.0;
  if (z >= zc + r) return (4.0 / 3.0) * std::numbers::pi * r * r * r;
  const double h = z - (zc - r); // cap height
  return std::numbers::pi * h * h * (3.0 * r - h) / 3.0;
}

std::vector<SlabDensity> solid_fraction_profile(const Particles& p, double area, double height, double slab) {
  std::vector<SlabDensity> out;
  const int n = std::max(1, static_cast<int>(std::ceil(height / slab - 1e-9)));
  for (int k = 0; k < n; ++k) {
    const double lo = k * slab, hi = std::min(height, (k + 1) * slab);
    double v = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      v += sphere_volume_below(p.position[i].z, p.radius[i], hi) -
           sphere_volume_below(p.position[i].z, p.radius[i], lo);
    out.push_back({lo, hi, v / (area * (hi - lo))});
  }
  return out;
}

std::string BedReport::describe() const {
  std::ostringstream s;
  s.precision(5);
  s << "bed: " << kept << " particles kept of " << inserted << " inserted; settled after "
    << settle_time * 1e3 << " ms (" << steps << " steps, " << wall_seconds << " s wall)\n";
  s << "bed: bulk density " << bulk_density << " kg/m^3, solid fraction " << solid_fraction << "\n";
  s << "bed: solid fraction by height slab:";
  for (const SlabDensity& d : slabs)
    s << "\n  z = " << d.z_lo * 1e3 << " .. " << d.z_hi * 1e3 << " mm: " << d.solid_fraction;
  return s.str();
}

namespace {

// What the insertion needs from the size distribution: the extreme diameters and the mean particle
// volume by number fraction.
struct SizeSummary {
  double d_min = 0, d_max = 0, mean_volume = 0;
};

SizeSummary summarise(const SizeDistribution& psd) {
  SizeSummary s{psd.diameters[0], psd.diameters[0], 0.0};
  double fsum = 0;
  for (std::size_t k = 0; k < psd.diameters.size(); ++k) {
    s.d_min = std::min(s.d_min, psd.diameters[k]);
    s.d_max = std::max(s.d_max, psd.diameters[k]);
    const double r = 0.5 * psd.diameters[k];
    s.mean_volume += psd.number_fractions[k] * (4.0 / 3.0) * std::numbers::pi * r * r * r;
    fsum += psd.number_fractions[k];
  }
  s.mean_volume /= fsum;
  return s;
}

// Particles to insert: bed.count, or enough to fill the bed height fill_factor times over at the
// expected settled solid fraction ~0.55 (NOTES "Scale of the real runs").
long particles_to_insert(const BedConfig& c, const SizeSummary& sizes) {
  const double area = c.box_x * c.box_y;
  return c.count > 0
             ? c.count
             : static_cast<long>(std::ceil(c.fill_factor * 0.55 * area * c.height / sizes.mean_volume));
}

// The settling simulation: gravity, the drag of terminal velocity v_set, the floor; the time step checked
// against the smallest particle. `skin` 0: the default of the particles added later.
Simulation settling_simulation(const BedConfig& c, const SizeSummary& sizes, double skin = 0.0) {
  SimulationSettings settings;
  settings.skin = skin;
  settings.dt = c.dt;
  settings.gravity = {0, 0, -9.81};
  settings.drag_rate = 9.81 / c.settling_velocity; // terminal velocity v_set under gravity
  settings.threads = c.threads;
  const TimeStepReport ts =
      time_step_report(c.model, c.material, 0.5 * sizes.d_min, c.material.density, c.settling_velocity, c.dt);
  check_time_step(ts, c.force_dt, c.source);
  return make_bed_simulation(c.model, c.material, c.floor_material, c.box_x, c.box_y, settings);
}

// The particles placed so far and a cell grid of their centres for the overlap test: cells of at least
// d_max (so an overlapping pair lies in adjacent cells), periodic in x and y, `layers` cells of d_max in
// z from z = r_max.
class PlacedParticles {
public:
  PlacedParticles(const BedConfig& c, double d_max, int layers) : box_x_(c.box_x), box_y_(c.box_y) {
    grid_.fit_axis(0, 0.0, c.box_x, d_max, true);
    grid_.fit_axis(1, 0.0, c.box_y, d_max, true);
    grid_.set_axis(2, 0.5 * d_max, d_max, layers, false);
    occupants_.resize(grid_.cell_count());
  }
  // Height above z = r_max that the grid covers with a layer to spare.
  double height() const { return (grid_.cells(2) - 1) * grid_.cell_size(2); }

  bool is_free(const Vec3& x, double r) const {
    bool free = true;
    grid_.for_each_neighbour_cell(grid_.coordinates_inside(x), [&](std::size_t cell, const auto&) {
      for (std::size_t k = 0; k < occupants_[cell].size() && free; ++k) {
        const std::uint32_t j = occupants_[cell][k];
        Vec3 d = x - centres[j];
        d.x -= box_x_ * std::round(d.x / box_x_);
        d.y -= box_y_ * std::round(d.y / box_y_);
        const double reach = r + radii[j];
        if (dot(d, d) < reach * reach) free = false;
      }
    });
    return free;
  }
  void add(const Vec3& x, double r) {
    occupants_[grid_.index(grid_.coordinates_inside(x))].push_back(
        static_cast<std::uint32_t>(centres.size()));
    centres.push_back(x);
    radii.push_back(r);
  }

  std::vector<Vec3> centres;
  std::vector<double> radii;

private:
  double box_x_, box_y_;
  CellGrid grid_;
  std::vector<std::vector<std::uint32_t>> occupants_;
};

// Random sequential insertion in [0, Lx) x [0, Ly) x [r_max, r_max + H], H from the insertion solid
// fraction. When a particle finds no free place in 2000 tries the region grows by 5 % upwards (random
// sequential addition jams near 0.38, earlier for the last, large particles), up to 4 times H.
PlacedParticles insert_particles(const BedConfig& c, long count, const SizeSummary& sizes) {
  const double r_max = 0.5 * sizes.d_max;
  double insert_height =
      static_cast<double>(count) * sizes.mean_volume / (c.box_x * c.box_y * c.insertion_solid_fraction);
  PlacedParticles placed(c, sizes.d_max, static_cast<int>(std::ceil(4.0 * insert_height / sizes.d_max)) + 1);
  Random rng(c.seed);
  for (long k = 0; k < count; ++k) {
    const double r = 0.5 * sample_diameter(c.size_distribution, rng);
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 2000 == 0) {
        insert_height *= 1.05;
        if (insert_height > placed.height())
          throw InputError(c.source + ": random insertion found no free place for particle " +
                           std::to_string(k) +
                           " even in a 4 times taller region; lower bed.insertion_solid_fraction");
      }
      const Vec3 x{rng.uniform() * c.box_x, rng.uniform() * c.box_y, r_max + rng.uniform() * insert_height};
      if (placed.is_free(x, r)) {
        placed.add(x, r);
        break;
      }
    }
  }
  return placed;
}

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The settling's checkpoints: the state with what the settling needs beyond it (the particles inserted, their
// total mass as summed at the start, the wall time so far), written every checkpoint_minutes and
// when `stop` is raised.
class SettlingCheckpoints {
public:
  SettlingCheckpoints(const BedConfig& c, const BedCheckpointing& ck, const std::atomic<bool>* stop)
      : c_(c), ck_(ck), stop_(stop) {}
  // False when `stop` was raised (a checkpoint written); writes one when it is due.
  bool poll(const Simulation& sim) {
    if (stop_ != nullptr && stop_->load()) {
      save(sim);
      return false;
    }
    if (seconds_between(last_, Clock::now()) > 60.0 * c_.checkpoint_minutes) {
      save(sim);
      last_ = Clock::now();
    }
    return true;
  }
  double wall_seconds() const { return wall_before + seconds_between(start_, Clock::now()); }

  std::size_t inserted = 0;
  double total_mass = 0;
  double wall_before = 0; // of the earlier segments of a resumed bed [s]

private:
  void save(const Simulation& sim) const {
    if (ck_.file.empty()) return;
    write_state(ck_.file, sim, {{"config", c_.toml_text}},
                {{"inserted", static_cast<double>(inserted)},
                 {"total_mass", total_mass},
                 {"wall_seconds", wall_seconds()}},
                {}, h5::Storage::plain); // a checkpoint (hdf5.hpp, Storage)
    test_kill_point("checkpoint-written");
  }

  const BedConfig& c_;
  const BedCheckpointing& ck_;
  const std::atomic<bool>* stop_;
  Clock::time_point start_ = Clock::now(), last_ = start_;
};

// Steps to the next settling check: a multiple of bed.check_every steps from the insertion, so that a resumed
// bed checks where an uninterrupted one does. Polls the checkpoints every 64 steps between checks.
bool run_to_next_check(Simulation& sim, const BedConfig& c, SettlingCheckpoints& checkpoints) {
  const long next = (sim.step_count() / c.check_every + 1) * c.check_every;
  while (sim.step_count() < next) {
    sim.step();
    if ((sim.step_count() & 63) == 0 && sim.step_count() != next && !checkpoints.poll(sim)) return false;
  }
  return true;
}

double rms_speed(const Particles& p, double total_mass) {
  double ke = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    ke += p.mass[i] * dot(p.velocity[i], p.velocity[i]);
  return std::sqrt(ke / total_mass);
}

// Runs until the rms speed sqrt(sum m v^2 / sum m) falls below bed.settle_rms_speed, checked (and
// reported to `progress`) every bed.check_every steps; InputError past bed.max_settle_time. Returns false if
// `stop` was raised before the bed settled (a checkpoint written).
bool settle(Simulation& sim, const BedConfig& c, const BedProgress& progress,
            SettlingCheckpoints& checkpoints) {
  const Particles& p = sim.particles();
  auto last = Clock::now();
  long last_steps = sim.step_count();
  while (true) {
    if (!run_to_next_check(sim, c, checkpoints)) return false;
    const double rms = rms_speed(p, checkpoints.total_mass);
    const auto now = Clock::now();
    const double secs = seconds_between(last, now);
    const double rate =
        secs > 0 ? static_cast<double>(p.size()) * static_cast<double>(sim.step_count() - last_steps) / secs
                 : 0.0;
    last = now;
    last_steps = sim.step_count();
    if (progress) progress(sim.time(), rms, rate);
    if (rms < c.settle_rms_speed) return true;
    if (sim.time() > c.max_settle_time) {
      std::ostringstream msg;
      msg << c.source << ": bed.max_settle_time = " << c.max_settle_time << " s reached with rms speed "
          << rms << " m/s above bed.settle_rms_speed = " << c.settle_rms_speed << " m/s";
      throw InputError(msg.str());
    }
    if (!checkpoints.poll(sim)) return false;
  }
}

// Trims the bed to its height (removes the particles whose centre lies above it) and measures it.
void trim_and_measure(Simulation& sim, const BedConfig& c, BedReport& report) {
  const Particles& p = sim.particles();
  const double area = c.box_x * c.box_y;
  report.settle_time = sim.time();
  report.steps = sim.step_count();
  sim.remove_particles_if_not([&](std::size_t i) { return p.position[i].z <= c.height; });
  report.kept = p.size();
  double mass = 0;
  for (double m : p.mass)
    mass += m;
  report.bulk_density = mass / (area * c.height);
  report.slabs = solid_fraction_profile(p, area, c.height, 0.5e-3);
  double v = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    v += sphere_volume_below(p.position[i].z, p.radius[i], c.height);
  report.solid_fraction = v / (area * c.height);
}

// The inserted particles at t = 0, moving at -v_set.
Simulation inserted_bed(const BedConfig& c, const SizeSummary& sizes, SettlingCheckpoints& checkpoints) {
  Simulation sim = settling_simulation(c, sizes);
  const PlacedParticles placed = insert_particles(c, particles_to_insert(c, sizes), sizes);
  for (std::size_t k = 0; k < placed.centres.size(); ++k)
    sim.particles().add(placed.centres[k], placed.radii[k], c.material.density, 0,
                        {0, 0, -c.settling_velocity});
  checkpoints.inserted = placed.centres.size();
  sim.prepare();
  for (double m : sim.particles().mass) // in the order after prepare()'s sort, as ever
    checkpoints.total_mass += m;
  return sim;
}

// The settling as the checkpoint left it (its neighbour-list skin kept: the list continues as saved).
Simulation resumed_bed(const BedConfig& c, const SizeSummary& sizes, const std::filesystem::path& file,
                       SettlingCheckpoints& checkpoints) {
  std::map<std::string, double> numbers;
  Simulation::State state = read_checkpoint_state(file, c.toml_text, nullptr, &numbers);
  for (const char* key : {"inserted", "total_mass", "wall_seconds"})
    if (numbers.count(key) == 0)
      throw InputError(file.string() + ": not a bed checkpoint (attribute '" + key +
                       "' is missing); start without --resume");
  checkpoints.inserted = static_cast<std::size_t>(numbers["inserted"]);
  checkpoints.total_mass = numbers["total_mass"];
  checkpoints.wall_before = numbers["wall_seconds"];
  Simulation sim = settling_simulation(c, sizes, state.list.skin);
  sim.prepare();
  sim.restore(std::move(state));
  return sim;
}

} // namespace

BedConfig settling_cell(const BedConfig& whole) {
  BedConfig c = whole;
  c.box_x = whole.box_x / whole.tiles_x;
  c.box_y = whole.box_y / whole.tiles_y;
  const long tiles = static_cast<long>(whole.tiles_x) * whole.tiles_y;
  c.count = (whole.count + tiles - 1) / tiles;
  c.tiles_x = c.tiles_y = 1;
  return c;
}

Simulation create_bed(const BedConfig& whole, BedReport& report, const BedProgress& progress,
                      const std::atomic<bool>* stop, const BedCheckpointing& checkpointing) {
  const BedConfig c = settling_cell(whole);
  const SizeSummary sizes = summarise(c.size_distribution);
  SettlingCheckpoints checkpoints(c, checkpointing, stop);
  Simulation sim = checkpointing.resume ? resumed_bed(c, sizes, checkpointing.file, checkpoints)
                                        : inserted_bed(c, sizes, checkpoints);
  report.inserted = checkpoints.inserted;
  report.interrupted = !settle(sim, c, progress, checkpoints);
  if (report.interrupted) return sim;
  trim_and_measure(sim, c, report);
  report.wall_seconds = checkpoints.wall_seconds();
  return sim;
}

} // namespace dosator
