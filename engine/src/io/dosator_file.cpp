#include "dosator_file.hpp"

#include "dosator/error.hpp"
#include "dosator/version.hpp"

#include <stdexcept>

namespace dosator::detail {

void check_attribute_names(const std::map<std::string, std::string>& text,
                           const std::map<std::string, double>& numbers,
                           const std::set<std::string>& reserved, const std::filesystem::path& path) {
  auto check_one = [&](const std::string& name) {
    if (name.empty()) throw std::invalid_argument(path.string() + ": empty attribute name");
    if (reserved.count(name) != 0)
      throw std::invalid_argument(path.string() + ": attribute name '" + name + "' is reserved");
  };
  for (const auto& [name, value] : text)
    check_one(name);
  for (const auto& [name, value] : numbers) {
    check_one(name);
    if (text.count(name) != 0)
      throw std::invalid_argument(path.string() + ": attribute '" + name +
                                  "' is given as text and as a number");
  }
}

void write_root_attributes(h5::File& f, const std::string& format, std::int64_t format_version,
                           const std::map<std::string, std::string>& text,
                           const std::map<std::string, double>& numbers) {
  f.set_string_attribute("format", format);
  f.set_int64_attribute("format_version", format_version);
  if (text.count("program_version") == 0) f.set_string_attribute("program_version", dosator::version);
  for (const auto& [name, value] : text)
    f.set_string_attribute(name, value);
  for (const auto& [name, value] : numbers)
    f.set_double_attribute(name, value);
}

h5::File open_dosator_file(const std::filesystem::path& path, const std::string& format,
                           std::int64_t max_version, const std::string& description) {
  h5::File f;
  try {
    f = h5::File::open(path);
  } catch (const h5::Error& e) {
    throw InputError(std::string(e.what()) + " (expected a " + description + ")");
  }
  std::string found;
  try {
    if (f.has_attribute("format") && f.attribute_kind("format") == h5::AttributeKind::text)
      found = f.string_attribute("format");
  } catch (const h5::Error& e) {
    throw InputError(std::string(e.what()) + " (expected a " + description + ")");
  }
  if (found != format)
    throw InputError(path.string() + ": not a " + description + " (root attribute 'format' is " +
                     (found.empty() ? std::string("missing") : "'" + found + "'") + ", expected '" + format +
                     "')");
  std::int64_t version = 0;
  try {
    version = f.int64_attribute("format_version");
  } catch (const h5::Error& e) {
    throw InputError(e.what());
  }
  if (version < 1 || version > max_version)
    throw InputError(path.string() + ": " + description + " format version " + std::to_string(version) +
                     " is not supported (this dosator reads up to " + std::to_string(max_version) + ")");
  return f;
}

void read_root_attributes(const h5::File& f, const std::set<std::string>& reserved,
                          std::map<std::string, std::string>& text, std::map<std::string, double>& numbers) {
  for (const std::string& name : f.attribute_names()) {
    if (reserved.count(name) != 0) continue;
    switch (f.attribute_kind(name)) {
    case h5::AttributeKind::text:
      text[name] = f.string_attribute(name);
      break;
    case h5::AttributeKind::real:
    case h5::AttributeKind::integer:
      numbers[name] = f.double_attribute(name);
      break;
    case h5::AttributeKind::other:
      break; // written by another tool; not ours to interpret
    }
  }
}

} // namespace dosator::detail
