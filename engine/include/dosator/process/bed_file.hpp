// A bed file: the settled state of a powder bed (Simulation::State) with the attributes that say what it
// is (box, height, density, how it was made). `dosator bed` and `dosator import-liggghts` write one,
// `dosator dose`, `step` and `export-liggghts` read one, `step --out` writes the advanced bed back. This is
// the only place that knows the attribute names; the layout on disk is docs/file-formats.md.
#pragma once
#include "dosator/core/simulation.hpp"
#include "dosator/io/state_checks.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace dosator {

struct BedConfig;
struct BedReport;

struct BedFile {
  Simulation::State state; // particles, neighbour list and contact history; one wall (the floor)

  // Required: every bed has them (InputError naming the file and the attribute when one is missing).
  double box_x = 0, box_y = 0; // sides of the box, periodic in x and y, starting at 0 [m]
  double bed_height = 0;       // h: no particle centre lies above it (thesis 2.4.1) [m]
  double density = 0;          // the one particle density [kg/m^3]

  // Written by some makers of beds only.
  std::optional<std::string> model;          // contact model the bed was settled (or last stepped) with
  std::optional<std::string> kind;           // "bed"
  std::optional<std::string> config;         // complete configuration that made the bed (TOML text)
  std::optional<std::string> source;         // the LIGGGHTS data file an imported bed came from
  std::optional<std::string> stepped_from;   // the bed `dosator step --out` advanced
  std::optional<std::string> step_overrides; // its --set lines
  std::optional<std::uint64_t> seed;         // of the random insertion (stored as a double: exact < 2^53)
  std::optional<double> settling_velocity;   // v_set [m/s]
  std::optional<double> bulk_density;        // mass below h / (box area x h) [kg/m^3]
  std::optional<double> solid_fraction;      // particle volume below h / (box area x h)
  std::optional<double> dt;                  // time step it was settled (or stepped) with [s]

  // The program that wrote the file (read only: a write stores this program's version).
  std::string program_version;
  // Attributes of other names, kept so that a read and a write lose nothing.
  std::map<std::string, std::string> other_text;
  std::map<std::string, double> other_numbers;
};

// Reads a bed file. InputError naming the file: not a dosator state file, a required attribute missing
// ("not a dosator bed (attribute 'box_x' is missing)"), a box side, height or density not positive and
// finite, a seed that is not a non-negative integer, a number of walls other than one (the floor), or
// particles that fail check_particles (io/state_checks.hpp) with bed_particle_limits(bed, true).
BedFile read_bed_file(const std::filesystem::path& path);

// Where the particles of a state in this bed's box may be: the bed's periodic box, above the floor z = 0,
// one material of the bed's density. With `as_stored`, a bed of `dosator bed` (kind "bed", not imported,
// not stepped) also has no centre above bed_height (it was trimmed there); a state that evolved from the
// bed (a dosing checkpoint) has no such top.
ParticleLimits bed_particle_limits(const BedFile& bed, bool as_stored);

// Writes the bed atomically (write_state); the attribute names and values as read_bed_file reads them.
void write_bed_file(const std::filesystem::path& path, const BedFile& bed);
// The same from a bed the caller gives up: its state is freed array by array as it is written (write_state
// of a State&&) and left empty.
void write_bed_file(const std::filesystem::path& path, BedFile&& bed);

// What `dosator bed` stores: the configuration, model, box, height, density, seed, settling velocity and
// dt of `c`, the bulk density and solid fraction of `report`, kind = "bed".
BedFile make_bed_file(const BedConfig& c, const BedReport& report, Simulation::State state);

} // namespace dosator
