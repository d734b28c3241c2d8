// Powder-bed creation (thesis 2.4.1): random non-overlapping insertion of the size distribution in a box
// periodic in x and y, every particle started at -v_set with a linear drag that limits its speed to
// v_set, settled onto the floor until the kinetic energy falls below a threshold, then trimmed to the
// bed height h by deleting the particles whose centre lies above it.
#pragma once
#include "dosator/core/simulation.hpp"
#include "dosator/process/bed_simulation.hpp"
#include "dosator/process/packing.hpp"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace dosator {

struct BedConfig {
  ContactModelKind model = ContactModelKind::luding;
  Material material; // particles and floor (the floor may get its own table: floor_material)
  Material floor_material;
  double box_x = 6e-3, box_y = 6e-3; // periodic box sides [m]
  // box.tiles_x, box.tiles_y: the box is settled as one cell of box_x / tiles_x by box_y / tiles_y and
  // filled with tiles_x x tiles_y copies of it (process/bed_tiling.hpp): a quarter of the settling's
  // cost for 2 x 2. 1 x 1: settled whole.
  int tiles_x = 1, tiles_y = 1;
  SizeDistribution size_distribution = thesis_size_distribution();
  double height = 5e-3;                   // bed height h after trimming [m]
  long count = 0;                         // particles to insert; 0 = estimate from height and fill_factor
  double fill_factor = 1.2;               // inserted volume over the trimmed bed's (at solid fraction 0.55)
  double insertion_solid_fraction = 0.30; // random sequential insertion packs up to ~0.38
  double settling_velocity = 0.8; // v_set [m/s]: initial -z velocity and terminal velocity of the drag
  double dt = 1e-7;               // [s]
  double settle_rms_speed = 2e-3; // settled when sqrt(2 KE_trans / sum m) < this [m/s]
  double max_settle_time = 0.5;   // give up (error) after this simulated time [s]
  long check_every = 2000;        // steps between kinetic-energy checks and progress lines
  double checkpoint_minutes = 10; // wall time between checkpoints of the settling (output.checkpoint_minutes)
  std::uint64_t seed = 1;
  int threads = 0;
  bool force_dt = false;
  std::string source = "bed"; // file name for messages
  std::string toml_text;      // the complete configuration, stored with the bed
};

// Reads BED.toml (see docs/bed-and-dose.md); unknown keys and bad values throw InputError.
BedConfig load_bed_config(const std::filesystem::path& file, const std::vector<std::string>& overrides);

// The configuration of the cell a tiled bed is settled in: the box divided by the tiles, bed.count (when
// given) divided and rounded up, tiles 1 x 1. `c` itself when it is not tiled.
BedConfig settling_cell(const BedConfig& c);

// The smallest side of a settling cell, in largest particle diameters: a packing is correlated over a few
// diameters (bed_tiling.hpp), and the copies of a smaller cell would repeat structure a real bed lacks.
inline constexpr double min_cell_diameters = 10.0;

struct SlabDensity {
  double z_lo, z_hi;     // [m]
  double solid_fraction; // particle volume inside the slab (exact sphere-slab intersection) / slab volume
};

struct BedReport {
  std::size_t inserted = 0, kept = 0;
  double settle_time = 0; // simulated [s]
  long steps = 0;
  double bulk_density = 0;   // mass of the kept particles / (box area x h) [kg/m^3]
  double solid_fraction = 0; // particle volume below h / (box area x h)
  std::vector<SlabDensity> slabs;
  double wall_seconds = 0;
  bool interrupted = false; // `stop` was raised: the bed is not settled, not trimmed and must not be written
  std::string describe() const;
};

// Where create_bed checkpoints the settling (docs/bed-and-dose.md): every c.checkpoint_minutes of wall time
// and when `stop` is raised, the complete state (process/dose_checkpoint.hpp) to `file`, replaced atomically.
struct BedCheckpointing {
  std::filesystem::path file; // empty: no checkpoints
  bool resume = false;        // continue from `file`: the same bed, bitwise, as an uninterrupted run
};

// Progress callback: (simulated time, rms speed, particle-steps per second).
using BedProgress = std::function<void(double, double, double)>;

// Creates the bed; returns the simulation (box, floor wall, settled and trimmed particles with history). A
// tiled configuration is settled in its cell (settling_cell): the simulation is the cell's, and
// make_bed_file (bed_file.hpp) tiles it.
// `stop` (a signal handler's flag) is polled every 64 steps of the settling and after each settling check:
// when it is raised, create_bed writes a checkpoint (if `checkpointing` has a file) and returns with
// report.interrupted set and the bed unfinished. With checkpointing.resume the insertion is skipped and the
// settling continues from the checkpoint (InputError naming it when it is missing or was written by another
// configuration). The caller removes the checkpoint once the bed is written.
Simulation create_bed(const BedConfig& c, BedReport& report, const BedProgress& progress = {},
                      const std::atomic<bool>* stop = nullptr, const BedCheckpointing& checkpointing = {});

// Solid fraction profile of the particles between z = 0 and `height` in slabs of `slab` thickness.
std::vector<SlabDensity> solid_fraction_profile(const Particles& p, double area, double height, double slab);

// Volume of a sphere (centre height zc, radius r) below the plane z [m^3]; exact (spherical cap).
double sphere_volume_below(double zc, double r, double z);

} // namespace dosator
