#include "dosator/io/trace_file.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/hdf5.hpp"
#include "dosator/version.hpp"
#include "dosator_file.hpp"

#include <cstdio>
#include <ostream>
#include <set>
#include <stdexcept>

namespace dosator {

namespace {

constexpr std::int64_t trace_format_version = 1;
const std::set<std::string> trace_reserved{"format", "format_version"};

bool valid_column_name(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name)
    if (c <= ' ' || c > '~' || c == '/' || c == ',' || c == '"') return false;
  return true;
}

void validate_trace(const Trace& t, const std::filesystem::path& path) {
  const std::string where = path.string() + ": trace: ";
  if (t.names.size() != t.columns.size())
    throw std::invalid_argument(where + std::to_string(t.names.size()) + " names for " +
                                std::to_string(t.columns.size()) + " columns");
  std::set<std::string> seen;
  for (std::size_t k = 0; k < t.names.size(); ++k) {
    if (!valid_column_name(t.names[k]))
      throw std::invalid_argument(where + "invalid quantity name '" + t.names[k] +
                                  "' (printable ASCII without spaces, '/', ',' or '\"')");
    if (!seen.insert(t.names[k]).second)
      throw std::invalid_argument(where + "duplicate quantity '" + t.names[k] + "'");
    if (t.columns[k].size() != t.columns[0].size())
      throw std::invalid_argument(where + "column '" + t.names[k] + "' has " +
                                  std::to_string(t.columns[k].size()) + " values, column '" + t.names[0] +
                                  "' has " + std::to_string(t.columns[0].size()));
  }
  for (const auto& [name, unit] : t.units) {
    if (seen.count(name) != 0) continue;
    std::string message = where;
    message += "unit given for unknown quantity '";
    message += name;
    message += "'";
    throw std::invalid_argument(message);
  }
}

void check_trace(const Trace& trace, const std::filesystem::path& path) {
  validate_trace(trace, path);
  detail::check_attribute_names(trace.text_attributes, trace.number_attributes, trace_reserved, path);
}

// <parent>/trace/<name> in column order, each with its `units`.
void write_columns(const h5::Group& parent, const Trace& trace) {
  const h5::Group g = parent.create_group("trace", true);
  for (std::size_t k = 0; k < trace.names.size(); ++k) {
    const h5::Dataset d = g.write(trace.names[k], trace.columns[k]);
    const auto unit = trace.units.find(trace.names[k]);
    if (unit != trace.units.end()) d.set_string_attribute("units", unit->second);
  }
}

void read_columns(const h5::Group& parent, Trace& t) {
  const h5::Group g = parent.open_group("trace");
  for (const std::string& name : g.link_names()) {
    const h5::Dataset d = g.open_dataset(name);
    t.names.push_back(name);
    t.columns.push_back(d.read_double());
    if (d.has_attribute("units")) t.units[name] = d.string_attribute("units");
  }
}

// A trace inside another file: the attributes of a trace file's root on the group (detail::
// write_root_attributes / read_root_attributes take the file's root only).
void write_trace_attributes(const h5::Group& g, const Trace& trace) {
  g.set_string_attribute("format", "dosator-trace");
  g.set_int64_attribute("format_version", trace_format_version);
  if (trace.text_attributes.count("program_version") == 0) g.set_string_attribute("program_version", version);
  for (const auto& [name, value] : trace.text_attributes)
    g.set_string_attribute(name, value);
  for (const auto& [name, value] : trace.number_attributes)
    g.set_double_attribute(name, value);
}

void read_trace_attributes(const h5::Group& g, Trace& t) {
  if (!g.has_attribute("format") || g.attribute_kind("format") != h5::AttributeKind::text ||
      g.string_attribute("format") != "dosator-trace")
    g.fail("not a dosator trace (attribute 'format' is not 'dosator-trace')");
  for (const std::string& name : g.attribute_names()) {
    if (trace_reserved.count(name) != 0) continue;
    const h5::AttributeKind kind = g.attribute_kind(name);
    if (kind == h5::AttributeKind::text)
      t.text_attributes[name] = g.string_attribute(name);
    else if (kind == h5::AttributeKind::real || kind == h5::AttributeKind::integer)
      t.number_attributes[name] = g.double_attribute(name);
  }
}

void check_column_lengths(const Trace& t, const std::string& where) {
  for (std::size_t k = 1; k < t.columns.size(); ++k)
    if (t.columns[k].size() != t.columns[0].size())
      throw InputError(where + "/trace/" + t.names[k] + " has " + std::to_string(t.columns[k].size()) +
                       " values, /trace/" + t.names[0] + " has " + std::to_string(t.columns[0].size()));
}

} // namespace

std::size_t Trace::add(const std::string& name, std::vector<double> values, const std::string& unit) {
  names.push_back(name);
  columns.push_back(std::move(values));
  if (!unit.empty()) units[name] = unit;
  return names.size() - 1;
}

const std::vector<double>& Trace::column(const std::string& name) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return columns.at(k);
  throw std::out_of_range("trace: no quantity '" + name + "'");
}

void write_trace(const std::filesystem::path& path, const Trace& trace) {
  check_trace(trace, path);
  write_hdf5_atomically(path, [&](h5::File& f) {
    detail::write_root_attributes(f, "dosator-trace", trace_format_version, trace.text_attributes,
                                  trace.number_attributes);
    write_columns(f, trace);
  });
}

void write_trace_group(const h5::Group& parent, const std::string& name, const Trace& trace,
                       const std::filesystem::path& file) {
  check_trace(trace, file);
  const h5::Group g = parent.create_group(name);
  write_trace_attributes(g, trace);
  write_columns(g, trace);
}

Trace read_trace(const std::filesystem::path& path) {
  h5::File f = detail::open_dosator_file(path, "dosator-trace", trace_format_version, "dosator trace file");
  Trace t;
  try {
    detail::read_root_attributes(f, trace_reserved, t.text_attributes, t.number_attributes);
    read_columns(f, t);
  } catch (const h5::Error& e) {
    throw InputError(e.what());
  }
  check_column_lengths(t, path.string() + ": ");
  return t;
}

Trace read_trace_group(const h5::Group& parent, const std::string& name, const std::filesystem::path& file) {
  Trace t;
  try {
    if (!parent.has_link(name)) parent.fail("no group /" + name);
    const h5::Group g = parent.open_group(name);
    read_trace_attributes(g, t);
    read_columns(g, t);
  } catch (const h5::Error& e) {
    throw InputError(e.what());
  }
  check_column_lengths(t, file.string() + ": /" + name);
  return t;
}

void write_trace_csv(const std::filesystem::path& path, const Trace& trace) {
  validate_trace(trace, path);
  const std::size_t rows = trace.columns.empty() ? 0 : trace.columns[0].size();
  write_file_atomically(path, [&](std::ostream& out) {
    for (std::size_t k = 0; k < trace.names.size(); ++k)
      out << (k ? "," : "") << trace.names[k];
    out << '\n';
    char buffer[32];
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t k = 0; k < trace.columns.size(); ++k) {
        std::snprintf(buffer, sizeof buffer, "%.17g", trace.columns[k][r]);
        if (k) out << ',';
        out << buffer;
      }
      out << '\n';
    }
  });
}

} // namespace dosator
