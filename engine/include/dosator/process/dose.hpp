// One dosing run (thesis 2.4.1-2.4.2): a settled bed is loaded, the dosator tube dips from z0 = h + 1 mm
// to the gap z_e and withdraws to z0 (Eq. 26-30), and the measurements of the trace are recorded every
// N steps. Long runs checkpoint, resume bitwise identically and stop cleanly on SIGINT/SIGTERM.
#pragma once
#include "dosator/core/simulation.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/process/motion.hpp"
#include "dosator/process/tube.hpp"

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace dosator {

struct DoseConfig {
  ContactModelKind model = ContactModelKind::luding;
  Material material, floor_material, tube_material; // density comes from the bed
  double dt = 1e-7;
  int threads = 0;
  bool force_dt = false;
  // process
  double machine_speed = 2500; // n [capsules/hour]
  double gap = 0.6e-3;         // z_e [m] (thesis Section 4 reference value; NOTES item 6)
  double start_height = 0;     // z0 [m]; 0 = bed height + 1 mm (thesis 2.4.2)
  MotionKind profile = MotionKind::sinusoidal;
  double constant_speed = 0; // [m/s] for profile = "constant_speed"
  double mean_speed = 0;     // v_bar [m/s]; 0 = 1.43e-4 m/s per cph (Table 1)
  double settle_after = 0;   // extra simulated time at z0 after the withdrawal [s]
  TubeGeometry tube;         // axis at the box centre; length 0 = long enough to stay above the bed
  // output
  long output_every = 500;         // steps between trace samples
  long snapshot_every = 0;         // steps between ParaView snapshots (0 = none)
  std::string snapshot_dir;        // default: <trace>.snapshots
  bool snapshot_at_bottom = false; // one snapshot at the end of dipping (the tube's lowest point; Fig. 21)
  double checkpoint_minutes = 10;
  std::string source = "run", toml_text;
};

DoseConfig load_dose_config(const std::filesystem::path& file, const std::vector<std::string>& overrides);

struct BedFile;
// The tube's path of a run on a bed of this height (Eq. 26-30; z0 = h + 1 mm unless given). InputError
// naming the run file and its [process] keys for a path the motion refuses.
MotionProfile dose_motion(const DoseConfig& c, double bed_height);
// The run's tube on the vertical axis through the centre of the bed's box, long enough for the bed, and
// checked to fit the box (InputError naming the run file otherwise). Shared by `dose` and the LIGGGHTS deck.
TubeGeometry place_tube(const DoseConfig& c, const BedFile& bed);

struct DoseProgress {
  double time, end_time, tube_z, mass, rate, eta_seconds;
};

struct DoseOptions {
  bool resume = false;
  std::filesystem::path checkpoint; // default: <trace>.checkpoint.h5
  std::function<void(const DoseProgress&)> progress;
  const std::atomic<bool>* stop = nullptr; // set by a signal handler: checkpoint, partial trace, return
  double progress_seconds = 2.0;
};

struct DoseOutcome {
  Trace trace;
  bool interrupted = false;
  double final_mass = 0; // [kg] in the chamber at the end
  std::size_t particles = 0;
  long steps = 0;
  double wall_seconds = 0;
  MotionProfile motion;
};

// The trace is written to `out` (atomically) at the end, and at every checkpoint and on interruption as a
// valid partial trace (number attribute "partial" = 1) after the checkpoint (dose_checkpoint.hpp), which
// holds the state and the partial trace in one file. The run holds `<out>.lock` (io/lock_file.hpp) from
// before any work to its end: a second run on the same `out`, or an output folder that cannot be written, is
// an InputError at once. Temporary files of killed runs beside `out` and the checkpoint are removed.
DoseOutcome run_dose(const DoseConfig& c, const std::filesystem::path& bed, const std::filesystem::path& out,
                     const DoseOptions& options);

} // namespace dosator
