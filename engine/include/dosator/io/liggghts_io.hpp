// LIGGGHTS / LAMMPS data files for atom_style granular, to run the same bed side by side in LIGGGHTS
// (bench/compare_liggghts.sh) and to import beds made there. Layout: docs/file-formats.md.
//
//   title line (always skipped)
//   N atoms / M atom types / xlo xhi / ylo yhi / zlo zhi        header, any order, '#' starts a comment
//   Atoms          id type diameter density x y z [ix iy iz]      one line per atom
//   Velocities     id vx vy vz wx wy wz                           optional, one line per atom
//
// The reader throws InputError "file:line: what is wrong" for anything malformed; the writer is atomic
// and prints every real with %.17g, so writing and reading back gives the same doubles.
#pragma once
#include "dosator/core/simulation.hpp"
#include "dosator/core/vec3.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dosator {

struct LiggghtsAtom {
  std::int64_t id = 0; // > 0
  int type = 1;        // 1 .. atom types
  double diameter = 0; // [m]
  double density = 0;  // [kg/m^3]
  Vec3 position, velocity, angular_velocity;
  int line = 0; // line of the Atoms entry in the file (messages); 0 when not read from a file
};

struct LiggghtsData {
  std::string title;
  int atom_types = 1;
  Vec3 lo, hi; // box bounds [m]
  std::vector<LiggghtsAtom> atoms;
  bool has_velocities = false;
};

// Throws InputError naming the file and the line.
LiggghtsData read_liggghts_data(const std::filesystem::path& path);
// Atomic (temporary file + rename); %.17g. The title must be one line.
void write_liggghts_data(const std::filesystem::path& path, const LiggghtsData& data);

// ---- bed <-> data file ------------------------------------------------------------------------------------

// The data file of a bed: box [0, box_x) x [0, box_y) x [0, top of the highest particle + 4 largest
// diameters], one atom type, ids = bed id + 1, positions wrapped into the periodic box, velocities and
// angular velocities. InputError for what a data file cannot hold (fixed particles, several materials).
LiggghtsData bed_to_liggghts(const Simulation::State& bed, double box_x, double box_y, double density,
                             const std::string& title);

struct ImportOptions {
  std::optional<double> density;    // use this density for every atom instead of the file's
  std::optional<double> bed_height; // default: the highest particle centre
  std::string source;               // file name for messages and the stored "source" attribute
};

struct ImportedBed {
  Simulation::State state;
  std::map<std::string, std::string> text_attributes;
  std::map<std::string, double> number_attributes; // box_x, box_y, density, bed_height, bulk_density, ...
  std::vector<std::string> notes;                  // things the user should know (printed by the program)
};

// A bed (the layout `dosator bed` writes) from a data file: periodic in x and y over the box bounds (shifted
// so that the box starts at 0), floor at z = 0, ids = LIGGGHTS id - 1, one particle density (the bed format
// holds one; mixed densities are refused unless options.density is given), neighbour list built, no contact
// history (a data file has none).
ImportedBed liggghts_to_bed(const LiggghtsData& data, const ImportOptions& options);

} // namespace dosator
