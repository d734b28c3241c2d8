#include "study_store.hpp"

#include "dosator/io/config.hpp"

namespace fs = std::filesystem;

namespace dosator::validation {

std::string point_run_config(const SweepStudy& s, const SweepPoint& p) {
  return configuration_text(s.run_config, p.run_sets);
}

std::string point_bed_config(const SweepStudy& s, const SweepPoint& p) {
  return configuration_text(s.bed_config, p.bed_sets);
}

// A summary per point, not per bed: the study's beds are numbered in the order of the points that need
// them (study.cpp), so a bed's number is no name that stays with it across sessions.
StoreEntry point_entry(const SweepStudy& s, const SweepPoint& p) {
  const std::string name = point_name(p);
  return {s.store_dir / (name + ".h5"),
          s.store_dir / "beds" / (name + ".toml"),
          name,
          point_run_config(s, p),
          point_bed_config(s, p),
          "dosator study; validation/studies/README.md"};
}

fs::path stored_point(const SweepStudy& s, const SweepPoint& p) {
  if (s.store_dir.empty()) return {};
  return stored_copy(point_entry(s, p));
}

bool store_point(const SweepStudy& s, const SweepPoint& p, const fs::path& trace, const fs::path& bed_file) {
  if (s.store_dir.empty()) return false;
  return keep_in_store(point_entry(s, p), trace, bed_file);
}

} // namespace dosator::validation
