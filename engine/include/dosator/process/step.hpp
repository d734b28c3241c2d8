// `dosator step`: advance a bed as it lies (gravity, floor at z = 0, periodic in x and y, no drag) for a
// number of steps, counting contacts before and after and timing the stepping alone. The side-by-side
// benchmark against LIGGGHTS (bench/compare_liggghts.sh) runs exactly this.
#pragma once
#include "dosator/core/simulation.hpp"

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace dosator {

struct StepConfig {
  ContactModelKind model = ContactModelKind::luding;
  Material material;       // the particles' table (the density comes from the bed file)
  Material floor_material; // the floor's, the particles' unless [floor.luding] / [floor.hertz] is set
  double dt = 1e-7;        // [s]
  long steps = 0;
  int threads = 0; // 0 = OpenMP default
  bool force_dt = false;
  const std::atomic<bool>* stop = nullptr; // a signal handler's flag, polled every `stop_poll_steps` steps
  std::string source = "step --set";       // name for messages
  std::string toml_text;                   // the --set lines, stored with the output bed
};

// The thesis tables (Table 2 Hertz, Table 3 Luding: the defaults of HertzParameters / LudingParameters)
// with `key=value` overrides of [<model>], [floor.<model>]: e.g. "luding.mu_d=0.24". Other keys, and keys
// of the other model, are refused by name (InputError).
StepConfig load_step_config(ContactModelKind model, const std::vector<std::string>& overrides);

struct ContactCounts {
  std::size_t particle_particle = 0;
  std::size_t particle_wall = 0;
};

struct StepResult {
  std::size_t particles = 0;
  int threads = 0;
  double skin = 0; // neighbour-list skin [m] (the bed's)
  ContactCounts before, after;
  double seconds = 0; // stepping only (no reading, preparing or writing)
  double particle_steps_per_second = 0;
  std::string bed_model;    // the model the bed file names ("" when it names none)
  std::string pair_loop;    // the pair loop's path, e.g. "AVX-512, 8 lanes" (Simulation::pair_loop)
  std::string parallel;     // its schedule, e.g. "gather, 64 blocks" (Simulation::parallel_schedule)
  long steps = 0;           // steps run: c.steps, or fewer when interrupted
  bool interrupted = false; // c.stop was raised: nothing was written
};

// How often step_bed looks at StepConfig::stop (an atomic load per this many steps: free next to a step).
inline constexpr long stop_poll_steps = 100;

// Reads the bed, steps it c.steps times and, when `out` is not empty, writes the advanced bed there (the same
// layout; atomic). InputError for a file that is not a bed or an unsafe dt (unless c.force_dt). When c.stop
// is raised it returns early with `interrupted` set and writes nothing (a bed advanced by an arbitrary number
// of steps is not the one asked for).
StepResult step_bed(const StepConfig& c, const std::filesystem::path& bed, const std::filesystem::path& out);

} // namespace dosator
