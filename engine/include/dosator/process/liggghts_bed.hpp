// A powder bed <-> a LIGGGHTS data file (atom_style granular); the file itself: io/liggghts_io.hpp.
#pragma once
#include "dosator/core/simulation.hpp"
#include "dosator/io/liggghts_io.hpp"
#include "dosator/process/bed_file.hpp"

#include <optional>
#include <string>
#include <vector>

namespace dosator {

// ---- bed <-> data file ------------------------------------------------------------------------------------

// The data file of a bed: box [0, box_x) x [0, box_y) x [0, top of the highest particle + 4 largest
// diameters], one atom type, ids = bed id + 1, positions wrapped into the periodic box, velocities and
// angular velocities. InputError for what a data file cannot hold (fixed particles, several materials).
LiggghtsData bed_to_liggghts(const Simulation::State& bed, double box_x, double box_y, double density,
                             const std::string& title);
// The same for a bed file (its box and density).
LiggghtsData bed_to_liggghts(const BedFile& bed, const std::string& title);

struct ImportOptions {
  std::optional<double> density;    // use this density for every atom instead of the file's
  std::optional<double> bed_height; // default: the highest particle centre
  std::string source;               // file name for messages and the stored "source" attribute
};

struct ImportedBed {
  BedFile bed; // box, density, bed height, bulk density, solid fraction; kind, source, config
  std::vector<std::string> notes; // things the user should know (printed by the program)
};

// A bed (the layout `dosator bed` writes) from a data file: periodic in x and y over the box bounds (shifted
// so that the box starts at 0), floor at z = 0, ids = LIGGGHTS id - 1, one particle density (the bed format
// holds one; mixed densities are refused unless options.density is given), neighbour list built, no contact
// history (a data file has none).
ImportedBed liggghts_to_bed(const LiggghtsData& data, const ImportOptions& options);

} // namespace dosator
