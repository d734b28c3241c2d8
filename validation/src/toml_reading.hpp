// Reading the suite runner's own TOML files (suite manifests, calibration studies): one table's keys with
// unknown keys rejected by name, arrays of tables, parse errors with line and column (private to
// dosator_validation).
#pragma once
#include "dosator/error.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace dosator::validation {

// Reads the keys of one TOML table and, at finish(), rejects the keys nobody asked for.
class TableReader {
public:
  TableReader(const toml::table& t, std::string where) : t_(t), where_(std::move(where)) {}
  std::string string(const std::string& key, bool required, const std::string& fallback = {}) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) throw InputError(where_ + ": missing key \"" + key + "\"");
      return fallback;
    }
    const auto v = n->value<std::string>();
    if (!v) throw InputError(where_ + ": " + key + " must be a string");
    return *v;
  }
  double number(const std::string& key, bool required, double fallback = 0) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) throw InputError(where_ + ": missing key \"" + key + "\"");
      return fallback;
    }
    const auto v = n->value<double>();
    if (!v || !std::isfinite(*v)) throw InputError(where_ + ": " + key + " must be a finite number");
    return *v;
  }
  bool boolean(const std::string& key, bool fallback) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) return fallback;
    const auto v = n->value<bool>();
    if (!v) throw InputError(where_ + ": " + key + " must be true or false");
    return *v;
  }
  long integer(const std::string& key, bool required, long fallback = 0) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) throw InputError(where_ + ": missing key \"" + key + "\"");
      return fallback;
    }
    const auto v = n->value_exact<std::int64_t>();
    if (!v) throw InputError(where_ + ": " + key + " must be an integer");
    return static_cast<long>(*v);
  }
  std::vector<std::string> strings(const std::string& key) {
    used_.insert(key);
    std::vector<std::string> out;
    const toml::node* n = t_.get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) throw InputError(where_ + ": " + key + " must be an array of strings");
    for (const toml::node& e : *a) {
      const auto v = e.value<std::string>();
      if (!v) throw InputError(where_ + ": " + key + " must be an array of strings");
      out.push_back(*v);
    }
    return out;
  }
  // A sub-table, or nullptr when the key is absent (InputError when it is something else).
  const toml::table* table(const std::string& key) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) return nullptr;
    if (!n->as_table()) throw InputError(where_ + ": " + key + " must be a table [" + key + "]");
    return n->as_table();
  }
  // An array of finite numbers (InputError naming the key otherwise); empty when absent and not required.
  std::vector<double> numbers(const std::string& key, bool required) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) throw InputError(where_ + ": missing key \"" + key + "\"");
      return {};
    }
    const toml::array* a = n->as_array();
    if (!a) throw InputError(where_ + ": " + key + " must be an array of numbers");
    std::vector<double> out;
    for (const toml::node& x : *a) {
      const auto v = x.value<double>();
      if (!v || !std::isfinite(*v))
        throw InputError(where_ + ": " + key + " must be an array of finite numbers");
      out.push_back(*v);
    }
    return out;
  }
  void skip(const std::string& key) { used_.insert(key); }
  void finish() const {
    for (const auto& [k, v] : t_)
      if (!used_.count(std::string(k.str())))
        throw InputError(where_ + ": unknown key \"" + std::string(k.str()) + "\"");
  }

private:
  const toml::table& t_;
  std::string where_;
  std::set<std::string> used_;
};

// `text` relative to `dir`, made absolute; InputError naming `where` if it is not a regular file.
inline std::filesystem::path existing_file(const std::filesystem::path& dir, const std::string& text,
                                           const std::string& where) {
  std::filesystem::path p = std::filesystem::absolute(dir / text).lexically_normal();
  if (!std::filesystem::is_regular_file(p)) throw InputError(where + ": " + p.string() + " is not a file");
  return p;
}

inline const toml::array* array_of_tables(const toml::table& root, const std::string& key,
                                          const std::string& where) {
  const toml::node* n = root.get(key);
  if (!n) return nullptr;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables())
    throw InputError(where + ": " + key + " must be an array of tables [[" + key + "]]");
  return a;
}

inline toml::table parse_manifest(const std::filesystem::path& file) {
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << file.string() << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw InputError(m.str());
  }
}

} // namespace dosator::validation
