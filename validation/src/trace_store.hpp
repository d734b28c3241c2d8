// The trace store of a suite (manifest key `store`; validation/README.md, "The trace store"): finished traces
// kept beyond the work folder -- for the full suite committed beside its report -- so that the Table 4 report
// fills up run by run on machines that keep nothing between sessions. A stored trace stands for its run while
// it is complete and was written from the run's configuration (the suite's own: no --set); beds are not
// stored (20-60 MB each), only a summary of each for the report's bed table. The files themselves:
// store_files.hpp, shared with `dosator study` (private to dosator_validation).
#pragma once
#include "dosator/validation/suite.hpp"
#include "store_files.hpp"

#include <filesystem>
#include <string>

namespace dosator::validation {

// The store's trace of run `e` (<store>/<name>.h5) if it is complete and written from `config` (the
// configuration text the run would have); an empty path otherwise, or when the suite has no store.
std::filesystem::path stored_trace(const Suite& suite, const RunEntry& e, const std::string& config);

// The trace that stands for run `e` in a report: the work folder's if it is complete (as before the store),
// else the store's written from the suite's configuration of the run; empty if neither.
std::filesystem::path finished_trace(const Suite& suite, const RunEntry& e,
                                     const std::filesystem::path& work);

// Copies the complete trace `trace` of run `e` into the store (atomically, byte for byte: the seal stays) and
// writes the summary of its bed from `bed_file` when that exists. Returns false, doing nothing, when the
// store already holds a trace of this configuration or the suite has no store.
bool store_trace(const Suite& suite, const RunEntry& e, const std::filesystem::path& trace,
                 const std::filesystem::path& bed_file);

// The bed's table row: from `bed_file` when it exists, else from the store's summary of bed `b` if that was
// written from the bed's present configuration; have = false otherwise.
BedInfo bed_info(const Suite& suite, const BedEntry& b, const std::filesystem::path& bed_file);

} // namespace dosator::validation
