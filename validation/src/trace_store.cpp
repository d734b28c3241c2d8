#include "trace_store.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/config.hpp"
#include "dosator/process/bed_file.hpp"
#include "tasks.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <ostream>

namespace fs = std::filesystem;

namespace dosator::validation {

namespace {

fs::path summary_path(const Suite& suite, const std::string& bed) {
  return suite.store_dir / "beds" / (bed + ".toml");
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

// The summary: the table row's numbers and the bed's configuration text, which decides whether the summary
// still describes the suite's bed.
void write_summary(const fs::path& file, const BedEntry& b, const BedInfo& info) {
  const toml::table t{{"bed", b.name},
                      {"particles", static_cast<std::int64_t>(info.particles)},
                      {"bulk_density", info.bulk_density},
                      {"solid_fraction", info.solid_fraction},
                      {"height", info.height},
                      {"settling_velocity", info.settling_velocity},
                      {"box_x", info.box_x},
                      {"box_y", info.box_y},
                      {"config", configuration_text(b.config, {})}};
  fs::create_directories(file.parent_path());
  write_file_atomically(file, [&](std::ostream& out) {
    out << "# Summary of a bed of the trace store (dosator validate; validation/README.md, 'The trace "
           "store').\n"
           "# The bed file itself is not stored. SI units.\n"
        << t << "\n";
  });
}

BedInfo read_summary(const fs::path& file, const BedEntry& b) {
  BedInfo info;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return info;
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(file.string() + ": " + std::string(e.description()));
  }
  const auto config = t["config"].value<std::string>();
  if (!config || !same_configuration(*config, configuration_text(b.config, {}))) return info; // stale
  auto number = [&](const char* key) {
    const auto v = t[key].value<double>();
    if (!v) throw InputError(file.string() + ": missing or non-numeric key \"" + key + "\"");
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

// A run's trace in the work folder is reused only on a reused bed (validate.cpp run_task); a stored one has
// no bed beside it, so its own record of the bed's configuration (attribute bed_config, process/dose.cpp)
// must be the suite's bed as it is now.
bool from_suite_bed(const fs::path& trace, const Suite& suite, const RunEntry& e) {
  return written_from(trace, configuration_text(suite.bed(e.bed).config, {}), "bed_config");
}

} // namespace

fs::path stored_trace(const Suite& suite, const RunEntry& e, const std::string& config) {
  if (suite.store_dir.empty()) return {};
  const fs::path p = suite.store_dir / (e.name + ".h5");
  return written_from(p, config) && complete_trace(p) && from_suite_bed(p, suite, e) ? p : fs::path{};
}

fs::path finished_trace(const Suite& suite, const RunEntry& e, const fs::path& work) {
  fs::path in_work = work / "traces" / (e.name + ".h5");
  if (complete_trace(in_work)) return in_work;
  return stored_trace(suite, e, configuration_text(e.config, {}));
}

bool store_trace(const Suite& suite, const RunEntry& e, const fs::path& trace, const fs::path& bed_file) {
  const std::string config = configuration_text(e.config, {});
  if (suite.store_dir.empty() || !stored_trace(suite, e, config).empty()) return false;
  if (!written_from(trace, config) || !complete_trace(trace)) return false; // a --set run is another run
  fs::create_directories(suite.store_dir);
  replace_file_atomically(suite.store_dir / (e.name + ".h5"), [&](const fs::path& tmp) {
    fs::copy_file(trace, tmp, fs::copy_options::overwrite_existing);
  });
  std::error_code ec;
  if (fs::is_regular_file(bed_file, ec))
    write_summary(summary_path(suite, e.bed), suite.bed(e.bed), read_bed(bed_file));
  return true;
}

BedInfo bed_info(const Suite& suite, const BedEntry& b, const fs::path& bed_file) {
  std::error_code ec;
  if (fs::exists(bed_file, ec)) return read_bed(bed_file);
  if (suite.store_dir.empty()) return {};
  return read_summary(summary_path(suite, b.name), b);
}

} // namespace dosator::validation
