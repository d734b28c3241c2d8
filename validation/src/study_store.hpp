// The trace store of a study (study file key `store`; validation/studies/README.md, "The trace store"):
// each finished point's trace kept beyond the work folder -- for the committed studies beside the study file
// -- so that a study fills up point by point on machines that keep nothing between sessions. A stored trace
// stands for its point while it is complete and was written from the point's run configuration (the run
// file with the study's and the point's run overrides) on a bed of the point's bed configuration (the bed
// file with its bed overrides); beds are kept only as summaries (store_files.hpp; private to
// dosator_validation).
#pragma once
#include "dosator/validation/study.hpp"
#include "store_files.hpp"

#include <filesystem>
#include <string>

namespace dosator::validation {

// The configuration texts the point's dose and bed are written from (io/config.hpp configuration_text).
std::string point_run_config(const SweepStudy& s, const SweepPoint& p);
std::string point_bed_config(const SweepStudy& s, const SweepPoint& p);

// The point's place in the store: <store>/<point>.h5, the summary of its bed <store>/beds/<point>.toml.
StoreEntry point_entry(const SweepStudy& s, const SweepPoint& p);

// The store's trace of point `p` if it stands for the point; empty otherwise, or when the study has no store.
std::filesystem::path stored_point(const SweepStudy& s, const SweepPoint& p);

// Copies the point's finished trace into the store with the summary of its bed `bed_file` (keep_in_store).
// Returns false, doing nothing, when the study has no store, the store already holds the point or `trace`
// does not stand for it. Throws when the store cannot be written.
bool store_point(const SweepStudy& s, const SweepPoint& p, const std::filesystem::path& trace,
                 const std::filesystem::path& bed_file);

} // namespace dosator::validation
