#include "store_files.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/config.hpp"
#include "dosator/process/bed_file.hpp"
#include "tasks.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <ostream>
#include <system_error>

namespace fs = std::filesystem;

namespace dosator::validation {

namespace {

// The summary: the table row's numbers and the bed's configuration text, which decides whether the summary
// still describes the bed.
void write_bed_summary(const StoreEntry& entry, const BedInfo& info) {
  const toml::table t{{"bed", entry.bed_name},
                      {"particles", static_cast<std::int64_t>(info.particles)},
                      {"bulk_density", info.bulk_density},
                      {"solid_fraction", info.solid_fraction},
                      {"height", info.height},
                      {"settling_velocity", info.settling_velocity},
                      {"box_x", info.box_x},
                      {"box_y", info.box_y},
                      {"config", entry.bed_config}};
  fs::create_directories(entry.summary.parent_path());
  write_file_atomically(entry.summary, [&](std::ostream& out) {
    out << "# Summary of a bed of the trace store (" << entry.writer
        << ", 'The trace store').\n"
           "# The bed file itself is not stored. SI units.\n"
        << t << "\n";
  });
}

} // namespace

bool stands_for(const fs::path& trace, const StoreEntry& entry) {
  return written_from(trace, entry.config) && complete_trace(trace) &&
         written_from(trace, entry.bed_config, "bed_config");
}

fs::path stored_copy(const StoreEntry& entry) {
  return stands_for(entry.trace, entry) ? entry.trace : fs::path{};
}

bool keep_in_store(const StoreEntry& entry, const fs::path& trace, const fs::path& bed_file) {
  // A trace of another configuration (a --set run of a suite) is another run: never stored.
  if (!stored_copy(entry).empty() || !stands_for(trace, entry)) return false;
  fs::create_directories(entry.trace.parent_path());
  replace_file_atomically(entry.trace, [&](const fs::path& tmp) {
    fs::copy_file(trace, tmp, fs::copy_options::overwrite_existing);
  });
  std::error_code ec;
  if (fs::is_regular_file(bed_file, ec)) write_bed_summary(entry, read_bed(bed_file));
  return true;
}

BedInfo read_bed(const fs::path& bed) {
  BedInfo b;
  const BedFile f = read_bed_file(bed); // a file that is not a bed is refused, naming the attribute
  b.have = true;
  b.particles = f.state.particles.size();
  b.bulk_density = f.bulk_density.value_or(0);
  b.solid_fraction = f.solid_fraction.value_or(0);
  b.height = f.bed_height;
  b.settling_velocity = f.settling_velocity.value_or(0);
  b.box_x = f.box_x;
  b.box_y = f.box_y;
  return b;
}

BedInfo read_bed_summary(const StoreEntry& entry) {
  BedInfo info;
  std::error_code ec;
  if (!fs::is_regular_file(entry.summary, ec)) return info;
  toml::table t;
  try {
    t = toml::parse_file(entry.summary.string());
  } catch (const toml::parse_error& e) {
    throw InputError(entry.summary.string() + ": " + std::string(e.description()));
  }
  const auto config = t["config"].value<std::string>();
  if (!config || !same_configuration(*config, entry.bed_config)) return info; // stale
  auto number = [&](const char* key) {
    const auto v = t[key].value<double>();
    if (!v) throw InputError(entry.summary.string() + ": missing or non-numeric key \"" + key + "\"");
    return *v;
  };
  info.particles = static_cast<std::size_t>(number("particles"));
  info.bulk_density = number("bulk_density");
  info.solid_fraction = number("solid_fraction");
  info.height = number("height");
  info.settling_velocity = number("settling_velocity");
  info.box_x = number("box_x");
  info.box_y = number("box_y");
  info.have = true;
  return info;
}

std::string store_name(const fs::path& store_dir, const fs::path& report_dir) {
  const fs::path rel = store_dir.lexically_relative(fs::absolute(report_dir).lexically_normal());
  return !rel.empty() && *rel.begin() != ".." ? rel.string() : store_dir.string();
}

} // namespace dosator::validation
