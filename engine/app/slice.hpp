// The plug's slice (thesis Fig. 21) through scripts/plot_slice.py: shared by `dosator slice` and the study
// report, which draws one for every point whose trace names a snapshot at the end of dipping.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace dosator {
struct Trace;
}

namespace dosator::app {

struct SliceFiles {
  std::filesystem::path particles, tube; // particles_<step>.vtu and the tube_<step>.vtu beside it
};

// The snapshot at the end of dipping that `trace` (read from `trace_path`) names in its text attribute
// `bottom_snapshot` (written by a dose with output.snapshot_at_bottom; relative to the trace's folder), or
// nothing when it names none.
std::optional<SliceFiles> bottom_snapshot(const Trace& trace, const std::filesystem::path& trace_path);
// A particles snapshot and the tube mesh of the same step beside it (particles_X.vtu -> tube_X.vtu).
SliceFiles snapshot_files(const std::filesystem::path& particles);

// Draws the slice to `png` (and the area fractions to `csv` unless empty), both written atomically; a
// script failure throws std::runtime_error with the script's reason on stderr before it.
void draw_slice(const SliceFiles& in, const std::filesystem::path& png, const std::filesystem::path& csv,
                double pixel, const std::string& title);

} // namespace dosator::app
