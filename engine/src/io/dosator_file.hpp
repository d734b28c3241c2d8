// The root of every dosator HDF5 file (internal to dosator_io; the trace and the state file share it):
// "format" names the layout, "format_version" its version, "program_version" the code that wrote it, and
// the caller's text and number attributes sit beside them. Layouts: docs/file-formats.md.
#pragma once
#include "dosator/io/hdf5.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>

namespace dosator::detail {

// Throws std::invalid_argument naming `path` for an empty or reserved name, or a name given both as text
// and as a number.
void check_attribute_names(const std::map<std::string, std::string>& text,
                           const std::map<std::string, double>& numbers,
                           const std::set<std::string>& reserved, const std::filesystem::path& path);

// "format", "format_version", "program_version" (dosator's version unless `text` gives one), then `text`
// and `numbers`.
void write_root_attributes(h5::File& f, const std::string& format, std::int64_t format_version,
                           const std::map<std::string, std::string>& text,
                           const std::map<std::string, double>& numbers);

// Opens a dosator file of the given format and a version up to `max_version`; anything else is an
// InputError naming the file (`description` says what was expected, e.g. "dosator trace file").
h5::File open_dosator_file(const std::filesystem::path& path, const std::string& format,
                           std::int64_t max_version, const std::string& description);

// The root attributes other than `reserved`, by kind (integers read as numbers; other kinds skipped).
void read_root_attributes(const h5::File& f, const std::set<std::string>& reserved,
                          std::map<std::string, std::string>& text, std::map<std::string, double>& numbers);

} // namespace dosator::detail
