// A dosing run (RUN.toml + bed) as a runnable LIGGGHTS deck, and the deck's output back as a trace
// (dosator export-liggghts-run / import-liggghts-trace; docs/liggghts.md).
//
// The folder holds: in.dose (the deck), bed.data (the bed, io/liggghts_io.hpp, 3 atom types), inner_wall.stl,
// outer_wall.stl, rim.stl, piston.stl (process/liggghts_deck.hpp), run.sh (`mpirun -np N liggghts -in in.dose
// -log log.liggghts`), run.toml (the run's configuration text) and run.info (`key value` lines the importer
// needs: geometry, heights, density, steps, sampling). LIGGGHTS writes log.liggghts and dose.txt:
//   # dosator-liggghts-output 1 columns: t z mass ...            the column names, in order
//   <one line of numbers per sample>                            at t = 0 and every output.every steps
//   # end steps <N>                                              written after the last step
#pragma once
#include "dosator/io/trace_file.hpp"
#include "dosator/process/dose.hpp"
#include "dosator/process/liggghts_deck.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace dosator {

struct LiggghtsRunOptions {
  int processes = 1; // run.sh's mpirun -np
  HertzCohesion hertz_cohesion = HertzCohesion::refuse;
  double max_area_error = 1e-3; // of the tube's polygons
};

struct LiggghtsRunExport {
  std::size_t particles = 0;
  long steps = 0;
  int sides = 0;                  // polygon sides of the tube meshes
  double area_error = 0;          // their cross-section area error
  std::vector<std::string> notes; // what differs from dosator's run (also in the deck's header)
};

// InputError (exit 2) for what LIGGGHTS cannot express (liggghts_materials) and for the run's own checks.
// `folder` is created if missing; the files in it are written atomically.
LiggghtsRunExport export_liggghts_run(const DoseConfig& c, const std::filesystem::path& bed,
                                      const std::filesystem::path& folder, const LiggghtsRunOptions& options);

// The output of a deck run in `folder` as a trace in our layout (docs/bed-and-dose.md), with the attributes
// engine = "LIGGGHTS", engine_version and processes (from log.liggghts) and the run's attributes. Columns
// LIGGGHTS does not measure here (edge_force_z, floor_force_z, contacts) are absent. InputError "file:line:
// what" for a missing, malformed or truncated output (no end line, fewer samples than the steps give).
Trace import_liggghts_trace(const std::filesystem::path& folder);

} // namespace dosator
