// Checkpoints of a dosing run: the complete simulation state (io/state_file.hpp write_state, from which the run
// continues bitwise identically) tagged with the configuration and the bed it belongs to, written together
// with a valid partial trace; and reading them back for --resume with the checks that the three belong
// together.
#pragma once
#include "dosator/core/simulation.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/io/trace_file.hpp"

#include <filesystem>
#include <string>

namespace dosator {

struct DoseCheckpoint {
  std::filesystem::path state; // the checkpoint file (default <trace>.checkpoint.h5)
  std::filesystem::path trace; // the run's trace file, which holds the partial trace
  std::string config_text;     // the run's complete configuration (DoseConfig::toml_text)
  std::string bed;             // the absolute path of the bed file
};

// Writes the state (attributes "config" and "bed"), then the partial trace; each atomically.
void write_checkpoint(const DoseCheckpoint& ck, const Simulation::State& state, const Trace& partial);

struct ResumePoint {
  Simulation::State state;
  Trace partial;
};

// InputError naming the file when the checkpoint was written by another configuration or bed, or when
// the partial trace's "steps" attribute is not the checkpoint's step count (both: "start without --resume").
ResumePoint read_checkpoint(const DoseCheckpoint& ck);

} // namespace dosator
