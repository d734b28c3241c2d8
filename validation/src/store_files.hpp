// The files of a trace store, whoever keeps one: a suite's (`dosator validate`, trace_store.hpp;
// validation/README.md, "The trace store") or a study's (`dosator study`, study_store.hpp;
// validation/studies/README.md, "The trace store"). A stored trace stands for its run while it is complete
// and was written from the run's configuration on a bed of the bed's configuration; a bed is kept only as a
// summary of the numbers a report shows (private to dosator_validation).
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

namespace dosator::validation {

// What the report's bed table shows of a bed.
struct BedInfo {
  bool have = false;
  std::size_t particles = 0;
  double bulk_density = 0, solid_fraction = 0, height = 0, settling_velocity = 0, box_x = 0, box_y = 0;
};

// One run's place in a store.
struct StoreEntry {
  std::filesystem::path trace;   // <store>/<run>.h5
  std::filesystem::path summary; // <store>/beds/<...>.toml: the summary of the run's bed
  std::string bed_name;          // the summary's key `bed`
  std::string config;            // the run's configuration text (io/config.hpp configuration_text)
  std::string bed_config;        // its bed's, as the dose records it (trace attribute bed_config)
  std::string writer;            // the command and its documentation, named in the summary's header
};

// True if `trace` is complete (tasks.hpp complete_trace), written from entry.config (its attribute
// `config`) and on a bed written from entry.bed_config (its attribute `bed_config`, process/dose.cpp): a
// stored trace has no bed beside it, so its own record of the bed decides whether the bed is still the one.
bool stands_for(const std::filesystem::path& trace, const StoreEntry& entry);

// entry.trace if it stands for the run; empty otherwise.
std::filesystem::path stored_copy(const StoreEntry& entry);

// Copies `trace` to entry.trace (atomically, byte for byte: the seal stays) when it stands for the run and
// the store holds no trace that does, then writes the summary of `bed_file` when that is a file. Returns
// whether it copied. Throws (filesystem_error, naming the path) when the store cannot be written.
bool keep_in_store(const StoreEntry& entry, const std::filesystem::path& trace,
                   const std::filesystem::path& bed_file);

// What a bed file says of itself (a file that is not a bed is refused, naming the attribute).
BedInfo read_bed(const std::filesystem::path& bed);

// The summary entry.summary if it exists and was written from entry.bed_config; have = false otherwise.
BedInfo read_bed_summary(const StoreEntry& entry);

// The store as a report's README names it: relative to the report folder when it lies below it (a committed
// layout), else its absolute path.
std::string store_name(const std::filesystem::path& store_dir, const std::filesystem::path& report_dir);

} // namespace dosator::validation
