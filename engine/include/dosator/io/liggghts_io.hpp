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
#include "dosator/core/vec3.hpp"

#include <cstdint>
#include <filesystem>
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

} // namespace dosator
