#include "trace_store.hpp"

#include "dosator/io/config.hpp"
#include "tasks.hpp"

#include <system_error>

namespace fs = std::filesystem;

namespace dosator::validation {

namespace {

// Run `e`'s place in the suite's store: its trace, the summary of its bed (per bed: runs share beds) and
// the suite's bed configuration, which a stored trace must have been computed on.
StoreEntry entry_of(const Suite& suite, const RunEntry& e, const std::string& config) {
  return {suite.store_dir / (e.name + ".h5"),
          suite.store_dir / "beds" / (e.bed + ".toml"),
          e.bed,
          config,
          configuration_text(suite.bed(e.bed).config, {}),
          "dosator validate; validation/README.md"};
}

} // namespace

fs::path stored_trace(const Suite& suite, const RunEntry& e, const std::string& config) {
  if (suite.store_dir.empty()) return {};
  return stored_copy(entry_of(suite, e, config));
}

fs::path finished_trace(const Suite& suite, const RunEntry& e, const fs::path& work) {
  fs::path in_work = work / "traces" / (e.name + ".h5");
  if (complete_trace(in_work)) return in_work;
  return stored_trace(suite, e, configuration_text(e.config, {}));
}

bool store_trace(const Suite& suite, const RunEntry& e, const fs::path& trace, const fs::path& bed_file) {
  if (suite.store_dir.empty()) return false;
  return keep_in_store(entry_of(suite, e, configuration_text(e.config, {})), trace, bed_file);
}

BedInfo bed_info(const Suite& suite, const BedEntry& b, const fs::path& bed_file) {
  std::error_code ec;
  if (fs::exists(bed_file, ec)) return read_bed(bed_file);
  if (suite.store_dir.empty()) return {};
  StoreEntry entry;
  entry.summary = suite.store_dir / "beds" / (b.name + ".toml");
  entry.bed_config = configuration_text(b.config, {});
  return read_bed_summary(entry);
}

} // namespace dosator::validation
