// Trace files: a time series of named quantities (the dosing run's measurements) as
// HDF5 (/trace/<name>, one dataset per quantity, in column order) or CSV. Layout: docs/file-formats.md.
//
// Writers are atomic (atomic_file.hpp). Readers throw InputError (naming the file) for anything that is not
// a readable dosator trace file.
#pragma once
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace dosator {

namespace h5 {
class Group;
}

// A time series: columns[k] holds the values of quantity names[k]; all columns have the same length.
// Names: printable ASCII without '/', ',', '"' or spaces, not "." or "..", unique.
struct Trace {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  std::map<std::string, std::string> units;           // name -> unit (optional, per column)
  std::map<std::string, std::string> text_attributes; // e.g. config (complete TOML), program_version
  std::map<std::string, double> number_attributes;    // e.g. dt, seed (store seeds > 2^53 as text)

  // Appends a column; returns its index.
  std::size_t add(const std::string& name, std::vector<double> values, const std::string& unit = {});
  // The column of `name`; throws std::out_of_range naming it when absent.
  const std::vector<double>& column(const std::string& name) const;
};

// /trace/<name> datasets (in column order), `units` attributes on them, the attributes on the root.
// Root attributes "format" and "format_version" are reserved; "program_version" defaults to dosator's
// version. Throws std::invalid_argument for an inconsistent Trace, h5::Error / std::runtime_error on I/O.
void write_trace(const std::filesystem::path& path, const Trace& trace);
// Throws InputError naming the file if it is missing, not HDF5, or not a dosator trace.
Trace read_trace(const std::filesystem::path& path);
// The same layout inside another file (a checkpoint's partial trace): the group <parent>/<name> carries the
// root attributes of a trace file and holds <name>/trace/<quantity>. The file is named in messages only.
void write_trace_group(const h5::Group& parent, const std::string& name, const Trace& trace,
                       const std::filesystem::path& file);
// InputError naming the file and the group when it is missing or not a dosator trace.
Trace read_trace_group(const h5::Group& parent, const std::string& name, const std::filesystem::path& file);
// CSV: header line = names, then one row per sample, %.17g (exact round trip), atomic.
void write_trace_csv(const std::filesystem::path& path, const Trace& trace);

} // namespace dosator
